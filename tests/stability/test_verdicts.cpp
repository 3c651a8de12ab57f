// The findings of issue 8, each as the answer it must now give: the leading mode is the rightmost
// non-continuum eigenvalue, the continuum is labelled, and every point gets a verdict.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "support.hpp"

namespace stripes {
namespace {

using stability::Class;
using stability::Verdict;
using cplx = std::complex<double>;

using test::dense_c;

model::Physics jop_i(double theta_deg) {
  auto ph = test::glass_beads(model::Kind::incompressible, theta_deg, 20.0);
  ph.dilatancy = nullptr;
  ph.phi_const = 0.6;
  return ph;
}

model::Physics prl2009(model::Kind kind, double theta_deg) {
  auto ph = test::glass_beads(kind, theta_deg, 16.0);
  ph.friction = rheology::make_polynomial({0.38, 0.33, 0.0, -0.03}, {0.0, 3.0});
  ph.dilatancy = rheology::make_quadratic_dilatancy(0.6, -0.12, 0.01, {0.0, 3.0});
  return ph;
}

// The rightmost eigenvalue that is neither continuum nor infinite at ladder level i.
cplx rightmost_candidate(const test::Verdicts& v, int i, double kx, double ky) {
  const auto sp = v.d->spectrum(i, kx, ky);
  const int j = sp.leading();
  return j < 0 ? cplx(NAN, NAN) : sp.eig[j].sigma;
}

TEST(Verdicts, HiddenInstabilityIsReportedUnstable) {
  // Finding 1: at 30° the rightmost eigenvalue is real and positive for k ~ 0.7–4.4; the old rule
  // printed deeper modes (e.g. −4.35 at k = 2.1) as the leading one.
  auto v = test::verdicts(dense_c(30.0), {25, 32, 41, 52, 67});
  for (double k : {1.0, 2.1, 3.5}) {
    const auto p = v.d->at(0.0, k);
    std::printf("k = %.2f: sigma = %.10f %+.3ei, %s at %d/%d\n", k, p.sigma.real(), p.sigma.imag(),
                stability::verdict_name(p.verdict).c_str(), p.degree, p.check_degree);
    EXPECT_EQ(p.verdict, Verdict::unstable) << "k = " << k;
    EXPECT_TRUE(p.converged);
    EXPECT_GT(p.sigma.real(), 0.005);
    EXPECT_EQ(p.sigma.imag(), 0.0);  // a stationary stripe mode
    // Independent of the ladder: the same eigenvalue at degree 60 (not on the ladder), directly.
    auto w = test::verdicts(dense_c(30.0), {45, 60});
    EXPECT_NEAR(rightmost_candidate(w, 1, 0.0, k).real(), p.sigma.real(), 1e-6 * std::abs(p.sigma.real()) + 1e-9);
  }
}

TEST(Verdicts, HiddenInstabilityPeaksNearPointTwoAtThirtyOne) {
  // The independent solver: at 31° the growth rate reaches about +0.19.
  auto v = test::verdicts(dense_c(31.0), {25, 32, 41, 52, 67});
  double best = -1;
  for (double k : {1.3, 1.8, 2.4, 3.2}) {
    const auto p = v.d->at(0.0, k);
    ASSERT_EQ(p.verdict, Verdict::unstable) << "k = " << k;
    best = std::max(best, p.sigma.real());
  }
  std::printf("max growth rate at 31 deg: %.6f\n", best);
  EXPECT_NEAR(best, 0.19, 0.01);
}

TEST(Verdicts, PrlPointReportsTheRightmostMode) {
  // Finding 2: prl2009 at 35°, k = 1.328149: degree 32 used to report −2.681 as resolved, while
  // degrees 48 and 96 give −1.383, the rightmost mode.
  auto v = test::verdicts(prl2009(model::Kind::compressible, 35.0), {25, 32, 49});
  const auto p = v.d->at(0.0, 1.328149);
  std::printf("prl2009 35 deg: sigma = %.8f %+.8fi, %s\n", p.sigma.real(), p.sigma.imag(), stability::verdict_name(p.verdict).c_str());
  EXPECT_NEAR(p.sigma.real(), -1.383, 2e-3);
  EXPECT_EQ(p.verdict, Verdict::stable);
  // Nothing but continuum lies to its right at the finest level used.
  for (const auto& e : v.d->spectrum(2, 0.0, 1.328149).eig)
    if (e.sigma.real() > p.sigma.real() + 1e-9) EXPECT_EQ(e.cls, Class::continuum) << e.sigma;
}

TEST(Verdicts, BulkFrictionCaseReportsTheRightmostRealMode) {
  // Finding 2, second part: μ_b = 1 at 25°: the rightmost eigenvalues beyond the continuum are
  // real (≈ −0.56 … −0.58 at k = 0.5; they accumulate at the continuum's edge λ(0)).
  auto v = test::verdicts(dense_c(25.0, 1.0), {25, 32, 41, 52, 67});
  const auto p = v.d->at(0.0, 0.5);
  std::printf("mu_b = 1: sigma = %.8f, band [%.6f, %.6f], %s\n", p.sigma.real(), p.band_min, p.band_max,
              stability::verdict_name(p.verdict).c_str());
  EXPECT_EQ(p.verdict, Verdict::stable);
  EXPECT_EQ(p.sigma.imag(), 0.0);
  EXPECT_GT(p.sigma.real(), -0.59);
  EXPECT_LT(p.sigma.real(), p.band_min);
  EXPECT_NEAR(p.band_max, 0.0, 1e-12);  // the continuum touches 0 at the free surface
}

TEST(Verdicts, TheContinuumIsLabelledAndNeverLeadingAtHighDegree) {
  // Finding 3: at degrees 48 and 64 members of the discretised continuum (−0.03281, −0.03279 at
  // k = 0.05) were promoted to the leading mode. Now, over three non-nested degrees, every real
  // eigenvalue inside the band is continuum, and the reported mode is the rightmost isolated one:
  // −0.05175 + 0.0122i, which converges (−0.0517545, −0.0517486, −0.0517456, −0.0517466 at degrees
  // 41, 67, 107, 134) at a distance 0.0122 from the band — the window in Im σ used to call it
  // continuum and report the oscillatory mode at Im σ > 2 behind it.
  const auto ph = test::glass_beads(model::Kind::compressible, 25.0, 10.0);
  std::vector<stability::Point> leading;
  for (const std::vector<int>& degrees : {std::vector<int>{37, 48, 61}, std::vector<int>{49, 64, 81}}) {
    auto v = test::verdicts(ph, degrees);
    const auto sp = v.d->spectrum(2, 0.0, 0.05);
    int continuum = 0, physical_in_band = 0;
    for (const auto& e : sp.eig) {
      const bool in_band = e.sigma.imag() == 0 && e.sigma.real() > sp.band.re_min && e.sigma.real() < 0;
      if (e.cls == Class::continuum) {
        ++continuum;
        EXPECT_LE(e.sigma.real(), sp.band.re_max);
        EXPECT_LE(sp.band.distance(e.sigma), 0.1 * std::abs(sp.band.re_min));
      }
      if (in_band && e.cls == Class::physical) ++physical_in_band;
    }
    std::printf("degree %d/%d/%d: %d continuum, %d physical inside the band\n", sp.degree, sp.check_degree,
                sp.older_degree, continuum, physical_in_band);
    EXPECT_GT(continuum, 40);
    EXPECT_EQ(physical_in_band, 0);
    const auto p = v.d->at(0.0, 0.05);
    std::printf("  reported %.10f %+.10fi, error %.2e, %s\n", p.sigma.real(), p.sigma.imag(), p.error,
                stability::verdict_name(p.verdict).c_str());
    EXPECT_TRUE(p.physical);
    EXPECT_EQ(p.verdict, Verdict::stable);
    EXPECT_EQ(p.sign, -1);
    EXPECT_GT(std::abs(p.sigma.real() + 0.0328), 1e-3);  // not the continuum member
    EXPECT_NEAR(p.sigma.imag(), 0.0122, 5e-4);
    EXPECT_LT(p.error, 1e-4);
    leading.push_back(p);
  }
  // The same mode from both ladders (no degree in common), within the larger error estimate.
  EXPECT_LT(std::abs(leading[0].sigma - leading[1].sigma), 3 * std::max(leading[0].error, leading[1].error));
}

TEST(Verdicts, IllPosedIsReportedIllPosed) {
  // Finding 4: model I at 21.5° (I_θ ≈ 0.0135, outside Barker's window) with kx != 0: the largest
  // Re σ grows without bound with the degree; kx = 0.1 used to print +1.594 + 0.178i as resolved.
  auto v = test::verdicts(jop_i(21.5), {25, 32, 41, 52, 67});
  EXPECT_EQ(v.d->local_criterion(1.0, 0.01), stability::Criterion::ill_posed);
  EXPECT_EQ(v.d->local_criterion(0.0, 1.0), stability::Criterion::well_posed);  // the stripes' direction
  for (const auto& [kx, ky] : {std::pair{1.0, 0.01}, std::pair{0.1, 0.01}}) {
    const auto p = v.d->at(kx, ky);
    std::printf("21.5 deg, kx = %g, ky = %g: %s (rightmost at the main degree %.4g)\n", kx, ky,
                stability::verdict_name(p.verdict).c_str(), p.rightmost_first);
    EXPECT_EQ(p.verdict, Verdict::ill_posed) << kx;
    EXPECT_FALSE(p.converged);
  }
  // Finding 5: the whole spectrum is searched: the +15.6 at degree 32 far from any SLEPc target.
  EXPECT_GT(v.d->at(1.0, 0.01).rightmost_first, 10.0);
  // Inside the window the same wave vectors are stable and converged.
  auto w = test::verdicts(jop_i(25.0), {25, 32, 41, 52, 67});
  EXPECT_EQ(w.d->local_criterion(1.0, 0.01), stability::Criterion::well_posed);
  for (const auto& [kx, ky] : {std::pair{1.0, 0.01}, std::pair{0.1, 0.01}}) {
    const auto p = w.d->at(kx, ky);
    EXPECT_EQ(p.verdict, Verdict::stable) << kx;
    EXPECT_TRUE(p.converged);
  }
}

TEST(Verdicts, ShortWaveModelIGivesTheRightMode) {
  // Finding 6: model I, 25°, h = 20, k = 10: the leading eigenvalue is −0.0311; the old rule
  // printed −182.75.
  auto v = test::verdicts(jop_i(25.0), {25, 32, 41, 52, 67});
  const auto p = v.d->at(0.0, 10.0);
  std::printf("k = 10: sigma = %.10f at %d/%d\n", p.sigma.real(), p.degree, p.check_degree);
  EXPECT_TRUE(p.converged);
  EXPECT_EQ(p.verdict, Verdict::stable);
  EXPECT_NEAR(p.sigma.real(), -0.0311, 2e-4);
  // It is the rightmost eigenvalue of the whole spectrum at that degree.
  const auto sp = v.d->spectrum(static_cast<int>(std::find(v.ladder->degrees().begin(), v.ladder->degrees().end(), p.degree) -
                                                 v.ladder->degrees().begin()),
                                0.0, 10.0);
  EXPECT_NEAR(sp.eig.front().sigma.real(), p.sigma.real(), 1e-12);
}

TEST(Verdicts, NonMonotonicFrictionOnEitherBranch) {
  // prl2009's cubic μ(I) at 37°: roots I = 1.361 (μ' > 0) and 2.419 (μ' < 0). On the falling branch
  // ν = Iμ'/μ < 0: model I's short waves grow without bound (ill-posed, also at kx = 0), and model
  // C's local compaction rate λ(z) ∝ ν turns positive, so its continuous spectrum is unstable at
  // every k with the same rate (no wavelength is selected). On the rising branch both are stable.
  const std::vector<int> ladder{25, 32, 41, 52, 67};
  auto i_rise = test::verdicts(prl2009(model::Kind::incompressible, 37.0), ladder);
  auto i_fall = test::verdicts(prl2009(model::Kind::incompressible, 37.0), ladder, column::Map::sqrt_surface, "falling");
  auto c_rise = test::verdicts(prl2009(model::Kind::compressible, 37.0), ladder);
  auto c_fall = test::verdicts(prl2009(model::Kind::compressible, 37.0), ladder, column::Map::sqrt_surface, "falling");
  for (double k : {0.1, 1.0}) {
    const auto a = i_rise.d->at(0.0, k), b = i_fall.d->at(0.0, k), c = c_rise.d->at(0.0, k), d = c_fall.d->at(0.0, k);
    std::printf("k = %.1f: I rising %s %.6g, I falling %s, C rising %s %.6g, C falling %s %.6g (band max %.6g)\n", k,
                stability::verdict_name(a.verdict).c_str(), a.sigma.real(), stability::verdict_name(b.verdict).c_str(),
                stability::verdict_name(c.verdict).c_str(), c.sigma.real(), stability::verdict_name(d.verdict).c_str(),
                d.sigma.real(), d.band_max);
    EXPECT_EQ(a.verdict, Verdict::stable);
    EXPECT_TRUE(a.converged);
    EXPECT_EQ(b.verdict, Verdict::ill_posed);
    EXPECT_EQ(c.verdict, Verdict::stable);
    EXPECT_EQ(d.verdict, Verdict::unstable);
    EXPECT_EQ(d.reason, stability::Reason::unstable_continuum);
    EXPECT_GT(d.band_max, 0.0);
    EXPECT_GE(d.sigma.real(), d.band_max);
  }
  EXPECT_EQ(i_fall.d->local_criterion(0.0, 1.0), stability::Criterion::ill_posed);
  EXPECT_EQ(i_rise.d->local_criterion(0.0, 1.0), stability::Criterion::well_posed);
}

TEST(Verdicts, ABadPointDoesNotAbortASweep) {
  // A level that cannot be built: the point gets a verdict and a reason, nothing is thrown.
  auto good = test::verdicts(test::glass_beads(model::Kind::compressible, 25.0, 10.0), {25, 32});
  int calls = 0;
  stability::Ladder broken(
      [&](int) -> std::unique_ptr<stability::Level> {
        ++calls;
        throw std::runtime_error("no base state");
      },
      {25, 32});
  stability::Dispersion d(broken, good.settings);
  stability::Point p;
  EXPECT_NO_THROW(p = d.at(0.0, 0.5));
  EXPECT_EQ(p.verdict, Verdict::unresolved);
  EXPECT_EQ(p.reason, stability::Reason::error);
  EXPECT_FALSE(std::isfinite(p.sigma.real()));
  EXPECT_GT(calls, 0);
}

TEST(Verdicts, LadderDegreesAreNonNested) {
  for (int n : {16, 24, 32, 48, 64}) {
    const auto d = stability::degree_ladder(n, stability::next_non_nested(n, 3 * n / 4), 200);
    for (std::size_t i = 1; i < d.size(); ++i) {
      EXPECT_TRUE(stability::non_nested(d[i - 1], d[i])) << d[i - 1] << " " << d[i];
      // No shared interior Gauss–Lobatto node, no shared Gauss point.
      for (int a = 1; a < d[i - 1]; ++a)
        for (int b = 1; b < d[i]; ++b)
          EXPECT_GT(std::abs(std::cos(std::numbers::pi * a / d[i - 1]) - std::cos(std::numbers::pi * b / d[i])), 1e-12);
      for (int a = 0; a < d[i - 1]; ++a)
        for (int b = 0; b < d[i]; ++b)
          EXPECT_GT(std::abs(std::cos(std::numbers::pi * (2 * a + 1) / (2.0 * d[i - 1])) -
                             std::cos(std::numbers::pi * (2 * b + 1) / (2.0 * d[i]))),
                    1e-12);
    }
  }
  EXPECT_FALSE(stability::non_nested(48, 64));
  EXPECT_FALSE(stability::non_nested(31, 33));  // both odd: the midpoint is shared
}

}  // namespace
}  // namespace stripes

