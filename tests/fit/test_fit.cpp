// Fits of synthetic cells drawn from a known mu(I) and Phi(I): every parameter is recovered within
// its reported (block-bootstrap) uncertainty, and over many seeds the one-sigma intervals cover the
// truth about 68% of the time.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "stripes/fit/draw.hpp"
#include "stripes/fit/laws.hpp"

using namespace stripes::fit;

namespace {

// portable normal deviates (Box-Muller on mt19937_64; std::normal_distribution is not portable)
double normal(std::mt19937_64& r) {
  const double u1 = (static_cast<double>(r() >> 11) + 0.5) * 0x1.0p-53, u2 = static_cast<double>(r() >> 11) * 0x1.0p-53;
  return std::sqrt(-2 * std::log(u1)) * std::cos(2 * 3.14159265358979323846 * u2);
}

// nb blocks of nc cells: y_bi = truth(I_i) + noise * N(0, 1); the data are the cell means over the
// blocks with their standard errors, the bootstrap resamples the blocks.
struct Synthetic {
  std::vector<double> I;
  std::vector<std::vector<double>> y;  // [block][cell]
  Observations means(const std::vector<int>& pick) const {
    Observations o;
    o.I = I;
    const std::size_t nb = pick.size();
    for (std::size_t c = 0; c < I.size(); ++c) {
      double m = 0, v = 0;
      for (int b : pick) m += y[b][c] / nb;
      for (int b : pick) v += (y[b][c] - m) * (y[b][c] - m);
      o.y.push_back(m), o.e.push_back(std::sqrt(v / (nb * (nb - 1.0))));
    }
    return o;
  }
};

Synthetic make(const Family& truth, const Eigen::VectorXd& q, double noise, int nb, int nc, std::uint64_t seed) {
  std::mt19937_64 r(seed);
  Synthetic s;
  for (int c = 0; c < nc; ++c) s.I.push_back(0.05 + 1.15 * c / (nc - 1.0));
  s.y.assign(nb, std::vector<double>(nc));
  for (int b = 0; b < nb; ++b)
    for (int c = 0; c < nc; ++c) s.y[b][c] = truth.value(s.I[c], q) + noise * normal(r);
  return s;
}

Fit fit_synthetic(const Family& fam, const Synthetic& s, int reps, std::uint64_t seed) {
  const int nb = static_cast<int>(s.y.size());
  std::vector<int> all(nb);
  for (int b = 0; b < nb; ++b) all[b] = b;
  const Observations data = s.means(all);
  return fit_with_bootstrap(
      fam, data,
      [&](std::mt19937_64& r) {
        std::vector<int> pick(nb);
        for (int& b : pick) b = static_cast<int>(uniform_below(r, nb));
        Observations o = s.means(pick);
        // the replicate weighs by its own block errors: the estimator includes the weights
        return o;
      },
      reps, seed);
}

struct Case {
  std::shared_ptr<Family> fam;
  Eigen::VectorXd q;
  double noise;
};

std::vector<Case> cases() {
  Eigen::VectorXd jop(3), cubic(4), lin(2), quad(3);
  jop << 0.38, 0.64, 0.28;                // glass beads (Jop et al. 2006)
  cubic << 0.38, 0.33, 0.0, -0.03;        // the shape of the PRL's cubic (cases/prl2009.yaml)
  lin << 0.6, -0.2;                       // Phi = phi_max - b I
  quad << 0.6, -0.12, 0.01;
  return {{std::make_shared<Jop>(), jop, 0.03},
          {std::make_shared<Polynomial>(3), cubic, 0.03},
          {std::make_shared<Polynomial>(1), lin, 0.01},
          {std::make_shared<Polynomial>(2), quad, 0.01}};
}

}  // namespace

