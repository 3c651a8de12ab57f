// Many-grain properties: conservation laws, static balance, determinism, exact restart.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <cstring>

#include "stripes/dem/run.hpp"
#include "stripes/dem/setup.hpp"
#include "stripes/io/h5.hpp"
#include "stripes/dem/system.hpp"

using namespace stripes::dem;

namespace {

double total_energy(const System& s) { return s.kinetic_energy() + s.potential_energy() + s.elastic_energy(); }

bool same_bits(const std::vector<V3>& a, const std::vector<V3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(V3)) == 0;
}

// Grains dropped on a jittered lattice (from z = 0.6, spacing 1.1, jitter 0.04) onto a flat frozen
// layer of a square periodic box tilted by theta, velocities uniform in +-vrand; set up.
System dropped(double box, double theta, std::uint64_t seed, std::size_t n, double vrand) {
  ContactParams cp;
  System s(cp, Box{box, box});
  s.set_theta(theta);
  add_flat_frozen_layer(s, 0.0);
  Rng rng(seed);
  add_lattice(s, n, 0.6, 1.1, 0.04, vrand, rng);
  s.setup();
  return s;
}

// The whole dynamic state, bit for bit.
void expect_same_bits(const System& a, const System& b) {
  EXPECT_TRUE(same_bits(a.x(), b.x()));
  EXPECT_TRUE(same_bits(a.v(), b.v()));
  EXPECT_TRUE(same_bits(a.w(), b.w()));
  EXPECT_TRUE(same_bits(a.f(), b.f()));
  EXPECT_TRUE(same_bits(a.shear(), b.shear()));
}

}  // namespace

// e = 1, mu_p = 0: a bouncing granular gas (90 grains, speeds ~2) on a frozen layer under vertical
// gravity. Velocity Verlet keeps KE + m g z + 1/2 k delta^2 up to a bounded, non-drifting error
// made at contact onsets (a random walk over the collisions, chaotic: its size depends on the seed
// and the pair order, 0.3-1.6% over six seeds). Stated tolerance over 1e5 steps: max |E - E0| < 3%
// of the initial kinetic energy at dt = t_c/10, < 1% at dt = t_c/20 (total energy ~ 3 E_kin).
double max_energy_error(double dt_fraction, double* k0) {
  ContactParams cp;
  cp.e = 1.0;
  cp.mu = 0.0;
  cp.dt_fraction = dt_fraction;
  System s(cp, Box{6, 6});
  s.set_theta(0.0);
  add_flat_frozen_layer(s, 0.0);
  Rng rng(7);
  add_lattice(s, 90, 0.6, 1.3, 0.1, 2.0, rng);
  s.setup();
  const double e0 = total_energy(s);
  *k0 = s.kinetic_energy();
  double worst = 0;
  for (int block = 0; block < 100; ++block) {
    s.run(1000);
    worst = std::max(worst, std::fabs(total_energy(s) - e0));
  }
  EXPECT_EQ(s.step_count(), 100000);
  EXPECT_GT(s.rebuilds(), 100);
  return worst;
}

TEST(DemSystem, ElasticFrictionlessEnergyConservedOver1e5Steps) {
  double k0 = 0;
  const double err10 = max_energy_error(0.1, &k0);
  std::printf("energy: Ekin0 = %.4f, max |E - E0| = %.3e at t_c/10\n", k0, err10);
  EXPECT_LT(err10, 3e-2 * k0);
  const double err20 = max_energy_error(0.05, &k0);
  std::printf("energy: max |E - E0| = %.3e at t_c/20\n", err20);
  EXPECT_LT(err20, 1e-2 * k0);
}

TEST(DemSystem, MomentumConservedAcrossPeriodicImages) {
  // No gravity, no base, dissipative frictional contacts; grains cross the periodic boundaries.
  ContactParams cp;
  cp.gamma_t = 20.0;
  System s(cp, Box{5, 5});
  s.set_gravity({0, 0, 0});
  Rng rng(11);
  add_lattice(s, 150, 0.0, 1.1, 0.04, 3.0, rng);
  s.setup();
  const V3 p0 = s.momentum();
  const std::vector<V3> x0 = s.x();
  s.run(5000);
  const V3 p1 = s.momentum();
  const double scale = 150 * kMass * 3.0;
  EXPECT_NEAR(p1.x, p0.x, 1e-12 * scale);
  EXPECT_NEAR(p1.y, p0.y, 1e-12 * scale);
  EXPECT_NEAR(p1.z, p0.z, 1e-12 * scale);
  EXPECT_LT(s.kinetic_energy(), 0.5 * 150 * kMass * 3.0) << "collisions dissipated energy";
  EXPECT_GT(s.rebuilds(), 10);
}

