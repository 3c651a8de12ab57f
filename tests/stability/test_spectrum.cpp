// Structure of the μ(I) spectra: symmetry in k, the long-wave limit, the complex (kx ≠ 0) path,
// the one-way streak coupling of model I, and the convergence of the leading mode with the degree.
#include <gtest/gtest.h>

#include "support.hpp"
#include "stripes/stability/dispersion.hpp"

using namespace stripes;
using cplx = std::complex<double>;

namespace {
const auto jopI = [] { return test::glass_beads(model::Kind::incompressible, 25.0, 10.0); };
const auto jopC = [] { return test::glass_beads(model::Kind::compressible, 25.0, 10.0); };
}  // namespace

TEST(Spectrum, EvenInWavenumber) {
  for (auto ph : {jopI(), jopC()}) {
    const auto s = test::solved(ph, 20, column::Map::sqrt_surface);
    for (double kx : {0.0, 0.2}) {
      const auto a = test::qz(s, kx, 0.7), b = test::qz(s, kx, -0.7);
      ASSERT_EQ(a.size(), b.size());
      for (std::size_t i = 0; i < 5; ++i) EXPECT_LT(std::abs(a[i].sigma - b[i].sigma), 1e-10 * std::max(1.0, std::abs(a[i].sigma)));
    }
  }
}

TEST(Spectrum, LongWaveLimitApproachesKZeroProblem) {
  // Eigenvalues at small k tend to those of the k = 0 problem with an O(k²) difference.
  const auto s = test::solved(jopI(), 20, column::Map::sqrt_surface);
  const auto e0 = test::qz(s, 0.0, 0.0);
  auto gap = [&](double k) {
    const auto ek = test::qz(s, 0.0, k);
    double worst = 0;
    for (std::size_t i = 1; i < 6; ++i) {  // skip the neutral surface mode σ(0) = 0 itself
      double best = 1e300;
      for (const auto& e : e0) best = std::min(best, std::abs(e.sigma - ek[i].sigma));
      worst = std::max(worst, best);
    }
    return worst;
  };
  const double g1 = gap(1e-3), g2 = gap(2e-3);
  std::printf("long-wave gap: k = 1e-3: %.3e, k = 2e-3: %.3e, ratio %.2f (expect 4)\n", g1, g2, g2 / g1);
  EXPECT_LT(g1, 1e-4);
  EXPECT_NEAR(g2 / g1, 4.0, 0.2);
  // k = 0 has the neutral mode of a uniformly thickened layer.
  double smallest = 1e300;
  for (const auto& e : e0) smallest = std::min(smallest, std::abs(e.sigma));
  EXPECT_LT(smallest, 1e-10);
}

TEST(Spectrum, ComplexPathSlepcMatchesZggev) {
  // kx ≠ 0: complex operators, SLEPc on the real-equivalent form against complex QZ.
  const auto s = test::solved(jopI(), 16, column::Map::sqrt_surface);
  const auto op = stability::operators(*s.t, 0.15, 0.6);
  ASSERT_FALSE(op.real);
  const auto a = stability::solve_dense_qz(op, true);
  stability::SlepcSettings st;
  st.from_options = false;
  st.nev = 8;
  st.target = a[0].sigma;
  const auto b = stability::solve_slepc(op, st);
  ASSERT_FALSE(b.empty());
  double best = 1e300;
  for (const auto& e : b) best = std::min(best, std::abs(e.sigma - a[0].sigma));
  EXPECT_LT(best, 1e-9 * std::abs(a[0].sigma));
  EXPECT_GT(std::abs(a[0].sigma.imag()), 1e-6);  // a travelling wave: U ∂x gives a frequency
}

