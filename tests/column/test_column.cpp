// The column's operators: exact on polynomials of the design degree, spectral on smooth fields, and
// the sqrt map resolving sqrt(h - z) exactly, the layer map (the sqrt map stretched towards the
// surface) spectral on both and on a thin surface layer.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>

#include "stripes/column/column.hpp"
#include "stripes/column/lagrange.hpp"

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

// ---- Map::layer: h - z = h S(t)^2, S = sinh(αt)/sinh α, t = 1 - ξ --------------------------------
namespace {
using stripes::column::MapSpec;
// Smooth in z, no derivative small at the surface: Re e^{cz + iφ}.
const std::complex<double> cz(0.6, 0.9), ph(0.0, 0.3);
double sm(double z) { return std::exp(cz * z + ph).real(); }
double dsm(double z) { return (cz * std::exp(cz * z + ph)).real(); }
double Ism(double z) { return (std::exp(cz * z + ph) / cz).real(); }
// A sqrt(h - z) part times a smooth field: g = sqrt(h - z) e^{z/2}; dg = (-1/(2 sqrt(h-z)) + sqrt(h-z)/2) e^{z/2}.
double sq(double z) { return std::sqrt(h - z) * std::exp(0.5 * z); }
double dsq(double z) { return (-0.5 / std::sqrt(h - z) + 0.5 * std::sqrt(h - z)) * std::exp(0.5 * z); }
double maxabs(const Eigen::VectorXd& v) { return v.cwiseAbs().maxCoeff(); }
}  // namespace

TEST(ColumnLayer, MapGeometry) {
  const double d = 0.05;  // δ/h = 1/40
  const Column c(24, h, {Map::layer, d});
  EXPECT_EQ(c.map(), Map::layer);
  EXPECT_DOUBLE_EQ(c.layer(), d);
  // δ = h/(4 cosh²(α/2)), independently of layer_alpha's log1p form.
  EXPECT_NEAR(h / (4.0 * std::pow(std::cosh(c.alpha() / 2.0), 2)), d, 1e-15);
  EXPECT_DOUBLE_EQ(c.z_nodes()(0), 0.0);
  EXPECT_NEAR(c.z_nodes()(24), h, 1e-15);
  EXPECT_NEAR(c.z_of(0.5), h - d, 1e-14);
  // Half the nodes (ξ > 1/2) in the layer h − z < δ, the others below it.
  int in_layer = 0;
  for (int j = 0; j <= 24; ++j) in_layer += h - c.z_nodes()(j) < d;
  EXPECT_EQ(in_layer, 12);
  for (double xi : {0.0, 0.01, 0.3, 0.5, 0.77, 0.999, 1.0}) {
    EXPECT_NEAR(c.xi_of(c.z_of(xi)), xi, 1e-12);
    // S(t) = sinh(αt)/sinh α by its definition.
    const double S = std::sinh(c.alpha() * (1.0 - xi)) / std::sinh(c.alpha());
    EXPECT_NEAR(h - c.z_of(xi), h * S * S, 1e-14);
    if (xi > 0.0 && xi < 1.0) {
      const double e = 1e-6;
      EXPECT_NEAR(c.dz_dxi(xi), (c.z_of(xi + e) - c.z_of(xi - e)) / (2 * e), 1e-7 * std::max(1.0, c.dz_dxi(xi)));
    }
  }
  EXPECT_EQ(stripes::column::parse_map("layer"), Map::layer);
  EXPECT_EQ(stripes::column::map_name(Map::layer), "layer");
  EXPECT_THROW(stripes::column::parse_map("tanh"), std::invalid_argument);
}

TEST(ColumnLayer, RefusesBadLayerThickness) {
  EXPECT_THROW(Column(16, h, Map::layer), std::invalid_argument);              // no δ
  EXPECT_THROW(Column(16, h, {Map::layer, h / 4}), std::invalid_argument);     // δ = h/4 is the sqrt map
  EXPECT_THROW(Column(16, h, {Map::layer, -0.1}), std::invalid_argument);
  EXPECT_THROW(Column(16, h, {Map::sqrt_surface, 0.1}), std::invalid_argument);  // only the layer map takes δ
  EXPECT_THROW(Column(16, h, {Map::layer, 1e-320}), std::invalid_argument);    // sinh α overflows
}