TEST(Fit, RecoversKnownLawsWithinTheirUncertainty) {
  for (const Case& c : cases()) {
    const Synthetic s = make(*c.fam, c.q, c.noise, 20, 40, 11);
    const Fit f = fit_synthetic(*c.fam, s, 400, 5);
    EXPECT_EQ(f.failed, 0);
    EXPECT_NEAR(f.chi2_dof, 1.0, 0.5) << c.fam->name();
    for (int k = 0; k < c.q.size(); ++k) {
      const double sd = std::sqrt(f.cov(k, k)), sd_wls = std::sqrt(f.cov_wls(k, k));
      std::printf("%s %s = %.5f +- %.5f (true %.5f; wls +- %.5f)\n", c.fam->name().c_str(), f.names[k].c_str(), f.q[k],
                  sd, c.q[k], sd_wls);
      EXPECT_LT(std::fabs(f.q[k] - c.q[k]), 3 * sd) << c.fam->name() << " " << f.names[k];
      // the bootstrap also carries the noise of the weights: never more precise than linearised
      EXPECT_GT(sd, 0.7 * sd_wls) << c.fam->name() << " " << f.names[k];
    }
  }
}

// 150 independent data sets per law: the fraction of one-sigma intervals that contain the truth
// is 0.68 for honest errors (binomial sd 0.038; the window is about +-3 sd; the bootstrap over 20
// blocks is narrower by sqrt(19/20), expected 0.665).
TEST(Fit, OneSigmaIntervalsCoverTheTruth) {
  for (const Case& c : cases()) {
    std::vector<int> hits(c.q.size(), 0);
    const int seeds = 150;
    for (int s = 0; s < seeds; ++s) {
      const Fit f = fit_synthetic(*c.fam, make(*c.fam, c.q, c.noise, 20, 40, 1000 + s), 100, 77 + s);
      for (int k = 0; k < c.q.size(); ++k) hits[k] += std::fabs(f.q[k] - c.q[k]) < std::sqrt(f.cov(k, k));
    }
    for (int k = 0; k < c.q.size(); ++k) {
      const double cover = static_cast<double>(hits[k]) / seeds;
      std::printf("%s parameter %d: coverage %.3f\n", c.fam->name().c_str(), k, cover);
      EXPECT_GT(cover, 0.55);
      EXPECT_LT(cover, 0.80);
    }
  }
}

// Wrong-sign guard: a decreasing law is not fitted as increasing, and the Jop limits keep their order.
TEST(Fit, JopRecoversTheLimitsOfAnExactLaw) {
  Jop j;
  Eigen::VectorXd q(3);
  q << 0.3, 0.7, 0.5;
  Observations o;
  for (int i = 0; i < 30; ++i) o.I.push_back(0.02 * std::pow(1.2, i)), o.y.push_back(j.value(o.I.back(), q)), o.e.push_back(1e-3);
  const Eigen::VectorXd r = j.solve(o);
  EXPECT_NEAR(r[0], 0.3, 1e-8);
  EXPECT_NEAR(r[1], 0.7, 1e-8);
  EXPECT_NEAR(r[2], 0.5, 1e-7);
  Polynomial p(1);
  Observations d;
  for (int i = 0; i < 10; ++i) d.I.push_back(0.1 * i), d.y.push_back(0.6 - 0.2 * 0.1 * i), d.e.push_back(0.01);
  EXPECT_NEAR(p.solve(d)[1], -0.2, 1e-12);
}

TEST(Fit, AJopLawIsRefusedWhenInvalidOrUndetermined) {
  // The refusal `stripes fit -fit_mu_law jop` exits 3 on: a valid, determined law passes; swapped
  // limits, a negative I_0, or an error bar above a value each give the reason.
  Fit f;
  f.names = Jop().parameter_names();
  f.q = Eigen::Vector3d(0.38, 0.64, 0.28);
  f.cov = Eigen::Vector3d(0.01, 0.05, 0.1).cwiseAbs2().asDiagonal();
  f.I_min = 0.02, f.I_max = 0.5;
  EXPECT_EQ(jop_refusal(f), "");
  Fit swapped = f;
  swapped.q = Eigen::Vector3d(0.64, 0.38, 0.28);
  EXPECT_NE(jop_refusal(swapped).find("not a valid law"), std::string::npos);
  Fit negative = f;
  negative.q[2] = -0.1;
  EXPECT_NE(jop_refusal(negative).find("not a valid law"), std::string::npos);
  Fit loose = f;
  loose.cov(1, 1) = 0.7 * 0.7;  // mu_2 = 0.64 +- 0.7
  const std::string why = jop_refusal(loose);
  EXPECT_NE(why.find("undetermined"), std::string::npos) << why;
  EXPECT_NE(why.find(f.names[1]), std::string::npos) << why;
}
