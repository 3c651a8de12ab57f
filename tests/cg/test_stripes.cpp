// The stripe analysis on synthetic coarse-grained chutes whose pattern is known: a layer of light
// point masses (a jittered fine lattice, so the sums carry sampling noise) with surface height,
// packing fraction and downslope velocity h0 + a e^{sigma t} cos(2 pi n y / ly), accumulated
// through the ordinary cg::Accumulator on a y-z grid. The analysis must recover n, sigma, the
// amplitudes and the sign of the correlations; a uniform layer must report no stripes.
#include <gtest/gtest.h>

#include <cmath>

#include "stripes/cg/stripes.hpp"
#include "stripes/dem/setup.hpp"

using namespace stripes;
using namespace stripes::cg;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Pattern {
  int n = 3;
  double sigma = 0.05;                    // growth rate [sqrt(g/d)]
  double h0 = 8, a_h = 0.2;               // surface height and its mode amplitude at t = 0 [d]
  double phi0 = 0.5, a_phi = 0.01;
  double u0 = 5, a_u = 0.1;               // u_x; a_u < 0: the fast regions are the low ones
  double u_rate = 0;                      // the whole velocity field grows as e^{u_rate t}
};

constexpr double kLy = 48, kDy = 1, kDz = 0.25, kSampleDt = 1;
constexpr int kSamples = 40, kBlock = 2;
constexpr double kFine = 0.125;           // lattice of the point masses

Accumulator synthetic(const Pattern& p, std::uint64_t seed) {
  const Kernel kz(Kernel::Type::delta, kDz), ky(Kernel::Type::delta, kDy);
  const Grid g = make_grid(Grid::Coords::yz, 1.0, kLy, 0.0, kDz, 61, 0.0, kDy, kz, ky);
  Accumulator a(g, kz, ky, kBlock);
  a.sample_dt = kSampleDt;
  dem::Rng r(seed);
  const double k = 2 * kPi * p.n / kLy;
  for (int s = 0; s < kSamples; ++s) {
    const double t = (s + 1) * kSampleDt, e = std::exp(p.sigma * t);
    Frame f;
    for (double y0 = 0.5 * kFine; y0 < kLy; y0 += kFine) {
      const double y = y0 + r.uniform(-0.5, 0.5) * kFine, c = std::cos(k * y);
      const double h = p.h0 + p.a_h * e * c, phi = p.phi0 + p.a_phi * e * c, u = (p.u0 + p.a_u * e * c) * std::exp(p.u_rate * t);
      // a column of points of mass phi dy dz per unit x-length, the top one cut at h
      for (double z = 0; z < h; z += kFine) {
        const double dz = std::min(kFine, h - z);
        f.grains.push_back({{0.5, y, z + 0.5 * dz + r.uniform(-0.5, 0.5) * dz},
                            {u + r.uniform(-0.05, 0.05), 0, 0},
                            {0, 0, 0},
                            phi * kFine * dz,
                            true});
      }
    }
    a.add(f);
  }
  return a;
}

StripeResult analyse(const Accumulator& a, StripeSpec s = {}) {
  return analyse_stripes(stripe_profiles(a, kSampleDt, s), s);
}

TEST(Stripes, ModeAmplitudeOfAPureCosineIsItsAmplitude) {
  const int ny = 40;
  std::vector<double> f(ny);
  for (int j = 0; j < ny; ++j) f[j] = 2.0 + 0.3 * std::cos(2 * kPi * 3 * j / ny + 0.7) + 0.1 * std::sin(2 * kPi * 5 * j / ny);
  EXPECT_NEAR(mode_amplitude(f.data(), ny, 3), 0.3, 1e-12);
  EXPECT_NEAR(mode_amplitude(f.data(), ny, 5), 0.1, 1e-12);
  EXPECT_NEAR(mode_amplitude(f.data(), ny, 1), 0.0, 1e-12);
}

