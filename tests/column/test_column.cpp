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

// ---- Map::layer: h - z = h S(t)^2, S = βt + (1 - β)t^5, t = 1 - ξ ----------------------------------
namespace {
// Smooth in z, no derivative small at the surface: Re e^{cz + iφ}.
const std::complex<double> cz(0.6, 0.9), ph(0.0, 0.3);
double sm(double z) { return std::exp(cz * z + ph).real(); }
double dsm(double z) { return (cz * std::exp(cz * z + ph)).real(); }
double Ism(double z) { return (std::exp(cz * z + ph) / cz).real(); }
// A sqrt(h - z) part times a smooth field, as a function of y = h - z: g = sqrt(y) e^{(h - y)/2} and
// dg/dz = (-1/(2 sqrt y) + sqrt(y)/2) e^{(h - y)/2}. (Its
// values are taken from y = h S(t)² computed from the map, not from the rounded z: next to the surface
// y(z) = h - z would carry a relative error ε h / y.)
double sq(double y) { return std::sqrt(y) * std::exp(0.5 * (h - y)); }
double dsq(double y) { return (-0.5 / std::sqrt(y) + 0.5 * std::sqrt(y)) * std::exp(0.5 * (h - y)); }
double maxabs(const Eigen::VectorXd& v) { return v.cwiseAbs().maxCoeff(); }
double S_of(double beta, double t) { return beta * t + (1.0 - beta) * std::pow(t, 5); }
// y = h − z at the nodes or flux points of a chebyshev layer column, from t = 1 − ξ.
Eigen::VectorXd depth_below(const Column& c, bool nodes) {
  const Eigen::VectorXd xi =
      nodes ? stripes::column::chebyshev_lobatto(c.degree()) : stripes::column::chebyshev_gauss(c.degree());
  Eigen::VectorXd y(xi.size());
  for (int i = 0; i < xi.size(); ++i) y(i) = h * std::pow(S_of(c.beta(), 1.0 - xi(i)), 2);
  return y;
}
// Round-off of applying an operator D to values f: 2 ε max_i Σ_j |D_ij| |f_j|. The layer map's
// derivative rows reach ~n⁴/(hβ²) at the outermost points (n² of the metric 1/z', n² of the
// differentiation, 1/β² of the stretch), so they carry more round-off than the linear map's; each
// check below is "truncation allowance + this bound", and the bound is printed.
double roundoff(const Eigen::MatrixXd& D, const Eigen::VectorXd& f) {
  return 2.0 * 2.220446049250313e-16 * (D.cwiseAbs() * f.cwiseAbs()).maxCoeff();
}
}  // namespace

TEST(ColumnLayer, MapGeometry) {
  const double d = 0.05;  // δ/h = 1/40
  const Column c(24, h, {Map::layer, d});
  EXPECT_EQ(c.map(), Map::layer);
  EXPECT_DOUBLE_EQ(c.layer(), d);
  EXPECT_DOUBLE_EQ(c.map().layer, d);
  EXPECT_NEAR(c.beta(), (32.0 * std::sqrt(d / h) - 1.0) / 15.0, 1e-15);
  EXPECT_DOUBLE_EQ(c.z_nodes()(0), 0.0);
  EXPECT_NEAR(c.z_nodes()(24), h, 1e-15);
  EXPECT_NEAR(c.z_of(0.5), h - d, 1e-14);
  // Half of the nodes (ξ > 1/2) in the layer h − z < δ, the others below it.
  int in_layer = 0;
  for (int j = 0; j <= 24; ++j) in_layer += h - c.z_nodes()(j) < d;
  EXPECT_EQ(in_layer, 12);
  // (Not closer to the surface than h − z = 1e-7 h: there z itself rounds to h, for the sqrt map too.)
  for (double xi : {0.0, 1e-9, 0.01, 0.3, 0.5, 0.77, 0.999, 1.0}) {
    EXPECT_NEAR(c.xi_of(c.z_of(xi)), xi, 1e-12) << xi;
    const double S = S_of(c.beta(), 1.0 - xi);
    EXPECT_NEAR(h - c.z_of(xi), h * S * S, 1e-14);
    if (xi > 0.0 && xi < 1.0) {
      const double e = 1e-6;
      EXPECT_NEAR(c.dz_dxi(xi), (c.z_of(xi + e) - c.z_of(xi - e)) / (2 * e), 1e-7 * std::max(1.0, c.dz_dxi(xi)));
    }
  }
  // A copy through map() keeps the layer thickness.
  const Column copy(16, h, c.map());
  EXPECT_DOUBLE_EQ(copy.layer(), d);
  EXPECT_EQ(stripes::column::parse_map("layer"), Map::layer);
  EXPECT_EQ(stripes::column::map_name(Map::layer), "layer");
  EXPECT_THROW(stripes::column::parse_map("tanh"), std::invalid_argument);
}

