#pragma once
// Classification of a computed spectrum. Every finite eigenvalue of the finer resolution gets one
// class, so that the leading mode is chosen from an explicit list rather than by a rule that can
// skip it:
//   physical    a partner at the second, non-nested resolution agrees to agree_tol (relative, with
//               an absolute floor rate_scale) AND the drift is small against the local eigenvalue
//               spacing (Boyd's ordinal/nearest drift test): converged;
//   continuum   not converged and on the continuous spectrum of the base state (band below): not
//               right of the band's maximum, or right of it by at most twice the gap between the
//               maximum and the first continuum eigenvalue, moving towards it with the degree (the
//               discretised band edge, spectrum.cpp);
//   unresolved  not converged and not explained by the continuum: an under-resolved or spurious
//               eigenvalue (or an ill-posed one, decided by the verdict, stability/verdict.hpp);
//   infinite    QZ's exact infinite eigenvalues (singular B: boundary and constraint rows) and the
//               finite ones beyond infinite_factor · ‖A‖∞/‖B‖max: the rows of B that vanish make the
//               finite spectrum that of a Schur complement; eigenvalues this large come from a
//               near-singular constraint block, never from the physics the grid resolves. Measured
//               (model I, Jop, h = 20, kx = 0.1–1, degrees 25–96): the resolved diffusive end of the
//               spectrum reaches 0.1 ‖A‖∞; the spurious ones sit at 5–1e7 ‖A‖∞.
#include <string>
#include <vector>

#include "stripes/model/residual.hpp"
#include "stripes/stability/operators.hpp"

namespace stripes::stability {

enum class Class { physical = 0, continuum = 1, unresolved = 2, infinite = 3 };
std::string class_name(Class c);

// The continuous spectrum of model C: local compaction relaxation, advected with the base flow,
//   σ(z) = λ(z) − i kx U(z),  λ(z) = Φ ν(I) sqrt(P + P₀) / (Φ′(I) (4μ/3 + μ_b))   (docs/model.md §8.2),
// for 0 <= z <= h; λ(h) = 0 since P(h) = 0 when P₀ = 0 (with P₀ > 0 the band ends short of 0).
// Empty for models N and I (no compaction dynamics).
struct Band {
  std::vector<cplx> curve;  // σ(z) on a fine z-grid, base to surface
  double re_min = 0, re_max = 0;
  bool present() const { return !curve.empty(); }
  // Distance of σ from the curve (piecewise linear between the samples).
  double distance(cplx sigma) const;
};
Band continuum_band(const model::ColumnModel& m, const Eigen::VectorXd& q0, double kx);

struct ClassifySettings {
  double agree_tol = 1e-6;       // relative agreement of the two resolutions
  double rate_scale = 1e-3;      // [sqrt(g/d)]: absolute floor of the agreement measure
  double drift_tol = 1e-2;       // drift / nearest-neighbour spacing (Boyd) of a converged eigenvalue
  double band_tol = 0.1;         // continuum membership: distance <= band_tol * band scale
  double infinite_factor = 1;    // |σ| > infinite_factor ‖A‖∞/‖B‖max is taken as infinite
};

struct Eigen1 {
  cplx sigma;
  Class cls = Class::unresolved;
  cplx partner{0, 0};   // nearest eigenvalue at the other resolution
  double drift = 0;     // |σ − partner|
  double spacing = 0;   // distance to the nearest other eigenvalue at this resolution
};

struct Spectrum {
  double kx = 0, ky = 0;
  int degree = 0, check_degree = 0;
  std::vector<Eigen1> eig;   // finer resolution, rightmost first
  std::vector<cplx> check;   // the other resolution, rightmost first
  int infinite = 0;          // eigenvalues QZ found infinite plus those classified infinite
  Band band;
  // Rightmost eigenvalue that is physical or unresolved (the leading candidate); -1 if none.
  int leading() const;
  // Largest Re σ among the non-continuum, finite eigenvalues (−inf if none).
  double rightmost_re() const;
};

// The finite eigenvalues at one wave vector (dense QZ), those beyond the bound above dropped.
struct Finite {
  std::vector<cplx> sigma;
  int size = 0;       // unknowns of the problem: size − sigma.size() eigenvalues are infinite
  double bound = 0;   // infinite_factor ‖A‖∞/‖B‖max
  // Largest Re σ (−inf if none): the one definition of "rightmost finite eigenvalue".
  double rightmost_re() const;
};
// The bound beyond which an eigenvalue of (A, B) counts as infinite: factor ‖A‖∞/‖B‖max.
double infinite_bound(const Operators& op, double infinite_factor);
// The eigenvalues of a solver's output within `bound` (non-finite ones dropped).
Finite finite_part(const std::vector<Eigenpair>& ev, int size, double bound);
// Classify `fine` against `other`.
Spectrum classify(const Finite& fine, const Finite& other, const Band& band, const ClassifySettings& s);

Finite eigenvalues(const model::Tangent& t, double kx, double ky, double infinite_factor);

}  // namespace stripes::stability