TEST(Spectrum, IncompressibleRollsDoNotSeeTheStreak) {
  // Model I at kx = 0: the (v, w, p, η) block of A and B has no column of u (one-way coupling).
  const auto s = test::solved(jopI(), 12, column::Map::sqrt_surface);
  const auto op = stability::operators(*s.t, 0.0, 0.8);
  const auto& L = s.m->layout();
  double coupling = 0, reverse = 0;
  for (int r = 0; r < L.size(); ++r) {
    const bool roll_row = r >= L.vel(1, 0);
    for (int j = 0; j < L.nn; ++j) {
      if (roll_row) coupling = std::max(coupling, std::abs(op.A(r, L.vel(0, j))) + std::abs(op.B(r, L.vel(0, j))));
    }
    if (!roll_row)
      for (int c = L.vel(1, 0); c < L.size(); ++c) reverse = std::max(reverse, std::abs(op.A(r, c)));
  }
  EXPECT_LT(coupling, 1e-20);  // zero up to round-off in the dual-number tangent
  EXPECT_GT(reverse, 1e-3);  // the rolls do force the streak (advection of U by w, surface terms)
  // Model C: the pressure responds to the streak shear rate, so the rolls see u.
  const auto c = test::solved(jopC(), 12, column::Map::sqrt_surface);
  const auto oc = stability::operators(*c.t, 0.0, 0.8);
  double back = 0;
  for (int r = L.vel(1, 0); r < L.size(); ++r)
    for (int j = 0; j < L.nn; ++j) back = std::max(back, std::abs(oc.A(r, L.vel(0, j))));
  EXPECT_GT(back, 1e-3);
}

TEST(Spectrum, ConvergenceTableIncompressible) {
  // Leading eigenvalue of model I (sqrt map) against degree 32; the error falls geometrically.
  // (At higher degree the large surface entries of the sqrt map cost digits to round-off:
  // docs/numerics.md.)
  const double k = 0.5;
  const cplx ref = test::qz(test::solved(jopI(), 32, column::Map::sqrt_surface), 0.0, k)[0].sigma;
  std::printf("%6s %24s %12s %10s\n", "n", "sigma", "error", "ratio");
  double prev = 0;
  for (int n : {8, 12, 16, 20, 24}) {
    const cplx sig = test::qz(test::solved(jopI(), n, column::Map::sqrt_surface), 0.0, k)[0].sigma;
    const double err = std::abs(sig - ref) / std::abs(ref);
    std::printf("%6d %24.16f %12.3e %10.1f\n", n, sig.real(), err, prev > 0 ? prev / err : 0.0);
    if (prev > 1e-10) EXPECT_GT(prev / err, 4.0) << "n = " << n;
    prev = err;
  }
  EXPECT_LT(prev, 1e-10);
}

TEST(Spectrum, ResolutionCheckRejectsTheContinuum) {
  // Model C: the eigenvalues nearest 0 belong to the continuous spectrum of the degenerate free
  // surface and move towards 0 as the degree grows. The verdict labels them continuum and never
  // takes one as the leading mode.
  const auto a = test::solved(jopC(), 25, column::Map::sqrt_surface), b = test::solved(jopC(), 32, column::Map::sqrt_surface);
  const cplx top25 = test::qz(a, 0.0, 0.5)[0].sigma, top32 = test::qz(b, 0.0, 0.5)[0].sigma;
  EXPECT_GT(std::abs(top25 - top32), 0.2 * std::abs(top32));  // not converged: moves with n
  auto v = test::verdicts(jopC(), {25, 32, 49});
  const auto p = v.d->at(0.0, 0.5);
  // Two resolutions cannot tell a member within `margin` of 0 from a mode still moving: the
  // continuum top (−7.5e-4) is unresolved at 32/25 and continuum at 49/32/25.
  const auto sp1 = v.d->spectrum(1, 0.0, 0.5);
  ASSERT_FALSE(sp1.eig.empty());
  EXPECT_NEAR(sp1.eig.front().sigma.real(), top32.real(), 1e-12);
  EXPECT_EQ(sp1.eig.front().cls, stability::Class::unresolved);
  const auto sp = v.d->spectrum(2, 0.0, 0.5);
  ASSERT_FALSE(sp.eig.empty());
  EXPECT_EQ(sp.eig.front().cls, stability::Class::continuum);  // the continuum top at degree 49
  EXPECT_GT(sp.eig.front().sigma.real(), top32.real());        // nearer 0 than at 32
  EXPECT_GT(std::abs(p.sigma - top32), 1e-3);  // the reported candidate is not the continuum top
  EXPECT_LT(p.sigma.real(), p.band_min);      // it lies left of the whole continuous spectrum
  EXPECT_EQ(p.verdict, stability::Verdict::stable);
  // At long waves the reported mode of model C is an isolated oscillatory one, tracked over the
  // three degrees with an error estimate small against its distance from the band (Im σ).
  const auto q = v.d->at(0.0, 0.05);
  EXPECT_TRUE(q.physical);
  EXPECT_EQ(q.verdict, stability::Verdict::stable);
  EXPECT_GT(q.sigma.imag(), 0.01);
  EXPECT_LT(q.error, 1e-2 * q.sigma.imag());
  EXPECT_LT(q.sigma.real() + 10 * q.error, 0.0);
}