TEST(ColumnLayer, OperatorsOnSmoothAndSqrtFields) {
  // n = 40, α = 3.64: spectral accuracy on a smooth-in-z field and on sqrt(h - z) e^{z/2}.
  const Column c(40, h, {Map::layer, 0.05});
  const Eigen::VectorXd fn = apply(c.z_nodes(), sm), ff = apply(c.z_flux(), sm);
  EXPECT_LT(maxabs(c.node_to_flux() * fn - ff), 1e-12);
  EXPECT_LT(maxabs(c.node_to_flux_dz() * fn - apply(c.z_flux(), dsm)), 1e-10);
  EXPECT_LT(maxabs(c.node_dz() * fn - apply(c.z_nodes(), dsm)), 1e-10);  // surface row: the limit
  EXPECT_LT(maxabs(c.flux_to_node() * ff - fn), 1e-12);
  EXPECT_LT(maxabs(c.flux_to_node_dz() * ff - apply(c.z_nodes(), dsm)), 1e-10);
  EXPECT_LT(maxabs(c.flux_dz() * ff - apply(c.z_flux(), dsm)), 1e-10);
  EXPECT_NEAR(c.flux_to_surface() * ff, sm(h), 1e-12);
  EXPECT_NEAR(c.flux_to_surface_dz() * ff, dsm(h), 1e-10);
  EXPECT_NEAR(c.node_weights() * fn, Ism(h) - Ism(0.0), 1e-13);

  const Eigen::VectorXd gn = apply(c.z_nodes(), sq), gf = apply(c.z_flux(), sq);
  EXPECT_LT(maxabs(c.node_to_flux() * gn - gf), 1e-12);
  // dg/dz ~ (h - z)^{-1/2} is infinite at the surface: compare at the flux points and interior nodes.
  const Eigen::VectorXd dg = apply(c.z_flux(), dsq);
  EXPECT_LT(maxabs((c.node_to_flux_dz() * gn - dg).cwiseQuotient(dg.cwiseAbs().cwiseMax(1.0))), 1e-10);
  const Eigen::VectorXd dgn = c.node_dz() * gn;
  for (int j = 0; j < c.surface_node(); ++j)
    EXPECT_NEAR(dgn(j), dsq(c.z_nodes()(j)), 1e-10 * std::max(1.0, std::abs(dsq(c.z_nodes()(j))))) << j;
  EXPECT_NEAR(c.flux_to_surface() * gf, 0.0, 1e-12);
  // ∫_0^h sqrt(h - z) e^{z/2} dz: the integrand in ξ is analytic; reference by a 200-point Gauss rule
  // on the substitution h - z = u², ∫_0^{sqrt h} 2u² e^{(h - u²)/2} du.
  Eigen::VectorXd gx, gw;
  stripes::column::gauss_legendre(200, 0.0, std::sqrt(h), gx, gw);
  double ref = 0.0;
  for (int q = 0; q < gx.size(); ++q) ref += gw(q) * 2.0 * gx(q) * gx(q) * std::exp(0.5 * (h - gx(q) * gx(q)));
  EXPECT_NEAR(c.node_weights() * gn, ref, 1e-12);
}

TEST(ColumnLayer, QuadratureOfAStrongStretch) {
  // α = 9.9 (δ = 2e-4 h): the metric z' is far from a polynomial; n + 2 points would not do.
  const double d = 2e-4 * h;
  const Column c(30, h, {Map::layer, d});
  EXPECT_GT(c.alpha(), 9.0);
  EXPECT_NEAR(c.node_weights().sum(), h, 1e-13);
  // ∫ of e^{-(h - z)/δ} = δ (1 - e^{-h/δ}): resolved by the layer map at this modest degree.
  const Eigen::VectorXd fn = (-(h - c.z_nodes().array()) / d).exp();
  EXPECT_NEAR(c.node_weights() * fn, d, 1e-10 * d);
}

