// The neighbour list is bookkeeping, invisible to the physics: it holds every pair within d + skin
// (checked against all N^2 pairs, across the periodic images), and the trajectory does not depend
// on how often it is rebuilt (tangential springs follow their pair through every rebuild and
// re-ordering of the arrays).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <utility>

#include "stripes/dem/setup.hpp"
#include "stripes/dem/system.hpp"

using namespace stripes::dem;

namespace {

// A fast, dense chute (grains move many skins) on a small periodic box with wrapped neighbours.
System chute(double skin, std::uint64_t seed = 3, bool streaming = true) {
  ContactParams cp;
  NeighbourParams np;
  np.skin = skin;
  np.streaming = streaming;
  System s(cp, Box{7.5, 6.2}, np);
  s.set_theta(32.0);
  add_flat_frozen_layer(s, 0.0);
  Rng rng(seed);
  add_lattice(s, 260, 0.6, 1.05, 0.02, 1.5, rng);
  s.setup();
  return s;
}

using TagPair = std::pair<std::int64_t, std::int64_t>;

TagPair key(const System& s, std::size_t i, std::size_t j) {
  return {std::min(s.tag()[i], s.tag()[j]), std::max(s.tag()[i], s.tag()[j])};
}

// Largest differences between two runs of the same grains (matched by tag; positions across the
// periodic images), and the largest speed of the first.
struct Gap {
  double dx = 0, dv = 0, vmax = 0;
};
Gap gap(const System& a, const System& b) {
  std::map<std::int64_t, std::size_t> where;
  for (std::size_t i = 0; i < b.size(); ++i) where[b.tag()[i]] = i;
  auto norm = [](V3 u) { return std::sqrt(u.x * u.x + u.y * u.y + u.z * u.z); };
  Gap g;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::size_t k = where.at(a.tag()[i]);
    V3 d{a.x()[i].x - b.x()[k].x, a.x()[i].y - b.x()[k].y, a.x()[i].z - b.x()[k].z};
    d.x -= a.box().lx * std::round(d.x / a.box().lx);
    d.y -= a.box().ly * std::round(d.y / a.box().ly);
    g.dx = std::max(g.dx, norm(d));
    g.dv = std::max(g.dv, norm({a.v()[i].x - b.v()[k].x, a.v()[i].y - b.v()[k].y, a.v()[i].z - b.v()[k].z}));
    g.vmax = std::max(g.vmax, norm(a.v()[i]));
  }
  return g;
}

}  // namespace

// Right after a build the list is exactly the set of pairs closer than d + skin (less base-base
// pairs), each once.
TEST(DemNeighbour, ListIsEveryPairWithinTheCutoffOnce) {
  System s = chute(0.15);
  int builds_checked = 0;
  for (int step = 0; step < 3000 && builds_checked < 6; ++step) {
    if (step > 0) {  // step 0: the list of setup()
      const long r0 = s.rebuilds();
      s.step();
      if (s.rebuilds() == r0) continue;
    }
    const double rc = 1.0 + s.neighbour().skin;
    std::set<TagPair> brute, listed;
    for (std::size_t i = 0; i < s.size(); ++i)
      for (std::size_t j = i + 1; j < s.size(); ++j) {
        if (s.frozen()[i] && s.frozen()[j]) continue;
        const V3 d = s.separation(i, j);
        if (d.x * d.x + d.y * d.y + d.z * d.z < rc * rc) brute.insert(key(s, i, j));
      }
    for (const Pair& p : s.pairs()) {
      EXPECT_NE(p.i, p.j);
      EXPECT_TRUE(listed.insert(key(s, p.i, p.j)).second) << "pair listed twice";
    }
    // pairs exactly at the cutoff are the only ones the two distance formulas may disagree on
    std::size_t near_cutoff = 0;
    for (const TagPair& t : brute)
      if (!listed.count(t)) ++near_cutoff;
    EXPECT_EQ(near_cutoff, 0u);
    EXPECT_EQ(listed.size(), brute.size());
    ++builds_checked;
  }
  EXPECT_GE(builds_checked, 6);
}

