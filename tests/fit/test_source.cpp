// fit::Source on an accumulator of known fields: simple shear u_x = gd z at every node, packing
// fraction and shear stress set per time block, so each cell's I, mu, phi, their block errors and a
// bootstrap replicate's values are known in closed form. And the portable block draw, pinned.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>

#include "stripes/fit/cells.hpp"
#include "stripes/fit/draw.hpp"
#include "stripes/fit/source.hpp"
#include "stripes/rheology/conventions.hpp"

using namespace stripes;

namespace {

constexpr double kDz = 0.5, kGd = 0.25, kP = 2.0, kTau = 0.8, kMass = 0.3;
constexpr int kNz = 9, kBlocks = 5, kPerBlock = 2;
// block offsets of the mass and the shear stress (each sums to zero: the run's mean is the base value)
constexpr double kDm[kBlocks] = {-2, 1, 0, 2, -1}, kDt[kBlocks] = {1, -1, 2, 0, -2};

double phi_of(int b) { return kMass * (1 + 0.05 * kDm[b]) / kDz; }  // one grain per node of a 1 x 1 box
double mu_of(int b) { return kTau * (1 + 0.1 * kDt[b]) / kP; }

// Every grain sits on a node, so the delta kernel puts it wholly there: rho = m / dz. Horizontal
// branch vectors lie wholly at their node too (sigma_xx = sigma_yy = -1.5 P, so p = P; sigma_zx =
// tau); a vertical chain from node to node gives each interior node sigma_xz = tau, so the stress is
// symmetric (fit::cells_of takes the symmetric part in place, s = (s + s^T)/2, which Eigen evaluates
// with aliasing: an asymmetric stress would not come out as its symmetric part).
cg::Accumulator synthetic() {
  const cg::Kernel k(cg::Kernel::Type::delta, kDz);
  const cg::Grid g = cg::make_grid(cg::Grid::Coords::z, 1, 1, 0, kDz, kNz, 0, 0, k, k);
  cg::Accumulator a(g, k, k, kPerBlock);
  for (int b = 0; b < kBlocks; ++b) {
    cg::Frame f;
    const double tau = mu_of(b) * kP;
    for (int n = 0; n < kNz; ++n) {
      const cg::V3 x{0.5, 0.5, n * kDz};
      f.grains.push_back({x, {kGd * x.z, 0, 0}, {0, 0, 0}, phi_of(b) * kDz, true});
      // C = -f r int psi with psi = 1 / dz at the node; a chain link gives each end half its -f r / dz
      f.contacts.push_back({x, {1, 0, 0}, {1.5 * kP * kDz, 0, -tau * kDz}});
      f.contacts.push_back({x, {0, 1, 0}, {0, 1.5 * kP * kDz, 0}});
      if (n > 0) f.contacts.push_back({x, {0, 0, kDz}, {-tau, 0, 0}});
    }
    for (int s = 0; s < kPerBlock; ++s) a.add(f);
  }
  return a;
}

double standard_error(const std::vector<int>& pick, double (*value)(int)) {
  const double n = static_cast<double>(pick.size());
  double m = 0, v = 0;
  for (int b : pick) m += value(b) / n;
  for (int b : pick) v += (value(b) - m) * (value(b) - m);
  return std::sqrt(v / (n * (n - 1)));
}

double mean(const std::vector<int>& pick, double (*value)(int)) {
  double m = 0;
  for (int b : pick) m += value(b) / static_cast<double>(pick.size());
  return m;
}

}  // namespace

TEST(FitSource, SyntheticShearGivesKnownCellsAndErrors) {
  const cg::Accumulator a = synthetic();
  const fit::Source s(a, 0, 0);
  EXPECT_EQ(s.blocks(), kBlocks);
  const std::vector<int> all = {0, 1, 2, 3, 4};
  ASSERT_EQ(s.selected().size(), static_cast<std::size_t>(kNz - 2));  // the end nodes have no gradient
  for (int c : s.selected()) {
    const fit::Cell& x = s.cells()[c];
    ASSERT_TRUE(x.valid) << c;
    EXPECT_NEAR(x.p, kP, 1e-12);
    EXPECT_NEAR(x.gamma_dot, kGd, 1e-12);
    EXPECT_NEAR(x.I, kGd / std::sqrt(kP), 1e-12);
    EXPECT_NEAR(x.mu, kTau / kP, 1e-12);
    EXPECT_NEAR(x.phi, kMass / kDz, 1e-12);
    EXPECT_NEAR(s.mu_error()[c], standard_error(all, mu_of), 1e-12);
    EXPECT_NEAR(s.phi_error()[c], standard_error(all, phi_of), 1e-12);
  }
  fit::Observations mu, phi;
  s.observe(mu, phi);
  EXPECT_EQ(mu.I.size(), s.selected().size());
  EXPECT_EQ(phi.I.size(), s.selected().size());
}