TEST(ColumnLayer, RefusesBadLayerThickness) {
  EXPECT_THROW(Column(16, h, Map::layer), std::invalid_argument);                    // no δ
  EXPECT_THROW(Column(16, h, {Map::layer, h / 4 * (1 + 1e-9)}), std::invalid_argument);  // thicker than the sqrt map's
  EXPECT_THROW(Column(16, h, {Map::layer, h / 1024}), std::invalid_argument);         // β = 0: no surface limit
  EXPECT_THROW(Column(16, h, {Map::layer, -0.1}), std::invalid_argument);
  EXPECT_THROW(Column(16, h, {Map::sqrt_surface, 0.1}), std::invalid_argument);        // only the layer map takes δ
  EXPECT_NO_THROW(Column(16, h, {Map::layer, h / 1024 * 1.01}));
}

TEST(ColumnLayer, ExactOnBagnoldAndPolynomials) {
  // z is of degree 10 and (h − z)^{3/2} = h^{3/2} S³ of degree 15 in ξ: exact from n = 15, with the
  // sqrt(h − z) in its derivative; the quadrature integrates it exactly.
  const Column c(16, h, {Map::layer, 0.05});
  const Eigen::VectorXd fn = apply(c.z_nodes(), bag);
  EXPECT_LT(maxabs(c.node_to_flux_dz() * fn - apply(c.z_flux(), dbag)), 1e-11);
  EXPECT_NEAR(c.node_weights() * fn, 0.4 * std::pow(h, 2.5), 1e-12);
  EXPECT_NEAR(c.node_weights().sum(), h, 1e-13);
  // A cubic in z is of degree 30 in ξ: exact (and so is the surface limit) from n = 31, to round-off.
  const Column c32(32, h, {Map::layer, 0.05});
  const Eigen::VectorXd gn = apply(c32.z_nodes(), cubic), gf = apply(c32.z_flux(), cubic);
  const double r1 = roundoff(c32.node_to_flux_dz(), gn), r2 = roundoff(c32.flux_to_surface_dz(), gf);
  std::printf("cubic, n = 32: round-off bounds %.2e (node_to_flux_dz), %.2e (flux_to_surface_dz)\n", r1, r2);
  EXPECT_LT(r1, 1e-7);  // the bound itself stays small: β = 0.27 costs a factor 14
  EXPECT_LT(maxabs(c32.node_to_flux_dz() * gn - apply(c32.z_flux(), dcubic)), 1e-12 + r1);
  EXPECT_NEAR(c32.flux_to_surface_dz() * gf, dcubic(h), 1e-12 + r2);
  EXPECT_NEAR(c32.node_weights() * gn, 2.0 + 2.0 - 4.0 / 3.0 + 1.0, 1e-12);
}

