// The weights alone: normalisation of the kernels, exactness of the branch-vector integral,
// conservation of mass, and independence of the grid's origin.
#include <gtest/gtest.h>

#include <cmath>

#include "stripes/cg/fields.hpp"
#include "stripes/dem/setup.hpp"

using namespace stripes;
using namespace stripes::cg;

namespace {

const Kernel::Type kTypes[] = {Kernel::Type::delta, Kernel::Type::gaussian, Kernel::Type::lucy};

// A random frame in a 4 x 5 box: 300 grains in 0.5 < z < 5.5 with random velocities and spins,
// and 200 random "contacts" with random forces and branch vectors of length up to 1.
Frame random_frame(std::uint64_t seed) {
  dem::Rng r(seed);
  Frame f;
  for (int i = 0; i < 300; ++i)
    f.grains.push_back({{r.uniform(0, 4), r.uniform(0, 5), r.uniform(0.5, 5.5)},
                        {r.uniform(-1, 1), r.uniform(-1, 1), r.uniform(-1, 1)},
                        {r.uniform(-1, 1), r.uniform(-1, 1), r.uniform(-1, 1)},
                        dem::kMass,
                        true});
  for (int c = 0; c < 200; ++c)
    f.contacts.push_back({{r.uniform(0, 4), r.uniform(0, 5), r.uniform(1.5, 4.5)},
                          {r.uniform(-0.6, 0.6), r.uniform(-0.6, 0.6), r.uniform(-0.6, 0.6)},
                          {r.uniform(-2, 2), r.uniform(-2, 2), r.uniform(-2, 2)}});
  return f;
}

// Grid spacings 0.1 (z) and 0.5 (y); smooth kernels `wide` spacings wide (Gaussian sigma, Lucy cutoff).
Accumulator accumulate(const Frame& f, Grid::Coords c, Kernel::Type t, double z0, double y0, double wide = 1) {
  const double dz = 0.1, dy = 0.5;
  const double s = t == Kernel::Type::delta ? 1.0 : wide;
  const Kernel kz(t, s * dz), ky(t, s * dy);
  const int nz = static_cast<int>(std::lround((7.0 - z0) / dz)) + 1;
  Accumulator a(make_grid(c, 4, 5, z0 - 0.5, dz, nz, y0, dy, kz, ky), kz, ky, 1);
  a.add(f);
  return a;
}

// sum over the cells of a raw component times the cell volume (dz dy lx, or dz lx ly)
double total(const Accumulator& a, int comp) {
  const Grid& g = a.grid();
  const double vol = g.dz * g.dy * g.lx;
  double s = 0;
  for (int c = 0; c < g.cells(); ++c) s += a.sum()[static_cast<std::size_t>(c) * raw::count + comp] * vol;
  return s;
}

}  // namespace

TEST(CgKernel, IntegratesToOne) {
  for (Kernel::Type t : kTypes)
    for (double w : {0.1, 0.45, 1.3}) {
      const Kernel k(t, w);
      // composite Simpson's rule on a fine grid over the support
      const int n = 200000;
      const double a = -k.reach(), h = 2 * k.reach() / n;
      double s = k(a) + k(-a);
      for (int i = 1; i < n; ++i) s += (i % 2 ? 4 : 2) * k(a + i * h);
      EXPECT_NEAR(s * h / 3, 1.0, 1e-6) << k.name() << " w " << w;
      EXPECT_NEAR(k.cdf(0.3 * w) - k.cdf(-0.7 * w), [&] {
        double q = 0;
        const int m = 20000;
        for (int i = 0; i < m; ++i) q += k(-0.7 * w + (i + 0.5) * w / m) * w / m;
        return q;
      }(), 1e-7) << k.name();
      EXPECT_EQ(k.cdf(-k.reach()), 0.0);
      EXPECT_EQ(k.cdf(k.reach()), 1.0);
    }
  // the hat sampled on its grid is a partition of unity: linear interpolation
  const Kernel hat(Kernel::Type::delta, 0.1);
  for (double z : {0.0123, 0.05, 0.0999}) {
    double s = 0;
    for (int k = -3; k <= 3; ++k) s += hat(k * 0.1 - z) * 0.1;
    EXPECT_NEAR(s, 1.0, 1e-14);
  }
}

