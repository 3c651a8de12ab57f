#pragma once
// Classification of a computed spectrum. Every finite eigenvalue of the finest resolution gets one
// class, so that the leading mode is chosen from an explicit list rather than by a rule that can
// skip it. Up to three non-nested resolutions are compared (fine, other = the next coarser, older =
// the one before): an eigenvalue is followed to its nearest partner at `other`, and that partner to
// its nearest at `older`.
//   physical    an isolated eigenvalue: either its partner agrees to agree_tol (relative, with the
//               absolute floor rate_scale) and the drift is small against the local eigenvalue
//               spacing (Boyd's ordinal/nearest drift test) — `converged`, the digits are good — or,
//               over three resolutions, both steps are small against the spacing and against the
//               distance to the continuous spectrum (classified by its own drift: no window in
//               Im σ). `error` is the estimate of |σ − σ_exact| the sign certificate uses
//               (dispersion.hpp): the last step, enlarged by r/(1 − r) when the steps contract
//               slowly (ratio r > 1/2), and the last step alone once they stop contracting (the
//               round-off floor);
//   continuum   not physical, on the continuous spectrum of the base state (band below), and, when it
//               lies within `margin` of Re σ = 0 or right of the band's maximum (the discretised band
//               edge), shown to be a member by how it moves over three resolutions: its sequence
//               approaches the band and its Aitken limit lies on it (the band edge's n^-2 … n^-3),
//               not at a nonzero distance like a mode that is still converging;
//   unresolved  not converged and not explained by the continuum: an under-resolved or spurious
//               eigenvalue (or an ill-posed one, decided by the verdict, dispersion.hpp);
//   infinite    QZ's exact infinite eigenvalues (singular B: boundary and constraint rows) and the
//               finite ones beyond infinite_factor · ‖A‖∞/‖B‖max: the rows of B that vanish make the
//               finite spectrum that of a Schur complement; eigenvalues this large come from a
//               near-singular constraint block, never from the physics the grid resolves. Measured
//               (model I, Jop, h = 20, kx = 0.1–1, degrees 25–96): the resolved diffusive end of the
//               spectrum reaches 0.1 ‖A‖∞; the spurious ones sit at 5–1e7 ‖A‖∞.
#include <cmath>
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
  // [sqrt(g/d)]: continuum members with Re σ > −margin must be shown members by their movement over
  // three resolutions; an under-resolved growing mode can sit inside the band this close to 0.
  double margin = 1e-2;
  double infinite_factor = 1;    // |σ| > infinite_factor ‖A‖∞/‖B‖max is taken as infinite
};

struct Eigen1 {
  cplx sigma;
  Class cls = Class::unresolved;
  cplx partner{0, 0};   // nearest eigenvalue at the other resolution
  double drift = 0;     // |σ − partner|
  double spacing = 0;   // distance to the nearest other eigenvalue at this resolution
  cplx partner2{NAN, NAN};  // the partner's nearest eigenvalue at the older resolution (NaN: none)
  double drift2 = NAN;      // |partner − partner2|
  bool converged = false;   // physical and agreeing to agree_tol: the digits are good
  // Estimated |σ − σ_exact| (physical: see above; otherwise the larger of the two steps, a measure
  // of how far it moves, not a bound).
  double error = INFINITY;
};

struct Spectrum {
  double kx = 0, ky = 0;
  int degree = 0, check_degree = 0, older_degree = 0;  // older_degree 0: two resolutions only
  std::vector<Eigen1> eig;   // finer resolution, rightmost first
  std::vector<cplx> check;   // the other resolution, rightmost first
  int infinite = 0;          // eigenvalues QZ found infinite plus those classified infinite
  Band band;
  // Rightmost eigenvalue that is physical or unresolved (the leading candidate); -1 if none.
  int leading() const;
  // Rightmost physical eigenvalue (the reported mode); -1 if none.
  int rightmost_physical() const;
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
// Classify `fine` against `other` and, when given, `older` (the resolution before `other`).
Spectrum classify(const Finite& fine, const Finite& other, const Finite* older, const Band& band,
                  const ClassifySettings& s);
inline Spectrum classify(const Finite& fine, const Finite& other, const Band& band, const ClassifySettings& s) {
  return classify(fine, other, nullptr, band, s);
}
// The Aitken Δ² limit of a, b, c when the steps b − a and c − b have one sign and contract
// (|c − b| < |b − a|); NaN otherwise.
double aitken_limit(double a, double b, double c);

Finite eigenvalues(const model::Tangent& t, double kx, double ky, double infinite_factor);

}  // namespace stripes::stability