TEST(ColumnLayer, OperatorsOnSmoothAndSqrtFields) {
  // n = 48, δ = h/40 (β = 0.27): spectral accuracy on a smooth-in-z field and on sqrt(h − z) e^{z/2}
  // (truncation allowance 1e-12 and the round-off bound of each operator).
  const Column c(48, h, {Map::layer, 0.05});
  const Eigen::VectorXd fn = apply(c.z_nodes(), sm), ff = apply(c.z_flux(), sm);
  auto check = [](const char* what, const Eigen::MatrixXd& D, const Eigen::VectorXd& f, const Eigen::VectorXd& exact) {
    const double r = roundoff(D, f), e = maxabs(D * f - exact);
    std::printf("%-28s error %.2e, round-off bound %.2e\n", what, e, r);
    EXPECT_LT(r, 1e-7) << what;
    EXPECT_LT(e, 1e-12 + r) << what;
  };
  check("smooth node_to_flux", c.node_to_flux(), fn, ff);
  check("smooth node_to_flux_dz", c.node_to_flux_dz(), fn, apply(c.z_flux(), dsm));
  check("smooth node_dz (surface limit)", c.node_dz(), fn, apply(c.z_nodes(), dsm));
  check("smooth flux_to_node", c.flux_to_node(), ff, fn);
  check("smooth flux_to_node_dz", c.flux_to_node_dz(), ff, apply(c.z_nodes(), dsm));
  check("smooth flux_dz", c.flux_dz(), ff, apply(c.z_flux(), dsm));
  check("smooth flux_to_surface", c.flux_to_surface(), ff, Eigen::VectorXd::Constant(1, sm(h)));
  check("smooth flux_to_surface_dz", c.flux_to_surface_dz(), ff, Eigen::VectorXd::Constant(1, dsm(h)));
  EXPECT_NEAR(c.node_weights() * fn, Ism(h) - Ism(0.0), 1e-12);

  const Eigen::VectorXd yn = depth_below(c, true), yf = depth_below(c, false);
  EXPECT_LT(maxabs(yn - (h - c.z_nodes().array()).matrix()), 1e-14);  // the same points
  const Eigen::VectorXd gn = apply(yn, sq), gf = apply(yf, sq);
  check("sqrt node_to_flux", c.node_to_flux(), gn, gf);
  check("sqrt flux_to_surface", c.flux_to_surface(), gf, Eigen::VectorXd::Zero(1));
  // dg/dz ~ (h − z)^{-1/2} is infinite at the surface: at the flux points, relative where it is large;
  // interior nodes only (the surface rows of node_dz assume a field even in t, docs/model.md §7).
  const Eigen::VectorXd dg = apply(yf, dsq);
  const Eigen::VectorXd rel_err = (c.node_to_flux_dz() * gn - dg).cwiseQuotient(dg.cwiseAbs().cwiseMax(1.0));
  EXPECT_LT(maxabs(rel_err), 1e-12 + roundoff(c.node_to_flux_dz(), gn));
  const Eigen::VectorXd dgn = c.node_dz() * gn;
  const double rn = roundoff(c.node_dz(), gn);
  for (int j = 0; j < c.surface_node(); ++j) EXPECT_NEAR(dgn(j), dsq(yn(j)), 1e-12 + rn) << j;
  // ∫_0^h sqrt(h − z) e^{z/2} dz, by h − z = u²: ∫_0^{sqrt h} 2u² e^{(h − u²)/2} du (200-point Gauss).
  Eigen::VectorXd gx, gw;
  stripes::column::gauss_legendre(200, 0.0, std::sqrt(h), gx, gw);
  double ref = 0.0;
  for (int q = 0; q < gx.size(); ++q) ref += gw(q) * 2.0 * gx(q) * gx(q) * std::exp(0.5 * (h - gx(q) * gx(q)));
  EXPECT_NEAR(c.node_weights() * gn, ref, 1e-12);
}