TEST(Spectrum, UniformThickeningIsTheNeutralMode) {
  // At k = 0 a uniformly thicker layer is again a steady state: δq = ∂q_base/∂h with η = 1 must be
  // a null vector of J. This tests every η entry of the surface rows, including the x-traction
  // term η ∂zΣ_xz = −φ sin θ η that no kx = 0 eigenvalue of models N and I depends on.
  // ∂/∂h of the base states (docs/model.md): Newtonian δU = φ sin θ z/η, δP = φ cos θ;
  // Bagnold δU = I_θ sqrt(φ cos θ)(h^{1/2} − (h − z)^{1/2}), δP = φ cos θ (I), δφ = 0 (C).
  struct Case {
    model::Physics ph;
    column::Map map;
  };
  for (const Case& c : {Case{test::newtonian_film(20.0, 1.0, 0.5), column::Map::linear},
                        Case{jopI(), column::Map::sqrt_surface}, Case{jopC(), column::Map::sqrt_surface}}) {
    // Degree 12: the residual of this exact null vector is round-off, which grows with n (8e-11,
    // 7e-10, 8e-7 at n = 8, 12, 24 for model C), while a wrong η entry would leave O(1).
    const auto a = test::solved(c.ph, 12, c.map);
    const auto& ph = a.ph;
    const auto& L = a.m->layout();
    const auto& col = a.m->column();
    const double h = ph.depth, st = std::sin(ph.theta), ct = std::cos(ph.theta);
    const bool comp = ph.kind == model::Kind::compressible;
    double I = 0, phi = ph.phi_const;
    if (ph.kind != model::Kind::newtonian) {
      I = base::select_branch(ph, "rising").I_theta;
      if (comp) phi = ph.dilatancy->phi(I);
    }
    Eigen::VectorXcd dq = Eigen::VectorXcd::Zero(L.size());
    for (int j = 0; j < L.nn; ++j) {
      const double z = col.z_nodes()(j);
      dq(L.vel(0, j)) = ph.kind == model::Kind::newtonian ? phi * st * z / ph.eta
                                                          : I * std::sqrt(phi * ct) * (std::sqrt(h) - std::sqrt(h - z));
    }
    for (int m = 0; m < L.nf; ++m) dq(L.scalar(m)) = comp ? 0.0 : phi * ct;
    Eigen::MatrixXcd J, B;
    a.t->assemble(0.0, 0.0, J, B);
    dq(L.eta()) = 1.0;
    const double with_eta = (J * dq).cwiseAbs().maxCoeff();
    dq(L.eta()) = 0.0;
    const double without_eta = (J * dq).cwiseAbs().maxCoeff();
    std::printf("model %s: |J dq| = %.2e with eta = 1, %.2e with eta = 0\n", model::kind_name(ph.kind).c_str(),
                with_eta, without_eta);
    EXPECT_LT(with_eta, 1e-8 * without_eta);
    EXPECT_GT(without_eta, 0.1);
  }
}

TEST(Spectrum, StressRowsCarryThePressure) {
  // Model I: σ = −p𝟙 + 2η D′ with D′ traceless, so −tr(δσ)/3 is exactly the pressure unknown for any
  // perturbation; this is how `stripes dispersion` reports p′ for model C.
  const auto s = test::solved(jopI(), 12, column::Map::sqrt_surface);
  const auto& L = s.m->layout();
  const auto sig = s.t->stress_rows(0.1, 0.7);
  Eigen::VectorXcd q = Eigen::VectorXcd::Random(L.size());
  const Eigen::VectorXcd p = -(sig[0] * q + sig[4] * q + sig[8] * q) / 3.0;
  EXPECT_LT((p - q.segment(L.scalar(0), L.nf)).cwiseAbs().maxCoeff(), 1e-9 * q.cwiseAbs().maxCoeff());
}

