// The tangent (the operators of the stability problem) against finite differences of the residual.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "fixtures.hpp"
#include "stripes/model/pointwise.hpp"
#include "stripes/model/residual.hpp"
#include "stripes/rheology/stress.hpp"

using namespace stripes;

namespace {

// A steady state that is not a solution, inside the laws' domain: sheared, with v and w profiles.
Eigen::VectorXd generic_state(const model::ColumnModel& m) {
  const auto& L = m.layout();
  const auto& col = m.column();
  const double h = m.physics().depth;
  Eigen::VectorXd q(L.steady_size());
  for (int j = 0; j < L.nn; ++j) {
    const double z = col.z_nodes()(j);
    q(L.vel(0, j)) = 0.3 * (std::pow(h, 1.5) - std::pow(h - z, 1.5)) + 0.01 * z * z;
    q(L.vel(1, j)) = 0.02 * z * (h - z / 2);
    q(L.vel(2, j)) = 0.01 * z * z / h;
  }
  for (int k = 0; k < L.nf; ++k) {
    const double z = col.z_flux()(k);
    q(L.scalar(k)) = m.physics().kind == model::Kind::compressible ? 0.55 - 0.001 * z : 0.5 * (h - z) + 0.05 * (h - z) * (h - z) / h;
  }
  return q;
}

// p_min: the minimum confining pressure P₀ (0: the plain laws).
double fd_check(model::Kind kind, column::Map map, double p_min = 0.0) {
  auto ph = test::glass_beads(kind);
  ph.p_min = p_min;
  // Moderate degree: the top flux point then sits at p ~ 1e-2, where a finite-difference step of 1e-5
  // stays in the linear range (the tangent itself is exact at any degree).
  model::ColumnModel m(ph, column::Column(8, ph.depth, map));
  const Eigen::VectorXd q = generic_state(m);
  Eigen::MatrixXcd J, B;
  model::Tangent(m, q).assemble(0.0, 0.0, J, B);
  const int n = m.layout().steady_size();
  double worst = 0;
  for (int c = 0; c < n; ++c) {
    const double eps = 1e-5;
    auto R = [&](double e) {
      Eigen::VectorXd x = q;
      x(c) += e;
      return m.steady_residual(x);
    };
    // Fourth-order central difference.
    const Eigen::VectorXd col = (8.0 * (R(eps) - R(-eps)) - (R(2 * eps) - R(-2 * eps))) / (12.0 * eps);
    const double scale = std::max(1.0, col.cwiseAbs().maxCoeff());
    worst = std::max(worst, (J.block(0, c, n, 1).real() - col).cwiseAbs().maxCoeff() / scale);
    EXPECT_LT(J.block(0, c, n, 1).imag().cwiseAbs().maxCoeff(), 1e-14);
  }
  std::printf("max relative deviation of the tangent from finite differences: %.2e\n", worst);
  return worst;
}

// An independent route to J and B at kx, ky != 0. A field that depends on x and y only through
// θ = kx x + ky y, sampled at kTheta equispaced θ: q(θ) = q0 + Re(q̂ e^{iθ}), ∂t q = Re(q̂_t e^{iθ}),
// with ∂x = kx ∂θ and ∂y = ky ∂θ. The perturbation's own θ-derivative is exact; that of σ(θ) is
// trigonometric differentiation. The residual is assembled here from the equations (pointwise stress,
// momentum and mass; the traction on z = h + η and the kinematic condition in their nonlinear form),
// not from the tangent; the returned e^{iθ} coefficient of R is J q̂ + B q̂_t to first order.
constexpr int kTheta = 8;

Eigen::VectorXcd residual_harmonic(const model::ColumnModel& m, const Eigen::VectorXd& q0, double kx, double ky,
                                   const Eigen::VectorXcd& dq, const Eigen::VectorXcd& dqt) {
  using cplx = std::complex<double>;
  const auto& L = m.layout();
  const auto& col = m.column();
  const auto& ph = m.physics();
  const auto law = ph.constitutive();
  const bool comp = ph.kind == model::Kind::compressible;
  const int nn = L.nn, nf = L.nf, M = kTheta;
  auto velocity = [&](const Eigen::VectorXd& v) {
    Eigen::MatrixXd U(nn, 3);
    for (int c = 0; c < 3; ++c) U.col(c) = v.segment(L.vel(c, 0), nn);
    return U;
  };
  auto grad = [&](const Eigen::MatrixXd& Uth, const Eigen::MatrixXd& dUz, int i) {
    rheology::Tensor<double> G{};
    for (int c = 0; c < 3; ++c) G[c] = {kx * Uth(i, c), ky * Uth(i, c), dUz(i, c)};
    return G;
  };
  std::vector<cplx> e(M);
  std::vector<Eigen::VectorXd> q(M), qth(M), qt(M);
  std::vector<Eigen::MatrixXd> sig(M, Eigen::MatrixXd(nf, 9));
  for (int k = 0; k < M; ++k) {
    e[k] = std::polar(1.0, 2 * std::numbers::pi * k / M);
    q[k] = q0 + (dq * e[k]).real();
    qth[k] = (dq * (cplx(0, 1) * e[k])).real();
    qt[k] = (dqt * e[k]).real();
    const Eigen::MatrixXd U = velocity(q[k]);
    const Eigen::MatrixXd Uth_f = col.node_to_flux() * velocity(qth[k]), dU_f = col.node_to_flux_dz() * U;
    for (int f = 0; f < nf; ++f) {
      const auto s = rheology::stress(law, grad(Uth_f, dU_f, f), q[k](L.scalar(f)));
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) sig[k](f, 3 * a + b) = s[a][b];
    }
  }
  Eigen::VectorXcd harmonic = Eigen::VectorXcd::Zero(L.size());
  for (int k = 0; k < M; ++k) {
    // ∂θ σ at θ_k: the differentiation matrix of the trigonometric interpolant on M (even) points.
    Eigen::MatrixXd sig_th = Eigen::MatrixXd::Zero(nf, 9);
    for (int l = 0; l < M; ++l)
      if (l != k) sig_th += 0.5 * ((k - l) % 2 ? -1.0 : 1.0) / std::tan(std::numbers::pi * (k - l) / M) * sig[l];
    const Eigen::MatrixXd U = velocity(q[k]), Uth = velocity(qth[k]), Ut = velocity(qt[k]);
    const Eigen::MatrixXd dU = col.node_dz() * U, U_f = col.node_to_flux() * U;
    const Eigen::MatrixXd Uth_f = col.node_to_flux() * Uth, dU_f = col.node_to_flux_dz() * U;
    const Eigen::VectorXd s = q[k].segment(L.scalar(0), nf), s_th = qth[k].segment(L.scalar(0), nf);
    const Eigen::VectorXd s_t = qt[k].segment(L.scalar(0), nf), ds = col.flux_dz() * s;
    const Eigen::VectorXd phi_n = comp ? Eigen::VectorXd(col.flux_to_node() * s) : Eigen::VectorXd::Constant(nn, ph.phi_const);
    Eigen::MatrixXd div(nn, 3);
    for (int a = 0; a < 3; ++a)
      div.col(a) = kx * col.flux_to_node() * sig_th.col(3 * a) + ky * col.flux_to_node() * sig_th.col(3 * a + 1) +
                   col.flux_to_node_dz() * sig[k].col(3 * a + 2);
    Eigen::VectorXd R(L.size());
    for (int c = 0; c < 3; ++c) R(L.vel(c, 0)) = U(0, c);
    for (int j = 1; j < nn - 1; ++j) {
      const auto r = model::momentum_residual<double>(ph, {U(j, 0), U(j, 1), U(j, 2)}, grad(Uth, dU, j),
                                                      {Ut(j, 0), Ut(j, 1), Ut(j, 2)}, phi_n(j), {div(j, 0), div(j, 1), div(j, 2)});
      for (int c = 0; c < 3; ++c) R(L.vel(c, j)) = r[c];
    }
    for (int f = 0; f < nf; ++f)
      R(L.scalar(f)) = model::mass_residual<double>(ph, {U_f(f, 0), U_f(f, 1), U_f(f, 2)}, grad(Uth_f, dU_f, f),
                                                    comp ? s(f) : ph.phi_const, {kx * s_th(f), ky * s_th(f), ds(f)}, s_t(f));
    // model C: φ at the top flux point continues the field below (its own closure, no mass row)
    if (comp) R(L.scalar(nf - 1)) = s(nf - 1) - (col.flux_top_from_below() * s).value();
    // σ(h + η) n = 0 with σ(h + η) = σ(h) + η ∂z σ(h) and n = ∇(z − h − η).
    const double eta = q[k](L.eta()), eta_th = qth[k](L.eta());
    const Eigen::RowVectorXd sig_h = col.flux_to_surface() * sig[k] + eta * (col.flux_to_surface_dz() * sig[k]);
    const double n[3] = {-kx * eta_th, -ky * eta_th, 1.0};
    for (int i = 0; i < 3; ++i) R(L.vel(i, nn - 1)) = sig_h(3 * i) * n[0] + sig_h(3 * i + 1) * n[1] + sig_h(3 * i + 2) * n[2];
    // D η / D t = w at the surface.
    R(L.eta()) = qt[k](L.eta()) + U(nn - 1, 0) * kx * eta_th + U(nn - 1, 1) * ky * eta_th - U(nn - 1, 2);
    harmonic += (2.0 / M) * std::conj(e[k]) * R.cast<cplx>();
  }
  return harmonic;
}

