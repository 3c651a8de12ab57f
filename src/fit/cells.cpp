#include "stripes/fit/cells.hpp"

#include <algorithm>
#include <cmath>

#include "stripes/rheology/conventions.hpp"

namespace stripes::fit {

using rheology::Mat3;

std::vector<Cell> cells_of(const cg::Fields& f, const cg::Grid& g) {
  std::vector<Cell> out(static_cast<std::size_t>(g.cells()));
  auto u = [&](int k, int j, int a) { return f.u[3 * g.cell(k, j) + a]; };
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j) {
      Cell& c = out[g.cell(k, j)];
      c.index = g.cell(k, j), c.z = g.z(k), c.y = g.ny > 1 ? g.y(j) : 0.0;
      c.phi = f.phi[c.index];
      if (k == 0 || k == g.nz - 1) continue;
      Mat3 grad = Mat3::Zero();  // (grad u)_ab = d u_a / d x_b
      for (int a = 0; a < 3; ++a) {
        grad(a, 2) = (u(k + 1, j, a) - u(k - 1, j, a)) / (2 * g.dz);
        if (g.ny > 2) grad(a, 1) = (u(k, (j + 1) % g.ny, a) - u(k, (j + g.ny - 1) % g.ny, a)) / (2 * g.dy);
      }
      Mat3 s;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) s(a, b) = f.stress[9 * c.index + 3 * a + b];
      // the symmetric part carries p, tau and mu; evaluated into a temporary: Eigen would read entries of
      // s it has already overwritten (aliasing), and sigma_zx = 0.8, sigma_xz = 0 gave mu 0.3, not 0.4
      s = (0.5 * (s + s.transpose())).eval();
      const Mat3 D = rheology::strain_rate(grad), Dd = rheology::deviator(D), tau = rheology::deviator(s);
      c.p = rheology::pressure(s);
      c.gamma_dot = rheology::gamma_dot(D);
      if (!(c.p > 0 && c.gamma_dot > 0 && c.phi > 0)) continue;
      c.valid = true;
      c.I = rheology::inertial_number(c.gamma_dot, c.p);
      c.I_prl = rheology::prl_inertial_number(D, c.p, c.phi);
      c.mu = rheology::friction(s, D);
      c.mu_prl = rheology::prl_friction(s, D);
      c.n1 = (s(0, 0) - s(2, 2)) / c.p, c.n2 = (s(2, 2) - s(1, 1)) / c.p;
      const double ct = (tau.array() * Dd.array()).sum() / (tau.norm() * Dd.norm());
      c.misalignment = std::acos(std::clamp(ct, -1.0, 1.0)) * 180.0 / 3.14159265358979323846;
    }
  return out;
}

std::vector<int> select_cells(const std::vector<Cell>& c, const cg::Fields& f, const cg::Grid& g, double exclude_base,
                              double exclude_top) {
  std::vector<double> phi(g.nz, 0.0);
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j) phi[k] += f.phi[g.cell(k, j)] / g.ny;
  const double half = 0.5 * *std::max_element(phi.begin(), phi.end());
  int lo = -1, hi = -1;
  for (int k = 0; k < g.nz; ++k)
    if (phi[k] >= half) hi = k, lo = lo < 0 ? k : lo;
  std::vector<int> keep;
  if (lo < 0) return keep;
  for (const Cell& x : c)
    if (x.valid && x.z >= g.z(lo) + exclude_base && x.z <= g.z(hi) - exclude_top) keep.push_back(x.index);
  return keep;
}

}  // namespace stripes::fit