// Each grain's mass and each contact's -f r appear in full on the grid: the sum over cells is
// the total mass, the total momentum and the virial, for the delta kernel to rounding and for the
// smooth kernels to their sampling error (Gaussian sigma = dz: exp(-2 pi^2) ~ 1e-9).
TEST(CgKernel, MassMomentumAndVirialConserved) {
  const Frame f = random_frame(5);
  double mass = 0, px = 0, vir_xz = 0, vir_zz = 0, abs_p = 0, abs_v = 0;
  for (const Grain& g : f.grains) mass += g.m, px += g.m * g.v.x, abs_p += g.m * std::fabs(g.v.x);
  for (const Contact& c : f.contacts)
    vir_xz -= c.f.x * c.r.z, vir_zz -= c.f.z * c.r.z, abs_v += std::fabs(c.f.x * c.r.z) + std::fabs(c.f.z * c.r.z);
  for (Grid::Coords co : {Grid::Coords::z, Grid::Coords::yz})
    for (Kernel::Type t : kTypes) {
      // Lucy two grid spacings wide, the Gaussian's sigma one: their sampling errors (delta: none)
      const Accumulator a = accumulate(f, co, t, 0.0, 0.0, t == Kernel::Type::lucy ? 2.0 : 1.0);
      const double tol = t == Kernel::Type::delta ? 1e-12 : 1e-3;
      EXPECT_NEAR(total(a, raw::slot<raw::Density>()), mass, tol * mass) << Kernel(t, 1).name();
      EXPECT_NEAR(total(a, raw::slot<raw::Momentum>()), px, tol * abs_p);
      EXPECT_NEAR(total(a, raw::slot<raw::ContactStress>(2)), vir_xz, tol * abs_v);
      EXPECT_NEAR(total(a, raw::slot<raw::ContactStress>(8)), vir_zz, tol * abs_v);
    }
}

// The branch-vector integral against an independent brute-force quadrature (40 000 midpoints)
// for one contact crossing several cells, on the y-z grid, for every kernel.
TEST(CgKernel, BranchIntegralMatchesBruteForce) {
  const V3 xi{1.3, 4.8, 2.37}, r{0.31, -0.52, 0.74};  // crosses the periodic y boundary
  for (Kernel::Type t : kTypes) {
    Frame f;
    f.contacts.push_back({xi, r, {0, 0, -1}});  // C_zz = f_z r_z... = 0.74 int psi
    const Accumulator a = accumulate(f, Grid::Coords::yz, t, 0.0, 0.0, t == Kernel::Type::lucy ? 2.0 : 1.0);
    const Grid& g = a.grid();
    const Kernel &kz = a.kernel_z(), &ky = a.kernel_y();
    double worst = 0, peak = 0;
    for (int k = 0; k < g.nz; ++k)
      for (int j = 0; j < g.ny; ++j) {
        double q = 0;
        const int m = 40000;
        for (int i = 0; i < m; ++i) {
          const double s = (i + 0.5) / m;
          double dy = g.y(j) - (xi.y - s * r.y);
          dy -= g.ly * std::round(dy / g.ly);
          q += kz(g.z(k) - (xi.z - s * r.z)) * ky(dy) / m;
        }
        const double expect = r.z * q / g.lx;
        const double got = a.sum()[static_cast<std::size_t>(g.cell(k, j)) * raw::count + raw::slot<raw::ContactStress>(8)];
        worst = std::max(worst, std::fabs(got - expect)), peak = std::max(peak, std::fabs(expect));
      }
    EXPECT_GT(peak, 0.1);
    EXPECT_LT(worst, 1e-6 * peak) << Kernel(t, 1).name();
  }
}