TEST(ColumnLayer, SurfaceDerivativeLimit) {
  // dz/dξ = 0 at the surface; the row holds −f''(1)/(2hβ²). Exact for smooth fields at a degree where
  // they are resolved: a cubic in z and Re e^{cz + iφ}.
  for (double d : {0.3, 0.05, 0.002}) {
    const Column c(48, h, {Map::layer, d});
    EXPECT_EQ(c.dz_dxi(1.0), 0.0);
    EXPECT_NEAR(c.flux_to_surface_dz() * apply(c.z_flux(), cubic), dcubic(h), 1e-10) << d;
    EXPECT_NEAR(c.flux_to_surface_dz() * apply(c.z_flux(), sm), dsm(h), 1e-10) << d;
    EXPECT_NEAR(c.node_dz().row(c.surface_node()) * apply(c.z_nodes(), sm), dsm(h), 1e-10) << d;
    EXPECT_NEAR(c.flux_to_node_dz().row(c.surface_node()) * apply(c.z_flux(), sm), dsm(h), 1e-10) << d;
    // Without the 1/β² the row would be off by the factor β² = (α/sinh α)²: the limit matters.
    const double beta = c.alpha() / std::sinh(c.alpha());
    EXPECT_GT(std::abs(beta * beta * dsm(h) - dsm(h)), 1e-3) << d;
  }
}

TEST(ColumnLayer, SmallStretchIsTheSqrtMap) {
  // δ → h/4 is α → 0: every operator tends to the sqrt map's, the difference O(α²).
  const int n = 20;
  const Column s(n, h, Map::sqrt_surface);
  auto rel = [](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).norm() / b.norm(); };
  double prev = 1.0;
  for (double eps : {1e-2, 1e-4, 1e-6}) {
    const Column c(n, h, {Map::layer, h / 4 * (1.0 - eps)});  // α² ≈ 4 eps
    const double d = std::max({rel(c.node_to_flux(), s.node_to_flux()), rel(c.node_to_flux_dz(), s.node_to_flux_dz()),
                               rel(c.flux_to_node_dz(), s.flux_to_node_dz()), rel(c.node_dz(), s.node_dz()),
                               rel(c.flux_dz(), s.flux_dz()), rel(c.z_nodes(), s.z_nodes()),
                               rel(c.flux_to_surface_dz(), s.flux_to_surface_dz()),
                               rel(c.node_weights(), s.node_weights())});
    std::printf("delta = h/4 (1 - %.0e): alpha = %.3e, max relative difference to the sqrt map %.2e\n", eps,
                c.alpha(), d);
    EXPECT_LT(d, 2.0 * eps);
    EXPECT_GT(d, 0.01 * eps);  // and it is the stretch, not an identical code path
    if (eps < 1e-2) {
      EXPECT_GT(prev / d, 50.0);
    }
    prev = d;
  }
}

TEST(ColumnLayer, SpectralConvergenceOnASurfaceLayer) {
  // f = e^{-(h - z)/δ_f} with δ_f = 1e-3 h, a surface layer. The sqrt map needs n ~ sqrt(h/δ_f) · log;
  // the layer map with δ = 5 δ_f converges geometrically from a low degree. Error of d/dz at the
  // flux points, relative to max |f'| = 1/δ_f.
  const double H = 20.0, df = 0.02;
  auto err = [&](const Column& c) {
    const Eigen::VectorXd fn = (-(H - c.z_nodes().array()) / df).exp();
    const Eigen::VectorXd d = (-(H - c.z_flux().array()) / df).exp() / df;
    return maxabs(c.node_to_flux_dz() * fn - d) * df;
  };
  double prev = 1.0;
  std::printf("%4s %12s %12s\n", "n", "sqrt", "layer");
  for (int n : {16, 24, 32, 40, 48}) {
    const double es = err(Column(n, H, Map::sqrt_surface)), el = err(Column(n, H, {Map::layer, 5 * df}));
    std::printf("%4d %12.3e %12.3e\n", n, es, el);
    if (n > 16 && prev > 1e-11) {
      EXPECT_GT(prev / el, 20.0) << n;  // geometric: each +8 gains > 20x
    }
    EXPECT_LT(el, es) << n;
    prev = el;
  }
  EXPECT_LT(prev, 1e-11);
  EXPECT_GT(err(Column(48, H, Map::sqrt_surface)), 1e-4);  // the sqrt map is far from it at n = 48
}