namespace stripes {
namespace {

TEST(Verdicts, OnlyAConvergedAnswerIsReportedAsAGrowthRate) {
  // What tables, CSV and HDF5 call growth_rate: the converged eigenvalue of a stable/unstable
  // point, or the unstable continuum's edge; never the candidate of an unresolved, ill-posed or
  // margin-rule-stable point (the candidate is written under its own name).
  auto point = [](Verdict v, bool physical, stability::Reason r = stability::Reason::none) {
    stability::Point p;
    p.sigma = {0.0123, 0.5};
    p.verdict = v, p.physical = p.converged = physical, p.reason = r;
    return p;
  };
  using stability::Reason;
  using stability::reported_sigma;
  EXPECT_EQ(reported_sigma(point(Verdict::unstable, true)), cplx(0.0123, 0.5));
  EXPECT_EQ(reported_sigma(point(Verdict::stable, true)), cplx(0.0123, 0.5));
  EXPECT_EQ(reported_sigma(point(Verdict::unstable, false, Reason::unstable_continuum)).real(), 0.0123);
  EXPECT_TRUE(std::isnan(reported_sigma(point(Verdict::stable, false, Reason::stable_unconverged)).real()));
  EXPECT_TRUE(std::isnan(reported_sigma(point(Verdict::unresolved, false, Reason::not_converged)).real()));
  EXPECT_TRUE(std::isnan(reported_sigma(point(Verdict::unresolved, false, Reason::frozen_only)).imag()));
  EXPECT_TRUE(std::isnan(reported_sigma(point(Verdict::ill_posed, false)).real()));

  // A sweep's "max growth rate" comes from reported points only: an unresolved candidate right of
  // every converged rate is not the sweep's best, and a margin-rule point is not a stable best.
  std::vector<stability::Point> pts = {point(Verdict::stable, true), point(Verdict::stable, false, Reason::stable_unconverged),
                                       point(Verdict::unresolved, false, Reason::not_converged)};
  pts[0].sigma = {-0.2, 0}, pts[1].sigma = {-0.01, 0}, pts[2].sigma = {0.3, 0};
  const auto sm = stability::summarise(pts);
  EXPECT_EQ(sm.verdict, Verdict::unresolved);
  EXPECT_EQ(sm.best, 0);
}

}  // namespace
}  // namespace stripes

