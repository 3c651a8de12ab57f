// The base state in the frame of its surface (model::Frame, issue 17): the change of frame changes no
// equation, and it is what keeps the stripe eigenvalue at large k from feeling the rounding of the
// surface velocity (docs/numerics.md, "The round-off floor's cause"). jop2006 model C, Φ = 0.65 − 0.3 I,
// μ_b = 0, h = 20, 29.9°.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "support.hpp"

namespace stripes {
namespace {

// The real eigenvalue nearest `guess` of the tangent about q (in `frame`) at k_x = 0, k.
double stripe_sigma(const model::ColumnModel& m, const Eigen::VectorXd& q, const model::Frame& frame, double k,
                    double guess) {
  const model::Tangent t(m, q, frame);
  double best = NAN, dist = INFINITY;
  for (const auto& e : stability::solve_dense_qz(stability::operators(t, 0.0, k), false))
    if (std::abs(e.sigma.imag()) < 1e-12 && std::abs(e.sigma.real() - guess) < dist)
      dist = std::abs(e.sigma.real() - guess), best = e.sigma.real();
  return best;
}

// Each entry times 1 + a·(uniform in [−1, 1]), the same draws for every call (a relative rounding).
Eigen::VectorXd jitter(Eigen::VectorXd q, double a) {
  std::mt19937_64 g(7);
  for (Eigen::Index i = 0; i < q.size(); ++i) q(i) *= 1 + a * (2.0 * static_cast<double>(g()) / 18446744073709551615.0 - 1);
  return q;
}

// On the linear map at low degree nothing cancels near the surface, and the frame changes nothing but
// rounding: the residual and the tangent in the frame of the surface are those in absolute velocities.
// (On the sqrt map they differ by the rounding of the absolute evaluation itself, up to 3e-5 of the
// largest tangent entry at n = 32: the point of the frame.)
TEST(Frame, ChangesNoEquation) {
  const auto s = test::solved(test::dense_c(29.9), 12, column::Map::linear);
  const auto& b = s.base;
  ASSERT_GT(b.frame[0], 0.0);  // the state is kept in the frame of its surface
  EXPECT_LT(std::abs(b.q_rel(s.m->layout().vel(0, s.m->column().surface_node()))), 1e-12 * b.frame[0]);
  const Eigen::VectorXd ra = s.m->steady_residual(b.q), rf = s.m->steady_residual(b.q_rel, b.frame);
  EXPECT_LT((ra - rf).lpNorm<Eigen::Infinity>(), 1e-12);
  Eigen::MatrixXcd Ja, Ba, Jf, Bf;
  model::Tangent(*s.m, b.q).assemble(0.0, 3.0, Ja, Ba);
  b.tangent(*s.m).assemble(0.0, 3.0, Jf, Bf);
  EXPECT_LT((Ja - Jf).cwiseAbs().maxCoeff(), 1e-12 * Ja.cwiseAbs().maxCoeff());
  EXPECT_EQ((Ba - Bf).cwiseAbs().maxCoeff(), 0.0);
  // Advection sees the absolute velocity: at k_x != 0 the frame must not Doppler-shift the spectrum.
  model::Tangent(*s.m, b.q).assemble(0.5, 3.0, Ja, Ba);
  b.tangent(*s.m).assemble(0.5, 3.0, Jf, Bf);
  EXPECT_LT((Ja - Jf).cwiseAbs().maxCoeff(), 1e-12 * Ja.cwiseAbs().maxCoeff());
  // Frame zero is the absolute state itself, bitwise.
  Eigen::MatrixXcd J0, B0;
  model::Tangent(*s.m, b.q, model::Frame{}).assemble(0.5, 3.0, J0, B0);
  EXPECT_EQ((Ja - J0).cwiseAbs().maxCoeff(), 0.0);
}

// A relative perturbation of 1e-15 of the stored state (the size of its rounding): in absolute
// velocities it moves the stripe eigenvalue at k = 100 by ~1e-7 (the shear rate at the outermost flux
// point has a relative error ~eps n⁶ there), in the frame by ~1e-10.
TEST(Frame, TheStripeModeDoesNotFeelTheRoundingOfTheSurfaceVelocity) {
  const auto s = test::solved(test::dense_c(29.9), 107, column::Map::sqrt_surface);
  const auto& b = s.base;
  const double k = 100, guess = 1.33026e-3;
  const double rel = stripe_sigma(*s.m, b.q_rel, b.frame, k, guess);
  const double rel_j = stripe_sigma(*s.m, jitter(b.q_rel, 1e-15), b.frame, k, guess);
  const double abs = stripe_sigma(*s.m, b.q, model::Frame{}, k, guess);
  const double abs_j = stripe_sigma(*s.m, jitter(b.q, 1e-15), model::Frame{}, k, guess);
  std::printf("k = 100, n = 107: sigma %.10e (frame) %.10e (absolute); moved by a 1e-15 jitter: %.2e (frame), "
              "%.2e (absolute)\n", rel, abs, std::abs(rel_j - rel), std::abs(abs_j - abs));
  EXPECT_LT(std::abs(rel_j - rel), 2e-9);
  EXPECT_GT(std::abs(abs_j - abs), 10 * std::abs(rel_j - rel));
}

}  // namespace
}  // namespace stripes
