#pragma once
// The leading mode and the verdict at one wave vector, from the whole finite spectrum.
//
// The spectrum is computed by dense QZ (every finite eigenvalue: the certificate that nothing lies
// to the right of the leading mode) at two non-nested resolutions and classified (spectrum.hpp).
// The leading candidate is the rightmost eigenvalue that is neither continuum nor infinite, full
// stop: no rule may substitute a deeper mode. If it is not converged, the resolution is raised
// along the ladder (auto) and, if it never converges, the point is `unresolved` and reports the
// candidate as such.
//
// Verdicts: stable (leading physical mode and the continuum in Re σ <= 0; or an unconverged
// candidate whose drift between the two finest resolutions, times stable_margin, cannot bring it
// to Re σ = 0 — then no growth rate is claimed), unstable (leading
// physical mode with Re σ > 0, or a continuum reaching Re σ > 0), ill-posed (the rightmost
// eigenvalue is positive and grows with the resolution and with |k|, and the frozen-coefficient
// short-wave analysis of the base state says ill-posed in that direction), unresolved (with a
// reason).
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
};
std::string reason_text(Reason r);

// The local (frozen-coefficient, short-wave) well-posedness of the base state in one horizontal
// direction (stability/shortwave.hpp): the largest leading-order Re σ/|k|² over the column and the
// vertical tilt, normalised by η_s/φ, is < −tol (well-posed), > tol (ill-posed), or in between.
enum class Criterion { well_posed, ill_posed, unknown };

struct DispersionSettings {
  ClassifySettings classify;
  bool auto_refine = true;                     // climb the ladder at unresolved points
  double criterion_tol = 1e-8;  // of the normalised frozen-coefficient rate
  double growth_factor = 1.5;  // rightmost Re σ must grow by this factor over the ladder for ill-posed
  // An unconverged leading candidate still certifies `stable` when Re σ + stable_margin |drift| < 0.
  double stable_margin = 10;
};

struct Point {
  double kx = 0, ky = 0;
  cplx sigma{NAN, NAN};     // leading candidate (NaN when the spectrum has none)
  cplx sigma_check{NAN, NAN};
  bool converged = false;   // the candidate is a physical (converged) eigenvalue
  Verdict verdict = Verdict::unresolved;
  Reason reason = Reason::none;
  int degree = 0, check_degree = 0;  // the pair the verdict comes from
  int candidates = 0;                // finite eigenvalues at `degree`
  int continuum = 0;                 // of which classified continuum
  double band_min = NAN, band_max = NAN;  // Re σ range of the continuous spectrum (NaN: none)
  double rightmost_first = NAN;      // rightmost candidate's Re σ at the first pair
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

// The σ a result reports as p's growth rate and frequency (tables, CSV, HDF5): the converged
// eigenvalue where the verdict is stable or unstable, or the unstable continuum's edge; NaN
// wherever the verdict rests on no converged number (ill-posed: the rightmost eigenvalue only
// reflects the resolution; unresolved; stable by the margin rule with an unconverged candidate).
// The candidate itself (p.sigma) is reported beside it, under its own name, never as a growth rate.
cplx reported_sigma(const Point& p);

class Dispersion {
 public:
  Dispersion(const Ladder& ladder, DispersionSettings s);
  // Never throws for a numerical failure at the point: the verdict is then `unresolved`.
  // With `levels`, the classified spectrum of every ladder level the analysis climbed (level 1 up
  // to p.degree's) is returned in it: what `stripes spectrum` prints, without a second QZ.
  Point at(double kx, double ky, std::vector<Spectrum>* levels = nullptr) const;
  // The spectrum at ladder level i (>= 1), classified against level i − 1.
  Spectrum spectrum(int level, double kx, double ky) const;
  // The eigenvector of p's candidate, at p.degree.
  Eigenpair mode(const Point& p) const;
  // The frozen-coefficient criterion in the direction of (kx, ky) about the main level's base
  // state (cached per direction).
  Criterion local_criterion(double kx, double ky) const;
  const DispersionSettings& settings() const { return s_; }
  const Ladder& ladder() const { return ladder_; }

 private:
  Point analyse(double kx, double ky, std::vector<Spectrum>* levels) const;
  // Level i's spectrum `fine` classified against level i − 1's `other`.
  Spectrum classified(int level, double kx, double ky, const Finite& fine, const Finite& other) const;
  // Ill-posedness in the direction of (kx, ky), at |k| = K = max(|k|, 1/d): the rightmost Re σ is
  // positive at the next degree of the ladder, larger than at the main degree by growth_factor,
  // and (unless the frozen analysis says ill-posed) larger still at 4K. A converged finite-k instability does not move with the degree; the
  // growth of an ill-posed problem (∝ |k|, reached through the vertical wavenumbers the column
  // resolves) does. Cached per direction.
  bool short_wave_growth(double kx, double ky) const;
  // Largest Re σ of the finite eigenvalues at ladder level `level` and (kx, ky).
  double rightmost_finite(int level, double kx, double ky) const;
  const Ladder& ladder_;
  DispersionSettings s_;
  mutable std::vector<std::tuple<double, double, bool>> short_wave_cache_;
  mutable std::vector<std::tuple<double, double, Criterion>> criterion_cache_;
};

}  // namespace stripes::stability
