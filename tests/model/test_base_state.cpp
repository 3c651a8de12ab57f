// Base state: SNES on the model residual reproduces Bagnold's profile (local μ(I) law) and the
// Newtonian half-parabola.
#include <gtest/gtest.h>

#include <cmath>

#include "fixtures.hpp"
#include "stripes/base/base_state.hpp"
#include "stripes/io/error.hpp"

using namespace stripes;

namespace {

double bagnold_error(model::Kind kind, double theta_deg) {
  auto ph = test::glass_beads(kind, theta_deg, 12.0);
  const auto br = base::select_branch(ph, "rising");
  base::set_incompressible_density(ph, br);
  model::ColumnModel m(ph, column::Column(16, ph.depth, column::Map::sqrt_surface));
  // Started 20% off in I (velocity and, for model C, φ), so that Newton really iterates.
  base::Branch off = br;
  off.I_theta *= 1.2;
  const auto res = base::solve(m, base::initial_guess(m, off));
  EXPECT_GT(res.iterations, 1);
  const double phi = kind == model::Kind::compressible ? ph.dilatancy->phi(br.I_theta) : ph.phi_const;
  double err = 0, umax = 0;
  for (int j = 0; j < m.layout().nn; ++j) {
    const double ue = base::bagnold_velocity(m.column().z_nodes()(j), ph.depth, ph.theta, br.I_theta, phi);
    err = std::max(err, std::abs(res.q(m.layout().vel(0, j)) - ue));
    umax = std::max(umax, std::abs(ue));
  }
  // Uniform I through the depth.
  const Eigen::VectorXd I = m.inertial_number_flux(res.q_rel, res.frame);
  EXPECT_LT((I.array() - br.I_theta).abs().maxCoeff(), 1e-10 * br.I_theta);
  return err / umax;
}

}  // namespace

TEST(BaseState, BagnoldIncompressible) { EXPECT_LT(bagnold_error(model::Kind::incompressible, 25.0), 1e-10); }
TEST(BaseState, BagnoldCompressible) { EXPECT_LT(bagnold_error(model::Kind::compressible, 28.0), 1e-10); }

namespace {

// U(z) = ∫₀^z I_θ sqrt(a (h − z') + P₀) dz', a = φ cos θ, by composite Simpson: a route to the profile
// that does not go through base::bagnold_velocity's closed form.
double regularised_velocity(double z, double h, double a, double I, double p0) {
  constexpr int n = 20000;
  const double dz = z / n;
  double s = 0;
  for (int i = 0; i <= n; ++i) {
    const double w = i == 0 || i == n ? 1.0 : i % 2 ? 4.0 : 2.0;
    s += w * I * std::sqrt(a * (h - i * dz) + p0);
  }
  return s * dz / 3.0;
}

// With a minimum confining pressure P₀ (I = γ̇/sqrt(p + P₀), τ = μ(I) p), the momentum balance still
// gives τ/p = tan θ, hence μ(I) = tan θ and I = I_θ at every height, P lithostatic and φ = Φ(I_θ)
// uniform; but γ̇ = I_θ sqrt(P + P₀) no longer vanishes at the surface, where it is I_θ sqrt(P₀).
void regularised_state(model::Kind kind, double theta_deg, double p0) {
  auto ph = test::glass_beads(kind, theta_deg, 12.0);
  ph.p_min = p0;
  const auto br = base::select_branch(ph, "rising");
  base::set_incompressible_density(ph, br);
  model::ColumnModel m(ph, column::Column(24, ph.depth, column::Map::sqrt_surface));
  base::Branch off = br;
  off.I_theta *= 1.1;
  const auto res = base::solve(m, base::initial_guess(m, off));
  EXPECT_GT(res.iterations, 1);
  std::printf("Newton: %d iterations, %s, accuracy %.1e\n", int(res.iterations), res.reason.c_str(), res.accuracy);
  const auto& L = m.layout();
  const auto& col = m.column();
  const double phi = kind == model::Kind::compressible ? ph.dilatancy->phi(br.I_theta) : ph.phi_const;
  const double a = phi * std::cos(ph.theta), h = ph.depth;
  // At the flux points the discrete state is exact (σ and P are linear, so μ(I) = tan θ holds there),
  // to Newton's accuracy: in model C, I = Φ⁻¹(φ) with φ known to stol = 1e-9 of the state, so I is
  // known to 1e-9 φ/|Φ′| (a few 1e-9 of I here).
  const double tol_I = kind == model::Kind::compressible
                           ? 1e-9 * phi / std::abs(ph.dilatancy->dphi(br.I_theta))
                           : 1e-10 * br.I_theta;
  // In the frame the state was solved in (base::Result::q_rel): derivatives of its absolute velocities
  // would add the rounding of u_s to the shear rate.
  const Eigen::VectorXd I = m.inertial_number_flux(res.q_rel, res.frame), P = m.pressure_flux(res.q_rel, res.frame);
  const Eigen::VectorXd gd = col.node_to_flux_dz() * res.q_rel.segment(L.vel(0, 0), L.nn);
  for (int k = 0; k < L.nf; ++k) {
    const double zf = col.z_flux()(k);
    EXPECT_NEAR(I(k), br.I_theta, tol_I);
    EXPECT_NEAR(P(k), a * (h - zf), 1e-10 * a * h);
    EXPECT_NEAR(gd(k), br.I_theta * std::sqrt(a * (h - zf) + p0), 1e-10);
  }
  // Surface: finite I (= I_θ), and the shear rate I_θ sqrt(P₀) (extrapolated from the flux points,
  // so to the interpolation error of sqrt(a h (1 − ξ)² + P₀) at this degree).
  // (Extrapolation amplifies the flux-point errors by at most the 1-norm of its weights.)
  EXPECT_NEAR(col.flux_to_surface().dot(I), br.I_theta, tol_I * col.flux_to_surface().lpNorm<1>());
  EXPECT_NEAR(col.flux_to_surface().dot(gd), br.I_theta * std::sqrt(p0), 1e-4 * br.I_theta * std::sqrt(p0));
  double err = 0, umax = 0;
  for (int j = 0; j < L.nn; ++j) {
    const double z = col.z_nodes()(j), ue = regularised_velocity(z, h, a, br.I_theta, p0);
    err = std::max(err, std::abs(res.q(L.vel(0, j)) - ue));
    umax = std::max(umax, std::abs(ue));
    // The closed form used for Newton's start agrees with the quadrature.
    EXPECT_NEAR(base::bagnold_velocity(z, h, ph.theta, br.I_theta, phi, p0), ue, 1e-10 * umax);
  }
  std::printf("model %s, P0 = %g: max |U - quadrature| / max U = %.2e\n", model::kind_name(kind).c_str(), p0, err / umax);
  EXPECT_LT(err / umax, 1e-6);
  // Faster than without P₀: the surface layer shears.
  EXPECT_GT(res.surface_velocity, base::bagnold_velocity(h, h, ph.theta, br.I_theta, phi));
}

}  // namespace