TEST(FitSource, ReplicateDerivesTheDrawnBlocks) {
  const cg::Accumulator a = synthetic();
  const fit::Source s(a, 0, 0);
  for (std::uint64_t seed : {1u, 7u, 2026u}) {
    std::mt19937_64 rng(seed), copy(seed);
    std::vector<int> pick(kBlocks);
    for (int& b : pick) b = static_cast<int>(fit::uniform_below(copy, kBlocks));
    fit::Observations mu, phi;
    s.draw(rng, mu, phi);
    EXPECT_EQ(rng(), copy());  // one engine output per block
    // the replicate's fields come from the summed sums of the drawn blocks, its errors from their spread
    ASSERT_EQ(mu.I.size(), s.selected().size()) << seed;
    for (std::size_t i = 0; i < mu.I.size(); ++i) {
      EXPECT_NEAR(mu.y[i], mean(pick, mu_of), 1e-12);
      EXPECT_NEAR(mu.e[i], standard_error(pick, mu_of), 1e-12);
      EXPECT_NEAR(phi.y[i], mean(pick, phi_of), 1e-12);
      EXPECT_NEAR(phi.e[i], standard_error(pick, phi_of), 1e-12);
    }
  }
}

TEST(FitDraw, PinnedDrawsForASeed) {
  // the bootstrap's draws over 20 blocks from seed 1 (the default -fit_seed): the same on every platform
  std::mt19937_64 r(1);
  const std::uint64_t expected[8] = {2, 2, 9, 0, 7, 18, 9, 1};
  for (std::uint64_t e : expected) EXPECT_EQ(fit::uniform_below(r, 20), e);
}

TEST(FitDraw, HighWordOfTheProductAndUniform) {
  std::mt19937_64 raw(5489), r(5489);  // the standard pins this engine: its 10000th output below
  for (int i = 0; i < 1000; ++i) {
    const unsigned __int128 x = raw();
    EXPECT_EQ(fit::uniform_below(r, 7), static_cast<std::uint64_t>((x * 7) >> 64));  // no rejection with n = 7 here
  }
  std::mt19937_64 e;
  e.discard(9999);
  EXPECT_EQ(e(), 9981545732273789042ull);
  std::vector<int> count(3, 0);
  const int n = 30000;
  for (int i = 0; i < n; ++i) ++count[fit::uniform_below(r, 3)];
  for (int c : count) EXPECT_NEAR(c, n / 3.0, 4 * std::sqrt(n * (1 / 3.0) * (2 / 3.0)));
  EXPECT_EQ(fit::uniform_below(r, 1), 0u);
}

namespace {

// The symmetric part of an asymmetric stress (the contact stress is asymmetric at the coarse-graining
// scale): fit::cells_of once took it in place, which Eigen evaluated with aliasing, so μ of σ_zx = 0.8,
// σ_xz = 0 came out 0.3 instead of the symmetric part's 0.4 / P.
TEST(FitCells, TheSymmetricPartOfAnAsymmetricStress) {
  const cg::Kernel k(cg::Kernel::Type::delta, kDz);
  const cg::Grid g = cg::make_grid(cg::Grid::Coords::z, 1, 1, 0, kDz, kNz, 0, 0, k, k);
  cg::Fields f;
  f.cells = g.cells();
  f.phi.assign(f.cells, 0.55);
  f.u.assign(3 * f.cells, 0.0);
  f.stress.assign(9 * f.cells, 0.0);
  for (int c = 0; c < f.cells; ++c) {
    f.u[3 * c] = kGd * g.z(c);
    double* s = &f.stress[9 * c];
    s[0] = s[4] = s[8] = -kP;  // sigma = -P I + the shear part, compressive negative
    s[3 * 2 + 0] = 0.8;        // sigma_zx only
  }
  const auto cells = fit::cells_of(f, g);
  rheology::Mat3 sym = -kP * rheology::Mat3::Identity(), grad = rheology::Mat3::Zero();
  sym(0, 2) = sym(2, 0) = 0.4;
  grad(0, 2) = kGd;
  const double mu = rheology::friction(sym, rheology::strain_rate(grad));
  int checked = 0;
  for (const auto& c : cells) {
    if (!c.valid) continue;
    EXPECT_NEAR(c.mu, mu, 1e-14) << "cell " << c.index;
    EXPECT_NEAR(std::abs(c.mu), 0.4 / kP, 1e-14);
    ++checked;
  }
  EXPECT_EQ(checked, kNz - 2);  // the end nodes have no central difference
}

}  // namespace