// The same chute with skins 0.15 and 0.6: different lists, rebuilt at different steps (and the
// arrays re-ordered at different times), same trajectory up to the round-off of a different
// summation order. A spring lost or mis-assigned at a rebuild changes a contact force by k_t s
// (~1e-1 of the weight here) and the positions by far more than the bound below.
TEST(DemNeighbour, TrajectoryDoesNotDependOnTheSkin) {
  System a = chute(0.15), b = chute(0.6);
  const int steps = 800;
  a.run(steps);
  b.run(steps);
  std::printf("rebuilds: skin 0.15: %ld, skin 0.6: %ld\n", a.rebuilds(), b.rebuilds());
  EXPECT_GE(a.rebuilds(), 8);
  EXPECT_LE(b.rebuilds(), a.rebuilds() / 2);
  const Gap g = gap(a, b);
  std::printf("max |x_a - x_b| = %.3e d, max |v_a - v_b| = %.3e (max |v| = %.3g)\n", g.dx, g.dv, g.vmax);
  EXPECT_LT(g.dx, 1e-9);
  EXPECT_LT(g.dv, 1e-7 * g.vmax);
}

namespace {

// The chute with a strong mean shear added, u_x = 2 (z - 0.5) downslope on top of the random
// velocities: the mean flow moves grains by many skins between classic rebuilds.
System sheared(bool streaming) {
  System s = chute(0.15, 11, streaming);
  for (std::size_t i = 0; i < s.size(); ++i)
    if (!s.frozen()[i]) s.v_mut()[i].x += 2.0 * (s.x()[i].z - 0.5);
  return s;
}

// Pairs in contact (r < d) that the list does not hold.
std::size_t unlisted_contacts(const System& s) {
  std::set<TagPair> listed;
  for (const Pair& p : s.pairs()) listed.insert(key(s, p.i, p.j));
  std::size_t missing = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = i + 1; j < s.size(); ++j) {
      if (s.frozen()[i] && s.frozen()[j]) continue;
      const V3 d = s.separation(i, j);
      if (d.x * d.x + d.y * d.y + d.z * d.z < 1.0 && !listed.count(key(s, i, j))) ++missing;
    }
  return missing;
}

}  // namespace

// The rebuild test in the mean-flow frame keeps the list about 3x longer in a sheared flow, and at
// every step every contact is still listed (both tests checked against all N^2 pairs).
TEST(DemNeighbour, EveryContactListedAtEveryStepInAShearedFlow) {
  System a = sheared(true), b = sheared(false);
  std::size_t missing_a = 0, missing_b = 0;
  for (int step = 0; step < 1200; ++step) {
    a.step(), b.step();
    missing_a += unlisted_contacts(a);
    missing_b += unlisted_contacts(b);
  }
  std::printf("rebuilds in 1200 steps: mean-flow frame %ld, classic %ld\n", a.rebuilds(), b.rebuilds());
  EXPECT_EQ(missing_a, 0u);
  EXPECT_EQ(missing_b, 0u);
  EXPECT_GE(b.rebuilds(), 20);
  EXPECT_LT(a.rebuilds(), b.rebuilds() / 2) << "the mean-flow frame is not exercised";
}

// Streaming on or off: other rebuild steps and orders, same trajectory to round-off.
TEST(DemNeighbour, TrajectoryDoesNotDependOnTheRebuildTest) {
  System a = sheared(true), b = sheared(false);
  a.run(800);
  b.run(800);
  const Gap g = gap(a, b);
  std::printf("rebuilds %ld vs %ld, max |v_a - v_b| = %.3e (max |v| = %.3g)\n", a.rebuilds(), b.rebuilds(), g.dv,
              g.vmax);
  EXPECT_NE(a.rebuilds(), b.rebuilds());
  EXPECT_LT(g.dv, 1e-7 * g.vmax);  // the bound of the skin test above: round-off grown by the chaos
}