TEST(ColumnLayer, SurfaceDerivativeLimit) {
  // dz/dξ = 0 at the surface; the row holds −f''(1)/(2hβ²), exact for smooth fields once resolved, to
  // the round-off bound, which grows like 1/β² (printed).
  for (double d : {0.2, 0.05, 0.005}) {
    const Column c(48, h, {Map::layer, d});
    EXPECT_EQ(c.dz_dxi(1.0), 0.0);
    const Eigen::VectorXd fn = apply(c.z_nodes(), sm), ff = apply(c.z_flux(), sm);
    const double r1 = roundoff(c.flux_to_surface_dz(), ff), r2 = roundoff(c.node_dz().row(c.surface_node()), fn),
                 r3 = roundoff(c.flux_to_node_dz().row(c.surface_node()), ff);
    std::printf("delta = %.3f, beta = %.4f: round-off bounds %.2e %.2e %.2e\n", d, c.beta(), r1, r2, r3);
    EXPECT_NEAR(c.flux_to_surface_dz() * ff, dsm(h), 1e-12 + r1) << d;
    EXPECT_NEAR(c.node_dz().row(c.surface_node()) * fn, dsm(h), 1e-12 + r2) << d;
    EXPECT_NEAR(c.flux_to_node_dz().row(c.surface_node()) * ff, dsm(h), 1e-12 + r3) << d;
    // Without the 1/β² the row would be off by |f'|(1 − β²), far beyond those bounds.
    EXPECT_GT(std::abs(dsm(h)) * (1.0 - c.beta() * c.beta()), 1e3 * (1e-12 + std::max({r1, r2, r3}))) << d;
  }
}

TEST(ColumnLayer, ThickestLayerIsTheSqrtMap) {
  // δ = h/4 is β = 1, S = t: the sqrt map's operators; δ = h/4 (1 − ε) moves them by O(ε).
  const int n = 20;
  const Column s(n, h, Map::sqrt_surface);
  auto rel = [](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).norm() / b.norm(); };
  auto diff = [&](const Column& c) {
    return std::max({rel(c.node_to_flux(), s.node_to_flux()), rel(c.node_to_flux_dz(), s.node_to_flux_dz()),
                     rel(c.flux_to_node_dz(), s.flux_to_node_dz()), rel(c.node_dz(), s.node_dz()),
                     rel(c.flux_dz(), s.flux_dz()), rel(c.z_nodes(), s.z_nodes()),
                     rel(c.flux_to_surface_dz(), s.flux_to_surface_dz()), rel(c.node_weights(), s.node_weights())});
  };
  EXPECT_LT(diff(Column(n, h, {Map::layer, h / 4})), 1e-13);
  double prev = 1.0;
  for (double eps : {1e-2, 1e-4, 1e-6}) {
    const Column c(n, h, {Map::layer, h / 4 * (1.0 - eps)});
    const double d = diff(c);
    std::printf("delta = h/4 (1 - %.0e): beta = 1 - %.3e, max relative difference to the sqrt map %.2e\n", eps,
                1.0 - c.beta(), d);
    EXPECT_LT(d, 10.0 * eps);
    EXPECT_GT(d, 0.01 * eps);  // the stretch, not an identical code path
    if (eps < 1e-2) {
      EXPECT_GT(prev / d, 50.0);
    }
    prev = d;
  }
}

TEST(ColumnLayer, SpectralConvergenceOnASurfaceLayer) {
  // f = e^{−(h − z)/δ_f}, a surface layer δ_f = h/2000 (the stripe mode's e^{−k(h − z)} at k = 100,
  // h = 20). Max error of the node-to-flux interpolation, and of d/dz relative to max |f'| = 1/δ_f:
  // the layer map with δ = 16 δ_f against the sqrt map.
  const double H = 20.0, df = 0.01;
  auto err = [&](const Column& c, bool dz) {
    const Eigen::VectorXd fn = (-(H - c.z_nodes().array()) / df).exp();
    const Eigen::VectorXd f = (-(H - c.z_flux().array()) / df).exp();
    return dz ? maxabs(c.node_to_flux_dz() * fn - f / df) * df : maxabs(c.node_to_flux() * fn - f);
  };
  std::printf("%4s %12s %12s %12s %12s\n", "n", "sqrt f", "layer f", "sqrt f'", "layer f'");
  double prev = 1.0, last_sqrt = 0.0;
  for (int n : {24, 32, 40, 48, 56, 64}) {
    const Column s(n, H, Map::sqrt_surface), l(n, H, {Map::layer, 16 * df});
    const double es = err(s, false), el = err(l, false), ds = err(s, true), dl = err(l, true);
    std::printf("%4d %12.3e %12.3e %12.3e %12.3e\n", n, es, el, ds, dl);
    if (n > 24 && prev > 1e-11) {
      EXPECT_GT(prev / el, 5.0) << n;  // geometric: each +8 gains more than 5x
    }
    prev = el;
    last_sqrt = es;
  }
  EXPECT_LT(prev, 1e-10);
  EXPECT_GT(last_sqrt, 1e3 * prev);  // the sqrt map is far behind at n = 64
}

