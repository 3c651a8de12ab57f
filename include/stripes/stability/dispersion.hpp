#pragma once
// The leading mode and the verdict at one wave vector, from the whole finite spectrum.
//
// The spectrum is computed by dense QZ (every finite eigenvalue: the certificate that nothing lies
// to the right of the leading mode) at non-nested resolutions up a ladder and classified against the
// two coarser ones (spectrum.hpp). The reported mode is the rightmost physical eigenvalue; the
// leading candidate is the rightmost eigenvalue that is neither continuum nor infinite.
//
// The verdict asks one question: is the sign certain? Each eigenvalue carries an error estimate
// (its drift over the non-nested resolutions, enlarged where the sequence contracts slowly); with
// the safety factor F (sign_factor):
//   unstable   a physical eigenvalue with Re σ > F·error (or a continuum reaching Re σ > 0);
//   stable     every physical and every unresolved eigenvalue with Re σ > −window has
//              Re σ + F·error < 0, and every
//              continuum member near Re σ = 0 or right of the band has been shown one by its
//              movement over three resolutions (spectrum.hpp);
//   ill-posed  the rightmost eigenvalue is positive and grows with the resolution and with |k|, and
//              the frozen-coefficient short-wave analysis of the base state says ill-posed in that
//              direction;
//   unresolved otherwise, with a reason.
// The ladder is climbed (auto) until the sign is certain and the leading candidate is the reported
// mode with its digits converged (agree_tol), or to its top. A point with a certain sign is never
// `unresolved`; the digits of the growth rate are judged separately (`converged`, `error`).
#include <functional>
#include <string>
#include <tuple>
#include <vector>

#include "stripes/stability/ladder.hpp"
#include "stripes/stability/solvers.hpp"
#include "stripes/stability/spectrum.hpp"