TEST(Stripes, GrowthFitOfAnExponentialIsExactAndHonoursTheWindow) {
  std::vector<double> t, a;
  for (int i = 0; i < 20; ++i) t.push_back(i), a.push_back(i < 10 ? 0.1 * std::exp(0.2 * i) : 0.1 * std::exp(1.8));
  const RateFit early = fit_growth(t, a, 0, 9);
  EXPECT_EQ(early.points, 10);
  EXPECT_NEAR(early.rate, 0.2, 1e-12);
  EXPECT_NEAR(early.err, 0.0, 1e-9);
  const RateFit late = fit_growth(t, a, 10, 19);  // saturated
  EXPECT_NEAR(late.rate, 0.0, 1e-12);
  const RateFit all = fit_growth(t, a, 0, 19);
  EXPECT_GT(all.err, 0.005);  // a kinked curve is not an exponential: the error says so
}

TEST(Stripes, RecoversModeGrowthRateAndDenseRegimeOfASyntheticStripe) {
  const Pattern p;
  const StripeResult r = analyse(synthetic(p, 1));
  EXPECT_EQ(r.dominant_n, p.n);
  EXPECT_TRUE(r.seen);
  EXPECT_EQ(r.regime, "dense");
  EXPECT_GT(r.corr_u_h, 0.95);
  EXPECT_GT(r.corr_u_phi, 0.95);
  EXPECT_NEAR(r.lambda, kLy / p.n, 1e-12);
  // the mean height of the last blocks is h0 (the mode averages out)
  EXPECT_NEAR(r.h_mean, p.h0, 0.02);
  EXPECT_NEAR(r.lambda_over_h, kLy / p.n / p.h0, 0.01);
  for (const FieldModes* f : {&r.u_s, &r.h, &r.phi}) {
    const RateFit& g = f->growth[p.n - 1];
    EXPECT_EQ(g.points, kSamples / kBlock);
    EXPECT_NEAR(g.rate, p.sigma, 0.03 * p.sigma) << (f == &r.u_s ? "u_s" : f == &r.h ? "h" : "phi") << " err " << g.err;
    EXPECT_LT(std::fabs(g.rate - p.sigma), 4 * g.err + 1e-4);
  }
  EXPECT_NEAR(r.growth.rate, p.sigma, 0.03 * p.sigma);
  // amplitude of h in the last block: a e^{sigma t} averaged over the block's samples, times the
  // y hat kernel's transfer sinc^2(k dy / 2)
  const int b = kSamples / kBlock - 1;
  const double t0 = (b * kBlock + 1) * kSampleDt, t1 = t0 + kSampleDt;
  const double mean_e = 0.5 * (std::exp(p.sigma * t0) + std::exp(p.sigma * t1));
  const double x = kPi * p.n / kLy * kDy, transfer = std::pow(std::sin(x) / x, 2);
  const int nm = StripeSpec{}.n_max;
  EXPECT_NEAR(r.h.amplitude[b * nm + p.n - 1], p.a_h * mean_e * transfer, 0.02 * p.a_h * mean_e);
  EXPECT_NEAR(r.u_s.amplitude[b * nm + p.n - 1], p.a_u * mean_e * transfer, 0.03 * p.a_u * mean_e);
  // the other modes stay at the noise
  EXPECT_LT(r.u_s.amplitude[b * nm + 0], 0.1 * r.u_s.amplitude[b * nm + p.n - 1]);
}

TEST(Stripes, FastLowRegionsAreTheDiluteRegime) {
  Pattern p;
  p.a_u = -p.a_u;
  const StripeResult r = analyse(synthetic(p, 2));
  EXPECT_TRUE(r.seen);
  EXPECT_LT(r.corr_u_h, -0.95);
  EXPECT_EQ(r.regime, "dilute");
}

TEST(Stripes, AnAcceleratingFlowsFixedModulationDoesNotGrow) {
  Pattern p;
  p.sigma = 0, p.a_h = p.a_phi = 0, p.a_u = 0.5, p.u_rate = 0.04;
  const StripeResult r = analyse(synthetic(p, 4));
  EXPECT_EQ(r.dominant_n, p.n);
  EXPECT_TRUE(r.seen);
  EXPECT_NEAR(r.modulation, p.a_u / p.u0 * 0.987, 0.005);  // the y kernel's transfer sinc^2(pi n dy / ly)
  EXPECT_NEAR(r.growth.rate, 0.0, 0.002);
  // while the absolute amplitude grows with the flow
  const int nm = StripeSpec{}.n_max, last = kSamples / kBlock - 1;
  const double ratio = r.u_s.amplitude[last * nm + p.n - 1] / r.u_s.amplitude[p.n - 1];
  EXPECT_NEAR(std::log(ratio), p.u_rate * last * kBlock * kSampleDt, 0.02);
}