TEST(DemSystem, SettledPileBasalForceEqualsWeight) {
  ContactParams cp;
  cp.gamma_t = 0.5 * derive(cp).gamma_n;
  System s(cp, Box{5, 5});
  s.set_theta(0.0);
  add_flat_frozen_layer(s, 0.0);
  Rng rng(3);
  const std::size_t n = 120;
  add_lattice(s, n, 0.7, 1.15, 0.05, 0.1, rng);
  s.setup();
  const double dt = s.derived().dt;
  s.run(static_cast<long>(30.0 / dt));
  const double weight = n * kMass;
  EXPECT_LT(s.kinetic_energy(), 1e-8 * weight);
  // The settled pile still rings faintly (contact frequency ~ sqrt(k_n/m) ~ 300): the base force of
  // one step differs from the weight by M a, a few 1e-5 of it; its mean over many periods does not.
  const V3 f_now = s.base_force();
  V3 fb{};
  const int avg = 2000;
  for (int k = 0; k < avg; ++k) {
    s.step();
    fb.x += s.base_force().x / avg, fb.y += s.base_force().y / avg, fb.z += s.base_force().z / avg;
  }
  std::printf("base force / weight: %.8f at one step, %.8f averaged over %d steps\n", -f_now.z / weight,
              -fb.z / weight, avg);
  EXPECT_NEAR(fb.z, -weight, 1e-5 * weight);
  EXPECT_NEAR(fb.x, 0.0, 1e-4 * weight);  // the residual ringing of the tangential springs
  EXPECT_NEAR(fb.y, 0.0, 1e-4 * weight);
  EXPECT_LT(s.max_overlap(), 0.01);
}

// Every grain's force is summed in one order (its weight, its pairs in list order, the wall)
// whatever the thread split, and the split follows the measured speed of the cores: 1, 2 and 3
// threads, and two runs on 2 threads (whose splits move with the timings), give the same bits
// after 600 steps of a falling, colliding, then sliding pile (900 grains: the parallel path).
TEST(DemSystem, SameBitsOnAnyThreadCount) {
  auto run = [](int threads) {
    omp_set_num_threads(threads);
    System s = dropped(12, 30.0, 5, 900, 0.5);
    s.run(600);
    return s.state();
  };
  const int nt = omp_get_max_threads();
  const auto a = run(2), b = run(2), c = run(1), d = run(3);
  omp_set_num_threads(nt);
  EXPECT_GT(a.step, 0);
  for (const auto* o : {&b, &c, &d}) {
    ASSERT_EQ(a.tag, o->tag);
    EXPECT_TRUE(same_bits(a.x, o->x));
    EXPECT_TRUE(same_bits(a.v, o->v));
    EXPECT_TRUE(same_bits(a.w, o->w));
    EXPECT_TRUE(same_bits(a.f, o->f));
    EXPECT_TRUE(same_bits(a.shear, o->shear));
  }
}

// 1 and 2 threads: from the same settled pile (contacts across the thread boundary and across the
// periodic seams of the cell layers), one step gives the same forces, bit for bit. A reaction
// applied by the wrong thread is lost or raced (an O(1) change of a force), one summed out of list
// order changes the last bits.
TEST(DemSystem, OneAndTwoThreadsGiveTheSameForces) {
  const int nt = omp_get_max_threads();
  omp_set_num_threads(1);
  System s = dropped(12, 30.0, 5, 900, 0.5);
  s.run(3000);  // the grains have landed: a dense, sliding pile
  const System::State st = s.state();
  auto one_step = [&](int threads) {
    omp_set_num_threads(threads);
    System t(s.contact(), s.box());
    t.set_theta(30.0);
    t.restore(st);
    t.step();
    return t;
  };
  const System a = one_step(1), b = one_step(2);
  omp_set_num_threads(nt);
  ASSERT_EQ(a.tag(), b.tag());
  double df = 0, fmax = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    df = std::max({df, std::fabs(a.f()[i].x - b.f()[i].x), std::fabs(a.f()[i].y - b.f()[i].y),
                   std::fabs(a.f()[i].z - b.f()[i].z)});
    fmax = std::max({fmax, std::fabs(a.f()[i].x), std::fabs(a.f()[i].y), std::fabs(a.f()[i].z)});
  }
  std::printf("1 vs 2 threads, one step from a pile with %zu pairs: max |dF| = %.3e (max |F| = %.3g)\n",
              a.pairs().size(), df, fmax);
  EXPECT_GT(a.pairs().size(), 2000u);
  EXPECT_TRUE(same_bits(a.f(), b.f()));
  EXPECT_TRUE(same_bits(a.torque(), b.torque()));
}