// Largest deviation, column by column, of the assembled J and B from the harmonic of the residual
// (Richardson over steps ε, 2ε cancels the O(ε²) term), relative to max(1, |column|).
double fourier_check(model::Kind kind, column::Map map, double kx, double ky, double p_min = 0.0) {
  auto ph = test::glass_beads(kind);
  ph.p_min = p_min;
  model::ColumnModel m(ph, column::Column(8, ph.depth, map));
  const auto& L = m.layout();
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(L.size());
  q0.head(L.steady_size()) = generic_state(m);
  Eigen::MatrixXcd J, B;
  model::Tangent(m, q0.head(L.steady_size())).assemble(kx, ky, J, B);
  const Eigen::VectorXcd none = Eigen::VectorXcd::Zero(L.size());
  double worst = 0;
  for (int c = 0; c < L.size(); ++c) {
    const double eps = 1e-5;
    auto fd = [&](bool rate) {
      auto h = [&](double e) {
        const Eigen::VectorXcd d = Eigen::VectorXcd::Unit(L.size(), c) * e;
        return rate ? residual_harmonic(m, q0, kx, ky, none, d) : residual_harmonic(m, q0, kx, ky, d, none);
      };
      return Eigen::VectorXcd((8.0 * h(eps) - h(2 * eps)) / (6.0 * eps));
    };
    const Eigen::VectorXcd dJ = fd(false), dB = fd(true);
    worst = std::max(worst, (J.col(c) - dJ).cwiseAbs().maxCoeff() / std::max(1.0, dJ.cwiseAbs().maxCoeff()));
    worst = std::max(worst, (B.col(c) - dB).cwiseAbs().maxCoeff() / std::max(1.0, dB.cwiseAbs().maxCoeff()));
  }
  std::printf("model %s, kx = %g, ky = %g: max relative deviation of J, B from the residual's harmonic: %.2e\n",
              model::kind_name(kind).c_str(), kx, ky, worst);
  return worst;
}

