// The fd2 / fd4 columns: every operator converges at its design order on a smooth field, on both
// maps (convergence tables printed, deal.II step-7 style), and the staggered point sets are the cell
// faces and centres.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <complex>
#include <cstdio>
#include <string>
#include <vector>

#include "stripes/column/column.hpp"
#include "stripes/column/stencil.hpp"

using stripes::column::Column;
using stripes::column::Map;
using stripes::column::Method;

namespace {
constexpr double h = 2.0;
// Smooth in z, with no derivative of order <= 6 small at either end (one that vanishes there would
// hide the leading error term of a boundary stencil): f = Re e^{cz + iφ}, c = 0.6 + 0.9i, φ = 0.3.
const std::complex<double> c0(0.6, 0.9), phase(0.0, 0.3);
double f(double z) { return std::exp(c0 * z + phase).real(); }
double df(double z) { return (c0 * std::exp(c0 * z + phase)).real(); }
double F(double z) { return (std::exp(c0 * z + phase) / c0).real(); }  // antiderivative

Eigen::VectorXd apply(const Eigen::VectorXd& z, double (*g)(double)) {
  Eigen::VectorXd v(z.size());
  for (int i = 0; i < z.size(); ++i) v(i) = g(z(i));
  return v;
}

constexpr int kOps = 9;
const std::array<const char*, kOps> names = {"n2f", "n2f_dz", "f2n", "f2n_dz", "node_dz", "flux_dz", "f2s", "f2s_dz", "weights"};

std::array<double, kOps> errors(const Column& c) {
  const Eigen::VectorXd fn = apply(c.z_nodes(), f), ff = apply(c.z_flux(), f);
  auto mx = [](const Eigen::VectorXd& e) { return e.cwiseAbs().maxCoeff(); };
  return {mx(c.node_to_flux() * fn - ff),
          mx(c.node_to_flux_dz() * fn - apply(c.z_flux(), df)),
          mx(c.flux_to_node() * ff - fn),
          mx(c.flux_to_node_dz() * ff - apply(c.z_nodes(), df)),
          mx(c.node_dz() * fn - apply(c.z_nodes(), df)),
          mx(c.flux_dz() * ff - apply(c.z_flux(), df)),
          std::abs(c.flux_to_surface() * ff - f(h)),
          std::abs(c.flux_to_surface_dz() * ff - df(h)),
          std::abs(c.node_weights() * fn - (F(h) - F(0.0)))};
}

void convergence_table(Method method, stripes::column::MapSpec map) {
  const int p = stripes::column::design_order(method);
  std::printf("\n%s, %s map: max error (observed order)\n%5s", stripes::column::method_name(method).c_str(),
              stripes::column::map_name(map.map).c_str(), "n");
  for (const char* s : names) std::printf(" %17s", s);
  std::printf("\n");
  std::array<double, kOps> prev{};
  std::array<double, kOps> order{};
  for (int n : {16, 32, 64, 128, 256}) {
    const auto e = errors(Column(n, h, map, method));
    std::printf("%5d", n);
    for (int i = 0; i < kOps; ++i) {
      order[i] = n > 16 ? std::log2(prev[i] / e[i]) : 0.0;
      std::printf("  %9.2e (%4.2f)", e[i], order[i]);
    }
    std::printf("\n");
    prev = e;
  }
  // The asymptotic order (finest pair) is the design order, up to a pre-asymptotic margin; the errors
  // (>= 1e-10 at n = 256) are far above round-off.
  for (int i = 0; i < kOps; ++i) EXPECT_GT(order[i], p - 0.3) << names[i];
}
}  // namespace

TEST(ColumnFd, FacesAndCentres) {
  for (Map map : {Map::linear, Map::sqrt_surface}) {
    const Column c(10, h, map, Method::fd4);
    EXPECT_EQ(c.n_nodes(), 11);
    EXPECT_EQ(c.n_flux(), 10);
    EXPECT_DOUBLE_EQ(c.z_nodes()(0), 0.0);
    EXPECT_DOUBLE_EQ(c.z_nodes()(10), h);
    for (int m = 0; m < 10; ++m) {
      EXPECT_NEAR(c.xi_of(c.z_flux()(m)), (m + 0.5) / 10.0, 1e-14);
      EXPECT_GT(c.z_flux()(m), c.z_nodes()(m));
      EXPECT_LT(c.z_flux()(m), c.z_nodes()(m + 1));
    }
  }
  // The sqrt grading clusters the faces at the surface: the top cell is n times thinner than a
  // uniform one.
  const Column s(10, h, Map::sqrt_surface, Method::fd2);
  EXPECT_NEAR(s.z_nodes()(10) - s.z_nodes()(9), h / 100.0, 1e-14);
}

