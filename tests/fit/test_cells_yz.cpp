// The per-cell rheology on a y-z grid: a shear flow with gradients in both y and z whose stress is
// an exact mu(I) stress must give back that mu and I in every interior cell (central differences are
// exact for a linear velocity). This is the path a fit from a striped state takes; the chute tests
// only exercise d/dz.
#include <gtest/gtest.h>

#include <cmath>

#include "stripes/fit/cells.hpp"
#include "stripes/rheology/conventions.hpp"

namespace {

using stripes::rheology::Mat3;

TEST(FitCells, YzShearGivesBackMuAndIExactly) {
  stripes::cg::Grid g;
  g.coords = stripes::cg::Grid::Coords::yz;
  g.nz = 7, g.dz = 0.5, g.z0 = 1.0;
  g.ny = 9, g.dy = 0.75, g.y0 = 0.0, g.ly = 9 * 0.75;
  const double alpha = 0.8, beta = -0.3;  // du_x/dz, du_x/dy
  const double mu = 0.45, p = 2.5, phi = 0.55;
  Mat3 grad = Mat3::Zero();
  grad(0, 2) = alpha, grad(0, 1) = beta;
  const Mat3 D = stripes::rheology::strain_rate(grad);
  const Mat3 sigma = stripes::rheology::mu_i_stress(mu, p, D);
  stripes::cg::Fields f;
  f.cells = g.cells();
  f.phi.assign(g.cells(), phi);
  f.u.assign(3 * g.cells(), 0.0);
  f.stress.assign(9 * g.cells(), 0.0);
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j) {
      const int c = g.cell(k, j);
      f.u[3 * c] = alpha * g.z(k) + beta * g.y(j);
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) f.stress[9 * c + 3 * a + b] = sigma(a, b);
    }
  const auto cells = stripes::fit::cells_of(f, g);
  const double gdot = std::hypot(alpha, beta);  // simple shear along the direction (0, beta, alpha)
  int checked = 0;
  for (int k = 1; k + 1 < g.nz; ++k)
    for (int j = 1; j + 1 < g.ny; ++j) {  // the periodic wrap of a linear field is not a gradient
      const auto& c = cells[g.cell(k, j)];
      ASSERT_TRUE(c.valid);
      EXPECT_NEAR(c.gamma_dot, gdot, 1e-12);
      EXPECT_NEAR(c.p, p, 1e-12);
      EXPECT_NEAR(c.mu, mu, 1e-12);
      EXPECT_NEAR(c.I, gdot / std::sqrt(p), 1e-12);
      EXPECT_NEAR(c.misalignment, 0.0, 1e-5);
      ++checked;
    }
  EXPECT_EQ(checked, (g.nz - 2) * (g.ny - 2));
  // A wrong sign of the y-gradient would show: the same field with beta's sign flipped in the
  // stress only is a misaligned stress, and mu drops below the true value.
  Mat3 grad2 = grad;
  grad2(0, 1) = -beta;
  const Mat3 sigma2 = stripes::rheology::mu_i_stress(mu, p, stripes::rheology::strain_rate(grad2));
  for (int c = 0; c < g.cells(); ++c)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) f.stress[9 * c + 3 * a + b] = sigma2(a, b);
  const auto wrong = stripes::fit::cells_of(f, g);
  const auto& w = wrong[g.cell(3, 4)];
  EXPECT_LT(w.mu, mu - 0.05);
  EXPECT_GT(w.misalignment, 10.0);
}

}  // namespace