constexpr double kWaveVectors[][2] = {{0.3, 0.7}, {0.0, 1.3}, {0.9, 0.0}};

}  // namespace

TEST(Tangent, MatchesFiniteDifferencesIncompressible) { EXPECT_LT(fd_check(model::Kind::incompressible, column::Map::sqrt_surface), 1e-7); }
TEST(Tangent, MatchesFiniteDifferencesCompressible) { EXPECT_LT(fd_check(model::Kind::compressible, column::Map::sqrt_surface), 1e-7); }
TEST(Tangent, MatchesFiniteDifferencesNewtonian) { EXPECT_LT(fd_check(model::Kind::newtonian, column::Map::linear), 1e-7); }
TEST(Tangent, MatchesFiniteDifferencesWithMinimumConfiningPressure) {
  EXPECT_LT(fd_check(model::Kind::incompressible, column::Map::sqrt_surface, 0.1), 1e-7);
  EXPECT_LT(fd_check(model::Kind::compressible, column::Map::sqrt_surface, 0.1), 1e-7);
}

namespace {

// Pointwise: the Dual<10> derivative of σ(∇u, s) against central differences, full 3-D gradient.
// s0: φ (model C) or p (model I); p_min: P₀.
void stress_tangent_check(model::Kind kind, double s0, double p_min) {
  auto ph = test::glass_beads(kind);
  ph.mu_b = kind == model::Kind::compressible ? 0.3 : 0.0;
  ph.p_min = p_min;
  const auto c = ph.constitutive();
  using D = rheology::Dual<10>;
  const double G0[3][3] = {{0.01, 0.02, 0.3}, {-0.01, 0.005, 0.04}, {0.02, -0.03, -0.012}};
  rheology::Tensor<D> G{};
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) G[a][b] = D::variable(G0[a][b], model::StressSlots::grad(a, b));
  const auto sd = rheology::stress(c, G, D::variable(s0, model::StressSlots::s));
  for (int k = 0; k < model::StressSlots::count; ++k) {
    auto eval = [&](double e) {
      rheology::Tensor<double> g{};
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) g[a][b] = G0[a][b] + (k == model::StressSlots::grad(a, b) ? e : 0.0);
      return rheology::stress(c, g, s0 + (k == model::StressSlots::s ? e : 0.0));
    };
    const double e = 1e-6;
    const auto sp = eval(e), sm = eval(-e);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) EXPECT_NEAR(sd[a][b].d[k], (sp[a][b] - sm[a][b]) / (2 * e), 1e-7 * std::max(1.0, std::abs(sd[a][b].d[k])));
  }
}

}  // namespace

