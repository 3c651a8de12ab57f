#pragma once
// The short-wave limit of model C's surface layer at k_x = 0 (docs/model.md §15, issue 17).
//
// With cross-slope wavenumber k and depth below the surface h − z = Z/k, the linearised model-C
// equations about the uniform-I base state are exactly (no approximation)
//
//     L₀(s) q = ε L₂(s) q,   σ = s k^{-1/2},   ε = k^{-2},   0 <= Z <= k h,
//
// where L₀ is quasi-static (stress divergence, body force of φ′, compaction, deflected surface)
// and L₂ holds the inertia and the lift-up. As k → ∞ the surface-layer (stripe) mode tends to an
// isolated eigenvalue s₀ of L₀ on the half-line Z ∈ [0, ∞), so σ(k) = k^{-1/2}(s₀ + s₁ k^{-2} + …),
// the depth entering only through the decay e^{-Z} at Z = k h. The limit problem's continuous
// spectrum (the local compaction rate of §8.2, scaled) is the whole half-line s <= 0.
//
// The half-line problem (any ε) is solved here by collocation in t = sqrt(Z) (the fields carry
// sqrt(Z) terms at the surface) on the algebraic map t = L (1 + x)/(1 − x), x ∈ [−1, 1], the
// fields vanishing at x = 1 (t = ∞): an independent discretisation (unstaggered, infinite domain,
// equations written by hand from §4.5, not the column's dual-number tangent).
#include <Eigen/Dense>
#include <complex>
#include <string>
#include <vector>

#include "stripes/model/residual.hpp"

