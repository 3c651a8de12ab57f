// The minimum confining pressure P₀ (docs/model.md §2.1) against the surface-layer stripe mode of
// jop2006 model C (Φ = 0.65 − 0.3 I, μ_b = 0, h = 20): at (30°, k = 0.93), where that mode grows
// without P₀, a larger P₀ must damp it (measured: docs/onset.md, "Surface regularisation"), and the
// continuous spectrum of §8.2 must stop short of 0 at λ(h) = Φ ν sqrt(P₀) / (Φ′ (4μ/3 + μ_b)).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "stripes/rheology/wellposed.hpp"
#include "stripes/stability/spectrum.hpp"
#include "support.hpp"

namespace stripes {
namespace {

constexpr double kTheta = 30.0, kK = 0.93;

model::Physics regularised(double p_min) {
  auto ph = test::dense_c(kTheta);
  ph.p_min = p_min;
  return ph;
}

// The rightmost real eigenvalue on which two degrees agree (a converged stationary mode), by QZ
// with no classification. With P₀ > 0 the linear map: the fields are smooth in z up to the surface.
double stationary_growth(double p_min, int n1, int n2, double* rightmost_any = nullptr) {
  const auto map = p_min > 0 ? column::Map::linear : column::Map::sqrt_surface;
  const auto a = test::solved(regularised(p_min), n1, map), b = test::solved(regularised(p_min), n2, map);
  const auto ea = test::qz(a, 0.0, kK), eb = test::qz(b, 0.0, kK);
  double best = -1e300, any = -1e300;
  for (const auto& y : eb)
    if (std::abs(y.sigma) < 1e3) any = std::max(any, y.sigma.real());
  for (const auto& x : ea) {
    if (std::abs(x.sigma.imag()) > 1e-8 || std::abs(x.sigma) > 1e3) continue;
    for (const auto& y : eb)
      if (std::abs(x.sigma - y.sigma) < 1e-6 * std::max(1e-2, std::abs(x.sigma))) best = std::max(best, x.sigma.real());
  }
  if (rightmost_any) *rightmost_any = any;
  std::printf("P0 = %g, degrees %d/%d: converged stationary growth %.6e (rightmost of all at %d: %.3e)\n", p_min, n1, n2,
              best, n2, any);
  return best;
}

TEST(Surface, MinimumConfiningPressureDampsTheSurfaceMode) {
  const double s0 = stationary_growth(0.0, 32, 41);
  const double s1 = stationary_growth(0.1, 67, 84);
  double any3 = 0;
  const double s3 = stationary_growth(0.3, 67, 84, &any3);
  EXPECT_GT(s0, 0.0);  // the surface mode grows without P₀
  EXPECT_LT(s1, s0);   // weaker with P₀ = 0.1
  EXPECT_LT(s3, s1);   // and damped with P₀ = 0.3
  EXPECT_LT(s3, 0.0);
  EXPECT_LT(any3, 0.0);  // nothing grows there at all
}

TEST(Surface, ContinuousSpectrumEndsShortOfZero) {
  const double p0 = 0.3;
  const auto s = test::solved(regularised(p0), 32, column::Map::linear);
  const auto band = stability::continuum_band(*s.m, s.base.q, 0.0);
  const auto br = base::select_branch(s.ph, "rising");
  const double I = br.I_theta, mu = s.ph.friction->mu(I);
  const double lam_h = s.ph.dilatancy->phi(I) * rheology::nu(*s.ph.friction, I) * std::sqrt(p0) /
                       (s.ph.dilatancy->dphi(I) * (4.0 / 3.0 * mu + s.ph.mu_b));
  std::printf("band [%.6f, %.6f], lambda(h) = %.6f\n", band.re_min, band.re_max, lam_h);
  EXPECT_LT(lam_h, 0.0);
  EXPECT_NEAR(band.re_max, lam_h, 1e-9 * std::abs(lam_h));
  // Without P₀ it touches 0.
  const auto s0 = test::solved(regularised(0.0), 32, column::Map::sqrt_surface);
  EXPECT_EQ(stability::continuum_band(*s0.m, s0.base.q, 0.0).re_max, 0.0);
}

}  // namespace
}  // namespace stripes