TEST(Spectrum, ConvergesGeometricallyNearTheStaticLimit) {
  // θ = 21° is 0.1° above atan μ_s: I_θ = 0.00215, the viscosity μ sqrt(P)/I is ~200x that of 25°
  // (a stiff limit of the μ(I) law). The leading eigenvalue of model I at k = 0.5 still converges
  // geometrically with the sqrt map, against degree 24 (measured relative errors 5.1e-4, 2.8e-6,
  // 2.3e-8 at n = 8, 12, 16: a factor ~150 per 4 degrees).
  const auto ph = test::glass_beads(model::Kind::incompressible, 21.0, 10.0);
  const cplx ref = test::qz(test::solved(ph, 24, column::Map::sqrt_surface), 0.0, 0.5)[0].sigma;
  double prev = 0;
  std::printf("%6s %24s %12s\n", "n", "sigma", "rel. error");
  for (int n : {8, 12, 16}) {
    const cplx sig = test::qz(test::solved(ph, n, column::Map::sqrt_surface), 0.0, 0.5)[0].sigma;
    const double err = std::abs(sig - ref) / std::abs(ref);
    std::printf("%6d %24.16e %12.3e\n", n, sig.real(), err);
    if (prev > 0) EXPECT_GT(prev / err, 50.0) << "n = " << n;  // at least 50x per 4 degrees
    prev = err;
  }
  EXPECT_LT(prev, 1e-7);
  EXPECT_LT(ref.real(), 0.0);
}

TEST(Spectrum, TheBandEdgeRuleAbsorbsOnlyTheEdgesOwnEigenvalue) {
  // The discretised band edge of model C puts one unconverged real eigenvalue just right of the
  // band's maximum, mirroring the first continuum member left of it (27°, k = 8, degree 32: +6.1e-3
  // against −7.6e-3). Synthetic spectra with those numbers: the real one is continuum, while a
  // growing oscillatory mode just as close in Re σ (Im σ = 0.03, moving the same way) stays
  // unresolved — it must reach the verdict, not vanish into the band.
  stability::Band band;
  for (int i = 0; i <= 100; ++i) band.curve.push_back({-0.5 + 0.005 * i, 0.0});
  band.re_min = -0.5, band.re_max = 0.0;
  // Three resolutions (the edge's measured sequence +6.1e-3, 4.4e-3, 3.2e-3 at degrees 32, 41, 52,
  // mirroring −7.6e-3, … left of the band), as the movement rule needs.
  auto spectrum = [&](cplx extra, cplx extra_coarse, cplx extra_older) {
    stability::Finite fine, coarse, older;
    fine.sigma = {{-5.5e-3, 0}, {-1.2e-2, 0}, {-3.0e-2, 0}, extra};
    coarse.sigma = {{-7.6e-3, 0}, {-1.6e-2, 0}, {-3.8e-2, 0}, extra_coarse};
    older.sigma = {{-1.2e-2, 0}, {-2.0e-2, 0}, {-4.8e-2, 0}, extra_older};
    fine.size = coarse.size = older.size = 10;
    return stability::classify(fine, coarse, &older, band, stability::ClassifySettings{});
  };
  auto class_of = [](const stability::Spectrum& sp, cplx z) {
    for (const auto& e : sp.eig)
      if (e.sigma == z) return e.cls;
    ADD_FAILURE() << "eigenvalue not found";
    return stability::Class::unresolved;
  };
  const cplx edge{3.2e-3, 0.0}, oscillatory{3.2e-3, 0.03};
  EXPECT_EQ(class_of(spectrum(edge, {4.4e-3, 0.0}, {6.1e-3, 0.0}), edge), stability::Class::continuum);
  // Two resolutions alone never absorb it.
  {
    stability::Finite fine, coarse;
    fine.sigma = {{-5.5e-3, 0}, {-1.2e-2, 0}, edge};
    coarse.sigma = {{-7.6e-3, 0}, {-1.6e-2, 0}, {4.4e-3, 0.0}};
    fine.size = coarse.size = 10;
    EXPECT_EQ(class_of(stability::classify(fine, coarse, band, stability::ClassifySettings{}), edge),
              stability::Class::unresolved);
  }
  const auto sp = spectrum(oscillatory, {4.4e-3, 0.03}, {6.1e-3, 0.03});
  EXPECT_EQ(class_of(sp, oscillatory), stability::Class::unresolved);
  EXPECT_EQ(sp.eig[sp.leading()].sigma, oscillatory);
  // A real eigenvalue moving away from the band (growing with the degree) is not absorbed either,
  // nor one approaching a limit at a finite distance (steps −1.2e-3, −3e-4: Aitken limit 3.1e-3).
  EXPECT_EQ(class_of(spectrum(edge, {2.0e-3, 0.0}, {1.0e-3, 0.0}), edge), stability::Class::unresolved);
  EXPECT_EQ(class_of(spectrum(edge, {3.5e-3, 0.0}, {4.7e-3, 0.0}), edge), stability::Class::unresolved);
}