// Moving the grid's origin by a fraction of a cell: the y-averaged profiles of a y-z grid do not
// change (the y weights are a partition of unity), and the zeroth and first z-moments of the z
// profiles do not change (linear interpolation keeps both).
TEST(CgKernel, InvariantUnderAFractionalGridShift) {
  const Frame f = random_frame(9);
  const Accumulator a = accumulate(f, Grid::Coords::yz, Kernel::Type::delta, 0.0, 0.0);
  const Accumulator b = accumulate(f, Grid::Coords::yz, Kernel::Type::delta, 0.0, 0.37 * 0.5);
  const Grid& g = a.grid();
  ASSERT_EQ(g.ny, 10);
  for (int comp : {raw::slot<raw::Density>(), raw::slot<raw::Momentum>(), raw::slot<raw::MomentumFlux>(4),
                   raw::slot<raw::ContactStress>(2), raw::slot<raw::ContactStress>(8), raw::slot<raw::MassAbove>()})
    for (int k = 0; k < g.nz; ++k) {
      double sa = 0, sb = 0, scale = 0;
      for (int j = 0; j < g.ny; ++j) {
        const std::size_t q = static_cast<std::size_t>(g.cell(k, j)) * raw::count + comp;
        sa += a.sum()[q], sb += b.sum()[q], scale += std::fabs(a.sum()[q]);
      }
      EXPECT_NEAR(sa, sb, 1e-12 * (1 + scale)) << comp << " " << k;
    }
  const Accumulator c = accumulate(f, Grid::Coords::z, Kernel::Type::delta, 0.0, 0.0);
  const Accumulator d = accumulate(f, Grid::Coords::z, Kernel::Type::delta, 0.063, 0.0);
  for (int comp : {raw::slot<raw::Density>(), raw::slot<raw::ContactStress>(8)}) {
    double m0c = 0, m0d = 0, m1c = 0, m1d = 0;
    for (int k = 0; k < c.grid().nz; ++k) {
      const double vc = c.sum()[static_cast<std::size_t>(k) * raw::count + comp];
      const double vd = d.sum()[static_cast<std::size_t>(k) * raw::count + comp];
      m0c += vc, m0d += vd, m1c += vc * c.grid().z(k), m1d += vd * d.grid().z(k);
    }
    EXPECT_NEAR(m0c, m0d, 1e-12 * std::fabs(m0c));
    if (comp == raw::slot<raw::Density>()) EXPECT_NEAR(m1c, m1d, 1e-12 * std::fabs(m1c));  // the centre of mass
  }
}

// The mass above a node (per area): sum of m cdf(z_i - z_k) over the grains, here computed grain by
// grain over every node (the code adds whole grains below their reach by a running sum).
TEST(CgKernel, MassAboveIsTheSmoothedMassOverTheNode) {
  const Frame f = random_frame(3);
  for (Kernel::Type t : kTypes)
    for (Grid::Coords co : {Grid::Coords::z, Grid::Coords::yz}) {
      // Lucy four spacings wide: its samples add up to one to 1e-3 (two: 4e-3)
      const Accumulator a = accumulate(f, co, t, 0.0, 0.0, t == Kernel::Type::lucy ? 4.0 : 1.0);
      const Grid& g = a.grid();
      const Kernel& kz = a.kernel_z();
      for (int k = 0; k < g.nz; ++k) {
        double expect = 0, got = 0;
        for (const Grain& gr : f.grains) expect += gr.m * kz.cdf(gr.x.z - g.z(k)) / (g.lx * g.ly);
        for (int j = 0; j < g.ny; ++j) got += a.sum()[static_cast<std::size_t>(g.cell(k, j)) * raw::count + raw::slot<raw::MassAbove>()] / g.ny;
        // y-average of the y kernel: exact for the hat, the sampling error for the others
        EXPECT_NEAR(got, expect, (t == Kernel::Type::delta || co == Grid::Coords::z ? 1e-12 : 1e-3) * (1 + expect));
      }
    }
}