TEST(Stripes, AUniformLayerHasNoStripes) {
  Pattern p;
  p.a_h = p.a_phi = p.a_u = 0;
  const StripeResult r = analyse(synthetic(p, 3));
  EXPECT_FALSE(r.seen);
  EXPECT_EQ(r.regime, "none");
  EXPECT_LT(r.amplitude, 3 * r.noise);
  EXPECT_NEAR(r.h_mean, p.h0, 0.02);
}

TEST(Stripes, FlowStateFollowsTheMeanVelocity) {
  std::vector<double> t, up, flat, down;
  for (int i = 0; i <= 100; ++i) t.push_back(i), up.push_back(5 + 0.02 * i), flat.push_back(5), down.push_back(7 - 0.02 * i);
  double rel = 0;
  EXPECT_EQ(flow_state(t, up, 0, 100, 0.05, &rel), "accelerating");
  EXPECT_NEAR(rel, 2.0 / 6.0, 1e-9);  // +2 over a mean of 6
  EXPECT_EQ(flow_state(t, flat, 0, 100, 0.05, &rel), "steady");
  EXPECT_EQ(flow_state(t, down, 0, 100, 0.05, &rel), "decelerating");
}

// The rule of docs/dem.md written before the steady-range runs, over the last 100 time units: a
// velocity that changes by 1 % is steady, by 3 % accelerating or decelerating, one of 0.005 arrested;
// a steady velocity with a bulk field drifting by far more than its noise is unsteady, and with the
// same field's drift buried in its noise steady. The trend's standard error is that of least squares.
TEST(Stripes, FlowRuleOfTheSteadyRange) {
  using stripes::cg::BulkSeries;
  using stripes::cg::classify_flow;
  std::vector<double> t, steady, up, down, stopped;
  for (int i = 0; i <= 400; ++i) {
    const double ti = 600 + i;  // the run ends at t = 1000; samples before the window do not count
    t.push_back(ti);
    const double s = (ti - 900) / 100;  // 0 … 1 over the window
    steady.push_back(3.0 * (1 + 0.01 * s) + (ti < 900 ? 5.0 : 0.0));
    up.push_back(3.0 * (1 + 0.03 * s));
    down.push_back(3.0 * (1 - 0.03 * s));
    stopped.push_back(0.005);
  }
  EXPECT_EQ(classify_flow(t, steady, {}, 1000).state, "steady");
  EXPECT_NEAR(classify_flow(t, steady, {}, 1000).relative_change, 0.03 / 3.015, 1e-12);
  EXPECT_EQ(classify_flow(t, up, {}, 1000).state, "accelerating");
  EXPECT_EQ(classify_flow(t, down, {}, 1000).state, "decelerating");
  EXPECT_EQ(classify_flow(t, stopped, {}, 1000).state, "arrested");
  // block means every 10: phi drifting by 0.01 with noise 0.001 trends; I's 0.0005 drift under noise
  // 0.002 (alternating signs) does not
  BulkSeries phi{"phi", {}, {}}, inertial{"I", {}, {}};
  for (int b = 0; b < 40; ++b) {
    const double tb = 605 + 10 * b, s = (tb - 900) / 100, sign = b % 2 ? 1.0 : -1.0;
    phi.t.push_back(tb), phi.value.push_back(0.55 - 0.01 * s + 0.001 * sign);
    inertial.t.push_back(tb), inertial.value.push_back(0.3 + 0.0005 * s + 0.002 * sign);
  }
  const auto with_phi = classify_flow(t, steady, {inertial, phi}, 1000);
  EXPECT_EQ(with_phi.state, "unsteady");
  EXPECT_EQ(with_phi.trending, "phi");
  EXPECT_EQ(classify_flow(t, steady, {inertial}, 1000).state, "steady");
  // the trend of an exact line has zero error; of too few samples, no trend
  const auto tr = stripes::cg::trend({0, 1, 2, 3}, {1, 2, 3, 4}, 0, 3);
  EXPECT_NEAR(tr.change, 3.0, 1e-14);
  EXPECT_NEAR(tr.error, 0.0, 1e-14);
  EXPECT_THROW(stripes::cg::trend({0, 1}, {1, 2}, 0, 1), std::invalid_argument);
}

}  // namespace