TEST(ColumnLayer, LayerForRule) {
  // δ = sqrt(h/k)/3 between h/512 and h/4 (docs/numerics.md "Resolution that follows the surface layer").
  using stripes::column::layer_for;
  EXPECT_NEAR(layer_for(10.0, 20.0), std::sqrt(2.0) / 3.0, 1e-15);
  EXPECT_NEAR(layer_for(100.0, 20.0), std::sqrt(0.2) / 3.0, 1e-15);
  EXPECT_NEAR(layer_for(-100.0, 20.0), std::sqrt(0.2) / 3.0, 1e-15);  // the sign of k does not matter
  EXPECT_DOUBLE_EQ(layer_for(0.0, 20.0), 5.0);                          // no wave: the sqrt map
  EXPECT_DOUBLE_EQ(layer_for(16.0 / (9.0 * 20.0) * 0.99, 20.0), 5.0);   // long waves: the sqrt map
  EXPECT_DOUBLE_EQ(layer_for(1e9, 20.0), 20.0 / 512);                   // short waves: the thinnest allowed
  double prev = 1e300;
  for (double k = 0.01; k < 1e5; k *= 1.7) {
    const double d = layer_for(k, 20.0);
    EXPECT_LE(d, prev);
    prev = d;
    EXPECT_NO_THROW(Column(40, 20.0, {Map::layer, d})) << k;
  }
  EXPECT_THROW(layer_for(1.0, 0.0), std::invalid_argument);
}

// The top flux point's value from the points below it (model C's φ closure): exact for the
// polynomials in ξ of one degree less than the flux polynomial (spectral), of the stencil's degree
// (fd2: linear, fd4: cubic), on every map; its own entry is zero, and a field that is a polynomial
// of the full flux degree is not reproduced (the top point carries information of its own).
TEST(Column, TopFluxPointFromTheOnesBelow) {
  using stripes::column::MapSpec;
  using stripes::column::Method;
  struct Case { Method method; int degree; int exact; };
  for (const Case c : {Case{Method::chebyshev, 12, 10}, Case{Method::fd2, 16, 1}, Case{Method::fd4, 16, 3}})
    for (const MapSpec map : {MapSpec{Map::linear, 0.0}, MapSpec{Map::sqrt_surface, 0.0}, MapSpec{Map::layer, 0.2}}) {
      const Column col(c.degree, h, map, c.method);
      const Eigen::RowVectorXd& w = col.flux_top_from_below();
      const int nf = col.n_flux();
      ASSERT_EQ(w.size(), nf);
      EXPECT_EQ(w(nf - 1), 0.0);
      auto poly = [&](int p) {
        Eigen::VectorXd f(nf);
        for (int m = 0; m < nf; ++m) f(m) = std::pow(0.3 + col.xi_of(col.z_flux()(m)), p);
        return f;
      };
      for (int p = 0; p <= c.exact; ++p) {
        const Eigen::VectorXd f = poly(p);
        EXPECT_NEAR(w * f, f(nf - 1), 1e-11 * std::abs(f(nf - 1))) << "degree " << p;
      }
      const Eigen::VectorXd g = poly(c.exact + 1);
      EXPECT_GT(std::abs(w * g - g(nf - 1)), 1e-9 * std::abs(g(nf - 1)));
    }
}
