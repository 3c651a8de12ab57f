// The short-wave limit of model C's surface layer (docs/model.md §15, issue 17): the half-line
// problem in Z = k (h − z) with σ = s k^{-1/2}, solved by its own collocation (t = sqrt(Z) on an
// algebraic map, equations written by hand), against the column (the dual-number tangent on the
// staggered sqrt-map Chebyshev column of depth h = 20, dense QZ), for jop2006 model C,
// Φ = 0.65 − 0.3 I, h = 20.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "stripes/stability/surface_limit.hpp"
#include "support.hpp"

namespace stripes {
namespace {

constexpr double kDeg = M_PI / 180;

stability::SurfaceLayerCoefficients coefficients(double theta_deg, double mu_b = 0.0) {
  return stability::surface_layer_coefficients(test::dense_c(theta_deg, mu_b));
}

double s_half(const stability::SurfaceLayerCoefficients& c, double eps, int n = 96) {
  return stability::half_line_eigenvalues(c, eps, n, 1.5).front().real();
}

// The half-line eigenvalue s(ε) continued from the limit's rightmost one.
double s_branch(const stability::SurfaceLayerCoefficients& c, double eps, int n = 96) {
  return stability::half_line_branch(c, eps, n, 1.5, stability::half_line_eigenvalues(c, 0.0, n, 1.5).front()).real();
}

// The column's real eigenvalue nearest `guess` (the stripe mode), by QZ at one degree, depth h
// (the layer is Z = k ζ < ~30, so a column of depth h with k h >= 20 holds the same mode; the
// case's own h = 20 needs far higher degrees at large k), and its rightmost finite eigenvalue.
double column_sigma(double theta_deg, double k, int degree, double guess, double h = 20.0, double* rightmost = nullptr) {
  auto ph = test::dense_c(theta_deg);
  ph.depth = h;
  const auto s = test::solved(ph, degree, column::Map::sqrt_surface);
  double best = NAN, dist = INFINITY, right = -INFINITY;
  for (const auto& e : test::qz(s, 0.0, k)) {
    if (std::abs(e.sigma) < 1e3) right = std::max(right, e.sigma.real());
    if (std::abs(e.sigma.imag()) < 1e-10 && std::abs(e.sigma.real() - guess) < dist)
      dist = std::abs(e.sigma.real() - guess), best = e.sigma.real();
  }
  if (rightmost) *rightmost = right;
  return best;
}

// The coefficients from the column's own base state equal those from the physics (rising root).
TEST(SurfaceLimit, CoefficientsFromTheBaseState) {
  const auto s = test::solved(test::dense_c(29.9), 24, column::Map::sqrt_surface);
  const auto a = stability::surface_layer_coefficients(*s.m, s.base.q), b = coefficients(29.9);
  EXPECT_NEAR(a.I, b.I, 1e-9 * b.I);
  EXPECT_NEAR(a.phi, b.phi, 1e-9);
  EXPECT_NEAR(a.mu, std::tan(29.9 * kDeg), 1e-9);
  EXPECT_DOUBLE_EQ(a.dphi, -0.3);
  // P₀ > 0 and model I are refused by the column-facing API with a reason, not a number.
  auto ph = test::dense_c(29.9);
  ph.p_min = 0.1;
  EXPECT_THROW(stability::surface_layer_coefficients(ph), std::invalid_argument);
  const auto r = stability::surface_limit(*s.m, s.base.q);
  EXPECT_TRUE(r.certified) << r.reason;
}

// Convergence of the collocation: the error against n = 128 falls geometrically until round-off
// (about 1e-9 absolute), and the map scale L does not matter.
TEST(SurfaceLimit, CollocationConverges) {
  const auto c = coefficients(29.9);
  const double ref = s_half(c, 0.0, 128);
  std::printf("s0 (n = 128, L = 1.5) = %.12f\n", ref);
  std::vector<int> ns = {12, 16, 20, 24, 32, 40, 48};
  std::vector<double> err;
  for (int n : ns) {
    err.push_back(std::abs(s_half(c, 0.0, n) - ref));
    std::printf("n = %3d  |s0 - ref| = %.3e\n", n, err.back());
  }
  // Observed geometric rate between n = 12 and 40: |e| ~ exp(−r n).
  const double rate = std::log(err[0] / err[5]) / (ns[5] - ns[0]);
  std::printf("observed rate r = %.3f per point (factor %.2f per 4 points)\n", rate, std::exp(4 * rate));
  EXPECT_GT(rate, 0.3);
  EXPECT_LT(err[6], 1e-8);
  EXPECT_GT(err[0], 1e4 * err[5]);
  for (double L : {1.0, 3.0}) {
    const double sL = stability::half_line_eigenvalues(c, 0.0, 96, L).front().real();
    std::printf("L = %.1f: s0 = %.12f\n", L, sL);
    EXPECT_NEAR(sL, ref, 1e-8);
  }
}

// The column at large k against the limit. The column (finite depth, inertia and lift-up, its own
// tangent and discretisation) must equal the half-line solve at ε = k^-2 to the column's accuracy, and
// differ from the limit s₀ k^-1/2 by the first correction s₁ k^-5/2 (order −2 in σ sqrt(k)).
TEST(SurfaceLimit, AgreesWithTheColumnAtLargeK) {
  const double theta = 29.9;
  const auto c = coefficients(theta);
  const auto lim = stability::surface_limit(c);
  ASSERT_TRUE(lim.certified) << lim.reason;
  const double s0 = lim.s0.real();
  std::printf("%s\n", lim.reason.c_str());
  struct Row {
    double k, h;
    int n1, n2;
    double tol;  // relative, the column's own accuracy there
  };
  std::vector<double> dev;
  for (const Row& row : {Row{10, 2, 56, 64, 2e-6}, Row{30, 1, 48, 56, 2e-6}, Row{10, 20, 84, 107, 1e-4}}) {
    const double k = row.k, sh = s_branch(c, 1 / (k * k)), pred = sh / std::sqrt(k);
    const double a = column_sigma(theta, k, row.n1, pred, row.h), b = column_sigma(theta, k, row.n2, pred, row.h);
    const double col = b * std::sqrt(k);
    std::printf("k = %g, h = %g: column sigma = %.10e (n = %d), %.10e (n = %d); sigma sqrt(k) = %.10f, "
                "half-line s(1/k^2) = %.10f, s0 = %.10f, s0 + s1/k^2 = %.10f, (sigma sqrt(k) - s0)/(s1/k^2) = %.4f\n",
                k, row.h, a, row.n1, b, row.n2, col, sh, s0, s0 + lim.s1 / (k * k), (col - s0) / (lim.s1 / (k * k)));
    EXPECT_NEAR(a, b, row.tol * b);        // the column is converged to tol at these degrees
    EXPECT_NEAR(col, sh, row.tol * sh);    // and is the half-line problem at ε = k^-2
    if (row.h < 20) dev.push_back(col - s0);
  }
  // The correction: σ sqrt(k) − s₀ against s₁ k^-2 (s₁ from the half-line at ε = 1e-3, 2e-3).
  EXPECT_NEAR(dev[0], lim.s1 / 100, 0.02 * std::abs(lim.s1) / 100);
  EXPECT_NEAR(dev[1], lim.s1 / 900, 0.05 * std::abs(lim.s1) / 900);
  const double order = std::log(dev[0] / dev[1]) / std::log(10.0 / 30.0);
  std::printf("observed order of the correction to sigma sqrt(k) (column, k = 10, 30): %.3f\n", order);
  EXPECT_NEAR(order, -2.0, 0.05);
  EXPECT_LT(lim.s1, 0.0);  // inertia and lift-up slow the layer mode: σ sqrt(k) rises to s₀
}

// The commands' ladders at large k (study::Following, the default for model C on the sqrt map): the
// verdict on the main sqrt ladder (25 … 134), and where its digits do not converge (k = 100) a second
// ladder on the layer map with δ = layer_for(k, h) rounded to a quarter octave, degrees up to 67. On the
// case's own depth h = 20 every k converges and is the half-line problem at ε = k^-2 (docs/numerics.md,
// "The ladder follows the layer"); the long waves have no second ladder.
TEST(SurfaceLimit, TheLadderThatFollowsTheLayerIsTheHalfLine) {
  const double theta = 29.9, h = 20;
  const auto c = coefficients(theta);
  const std::vector<int> degrees = stability::degree_ladder(32, study::check_degree(32), 140);
  const auto v = test::verdicts(test::dense_c(theta), degrees, column::Map::sqrt_surface, "rising", {},
                                study::Following{true, 67});
  EXPECT_EQ(v.problem->layer_at(1.0), 0.0);  // δ(1) = 1.49 > h/16: no second ladder
  EXPECT_EQ(&v.problem->ladder_at(1.0), v.ladder);
  struct Row {
    double k;
    bool second;  // the digits come from the layer ladder
  };
  for (const Row& row : {Row{10, false}, Row{30, false}, Row{100, true}}) {
    const double k = row.k, delta = v.problem->layer_at(k), rule = column::layer_for(k, h);
    EXPECT_LT(std::abs(std::log2(delta / rule)), 0.125 + 1e-12) << "k = " << k;  // within an eighth of an octave
    EXPECT_EQ(&v.problem->ladder_at(k), &v.problem->ladder_at(k * 1.01));  // neighbours share their base states
    const auto p = v.d->at(0.0, k);
    const double pred = s_branch(c, 1 / (k * k)) / std::sqrt(k);
    std::printf("k = %g: sigma = %.10e +- %.1e at %d/%d on %s, half-line %.10e, diff %.1e\n", k, p.sigma.real(),
                p.error, p.degree, p.check_degree, p.layer > 0 ? "the layer ladder" : "the sqrt ladder", pred,
                p.sigma.real() - pred);
    EXPECT_EQ(p.verdict, stability::Verdict::unstable);
    EXPECT_TRUE(p.converged);
    EXPECT_EQ(p.layer > 0, row.second) << "k = " << k;
    if (row.second) {
      EXPECT_EQ(p.layer, delta);
      EXPECT_LE(p.degree, 67);
    }
    EXPECT_NEAR(p.sigma.real(), pred, 3e-9);  // both discretisations' errors; the wall term e^{-2kh} is nil
  }
  // The onset's points (signs only, -onset_digits false) never take the second ladder.
  stability::DispersionSettings signs;
  signs.climb_for_digits = false;
  const auto w = test::verdicts(test::dense_c(theta), degrees, column::Map::sqrt_surface, "rising", signs,
                                study::Following{true, 67});
  EXPECT_EQ(w.d->at(0.0, 100.0).layer, 0.0);
}

// The sign: s₀ > 0 at 29.9° (the tail grows, certified beyond k*), no isolated limit eigenvalue at
// 29.5°, and the angle θ_∞ at which it leaves the continuum edge s = 0. At s = 0 the mass equation
// makes the flow divergence-free, so the bulk friction μ_b drops out of the marginal problem: θ_∞
// must be the same for μ_b = 0 and 1 (while s₀ itself depends on μ_b).
TEST(SurfaceLimit, SignOfTheTailAndItsOnsetAngle) {
  const auto up = stability::surface_limit(coefficients(29.9));
  EXPECT_TRUE(up.certified) << up.reason;
  EXPECT_EQ(up.sign, 1);
  EXPECT_GT(up.s0.real(), 0.0);
  EXPECT_EQ(up.s0.imag(), 0.0);
  EXPECT_TRUE(std::isfinite(up.k_star));
  EXPECT_LT(up.k_star, 10.0);
  const auto down = stability::surface_limit(coefficients(29.5));
  EXPECT_FALSE(down.certified);
  EXPECT_EQ(down.sign, 0);
  EXPECT_TRUE(down.isolated.empty()) << down.reason;
  std::printf("29.5 deg: %s\n", down.reason.c_str());
  const auto up1 = stability::surface_limit(coefficients(29.9, 1.0));
  EXPECT_TRUE(up1.certified) << up1.reason;
  std::printf("mu_b = 1, 29.9 deg: %s\n", up1.reason.c_str());
  double theta_inf[2];
  for (int b = 0; b < 2; ++b) {
    const auto o = stability::surface_limit_onset(test::dense_c(29.9, b), 29.5 * kDeg, 29.9 * kDeg, 4e-4 * kDeg);
    theta_inf[b] = o.theta / kDeg;
    std::printf("mu_b = %d: theta_inf = %.5f deg, bracket [%.5f, %.5f], s0 = %.3e at the upper end, ds0/dtheta = %.4f /deg\n",
                b, theta_inf[b], o.lo / kDeg, o.hi / kDeg, o.s0_hi, o.slope * kDeg);
  }
  EXPECT_NEAR(theta_inf[0], theta_inf[1], 2e-3);
  EXPECT_GT(theta_inf[0], 29.75);  // the column at 29.75° has no mode (below), at 29.80° it has one
  EXPECT_LT(theta_inf[0], 29.80);
  // The column at k = 10 on either side of θ_∞: at 29.80° a converged growing mode, equal to the
  // half-line prediction (the column resolves the φ′ layer √Z ~ s₀ less well than the half-line as
  // s₀ → 0: 5e-5 here); at 29.75° (below θ_∞) no mode.
  const double pred = s_branch(coefficients(29.8), 0.01) / std::sqrt(10.0);
  const double a = column_sigma(29.8, 10, 56, pred, 2.0), b = column_sigma(29.8, 10, 64, pred, 2.0);
  std::printf("29.80 deg, k = 10, h = 2: column %.10e, %.10e (n = 56, 64), half-line %.10e\n", a, b, pred);
  EXPECT_GT(b, 0.0);
  // Both degrees within 1e-4 of the half-line, the finer the closer (measured with the row-
  // equilibrated QZ: 4.4e-5 and 6.5e-6 relative at n = 56, 64).
  EXPECT_NEAR(a, pred, 1e-4 * pred);
  EXPECT_NEAR(b, pred, 1e-4 * pred);
  EXPECT_LT(std::abs(b - pred), std::abs(a - pred));
  double r48 = 0, r64 = 0;
  column_sigma(29.75, 10, 48, 0.0, 2.0, &r48);
  column_sigma(29.75, 10, 64, 0.0, 2.0, &r64);
  std::printf("29.75 deg, k = 10, h = 2: rightmost %.4e (n = 48), %.4e (n = 64): ratio %.2f, ~n^%.2f\n", r48, r64,
              r48 / r64, std::log(r64 / r48) / std::log(64.0 / 48.0));
  // With φ's top closure (docs/model.md §7) there is no positive eigenvalue below θ_∞: the rightmost
  // is the discretised continuum's edge, left of 0 and approaching it as n grows (~n^-2).
  EXPECT_LT(r48, 0.0);
  EXPECT_LT(r64, 0.0);
  EXPECT_GT(r64, r48);
}

// The limit mode's local structure at the surface (§15.2): the streak U carries a sqrt(Z) term
// (U_t(0) ≠ 0, the deflected Bagnold profile), W does not (the x and z traction rows together force
// W_t(0) = 0), V neither (zero tangential traction); and the mode decays into the depth.
TEST(SurfaceLimit, LimitModeStructure) {
  const auto m = stability::half_line_mode(coefficients(29.9), 0.0, 96, 1.5);
  const double t1 = m.t(1), t2 = m.t(2);
  // one-sided slopes at t = 0 from the first two nodes (exact for a quadratic)
  auto slope = [&](const Eigen::VectorXcd& f) {
    return std::abs((f(1) - f(0)) * t2 * t2 - (f(2) - f(0)) * t1 * t1) / (t1 * t2 * (t2 - t1));
  };
  const double sU = slope(m.U), sV = slope(m.V), sW = slope(m.W);
  std::printf("s = %.10f; slopes at t = 0: U_t %.3e, V_t %.3e, W_t %.3e; E = %.4f\n", m.s.real(), sU, sV, sW, std::abs(m.E));
  EXPECT_GT(sU, 1e-2);
  EXPECT_LT(sV, 1e-4 * sU);
  EXPECT_LT(sW, 1e-4 * sU);
  double deep = 0;
  for (int j = 0; j < m.t.size(); ++j)
    if (m.t(j) * m.t(j) > 30) deep = std::max({deep, std::abs(m.U(j)), std::abs(m.V(j)), std::abs(m.W(j))});
  std::printf("largest |U|, |V|, |W| beyond Z = 30: %.3e\n", deep);
  EXPECT_LT(deep, 1e-8);
}

}  // namespace
}  // namespace stripes
