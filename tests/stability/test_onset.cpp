// The onset search against a bisection done here with Dispersion::at alone, and the modes a
// periodic width admits.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "stripes/io/error.hpp"
#include "stripes/stability/onset.hpp"
#include "newtonian_exact.hpp"
#include "stripes/stability/location.hpp"
#include "support.hpp"

namespace stripes {
namespace {

using stability::Verdict;

// The small ladder keeps each angle cheap; the search and the check below use the same one. (At
// 25/32/41 the point 29°, k = 2 is not certified: three resolutions with the top at 41 leave its
// candidate −0.807 ± 0.03 and the members near 0 unexplained; 52 certifies it stable.)
const std::vector<int> kDegrees{25, 32, 41, 52};

stability::DispersionAt dense_c_at() {
  return [](double theta_deg) {
    auto v = std::make_shared<test::Verdicts>(test::verdicts(test::dense_c(theta_deg), kDegrees));
    return std::shared_ptr<const stability::Dispersion>(v, v->d);
  };
}

stability::OnsetSettings small() {
  stability::OnsetSettings s;
  s.k_min = 0.1, s.k_max = 2.0, s.k_grid = 5, s.theta_tol = 0.02, s.k_rtol = 1e-2, s.flat_steps = 3;
  return s;
}


// The full default ladder (to 134) with signs only, as `stripes onset` runs it, on k in [0.6, 1.2]
// (the stripe mode's band near its onset): every angle there is decided.
stability::DispersionAt certified_at() {
  return [](double theta_deg) {
    stability::DispersionSettings st;
    st.climb_for_digits = false;
    auto v = std::make_shared<test::Verdicts>(test::verdicts(test::dense_c(theta_deg), stability::degree_ladder(32, 25, 140),
                                                             column::Map::sqrt_surface, "rising", st));
    return std::shared_ptr<const stability::Dispersion>(v, v->d);
  };
}

TEST(Onset, AgreesWithABisectionOnAFixedGrid) {
  auto s = small();
  s.k_min = 0.6, s.k_max = 1.2, s.k_grid = 3;
  const auto at = certified_at();
  const auto r = stability::find_onset(at, 29.5, 30.0, s);
  std::printf("theta_c = %.5f deg, bracket [%.5f, %.5f], k_c = %.5f in [%.5f, %.5f], %zu angles\n", r.theta_c, r.lo, r.hi,
              r.k_c, r.k_lo, r.k_hi, r.history.size());
  for (const auto& n : r.notes) std::printf("note: %s\n", n.c_str());
  EXPECT_TRUE(r.certified);
  EXPECT_LE(r.hi - r.lo, s.theta_tol);
  EXPECT_GE(r.theta_c, r.lo);
  EXPECT_LE(r.theta_c, r.hi);
  ASSERT_TRUE(std::isfinite(r.k_c));
  EXPECT_GE(r.k_c, s.k_min);
  EXPECT_LE(r.k_c, s.k_max);
  EXPECT_LE(r.k_lo, r.k_c);
  EXPECT_GE(r.k_hi, r.k_c);

  // Independent: plain bisection on the verdict over a fixed grid that is not the search's.
  const std::vector<double> ks{0.6, 0.75, 0.9, 1.05, 1.2};
  auto unstable = [&](double theta) {
    const auto d = at(theta);
    for (double k : ks)
      if (d->at(0.0, k).verdict == Verdict::unstable) return true;
    return false;
  };
  double a = 29.5, b = 30.0;
  ASSERT_FALSE(unstable(a));
  ASSERT_TRUE(unstable(b));
  while (b - a > s.theta_tol) {
    const double m = (a + b) / 2;
    (unstable(m) ? b : a) = m;
  }
  std::printf("grid bisection: [%.5f, %.5f] deg\n", a, b);
  // The two brackets are each theta_tol wide; the grids sample k differently, so the first
  // unstable angle of either can differ by what a grid misses: the overlap within one tolerance.
  EXPECT_LE(r.lo, b + s.theta_tol);
  EXPECT_GE(r.hi, a - s.theta_tol);
}

TEST(Onset, RefusesARangeWithoutOnset) {
  // 27–28°: the dense glass beads are stable (the onset lies above 29°).
  auto s = small();
  s.k_grid = 3;
  try {
    stability::find_onset(dense_c_at(), 27.0, 28.0, s);
    FAIL() << "no onset in [27, 28] deg was expected";
  } catch (const io::NoSolution& e) {
    EXPECT_NE(std::string(e.what()).find("no onset in"), std::string::npos) << e.what();
  }
  // And unstable at both ends: the onset lies below.
  try {
    stability::find_onset(dense_c_at(), 30.5, 31.0, s);
    FAIL() << "unstable at 30.5 deg was expected";
  } catch (const io::NoSolution& e) {
    EXPECT_NE(std::string(e.what()).find("below the range"), std::string::npos) << e.what();
  }
}

TEST(Onset, WidthAdmitsOnlyItsModes) {
  // W = 20 d: k_n = 2πn/20 = 0.314n; k_c = 1 lies nearest k_3 = 0.942 (k_4 = 1.257).
  auto v = test::verdicts(test::dense_c(30.5), kDegrees);
  const double W = 20.0;
  const auto q = stability::quantise(*v.d, 1.0, W, 2);
  EXPECT_EQ(q.n_nearest, 3);
  ASSERT_EQ(q.n, (std::vector<int>{1, 2, 3, 4, 5}));
  // Independently: the converged growth rates at those k, the largest wins, and it grows.
  int best = 0;
  double gbest = -1e300;
  for (int n = 1; n <= 5; ++n) {
    const auto p = v.d->at(0.0, 2 * M_PI * n / W);
    std::printf("n = %d, k = %.4f: %s %.6e\n", n, p.ky, stability::verdict_name(p.verdict).c_str(), p.sigma.real());
    if (p.converged && p.verdict != Verdict::ill_posed && p.sigma.real() > gbest) best = n, gbest = p.sigma.real();
  }
  EXPECT_EQ(q.n_first, best);
  EXPECT_DOUBLE_EQ(q.growth_first, gbest);
  EXPECT_GT(q.growth_first, 0.0);
}

TEST(Onset, LocationOfAnExactStreakMode) {
  // The Newtonian film's streak modes at k_x = 0 are u' = sin(a z), a = (2n+1)π/(2h), v' = w' = 0
  // (docs/model.md §6.1). With ζ = h − z: centroid of sin² = h/2 − 1/(2a²h), and the fraction of
  // ∫ sin² within δ of the surface = (δ/2 + sin(2a(h − δ))/(4a)) / (h/2).
  const auto ph = test::newtonian_film(20.0, 10.0, 0.5);
  const double h = ph.depth, nu = ph.eta / ph.phi_const, k = 0.5, delta = 3.0;
  const auto s = test::solved(ph, 32, column::Map::linear);
  const auto ev = test::qz(s, 0.0, k);
  for (int n : {0, 2}) {
    const double exact = test::streak_rate(n, k, h, nu);
    const stability::Eigenpair* e = nullptr;
    for (const auto& x : ev)
      if (!e || std::abs(x.sigma - exact) < std::abs(e->sigma - exact)) e = &x;
    ASSERT_NE(e, nullptr);
    ASSERT_LT(std::abs(e->sigma - exact), 1e-8 * std::abs(exact));
    const auto loc = stability::locate(*s.m, e->q, delta, 4001);
    const double a = (2 * n + 1) * M_PI / (2 * h);
    const double centroid = h / 2 - 1 / (2 * a * a * h);
    const double top = (delta / 2 + std::sin(2 * a * (h - delta)) / (4 * a)) / (h / 2);
    std::printf("streak n = %d: centroid %.6f (exact %.6f), top fraction %.6f (exact %.6f)\n", n, loc.velocity.centroid, centroid,
                loc.velocity.top_fraction, top);
    EXPECT_NEAR(loc.velocity.centroid, centroid, 1e-4 * h);
    EXPECT_NEAR(loc.velocity.top_fraction, top, 1e-4);
    EXPECT_LT(loc.scalar.norm, 1e-16 * loc.velocity.norm);  // p' = 0 but for round-off
  }
}

TEST(Onset, ModelIIsDampedAtKx0) {
  // docs/model.md §12: at k_x = 0 model I's roll problem is Stokes flow with the secant viscosity
  // and the streak operator is damped when μ' > 0, so every eigenvalue has Re σ < 0, at any angle.
  for (double theta : {22.0, 26.0, 30.0}) {
    auto ph = test::glass_beads(model::Kind::incompressible, theta, 20.0);
    ph.dilatancy = nullptr;
    ph.phi_const = 0.6;
    const auto s = test::solved(ph, 32, column::Map::sqrt_surface);
    for (double k : {0.1, 1.0, 4.0}) {
      double right = -1e300;
      for (const auto& e : test::qz(s, 0.0, k))
        if (std::abs(e.sigma) < 1e7) right = std::max(right, e.sigma.real());
      std::printf("model I, %.0f deg, k = %.1f: rightmost finite Re sigma %.6e\n", theta, k, right);
      EXPECT_LT(right, 0.0);
    }
  }
}

TEST(Onset, ObliqueModesOfModelC) {
  // Model C is ill-posed in the downslope direction iff μ_b < 2 − 7μ/3 (docs/model.md §10.3, the
  // x–z plane holds the worst direction): with μ_b = 0 the stripes are never the first instability;
  // with μ_b = 1 (> 2 − 7 tan 30°/3 = 0.65) the frozen criterion is well-posed in every direction.
  // (An oblique direction with |k_x| << |k_y| can be well-posed even at μ_b = 0: not asserted.)
  const double theta = 30.0, bound = 2 - 7 * std::tan(theta * M_PI / 180) / 3;
  for (double mu_b : {0.0, 1.0}) {
    auto v = test::verdicts(test::dense_c(theta, mu_b), kDegrees);
    const auto o = stability::oblique(*v.d, 0.9, 0.0, {0.2});
    ASSERT_EQ(o.points.size(), 2u);
    EXPECT_EQ(o.points[0].kx, 0.2);
    EXPECT_EQ(o.points[0].ky, 0.0);
    EXPECT_EQ(o.points[1].ky, 0.9);
    for (std::size_t i = 0; i < o.points.size(); ++i)
      std::printf("mu_b = %g: (%g, %g) %s %.4e criterion %d\n", mu_b, o.points[i].kx, o.points[i].ky,
                  stability::verdict_name(o.points[i].verdict).c_str(), o.points[i].sigma.real(), static_cast<int>(o.criterion[i]));
    if (mu_b < bound) {
      EXPECT_EQ(o.criterion[0], stability::Criterion::ill_posed);
    } else {
      for (const auto c : o.criterion) EXPECT_EQ(c, stability::Criterion::well_posed);
    }
    EXPECT_EQ(o.frozen_ill_posed, mu_b < bound);
    if (mu_b < bound) EXPECT_TRUE(o.beaten);
    // beaten otherwise means exactly: a converged k_x != 0 mode grows faster than the stripe (0 here).
    bool faster = false;
    for (const auto& p : o.points) faster = faster || (p.converged && p.verdict != Verdict::ill_posed && p.sigma.real() > 0.0);
    if (!(mu_b < bound)) EXPECT_EQ(o.beaten, faster || o.verdict == Verdict::ill_posed);
  }
}

TEST(Onset, RefusesIllPosedBeforeUnstable) {
  // prl2009's cubic μ(I): model I is stable on the rising branch at k_x = 0 (§12) and ill-posed on
  // the falling one (docs/model.md §11). A family that follows the rising root below 37.3° and the
  // falling root above it turns ill-posed before it turns unstable: the search must say so and name
  // an ill-posed angle within one tolerance above 37.3°. (No uniform base state of one law reaches
  // this at k_x = 0 by itself: the branch must change; see docs/onset.md.)
  const double swap = 37.3;
  const std::vector<int> ladder{25, 32, 41, 52};
  auto at = [&](double theta_deg) {
    auto ph = test::glass_beads(model::Kind::incompressible, theta_deg, 16.0);
    ph.friction = rheology::make_polynomial({0.38, 0.33, 0.0, -0.03}, {0.0, 3.0});
    ph.dilatancy = rheology::make_quadratic_dilatancy(0.6, -0.12, 0.01, {0.0, 3.0});
    auto v = std::make_shared<test::Verdicts>(
        test::verdicts(ph, ladder, column::Map::sqrt_surface, theta_deg < swap ? "rising" : "falling"));
    return std::shared_ptr<const stability::Dispersion>(v, v->d);
  };
  stability::OnsetSettings s;
  s.k_min = 0.1, s.k_max = 1.0, s.k_grid = 2, s.theta_tol = 0.05;
  try {
    stability::find_onset(at, 36.5, 38.0, s);
    FAIL() << "ill-posed before unstable was expected";
  } catch (const io::NoSolution& e) {
    const std::string m = e.what();
    std::printf("%s\n", m.c_str());
    const auto at_from = m.find("ill-posed from theta = ");
    ASSERT_NE(m.find("ill-posed before unstable"), std::string::npos) << m;
    ASSERT_NE(at_from, std::string::npos) << m;
    const double from = std::stod(m.substr(at_from + 23));
    EXPECT_GE(from, swap);
    EXPECT_LE(from, swap + s.theta_tol);
  }
}

// The physical eigenvalues with Im σ > 1e-6 at k (k_x = 0), by agreement of two degrees computed
// here with QZ alone (no classification): the largest Re σ among those within tol of a partner.
double oscillatory_growth(double theta, double k) {
  const auto a = test::solved(test::dense_c(theta), 32, column::Map::sqrt_surface);
  const auto b = test::solved(test::dense_c(theta), 41, column::Map::sqrt_surface);
  const auto ea = test::qz(a, 0.0, k), eb = test::qz(b, 0.0, k);
  double best = -1e300;
  for (const auto& x : ea) {
    if (!(x.sigma.imag() > 1e-6) || std::abs(x.sigma) > 1e3) continue;
    for (const auto& y : eb)
      if (std::abs(x.sigma - y.sigma) < 1e-6 * std::max(1.0, std::abs(x.sigma))) best = std::max(best, x.sigma.real());
  }
  return best;
}

TEST(Onset, ReportsBothBranches) {
  // jop2006 model C (Φ = 0.65 − 0.3 I, h = 20): a stationary stripe mode crosses first, then a
  // long-wave oscillatory mode in another k-band (docs/onset.md, "Branches").
  stability::BranchSettings b;
  b.ranks = 1, b.angles = 3, b.k_min = 0.05, b.k_max = 3.0, b.k_grid = 8, b.steps = 3;
  const auto br = stability::find_branches(dense_c_at(), 29.6, 30.8, b);
  for (const auto& c : br.crossings)
    std::printf("%s %d: theta_c %.4f [%.4f, %.4f], k_c %.4f, sigma %.4e %+.4ei, centroid %.3f, top %.3f\n",
                c.oscillatory ? "oscillatory" : "stationary", c.rank, c.theta_c, c.lo, c.hi, c.k_c, c.growth, c.frequency,
                c.where.velocity.centroid, c.where.velocity.top_fraction);
  ASSERT_EQ(br.crossings.size(), 2u);
  const auto& st = br.crossings[0].oscillatory ? br.crossings[1] : br.crossings[0];
  const auto& os = br.crossings[0].oscillatory ? br.crossings[0] : br.crossings[1];
  EXPECT_FALSE(st.oscillatory);
  EXPECT_TRUE(os.oscillatory);
  EXPECT_EQ(st.frequency, 0.0);
  EXPECT_GT(os.frequency, 0.0);
  EXPECT_LT(st.theta_c, os.theta_c);  // the stripe mode first
  EXPECT_LT(os.k_c, st.k_c);          // the oscillatory one at longer waves
  // Independently (QZ at two degrees, no classification): the oscillatory branch grows at its
  // bracket's upper end at k_c and not at its lower end.
  EXPECT_GT(oscillatory_growth(os.hi, os.k_c), 0.0);
  EXPECT_LT(oscillatory_growth(os.lo, os.k_c), 0.0);
  // The stripe mode sits in the surface layer, the oscillatory one fills more of the depth.
  EXPECT_GT(st.where.velocity.top_fraction, 0.5);
  EXPECT_GT(os.where.velocity.centroid, st.where.velocity.centroid);
}

}  // namespace
}  // namespace stripes

