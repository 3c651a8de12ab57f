#pragma once
// The onset of longitudinal rolls (k_x = 0): the neutral angle θ_c where the largest converged
// growth rate over k, g(θ) = max_k Re σ(θ, k), crosses zero (docs/onset.md).
//
// g(θ) at one angle: a coarse log k-grid, then a golden-section maximisation in log k about the
// best physical point. θ_c: the range's upper end is capped where steady uniform flow ends (no base
// state: found by bisection, noted); both ends must be certified (stable: every k certified stable;
// unstable: a certified growing mode), the bracket is narrowed on the verdict while its upper end is
// ill-posed, then on g(θ) by the Illinois false-position method to the angle tolerance. An
// unresolved angle decides nothing: at an end the search stops (io::NoSolution, naming it); inside
// the bracket the narrowing stops there, the bracket stays certified at both ends, and the result
// says it was not narrowed to the tolerance (`certified` false, a note).
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "stripes/stability/dispersion.hpp"
#include "stripes/stability/location.hpp"

namespace stripes::stability {

struct OnsetSettings {
  double k_min = 0.1, k_max = 10.0;  // [1/d]
  int k_grid = 9;                    // coarse log k-grid points
  double k_rtol = 1e-3;              // golden-section stop: bracket width in ln k
  double theta_tol = 1e-3;           // bracket width that stops the θ search [unit of θ]
  double flat_tol = 1e-4;            // k_c's range: Re σ within this of the max [sqrt(g/d)]
  int flat_steps = 5;                // bisections in ln k of each end of that range
};

// The growth over k at one angle.
struct KMax {
  double theta = 0;
  Verdict verdict = Verdict::unresolved;  // summarise() of every point evaluated
  int count[4] = {0, 0, 0, 0};
  double k = NAN;          // argmax of the converged growth rate (NaN: no converged point)
  double growth = NAN;     // its Re σ
  double frequency = NAN;  // its Im σ
  bool at_edge = false;    // k sits at an end of [k_min, k_max]: the maximum may lie outside
  double ill_posed_k = NAN;  // the first ill-posed wavenumber met (NaN: none)
  // The rightmost candidate Re σ over the unresolved points, and its k (NaN: none).
  double unresolved_growth = NAN, unresolved_k = NAN;
  std::vector<Point> points;  // every point evaluated, ascending k
};

// A Dispersion at angle θ (owning its ladder); may throw io::NoSolution (no steady flow).
using DispersionAt = std::function<std::shared_ptr<const Dispersion>(double theta)>;
// The verdict points at angle θ (a Dispersion, or a synthetic source in tests); may throw
// io::NoSolution (no steady flow).
using SourceAt = std::function<std::shared_ptr<const PointSource>(double theta)>;

KMax max_growth(const PointSource& d, double theta, const OnsetSettings& s);

struct Onset {
  // The root of g(θ) interpolated in the final bracket; its unstable end when the stable end is
  // unresolved (no neutral point to interpolate, see the notes).
  double theta_c = NAN;
  double lo = NAN, hi = NAN;  // final bracket: stable at lo, unstable at hi
  KMax at_c;                  // the k-curve at θ_c (k_c and its range come from it)
  double k_c = NAN;           // at_c.k
  double k_lo = NAN, k_hi = NAN;  // where Re σ(θ_c, k) >= max − flat_tol
  bool lo_open = false, hi_open = false;  // that edge met an unresolved point or the k-range's end
  // Both ends carry certified verdicts (every k stable at lo, a certified growing mode at hi) and
  // the bracket closed to theta_tol; false when an undecided angle stopped the narrowing.
  bool certified = true;
  // When the range was capped: the last angle with a base state and the first without.
  double steady_last = NAN, steady_end = NAN;
  std::vector<KMax> history;  // every angle evaluated, in order
  std::vector<std::string> notes;
};

// Throws io::NoSolution when the range holds no onset, when it is ill-posed before unstable (the
// message names the angle), or when an unresolved angle leaves the bracket undecided.
Onset find_onset(const SourceAt& at, double theta_lo, double theta_hi, const OnsetSettings& s);

// The k-range about k_c where Re σ(θ, k) >= growth − flat_tol, from the points of `m` and
// bisection in ln k; an edge is open where an unresolved point or the k-range's end bounds it.
struct FlatRange {
  double lo = NAN, hi = NAN;
  bool lo_open = false, hi_open = false;
};
FlatRange flat_range(const PointSource& d, const KMax& m, const OnsetSettings& s);

// A periodic width W admits only k_n = 2πn/W.
struct Quantised {
  int n_nearest = 0;  // the n with k_n closest to k_c
  int n_first = 0;    // the n of the largest converged Re σ among those tried (0: none converged)
  double growth_first = NAN;
  std::vector<int> n;  // tried
  std::vector<Point> points;
};
// The modes n_nearest − span .. n_nearest + span (n >= 1) at angle θ (just above θ_c).
Quantised quantise(const Dispersion& d, double k_c, double width, int span);

// Several branches. At k_x = 0 the problem is real: an eigenvalue is real (a stationary mode) or one
// of a pair (an oscillatory one, Im σ > 0 kept). A branch is (family, rank j): the j-th rightmost
// converged physical eigenvalue of its family, taken only where the point's leading candidate is
// usable; its growth is g(θ) = max over the scan's k-grid of its Re σ, and it crosses where g turns
// positive. Two families in distinct k-bands (one unstable mode per k) are thus two branches; two
// branches of one family at the same k are ranks 1 and 2. `bands` counts, per scan angle, the
// disjoint k-bands where the leading mode grows.
struct BranchSettings {
  int ranks = 2;               // ranks scanned per family
  int angles = 9;              // scan angles, uniform on the search range [θ_min, θ_max]
  double k_min = 0.02, k_max = 10.0;  // the scan's log k-grid [1/d]
  int k_grid = 15;
  int steps = 5;               // bisections of each crossing's bracket
  double surface_depth = 3.0;  // δ of Location::top_fraction [d]
};

struct RankedPoint {
  double theta = NAN, k = NAN;
  std::vector<cplx> family[2];  // [0] stationary (real σ), [1] oscillatory (Im σ > 0); rightmost first
  bool usable = false;          // the leading candidate is a converged physical mode
  int degree = 0;
  double leading = NAN;         // Re σ of the leading candidate (usable points)
};

struct BranchCrossing {
  bool oscillatory = false;
  int rank = 0;
  double theta_c = NAN, lo = NAN, hi = NAN;  // interpolated zero of g and its bracket
  double k_c = NAN, growth = NAN, frequency = NAN;  // at hi: argmax over k of its Re σ
  bool at_edge = false;  // k_c at an end of the scan's k-grid
  ModeLocation where;    // of its eigenvector at (hi, k_c)
  int degree = 0;
};

struct Branches {
  std::vector<RankedPoint> map;  // the scan: every (θ, k) evaluated, θ ascending
  std::vector<int> bands;        // per scan angle
  std::vector<double> band_theta;
  std::vector<BranchCrossing> crossings;  // in order of θ_c
};

// The physical eigenvalues at (θ, k) (k_x = 0), by family, at most `ranks` each.
RankedPoint ranked(const Dispersion& d, double theta, double k, int ranks);
// The eigenvector of p's candidate and where it lives (throws std::invalid_argument: no candidate).
ModeLocation locate_point(const Dispersion& d, const Point& p, double surface_depth);
// The eigenvector of (family, rank) (rank 1-based) at p and where it lives.
ModeLocation locate_rank(const Dispersion& d, const RankedPoint& p, int family, int rank, double surface_depth);

Branches find_branches(const DispersionAt& at, double theta_lo, double theta_hi, const BranchSettings& b);

// Oblique and downslope modes (k_x != 0) at one angle: is the stripe the first instability?
struct Oblique {
  std::vector<Point> points;         // (k_x, 0) and (k_x, k_y) for each k_x
  std::vector<Criterion> criterion;  // the frozen-coefficient criterion of each point's direction
  Verdict verdict = Verdict::unresolved;  // summarise(points)
  bool frozen_ill_posed = false;    // some direction is ill-posed by the frozen analysis
  int fastest = -1;                 // the usable point of largest Re σ (-1: none)
  // Some k_x != 0 point grows faster than `growth` (the stripe's), or the problem is ill-posed there.
  bool beaten = false;
};
Oblique oblique(const Dispersion& d, double ky, double growth, const std::vector<double>& kx);

}  // namespace stripes::stability