TEST(BaseState, MinimumConfiningPressureCompressible) { regularised_state(model::Kind::compressible, 28.0, 0.3); }
TEST(BaseState, MinimumConfiningPressureIncompressible) { regularised_state(model::Kind::incompressible, 25.0, 0.1); }

TEST(BaseState, JopRootIsTheAnalyticOne) {
  // μ(I) = μ_s + (μ_2 − μ_s) I/(I_0 + I) = tan θ  ⇒  I = I_0 (tan θ − μ_s)/(μ_2 − tan θ).
  auto ph = test::glass_beads(model::Kind::incompressible, 25.0);
  const auto br = base::select_branch(ph, "rising");
  const double t = std::tan(ph.theta), ms = std::tan(20.9 * M_PI / 180), m2 = std::tan(32.76 * M_PI / 180);
  EXPECT_NEAR(br.I_theta, 0.279 * (t - ms) / (m2 - t), 1e-12);
}

// A law given on a finite range (a fitted cubic) is known only there: beyond its ends the refusal
// says so, and does not claim that no steady flow exists (issue 19).
TEST(BaseState, BeyondAFittedLawsRangeTheRefusalSaysExtrapolation) {
  auto ph = test::glass_beads(model::Kind::compressible, 28.0);
  ph.friction = rheology::make_polynomial({0.4028226952, 0.04783810583, 5.418494198, -18.40246774}, {0.0248, 0.2193});
  for (double deg : {28.0, 20.0}) {
    ph.theta = deg * M_PI / 180;
    try {
      base::select_branch(ph, "rising");
      FAIL() << "expected a refusal at " << deg << " deg";
    } catch (const io::NoSolution& e) {
      const std::string w = e.what();
      EXPECT_NE(w.find("outside the law's range"), std::string::npos) << w;
      EXPECT_NE(w.find("extrapolation"), std::string::npos) << w;
      EXPECT_EQ(w.find("no steady uniform flow exists"), std::string::npos) << w;
    }
  }
}

TEST(BaseState, NoSteadyFlowOutsideTheFrictionRange) {
  auto slow = test::glass_beads(model::Kind::incompressible, 18.0);
  EXPECT_THROW(base::select_branch(slow, "rising"), io::NoSolution);
  auto fast = test::glass_beads(model::Kind::incompressible, 34.0);
  try {
    base::select_branch(fast, "rising");
    FAIL() << "expected accelerating";
  } catch (const io::NoSolution& e) {
    EXPECT_NE(std::string(e.what()).find("accelerating"), std::string::npos);
  }
}

TEST(BaseState, NewtonianHalfParabola) {
  auto ph = test::newtonian_film(20.0, 1.5, 0.4);
  model::ColumnModel m(ph, column::Column(8, ph.depth, column::Map::linear));
  const auto res = base::solve(m, base::initial_guess(m, {}));
  const double a = ph.phi_const * std::sin(ph.theta) / ph.eta;
  for (int j = 0; j < m.layout().nn; ++j) {
    const double z = m.column().z_nodes()(j);
    EXPECT_NEAR(res.q(m.layout().vel(0, j)), a * (ph.depth * z - 0.5 * z * z), 1e-12);
  }
  // Hydrostatic pressure at the flux points.
  for (int k = 0; k < m.layout().nf; ++k)
    EXPECT_NEAR(res.q(m.layout().scalar(k)), ph.phi_const * std::cos(ph.theta) * (ph.depth - m.column().z_flux()(k)), 1e-12);
}