namespace stripes::stability {

// The constants of the surface-layer problem, all at the base state's I_θ.
struct SurfaceLayerCoefficients {
  double theta = 0;  // [rad]
  double I = 0;      // I_θ
  double mu = 0;     // μ(I_θ) = tan θ
  double dmu = 0;    // μ′(I_θ)
  double phi = 0;    // Φ(I_θ)
  double dphi = 0;   // Φ′(I_θ) (< 0 for a dilatant law)
  double mu_b = 0;
};

// From a model-C column and its base state (I and φ taken from q0 at the flux points; they must be
// uniform). Throws std::invalid_argument when the limit does not apply: not model C, P₀ > 0 (the
// surface is then not degenerate and the layer has another scaling), or a non-uniform base state.
SurfaceLayerCoefficients surface_layer_coefficients(const model::ColumnModel& m, const Eigen::VectorXd& q0);
// The same from the physics alone (the rising root of μ(I) = tan θ, as base::select_branch "rising").
SurfaceLayerCoefficients surface_layer_coefficients(const model::Physics& ph);

// Finite eigenvalues s = σ k^{1/2} of the half-line problem at ε = k^{-2} (ε = 0: the limit problem),
// n collocation points (n − 1 interior), map scale L in t = sqrt(Z). Sorted by descending real part.
// Eigenvalues with |s| > 1e8 (numerically infinite) are left out.
std::vector<std::complex<double>> half_line_eigenvalues(const SurfaceLayerCoefficients& c, double eps, int n,
                                                        double L = 1.5);

// The eigenvalue of the half-line problem at ε nearest `guess` (a continuation of a limit eigenvalue
// to ε > 0), by a fixed-point iteration on the ε = 0 reduction; as accurate as the ε = 0 solve.
std::complex<double> half_line_branch(const SurfaceLayerCoefficients& c, double eps, int n, double L,
                                      std::complex<double> guess);

// The eigenvector of the rightmost eigenvalue at ε: fields U, V, W, F at the nodes t_j (j = 0 the
// surface), and E. Normalised to max |W| = 1. For the location of the mode.
struct HalfLineMode {
  std::complex<double> s;
  Eigen::VectorXd t;
  Eigen::VectorXcd U, V, W, F;
  std::complex<double> E;
};
HalfLineMode half_line_mode(const SurfaceLayerCoefficients& c, double eps, int n, double L = 1.5);

struct SurfaceLimitSettings {
  std::vector<int> degrees = {40, 56, 80, 112};  // collocation points, ascending
  double map_scale = 1.5;                        // L
  double agree_tol = 1e-6;                       // |Δs| between the two finest degrees, relative to max(|s|, 1e-3)
  double eps_fd = 1e-3;                          // ε step of the one-sided estimate of s₁ = ds/dε at 0
  double margin = 0.5;                           // k* where |s₁| k^{-2} = margin |s₀|
  double sign_factor = 10;  // s₀'s sign is certain when |Δs₀| × this < |s₀| (as dispersion.hpp's sign_factor)
};

struct SurfaceLimit {
  bool certified = false;
  std::string reason;              // why (not) certified, one line
  double exponent = -0.5;          // σ ≈ s₀ k^exponent
  double correction_order = -2.0;  // σ k^{1/2} = s₀ + s₁ k^{correction_order} + …
  std::complex<double> s0{NAN, NAN};  // the rightmost isolated (converged, outside s <= 0) limit eigenvalue
  double s0_error = NAN;           // |Δs₀| between the two finest degrees
  double observed_order = NAN;     // of the collocation: log(e₁/e₂)/log(n₂/n₁) on the last three degrees
  double s1 = NAN;                 // ds/dε at ε = 0 (real part)
  double k_star = NAN;             // sign of the tail's rightmost isolated mode certified for k > k_star
  int sign = 0;                    // +1: the tail grows (σ ≈ s₀ k^{-1/2} > 0); −1: decays; 0: none
  std::vector<std::complex<double>> isolated;  // every converged limit eigenvalue off the half-line s <= 0
  std::vector<double> s0_by_degree;            // Re s₀ at each degree (convergence record)
};

// The limit of the surface-layer problem for (m, q0), with its convergence check and certificate.
// Certified means: the rightmost isolated limit eigenvalue s₀ converged to agree_tol between the two
// finest degrees, k* = sqrt(|s₁| / (margin |Re s₀|)) from the first correction s₁ (ε = k^{-2}), and the
// two-term expansion s₀ + s₁ k^{-2} agrees with the direct half-line solve at k*, 2k*, 4k*, 8k* to
// within |Re s₀|/4 with the sign of Re s₀. Then sign(Re σ) = sign(Re s₀) for k > k* on this branch, in
// the asymptotic sense of docs/model.md §15.5 (the O(k^{-4}) remainder is checked, not bounded; the
// wall term e^{-2kh} is not included). With no isolated eigenvalue (only the limit's continuum
// s <= 0): sign = 0, certified = false, with the reason: the continuum touches 0 at every k, so
// "stable" cannot be certified by the limit, only "no surface-layer mode grows like k^{-1/2}".
// The column-facing overload returns certified = false with the reason where the limit does not
// apply (not model C, P₀ > 0, non-uniform base state).
SurfaceLimit surface_limit(const model::ColumnModel& m, const Eigen::VectorXd& q0, const SurfaceLimitSettings& st = {});
SurfaceLimit surface_limit(const SurfaceLayerCoefficients& c, const SurfaceLimitSettings& st = {});

// The angle θ_∞ at which the limit's isolated eigenvalue leaves the continuum edge s = 0 (the
// short-wave end of the surface mode's neutral curve): s₀ > 0 above it, no isolated eigenvalue
// below. Bisection on the existence of a converged real s₀ > 0 (two finest degrees) in
// [theta_lo, theta_hi] [rad], to tol [rad]; then θ_∞ is the root of the parabola through s₀ at three
// angles 25, 50, 75 tol above the bracket (s₀ → 0 with a φ′ layer √Z ~ s₀ that no fixed grid resolves
// all the way down, so the bracket's upper end is where the solver loses it, slightly above θ_∞).
// Throws std::runtime_error when the bracket does not hold a sign change.
struct SurfaceLimitOnset {
  double theta = NAN;   // [rad]
  double lo = NAN, hi = NAN;  // bracket: no isolated s₀ at lo, s₀ > 0 at hi
  double s0_hi = NAN;   // s₀ at hi
  double slope = NAN;   // ds₀/dθ at 25 tol above the bracket [1/rad]
};
SurfaceLimitOnset surface_limit_onset(model::Physics ph, double theta_lo, double theta_hi, double tol,
                                      const SurfaceLimitSettings& st = {});

}  // namespace stripes::stability
