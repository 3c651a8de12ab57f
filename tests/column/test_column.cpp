// The column's operators: exact on polynomials of the design degree, spectral on smooth fields, and
// the sqrt map resolving sqrt(h - z) exactly.
#include <gtest/gtest.h>

#include <cmath>

#include "stripes/column/column.hpp"

using stripes::column::Column;
using stripes::column::Map;

namespace {
Eigen::VectorXd apply(const Eigen::VectorXd& z, double (*f)(double)) {
  Eigen::VectorXd v(z.size());
  for (int i = 0; i < z.size(); ++i) v(i) = f(z(i));
  return v;
}
constexpr double h = 2.0;
double cubic(double z) { return 1.0 + z - 0.5 * z * z + 0.25 * z * z * z; }
double dcubic(double z) { return 1.0 - z + 0.75 * z * z; }
// Bagnold-like: (h - z)^{3/2} and its derivative -(3/2) sqrt(h - z).
double bag(double z) { return std::pow(h - z, 1.5); }
double dbag(double z) { return -1.5 * std::sqrt(h - z); }
}  // namespace

TEST(Column, LinearMapIsExactOnCubics) {
  Column c(8, h, Map::linear);
  const auto fn = apply(c.z_nodes(), cubic);
  EXPECT_LT((c.node_to_flux() * fn - apply(c.z_flux(), cubic)).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_LT((c.node_to_flux_dz() * fn - apply(c.z_flux(), dcubic)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((c.node_dz() * fn - apply(c.z_nodes(), dcubic)).cwiseAbs().maxCoeff(), 1e-12);
  const auto ff = apply(c.z_flux(), cubic);
  EXPECT_LT((c.flux_to_node() * ff - fn).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((c.flux_to_node_dz() * ff - apply(c.z_nodes(), dcubic)).cwiseAbs().maxCoeff(), 1e-11);
  EXPECT_NEAR(c.flux_to_surface() * ff, cubic(h), 1e-12);
  EXPECT_NEAR(c.flux_to_surface_dz() * ff, dcubic(h), 1e-11);
  // ∫_0^2 cubic = 2 + 2 - 4/3 + 1
  EXPECT_NEAR(c.node_weights() * fn, 2.0 + 2.0 - 4.0 / 3.0 + 1.0, 1e-13);
}

TEST(Column, SqrtMapResolvesSurfaceSingularityExactly) {
  // (h - z)^{3/2} = h^{3/2} (1-ξ)^3 is a cubic in ξ; its z-derivative has a sqrt(h - z) factor.
  Column c(6, h, Map::sqrt_surface);
  const auto fn = apply(c.z_nodes(), bag);
  EXPECT_LT((c.node_to_flux_dz() * fn - apply(c.z_flux(), dbag)).cwiseAbs().maxCoeff(), 1e-12);
  // ∫_0^h (h-z)^{3/2} dz = (2/5) h^{5/2}
  EXPECT_NEAR(c.node_weights() * fn, 0.4 * std::pow(h, 2.5), 1e-12);
  // Smooth-in-z fields are even in s: the surface derivative limit is exact for them (a cubic in z
  // is of degree 6 in s, so the flux polynomial needs n >= 7).
  Column c8(8, h, Map::sqrt_surface);
  const auto gf = apply(c8.z_flux(), cubic);
  EXPECT_NEAR(c8.flux_to_surface_dz() * gf, dcubic(h), 1e-10);
  EXPECT_NEAR(c8.node_dz().row(c8.surface_node()) * apply(c8.z_nodes(), cubic), dcubic(h), 1e-10);
}

TEST(Column, SpectralConvergenceOnSmoothField) {
  // Error of d/dz of exp(z) falls geometrically with the degree: print the table, check the rate.
  double prev = 1.0;
  for (int n : {4, 8, 12, 16}) {
    Column c(n, h, Map::linear);
    Eigen::VectorXd f = c.z_nodes().array().exp();
    const double err = (c.node_to_flux_dz() * f - Eigen::VectorXd(c.z_flux().array().exp())).cwiseAbs().maxCoeff();
    std::printf("n = %2d  max error of d/dz exp(z) = %.3e  ratio = %.1f\n", n, err, prev / err);
    if (n > 4 && prev > 1e-10) {
      EXPECT_GT(prev / err, 100.0);  // until the round-off floor
    }
    prev = err;
  }
  EXPECT_LT(prev, 1e-12);
}