namespace stripes {
namespace {

TEST(Verdicts, ReasonsThatComeFromTheLadder) {
  // frozen_only: model C with μ_b = 0 is ill-posed at k_x != 0 by the frozen-coefficient analysis,
  // while the column eigenvalues still converge: no growth rate can be trusted.
  {
    auto v = test::verdicts(test::dense_c(29.0), {25, 32, 41});
    const auto p = v.d->at(0.2, 0.001);
    EXPECT_EQ(v.d->local_criterion(0.2, 0.001), stability::Criterion::ill_posed);
    EXPECT_EQ(p.verdict, Verdict::unresolved);
    EXPECT_EQ(p.reason, stability::Reason::frozen_only);
    EXPECT_TRUE(std::isnan(stability::reported_sigma(p).real()));
  }
  // no_level: 29.78°, k = 1.5 is not decided at 32/25 (the stripe mode +1.0e-3 is still moving);
  // the ladder climbs, and a base state that cannot be built at degree 41 leaves it unresolved.
  {
    auto ph = test::dense_c(29.78);
    const auto br = base::select_branch(ph, "rising");
    auto make = [ph, br](int degree) {
      if (degree == 41) throw std::runtime_error("no base state at this degree (test)");
      auto lv = std::make_unique<stability::Level>();
      lv->degree = degree;
      lv->model = std::make_unique<model::ColumnModel>(ph, column::Column(degree, ph.depth, column::Map::sqrt_surface));
      const auto b = base::solve(*lv->model, base::initial_guess(*lv->model, br));
      lv->q0 = b.q;
      lv->tangent = std::make_unique<model::Tangent>(b.tangent(*lv->model));
      return lv;
    };
    stability::Ladder ladder(make, {25, 32, 41, 52});
    stability::Dispersion d(ladder, stability::DispersionSettings{});
    const auto p = d.at(0.0, 1.5);
    EXPECT_EQ(p.verdict, Verdict::unresolved);
    EXPECT_EQ(p.reason, stability::Reason::no_level);
    EXPECT_EQ(p.degree, 32);
    // The full ladder decides it: a certified growing mode.
    auto full = test::verdicts(test::dense_c(29.78), stability::degree_ladder(32, 25, 140));
    const auto q = full.d->at(0.0, 1.5);
    EXPECT_EQ(q.verdict, Verdict::unstable);
    EXPECT_EQ(q.sign, +1);
    EXPECT_NEAR(q.sigma.real(), 1.00651e-3, 5e-8);  // the independent solver's value (issue 17)
    EXPECT_LT(q.error, 1e-6);
  }
  // 0.0008° above θ_∞ = 29.7634° the limit predicts σ ≈ +1e-5 at k ≈ 9.5. With φ's top closure the
  // column resolves that growth itself: a certified growing mode (before it, the stripe mode sat on
  // the edge of the artefact and the point relied on the limit to avoid `stable`).
  // tail_grows: the limit's prediction overrules a column `stable` (measured below θ_∞, where the
  // column certifies stability): the two methods disagree, so the point is unresolved.
  {
    auto v = test::verdicts(test::dense_c(29.7642), stability::degree_ladder(32, 25, 140));
    const double pred = v.d->tail_prediction(9.486833);
    EXPECT_GT(pred, 0.0);
    EXPECT_LT(pred, 1e-4);
    const auto p = v.d->at(0.0, 9.486833);
    std::printf("29.7642 deg, k = 9.486833: column %.6e +- %.1e, limit %.6e\n", p.sigma.real(), p.error, pred);
    EXPECT_EQ(p.verdict, Verdict::unstable);
    EXPECT_EQ(p.sign, +1);
    EXPECT_GT(p.sigma.real(), 10 * p.error);
    // Below θ_∞ the limit has no growing mode and predicts nothing, and the column certifies `stable`.
    auto w = test::verdicts(test::dense_c(29.75), stability::degree_ladder(32, 25, 140));
    EXPECT_TRUE(std::isnan(w.d->tail_prediction(9.486833)));
    auto q = w.d->at(0.0, 9.486833);
    ASSERT_EQ(q.verdict, Verdict::stable);
    stability::guard_tail(q, std::nan(""));
    EXPECT_EQ(q.verdict, Verdict::stable);
    stability::guard_tail(q, pred);
    EXPECT_EQ(q.verdict, Verdict::unresolved);
    EXPECT_EQ(q.reason, stability::Reason::tail_grows);
    EXPECT_EQ(q.sign, 0);
  }
}

TEST(Verdicts, TheShortWaveLimitAgreesWithTheColumn) {
  // Two methods for σ(k) at 29.9°, k = 10 and 30: the column's certified growth rate and the
  // half-line limit's two-term prediction k^-1/2 (s₀ + s₁ k^-2) (docs/model.md §15); they differ by
  // the O(k^-4) remainder and the column's round-off (~1e-5 relative).
  auto v = test::verdicts(test::dense_c(29.9), stability::degree_ladder(32, 25, 140));
  for (double k : {10.0, 30.0}) {
    const auto p = v.d->at(0.0, k);
    const double pred = v.d->tail_prediction(k);
    std::printf("29.9 deg, k = %g: column %.9e +- %.1e, limit %.9e\n", k, p.sigma.real(), p.error, pred);
    EXPECT_EQ(p.verdict, Verdict::unstable);
    EXPECT_NEAR(p.sigma.real(), pred, 1e-4 * pred);
  }
}

}  // namespace
}  // namespace stripes