namespace stripes {
namespace {

// A synthetic flow with a known neutral angle: g(θ, k) = a (θ − θ0) − b (ln k − ln k0)², its sign
// certified when |g| > 10 × err (the verdict rule of dispersion.hpp), and no steady flow above
// θ_end (io::NoSolution, as the base state throws).
struct Synthetic : stability::PointSource {
  double theta, theta0, k0, err;
  Synthetic(double th, double th0, double kk0, double e) : theta(th), theta0(th0), k0(kk0), err(e) {}
  stability::Point at(double kx, double ky) const override {
    stability::Point p;
    p.kx = kx, p.ky = ky;
    const double l = std::log(ky / k0);
    p.sigma = {0.05 * (theta - theta0) - 0.01 * l * l, 0.0};
    p.error = err;
    p.physical = true;
    p.converged = err <= 1e-9;
    p.verdict = p.sigma.real() > 10 * err ? Verdict::unstable
                : p.sigma.real() < -10 * err ? Verdict::stable
                                             : Verdict::unresolved;
    p.sign = p.verdict == Verdict::unstable ? 1 : p.verdict == Verdict::stable ? -1 : 0;
    if (p.verdict == Verdict::unresolved) p.physical = false, p.reason = stability::Reason::not_converged;
    return p;
  }
};

// theta_end: no steady flow above it. Within `dead` below it every sign is uncertain (err 1): the
// ill-conditioned end of steady flow, where Φ(I_θ) → 0.
stability::SourceAt synthetic(double theta0, double k0, double err, double theta_end = 90.0, double dead = 0.0) {
  return [=](double theta) -> std::shared_ptr<const stability::PointSource> {
    if (theta > theta_end) throw io::NoSolution("no steady state at " + std::to_string(theta));
    return std::make_shared<Synthetic>(theta, theta0, k0, theta > theta_end - dead ? 1.0 : err);
  };
}

TEST(Onset, FindsAKnownNeutralAngle) {
  stability::OnsetSettings s;
  s.k_min = 0.1, s.k_max = 10.0, s.theta_tol = 1e-4;
  const double theta0 = 29.8123, k0 = 0.9;
  const auto r = stability::find_onset(synthetic(theta0, k0, 1e-10), 25.0, 31.0, s);
  for (const auto& m : r.history) std::printf("theta %.8f: g %.3e at k %.5f, %s\n", m.theta, m.growth, m.k, stability::verdict_name(m.verdict).c_str());
  for (const auto& n : r.notes) std::printf("note: %s\n", n.c_str());
  EXPECT_TRUE(r.certified);
  EXPECT_LE(r.hi - r.lo, s.theta_tol);
  EXPECT_LE(r.lo, theta0);
  EXPECT_GE(r.hi, theta0);
  EXPECT_NEAR(r.theta_c, theta0, 1e-6);  // g is linear in θ: the interpolated root is exact
  EXPECT_NEAR(std::log(r.k_c / k0), 0.0, 2e-2);
  EXPECT_TRUE(std::isnan(r.steady_end));
}

TEST(Onset, CapsTheRangeWhereSteadyFlowEnds) {
  stability::OnsetSettings s;
  s.k_min = 0.1, s.k_max = 10.0, s.theta_tol = 1e-3;
  // No steady flow above 30.3°: the default-style range [25, 32] is capped there, θ_c found below.
  const auto r = stability::find_onset(synthetic(29.9, 2.0, 1e-10, 30.3), 25.0, 32.0, s);
  EXPECT_NEAR(r.steady_last, 30.3, s.theta_tol);
  EXPECT_GT(r.steady_end, 30.3);
  EXPECT_LT(r.steady_end - r.steady_last, s.theta_tol);
  EXPECT_NEAR(r.theta_c, 29.9, 1e-6);
  EXPECT_TRUE(r.certified);
  // With the crossing above the end of steady flow: no onset where base states exist.
  try {
    stability::find_onset(synthetic(31.0, 2.0, 1e-10, 30.3), 25.0, 32.0, s);
    FAIL() << "expected no onset below 30.3 deg";
  } catch (const io::NoSolution& e) {
    EXPECT_NE(std::string(e.what()).find("stable at both ends"), std::string::npos) << e.what();
  }
}

// The top of the range (the end of steady flow) decides nothing: the search steps down to the first
// angle with a certified sign and finds θ_c below it (exit 3 only when no crossing is certified).
TEST(Onset, AnUndecidedTopStepsDownToACertifiedEnd) {
  stability::OnsetSettings s;
  s.k_min = 0.1, s.k_max = 10.0, s.theta_tol = 1e-3;
  const auto r = stability::find_onset(synthetic(29.9, 2.0, 1e-10, 30.3, 0.02), 25.0, 32.0, s);
  EXPECT_TRUE(r.certified);
  EXPECT_NEAR(r.theta_c, 29.9, 1e-6);
  bool said = false;
  for (const auto& n : r.notes) said = said || n.find("the top of the range decides nothing") != std::string::npos;
  EXPECT_TRUE(said);
  // Stable below the undecided top: no certified crossing, refused.
  try {
    stability::find_onset(synthetic(31.0, 2.0, 1e-10, 30.3, 0.02), 25.0, 32.0, s);
    FAIL() << "expected no certified onset";
  } catch (const io::NoSolution& e) {
    EXPECT_NE(std::string(e.what()).find("no certified onset"), std::string::npos) << e.what();
  }
}

TEST(Onset, AnUndecidedAngleStopsTheNarrowingAndSaysSo) {
  // Sign errors of 2e-4: within 10 × 2e-4 / 0.05 = 0.04° of θ0 no angle is decided. The bracket's
  // ends stay certified (and contain θ0), the search says it was not narrowed to the tolerance.
  stability::OnsetSettings s;
  s.k_min = 0.1, s.k_max = 10.0, s.theta_tol = 1e-3;
  const double theta0 = 29.8;
  const auto r = stability::find_onset(synthetic(theta0, 1.0, 2e-4), 25.0, 31.0, s);
  EXPECT_FALSE(r.certified);
  EXPECT_LE(r.lo, theta0);
  EXPECT_GE(r.hi, theta0);
  EXPECT_GT(r.hi - r.lo, s.theta_tol);
  // The ends hug the undecided zone |θ − θ0| <= 10 × 2e-4 / 0.05 = 0.04° to within the tolerance.
  EXPECT_GE(r.lo, theta0 - 0.04 - s.theta_tol);
  EXPECT_LE(r.hi, theta0 + 0.04 + s.theta_tol);
  bool said = false;
  for (const auto& n : r.notes) said = said || n.find("could not be narrowed") != std::string::npos;
  EXPECT_TRUE(said);
  // An undecided lower end is refused outright.
  try {
    stability::find_onset(synthetic(theta0, 1.0, 2e-4), 29.79, 31.0, s);
    FAIL() << "expected the stable end to be refused";
  } catch (const io::NoSolution& e) {
    EXPECT_NE(std::string(e.what()).find("stable end cannot be certified"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace stripes