TEST(Tangent, StressTangentMatchesFiniteDifferences) { stress_tangent_check(model::Kind::compressible, 0.55, 0.0); }
TEST(Tangent, StressTangentMatchesFiniteDifferencesWithMinimumConfiningPressure) {
  stress_tangent_check(model::Kind::compressible, 0.55, 0.2);
  stress_tangent_check(model::Kind::incompressible, 0.4, 0.2);
  // p far below P₀: the surface-layer regime the regularisation is for.
  stress_tangent_check(model::Kind::incompressible, 0.01, 0.3);
}

TEST(Tangent, MatchesTheResidualHarmonicAtNonzeroWaveNumbersNewtonian) {
  for (const auto& k : kWaveVectors) EXPECT_LT(fourier_check(model::Kind::newtonian, column::Map::linear, k[0], k[1]), 1e-7);
}
TEST(Tangent, MatchesTheResidualHarmonicAtNonzeroWaveNumbersIncompressible) {
  for (const auto& k : kWaveVectors)
    EXPECT_LT(fourier_check(model::Kind::incompressible, column::Map::sqrt_surface, k[0], k[1]), 1e-7);
}
TEST(Tangent, MatchesTheResidualHarmonicAtNonzeroWaveNumbersCompressible) {
  for (const auto& k : kWaveVectors)
    EXPECT_LT(fourier_check(model::Kind::compressible, column::Map::sqrt_surface, k[0], k[1]), 1e-7);
}
TEST(Tangent, MatchesTheResidualHarmonicWithMinimumConfiningPressure) {
  for (const auto kind : {model::Kind::incompressible, model::Kind::compressible})
    EXPECT_LT(fourier_check(kind, column::Map::sqrt_surface, 0.3, 0.7, 0.1), 1e-7);
}