// run(n) fuses each step's closing half kick with the next step's opening kick and drift: the
// same arithmetic in the same order as n calls of step(), so the same bits (2 threads, 900 grains).
TEST(DemSystem, FusedRunEqualsSingleSteps) {
  const int nt = omp_get_max_threads();
  omp_set_num_threads(2);
  System a = dropped(12, 30.0, 5, 900, 0.5), b = dropped(12, 30.0, 5, 900, 0.5);
  a.run(700);
  for (int k = 0; k < 700; ++k) b.step();
  omp_set_num_threads(nt);
  EXPECT_GT(a.rebuilds(), 5);
  EXPECT_EQ(a.rebuilds(), b.rebuilds());
  expect_same_bits(a, b);
}

TEST(DemSystem, RestoreContinuesBitForBit) {
  ContactParams cp;
  auto make = [] { return dropped(6, 28.0, 9, 200, 0.5); };
  System a = make();
  a.run(1500);
  a.run(1501);  // straight through 3001 steps
  System b = make();
  b.run(1500);
  const System::State st = b.state();
  System c(cp, Box{6, 6});
  c.set_theta(28.0);
  c.restore(st);
  c.run(1501);
  EXPECT_EQ(c.step_count(), a.step_count());
  expect_same_bits(a, c);
  EXPECT_EQ(a.tag(), c.tag());
}

namespace {
// An observer that accumulates (like a coarse-graining grid): its sums go into checkpoints.
class Counter : public stripes::dem::Observer {
 public:
  long every() const override { return 7; }
  bool needs_pair_forces() const override { return true; }
  void sample(const System& s) override {
    ++n;
    double sum = 0;
    for (const V3& f : s.pair_force()) sum += std::fabs(f.z);
    contact_force += sum;
  }
  void save(stripes::io::H5File& f, const std::string& g) const override {
    f.write(g + "/sums", std::vector<double>{static_cast<double>(n), contact_force}, "1", "samples, sum |F_z|");
  }
  void load(const stripes::io::H5File& f, const std::string& g) override {
    const auto v = f.read_doubles(g + "/sums");
    n = static_cast<long>(v[0]), contact_force = v[1];
  }
  std::string name() const override { return "counter"; }
  long n = 0;
  double contact_force = 0;
};
}  // namespace

TEST(DemSystem, ObserverSumsSurviveACheckpoint) {
  ContactParams cp;
  auto make = [] { return dropped(6, 25.0, 2, 150, 0.3); };
  stripes::dem::RunConfig cfg;
  cfg.series_every = 50;
  cfg.progress_seconds = 0;
  cfg.z_base = 0.5;
  const std::string ck = testing::TempDir() + "dem_observer_checkpoint.h5";
  cfg.checkpoint_path = ck;
  // straight through 2000 steps
  System a = make();
  Counter ca;
  stripes::dem::Series sa;
  cfg.end_step = 2000;
  ASSERT_EQ(stripes::dem::run_loop(a, cfg, sa, {&ca}).end, stripes::dem::RunResult::End::done);
  // 1000 steps, checkpoint, a fresh system and observer resumed from it, 1000 more
  System b = make();
  Counter cb;
  stripes::dem::Series sb;
  cfg.end_step = 1000;
  stripes::dem::run_loop(b, cfg, sb, {&cb});
  stripes::dem::write_checkpoint(ck, b, sb, {&cb}, cfg);
  System c(cp, Box{6, 6});
  c.set_theta(25.0);
  Counter cc;
  stripes::dem::Series sc;
  ASSERT_TRUE(stripes::dem::read_checkpoint(ck, cfg, c, sc, {&cc}, nullptr));
  cfg.end_step = 2000;
  stripes::dem::run_loop(c, cfg, sc, {&cc});
  EXPECT_EQ(ca.n, 2000 / 7);
  EXPECT_EQ(cc.n, ca.n);
  EXPECT_EQ(cc.contact_force, ca.contact_force);  // bit for bit
  EXPECT_GT(ca.contact_force, 0.0);
  ASSERT_EQ(sc.rows.size(), sa.rows.size());
  EXPECT_EQ(sc.rows.back().ke, sa.rows.back().ke);
  std::remove(ck.c_str());
}