TEST(ColumnFd, FornbergWeightsAreTheTaylorFormulas) {
  // Independent formulas: centred 3-point second difference and the 4-point midpoint derivative.
  Eigen::VectorXd x(3);
  x << -1.0, 0.0, 1.0;
  const Eigen::MatrixXd c = stripes::column::fornberg_weights(0.0, x, 2);
  EXPECT_NEAR(c(2, 0), 1.0, 1e-15);
  EXPECT_NEAR(c(2, 1), -2.0, 1e-15);
  EXPECT_NEAR(c(1, 2), 0.5, 1e-15);
  EXPECT_NEAR(c(0, 1), 1.0, 1e-15);
  Eigen::VectorXd y(4);
  y << -1.5, -0.5, 0.5, 1.5;
  const Eigen::MatrixXd d = stripes::column::fornberg_weights(0.0, y, 1);
  EXPECT_NEAR(d(1, 0), 1.0 / 24.0, 1e-15);
  EXPECT_NEAR(d(1, 1), -27.0 / 24.0, 1e-15);
  EXPECT_NEAR(d(1, 3), -1.0 / 24.0, 1e-15);
}

TEST(ColumnFd, ExactOnPolynomialsOfTheStencilDegree) {
  // fd2 interpolates linears exactly (linear map); fd4 cubics: sharper than the tables.
  auto lin = [](double z) { return 1.0 - 0.5 * z; };
  auto cub = [](double z) { return 1.0 + z - 0.5 * z * z + 0.25 * z * z * z; };
  auto dcub = [](double z) { return 1.0 - z + 0.75 * z * z; };
  const Column c2(12, h, Map::linear, Method::fd2), c4(12, h, Map::linear, Method::fd4);
  Eigen::VectorXd a(13), b(13), db(13), bf(12), dbf(12);
  for (int j = 0; j <= 12; ++j) {
    a(j) = lin(c2.z_nodes()(j));
    b(j) = cub(c4.z_nodes()(j));
    db(j) = dcub(c4.z_nodes()(j));
  }
  for (int m = 0; m < 12; ++m) {
    bf(m) = cub(c4.z_flux()(m));
    dbf(m) = dcub(c4.z_flux()(m));
    EXPECT_NEAR((c2.node_to_flux() * a)(m), lin(c2.z_flux()(m)), 1e-14);
  }
  EXPECT_LT((c4.node_to_flux() * b - bf).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_LT((c4.node_to_flux_dz() * b - dbf).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((c4.flux_to_node_dz() * bf - db).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(c4.node_weights() * b, 2.0 + 2.0 - 4.0 / 3.0 + 1.0, 1e-13);
}

TEST(ColumnFd, Fd2ConvergesAtSecondOrder) {
  convergence_table(Method::fd2, Map::linear);
  convergence_table(Method::fd2, Map::sqrt_surface);
  convergence_table(Method::fd2, {Map::layer, 0.1});  // same metric as the spectral column: α = 2.89
}

TEST(ColumnFd, Fd4ConvergesAtFourthOrder) {
  convergence_table(Method::fd4, Map::linear);
  convergence_table(Method::fd4, Map::sqrt_surface);
  convergence_table(Method::fd4, {Map::layer, 0.1});
}

TEST(ColumnFd, MethodNames) {
  for (Method m : {Method::chebyshev, Method::fd2, Method::fd4})
    EXPECT_EQ(stripes::column::parse_method(stripes::column::method_name(m)), m);
  EXPECT_THROW(stripes::column::parse_method("fd3"), std::invalid_argument);
  EXPECT_THROW(Column(5, h, Map::linear, Method::fd4), std::invalid_argument);  // narrower than a stencil
}