// The command on a real (tiny, short) DEM run: a y-z run is analysed and gives the headline
// lines and a CSV row; a z-only run and a case file are refused as bad input (exit 2).
#include "../support/run_command.hpp"

namespace {

TEST(StripesCommand, AnalysesAYzRunAndRefusesOthers) {
  const std::string d = stripes::test::tmpdir(), c = std::string(STRIPES_SOURCE_DIR) + "/cases/dem_tiny.yaml";
  ASSERT_EQ(stripes::test::run("dem base " + c + " -output " + d + "/base.h5").rc, 0);
  const std::string run = "dem run " + c + " -dem_base_file " + d + "/base.h5 -dem_t_end 3 -dem_threads 1 -cg_every 50 -cg_block_dt 0.5";
  ASSERT_EQ(stripes::test::run(run + " -cg_coordinates yz -cg_dy 0.5 -cg_dz 0.5 -output " + d + "/yz.h5").rc, 0);
  ASSERT_EQ(stripes::test::run(run + " -output " + d + "/z.h5").rc, 0);
  const auto ok = stripes::test::run("dem stripes " + d + "/yz.h5 -stripes_n_max 2 -stripes_t_from 1 -output " + d +
                                     "/s.h5 -csv " + d + "/s.csv");
  ASSERT_EQ(ok.rc, 0) << ok.text;
  EXPECT_NE(ok.text.find("dominant n = "), std::string::npos) << ok.text;
  EXPECT_NE(ok.text.find("growth_rate = "), std::string::npos) << ok.text;
  const std::string csv = stripes::test::slurp(d + "/s.csv");
  EXPECT_EQ(csv.rfind("theta_deg,lx,ly,n_grains,kn,dt,t_end,max_overlap,flow_state,", 0), 0u) << csv;
  EXPECT_NE(csv.find("\n28,5,5,150,50000,"), std::string::npos) << csv;  // the tiny case's theta, box, grains, k_n
  const auto z = stripes::test::run("dem stripes " + d + "/z.h5 -output " + d + "/s2.h5");
  EXPECT_EQ(z.rc, 2) << z.text;
  EXPECT_NE(z.text.find("-cg_coordinates yz"), std::string::npos) << z.text;
  EXPECT_EQ(stripes::test::run("dem stripes " + c + " -output " + d + "/s3.h5").rc, 2);
  // dem state: the flow-state rule on the same run (a window the run holds), a window longer than the
  // run refused as bad input, a case file too. The tiny layer, released at t = 0, is accelerating.
  const auto st = stripes::test::run("dem state " + d + "/z.h5 -state_window 2 -output " + d + "/st.h5 -csv " + d + "/st.csv");
  ASSERT_EQ(st.rc, 0) << st.text;
  EXPECT_NE(st.text.find("flow state: accelerating"), std::string::npos) << st.text;
  EXPECT_EQ(stripes::test::slurp(d + "/st.csv").rfind("theta_deg,t_end,mean_velocity,velocity_change,I,", 0), 0u);
  const auto longer = stripes::test::run("dem state " + d + "/z.h5 -output " + d + "/st2.h5");
  EXPECT_EQ(longer.rc, 2) << longer.text;
  EXPECT_NE(longer.text.find("shorter than the window"), std::string::npos) << longer.text;
  EXPECT_EQ(stripes::test::run("dem state " + c + " -output " + d + "/st3.h5").rc, 2);
  std::filesystem::remove_all(d);
}

}  // namespace