namespace stripes::stability {

enum class Verdict { stable = 0, unstable = 1, ill_posed = 2, unresolved = 3 };
std::string verdict_name(Verdict v);  // "stable", "unstable", "ill-posed", "unresolved"

enum class Reason {
  none = 0,
  not_converged = 1,          // the rightmost candidate moved between the two finest resolutions
  grows_with_resolution = 2,  // it grows with the degree while the frozen analysis says well-posed
  no_level = 3,               // the base state could not be solved at a raised degree
  error = 4,                  // a numerical failure at this point (the sweep goes on)
  unstable_continuum = 5,     // the continuous spectrum reaches Re σ > 0
  stable_unconverged = 6,     // stable although the candidate is not converged (stable_margin)
  frozen_only = 7,            // the frozen analysis says ill-posed; the column problem shows no growth
  unexplained_right = 8,      // unstable, but an unresolved eigenvalue lies right of the reported mode
  tail_grows = 9,             // the column says stable, the short-wave limit predicts growth at this k
};
std::string reason_text(Reason r);

// The local (frozen-coefficient, short-wave) well-posedness of the base state in one horizontal
// direction (stability/shortwave.hpp): the largest leading-order Re σ/|k|² over the column and the
// vertical tilt, normalised by η_s/φ, is < −tol (well-posed), > tol (ill-posed), or in between.
enum class Criterion { well_posed, ill_posed, unknown };

// Which eigenvalues a verdict is about. At k_x = 0 the problem is real, so an eigenvalue is real (a
// stationary mode) or one of a conjugate pair (an oscillatory one): a family's verdict says whether
// that family grows, and is certified as the whole spectrum's is (every eigenvalue of the family
// right of −window accounted for; the continuous spectrum, real, belongs to the stationary family).
// `stripes onset -onset_family` certifies each branch's θ_c with it. At k_x != 0 every eigenvalue is
// complex and the family is ignored.
enum class Family { any = 0, stationary = 1, oscillatory = 2 };
std::string family_name(Family f);   // "any", "stationary", "oscillatory"
Family parse_family(const std::string& s);  // throws std::invalid_argument

struct DispersionSettings {
  ClassifySettings classify;
  Family family = Family::any;
  bool auto_refine = true;                     // climb the ladder at unresolved points
  double criterion_tol = 1e-8;  // of the normalised frozen-coefficient rate
  double growth_factor = 1.5;  // rightmost Re σ must grow by this factor over the ladder for ill-posed
  // The sign of an eigenvalue is certain when |Re σ| > sign_factor × its error estimate.
  double sign_factor = 10;
  // [sqrt(g/d)]: `stable` needs every physical and unresolved eigenvalue with Re σ > −window left
  // of 0 by sign_factor × its error; further left lies the discretisation's own tail (measured,
  // jop2006 C, 30°, k = 0.12, degree 67: Re σ ≈ −50 … −80 drifting by 0.03–6 between degrees).
  double window = 1.0;
  // Climb on, once the sign is certain, until the reported mode's digits converge (agree_tol). The
  // onset search needs signs only (its g(θ) carries the error estimate).
  bool climb_for_digits = true;
};

struct Point {
  double kx = 0, ky = 0;
  cplx sigma{NAN, NAN};     // leading candidate (NaN when the spectrum has none)
  cplx sigma_check{NAN, NAN};
  double error = NAN;       // estimated |sigma − sigma_exact| (spectrum.hpp)
  bool physical = false;    // the candidate is a physical eigenvalue (isolated, tracked over resolutions)
  bool converged = false;   // ... and its digits agree to agree_tol
  int sign = 0;             // certified sign of the verdict: +1 unstable, −1 stable, 0 none
  Verdict verdict = Verdict::unresolved;
  Reason reason = Reason::none;
  int degree = 0, check_degree = 0;  // the pair the verdict comes from
  int candidates = 0;                // finite eigenvalues at `degree`
  int continuum = 0;                 // of which classified continuum
  double band_min = NAN, band_max = NAN;  // Re σ range of the continuous spectrum (NaN: none)
  double rightmost_first = NAN;      // rightmost candidate's Re σ at the first pair
  double layer = 0;                  // δ [d] of the layer-map ladder the digits come from (0: the main ladder)
};

// The verdict of a whole sweep: ill-posed if any point is, else unstable if any point is (best: the
// largest converged growth rate, at_edge when it sits at an end of the grid), else unresolved if
// any point is, else stable (best: the largest converged growth rate).
struct Summary {
  Verdict verdict = Verdict::unresolved;
  int best = -1;
  bool at_edge = false;
  int count[4] = {0, 0, 0, 0};  // points per verdict
};
Summary summarise(const std::vector<Point>& points);

// The verdict a classified spectrum supports by itself (no ill-posedness evidence): unstable, stable
// or unresolved, the eigenvalue reported, and whether the ladder may stop there.
struct Decision {
  Verdict verdict = Verdict::unresolved;
  Reason reason = Reason::not_converged;
  int report = -1;  // index into sp.eig (-1: none)
  int sign = 0;
  bool done = false;
};
Decision decide(const Spectrum& sp, const DispersionSettings& s);
// The point's verdict from that decision (p carries its candidate, and reason no_level when a level
// could not be built) and the ill-posedness evidence: the frozen-coefficient criterion of the
// direction and whether the rightmost eigenvalue grows with the resolution (and with |k|). Growth
// with ill-posed (or unknown) criterion: ill-posed; growth, well-posed criterion, no certified sign:
// unresolved (reason 2); an ill-posed criterion without growth: unresolved (reason 7).
void judge(Point& p, const Decision& dec, const Spectrum& sp, Criterion crit, bool grows);
// The short-wave limit's word on a judged point at k_x = 0 (prediction: its σ at this k, NaN where it
// predicts nothing): a `stable` point where it predicts growth is `unresolved` (reason 9), whatever
// the column's certificate says — the two methods disagree and neither is shown wrong.
void guard_tail(Point& p, double prediction);

// The σ a result reports as p's growth rate and frequency (tables, CSV, HDF5): the physical
// eigenvalue where the verdict is stable or unstable (its accuracy is p.error; p.converged says
// whether it meets agree_tol), or the unstable continuum's edge; NaN wherever the verdict rests on
// no physical eigenvalue (ill-posed: the rightmost eigenvalue only reflects the resolution;
// unresolved; stable with an unresolved candidate certified left of 0 by its own drift).
// The candidate itself (p.sigma) is reported beside it, under its own name, never as a growth rate.
cplx reported_sigma(const Point& p);

// What a search over wavenumbers asks of one flow: the verdict point at a wave vector. The onset
// search (onset.hpp) depends on this alone, so that it can be tested on a synthetic g(θ, k).
class PointSource {
 public:
  virtual ~PointSource() = default;
  virtual Point at(double kx, double ky) const = 0;
};

// A second ladder per wave vector for the digits of a certified growing mode: the layer map that
// follows the surface layer (study::FlowProblem, docs/numerics.md). The ladders it returns must
// outlive the Dispersion; returning the main ladder means "none other".
using LadderFor = std::function<const Ladder&(double kx, double ky)>;

class Dispersion : public PointSource {
 public:
  // The verdict always comes from `ladder`. With `digits`, a point that is certified `unstable` at k_x
  // = 0 but whose digits did not converge on it (the stripe mode at large k) is analysed again on
  // digits(kx, ky); when that ladder certifies the same sign and converges, to an eigenvalue within
  // the first's error estimate (×sign_factor), the point reports its digits (Point::layer says so).
  Dispersion(const Ladder& ladder, DispersionSettings s, LadderFor digits = {});
  // Never throws for a numerical failure at the point: the verdict is then `unresolved`.
  Point at(double kx, double ky) const override { return at(kx, ky, nullptr); }
  // With `levels`, the classified spectrum of every ladder level the analysis climbed (level 1 up
  // to p.degree's) is returned in it: what `stripes spectrum` prints, without a second QZ.
  Point at(double kx, double ky, std::vector<Spectrum>* levels) const;
  // The spectrum at ladder level i (>= 1), classified against level i − 1.
  Spectrum spectrum(int level, double kx, double ky) const;
  // The eigenvector of p's candidate, at p.degree.
  Eigenpair mode(const Point& p) const;
  // The frozen-coefficient criterion in the direction of (kx, ky) about the main level's base
  // state (cached per direction).
  Criterion local_criterion(double kx, double ky) const;
  // The short-wave limit's prediction of Re σ at k_x = 0, k (model C, P₀ = 0, docs/model.md §15):
  // k^-1/2 (s₀ + s₁ k^-2) where the limit has a growing isolated eigenvalue s₀ with a certain sign and
  // k is beyond the two-term expansion's own root (k > 2 sqrt(|s₁|/s₀)); NaN otherwise. A `stable`
  // verdict there would contradict it: near θ_∞ the stripe mode sits on the continuum's edge (σ ≈ 0),
  // where no rule on the discrete spectrum separates them, and the point is `unresolved` (reason 9).
  double tail_prediction(double k) const;
  const DispersionSettings& settings() const { return s_; }
  // The ladder of the verdicts; level 1 carries the main column's base state.
  const Ladder& ladder() const { return main_; }
  // The ladder p's degree refers to: the digits' ladder where p.layer > 0, else the main one.
  const Ladder& ladder_of(const Point& p) const { return p.layer > 0 && digits_ ? digits_(p.kx, p.ky) : main_; }
  // The level at p.degree on the ladder of p's wave vector (throws std::invalid_argument if none).
  const Level& level_of(const Point& p) const;

