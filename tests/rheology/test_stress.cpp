// The stress laws with a minimum confining pressure P₀, in simple shear u = (γ̇ z, 0, 0), against the
// definitions written out here: I = γ̇/sqrt(p + P₀), σ_xz = μ(I) p, σ_zz = −p; model C's pressure
// p = (γ̇/Φ⁻¹(φ))² − P₀.
#include <gtest/gtest.h>

#include <cmath>

#include "stripes/rheology/stress.hpp"

using namespace stripes::rheology;

namespace {

Tensor<double> simple_shear(double gd) {
  Tensor<double> G{};
  G[0][2] = gd;
  return G;
}

struct Laws {
  std::shared_ptr<const FrictionLaw> mu = make_jop(0.38, 0.64, 0.279);
  std::shared_ptr<const DilatancyLaw> Phi = make_linear_dilatancy(0.65, 0.3);
  Constitutive of(Kind kind, double p_min) const {
    Constitutive c;
    c.kind = kind, c.friction = mu, c.dilatancy = Phi, c.p_min = p_min;
    return c;
  }
};

}  // namespace

TEST(Stress, MinimumConfiningPressureIncompressible) {
  const Laws l;
  const double gd = 0.2, p0 = 0.3;
  for (const double p : {2.0, 0.05, 1e-6}) {
    const auto s = stress(l.of(Kind::incompressible, p0), simple_shear(gd), p);
    const double I = gd / std::sqrt(p + p0);
    EXPECT_NEAR(s[0][2], l.mu->mu(I) * p, 1e-14);
    EXPECT_NEAR(s[2][2], -p, 1e-14);
    // Without P₀ the same shear and pressure mean a larger I, hence a larger friction.
    const auto plain = stress(l.of(Kind::incompressible, 0.0), simple_shear(gd), p);
    EXPECT_GT(plain[0][2], s[0][2]);
  }
  // The laws stay defined down to p = 0 (zero stress, finite I) and a little below, as far as p + P₀ > 0.
  const auto zero = stress(l.of(Kind::incompressible, p0), simple_shear(gd), 0.0);
  EXPECT_EQ(zero[0][2], 0.0);
  EXPECT_THROW(stress(l.of(Kind::incompressible, 0.0), simple_shear(gd), 0.0), std::domain_error);
  EXPECT_THROW(stress(l.of(Kind::incompressible, p0), simple_shear(gd), -p0), std::domain_error);
}

TEST(Stress, MinimumConfiningPressureCompressible) {
  const Laws l;
  const double gd = 0.2, p0 = 0.1, phi = 0.62;
  const double I = (0.65 - phi) / 0.3;  // Φ⁻¹ of the linear law
  const auto s = stress(l.of(Kind::compressible, p0), simple_shear(gd), phi);
  const double p = (gd / I) * (gd / I) - p0;
  EXPECT_NEAR(s[2][2], -p, 1e-12);
  EXPECT_NEAR(s[0][2], l.mu->mu(I) * p, 1e-12);
  EXPECT_NEAR(compressible_pressure(l.of(Kind::compressible, p0), gd, phi), p, 1e-12);
  // A shear rate below I sqrt(P₀) is a tensile state: p < 0, the traction-free surface's other side.
  EXPECT_LT(compressible_pressure(l.of(Kind::compressible, p0), 0.5 * I * std::sqrt(p0), phi), 0.0);
}

TEST(Stress, NoMinimumConfiningPressureIsThePlainLawToTheBit) {
  // P₀ = 0 must leave the unregularised expressions themselves (not p + 0, which is also exact, but
  // the point is that no other rounding enters): the default reproduces earlier results bitwise.
  const Laws l;
  const auto c = l.of(Kind::compressible, 0.0);
  for (const double gd : {0.37, 1e-3, 5.1})
    for (const double x : {0.8, 1e-7, 13.0}) {
      EXPECT_EQ(inertial_number_at(c, gd, x), gd / std::sqrt(x));
      EXPECT_EQ(pressure_at(c, gd, x), (gd / x) * (gd / x));
    }
}

TEST(Stress, NewtonianIgnoresTheMinimumConfiningPressure) {
  // Model N has no inertial number: σ = −p 𝟙 + η (G + Gᵀ) whatever P₀.
  const Laws l;
  const auto a = stress(l.of(Kind::newtonian, 0.0), simple_shear(0.2), 0.5);
  const auto b = stress(l.of(Kind::newtonian, 0.3), simple_shear(0.2), 0.5);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_EQ(a[i][j], b[i][j]);
  EXPECT_EQ(b[0][2], 0.2);  // η = 1
}