 private:
  Point analyse(const Ladder& ladder, double kx, double ky, std::vector<Spectrum>* levels) const;
  // p's digits from the digits' ladder, where they converge there (see the constructor).
  void refine_digits(Point& p) const;
  // Level i's spectrum `fine` classified against level i − 1's `other` and level i − 2's `older`.
  Spectrum classified(const Ladder& ladder, int level, double kx, double ky, const Finite& fine, const Finite& other,
                      const Finite* older) const;
  // Ill-posedness in the direction of (kx, ky), at |k| = K = max(|k|, 1/d): the rightmost Re σ is
  // positive at the next degree of the ladder, larger than at the main degree by growth_factor,
  // and (unless the frozen analysis says ill-posed) larger still at 4K. A converged finite-k instability does not move with the degree; the
  // growth of an ill-posed problem (∝ |k|, reached through the vertical wavenumbers the column
  // resolves) does. Cached per direction.
  bool short_wave_growth(double kx, double ky) const;
  // Largest Re σ of the finite eigenvalues at level `level` of `ladder` and (kx, ky).
  double rightmost_finite(const Ladder& ladder, int level, double kx, double ky) const;
  const Ladder& main() const { return main_; }
  const Ladder& main_;
  LadderFor digits_;
  DispersionSettings s_;
  mutable std::vector<std::tuple<double, double, bool>> short_wave_cache_;
  mutable std::vector<std::tuple<double, double, Criterion>> criterion_cache_;
  mutable bool tail_done_ = false;
  mutable double tail_s0_ = NAN, tail_s1_ = NAN;
};

}  // namespace stripes::stability
