#include "stripes/cg/fields.hpp"

#include <array>
#include <cmath>
#include <stdexcept>

namespace stripes::cg {

Grid make_grid(Grid::Coords c, double lx, double ly, double z0, double dz, int nz, double y0, double dy,
               const Kernel& kz, const Kernel& ky) {
  if (!(lx > 0 && ly > 0 && dz > 0 && nz >= 1)) throw std::invalid_argument("cg: grid needs lx, ly, dz > 0 and nz >= 1");
  Grid g;
  g.coords = c, g.lx = lx, g.ly = ly, g.z0 = z0, g.dz = dz, g.nz = nz;
  if (c == Grid::Coords::yz) {
    if (!(dy > 0)) throw std::invalid_argument("cg: grid needs dy > 0");
    g.ny = std::max(1, static_cast<int>(std::lround(ly / dy)));
    g.dy = ly / g.ny;
    g.y0 = y0;
    if (!(2 * ky.reach() < ly)) throw std::invalid_argument("cg: the y kernel must be narrower than half the box");
  } else {
    g.ny = 1, g.dy = ly, g.y0 = 0;
  }
  (void)kz;
  return g;
}

Accumulator::Accumulator(const Grid& g, const Kernel& kz, const Kernel& ky, long block)
    : coords_(g, kz, ky), kz_(kz), ky_(ky), block_(block) {
  if (block < 1) throw std::invalid_argument("cg: a time block needs at least one sample");
  const std::size_t n = static_cast<std::size_t>(g.cells()) * raw::count;
  sum_.assign(n, 0.0), sq_.assign(n, 0.0), frame_.assign(n, 0.0);
}

void Accumulator::add(const Frame& fr) {
  std::fill(frame_.begin(), frame_.end(), 0.0);
  double* F = frame_.data();
  for (const Grain& g : fr.grains) {
    if (!g.mobile) continue;
    const V3 v = g.v, w = g.w;
    const double m = g.m;
    coords_.point(g.x.y, g.x.z, 1.0, [&](int c, double psi) {
      double* o = F + static_cast<std::size_t>(c) * raw::count;
      const double mp = m * psi;
      o[raw::slot<raw::Density>()] += mp;
      double* p = o + raw::slot<raw::Momentum>();
      p[0] += mp * v.x, p[1] += mp * v.y, p[2] += mp * v.z;
      double* M = o + raw::slot<raw::MomentumFlux>();
      M[0] += mp * v.x * v.x, M[1] += mp * v.y * v.y, M[2] += mp * v.z * v.z;
      M[3] += mp * v.x * v.y, M[4] += mp * v.x * v.z, M[5] += mp * v.y * v.z;
      double* L = o + raw::slot<raw::AngularMomentum>();
      L[0] += mp * w.x, L[1] += mp * w.y, L[2] += mp * w.z;
    });
  }
  const Grid& gd = coords_.grid();
  std::vector<double>& full = full_;
  full.assign(static_cast<std::size_t>(gd.cells()), 0.0);
  for (const Grain& g : fr.grains) {
    if (!g.mobile) continue;
    coords_.above(
        g.x.y, g.x.z, g.m, [&](int c, double w) { F[static_cast<std::size_t>(c) * raw::count + raw::slot<raw::MassAbove>()] += w; },
        [&](int k, int j, double w) { full[gd.cell(k, j)] += w; });
  }
  for (int j = 0; j < gd.ny; ++j) {  // nodes below a grain's reach hold all of its mass
    double acc = 0;
    for (int k = gd.nz - 1; k >= 0; --k) {
      acc += full[gd.cell(k, j)];
      F[static_cast<std::size_t>(gd.cell(k, j)) * raw::count + raw::slot<raw::MassAbove>()] += acc;
    }
  }
  for (const Contact& k : fr.contacts) {
    const double fr_[3] = {k.f.x, k.f.y, k.f.z}, rr[3] = {k.r.x, k.r.y, k.r.z};
    double fxr[9];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) fxr[3 * a + b] = -fr_[a] * rr[b];
    coords_.branch(k.xi, k.r, [&](int c, double psi) {
      double* o = F + static_cast<std::size_t>(c) * raw::count + raw::slot<raw::ContactStress>();
      for (int q = 0; q < 9; ++q) o[q] += psi * fxr[q];
    });
  }
  if (blocks_.empty() || block_n_.back() == block_) blocks_.emplace_back(frame_.size(), 0.0), block_n_.push_back(0);
  std::vector<double>& b = blocks_.back();
  for (std::size_t q = 0; q < frame_.size(); ++q) {
    const double x = frame_[q];
    sum_[q] += x, sq_[q] += x * x, b[q] += x;
  }
  ++block_n_.back();
  ++samples_;
}

Fields derive(const std::vector<double>& sum, long samples, int cells) {
  Fields f;
  f.cells = cells;
  f.phi.assign(cells, 0.0), f.temperature.assign(cells, 0.0), f.mass_above.assign(cells, 0.0);
  f.u.assign(3 * cells, 0.0), f.spin.assign(3 * cells, 0.0);
  f.stress_contact.assign(9 * cells, 0.0), f.stress_kinetic.assign(9 * cells, 0.0), f.stress.assign(9 * cells, 0.0);
  if (samples <= 0) return f;
  for (int c = 0; c < cells; ++c) {
    const CellSums s(sum, c, samples);
    f.phi[c] = s.density();
    f.mass_above[c] = s.mass_above();
    const std::array<double, 3> u = s.velocity(), w = s.spin();
    const std::array<double, 9> kin = s.kinetic_stress(), con = s.contact_stress();
    for (int a = 0; a < 3; ++a) f.u[3 * c + a] = u[a], f.spin[3 * c + a] = w[a];
    for (int q = 0; q < 9; ++q)
      f.stress_kinetic[9 * c + q] = kin[q], f.stress_contact[9 * c + q] = con[q], f.stress[9 * c + q] = kin[q] + con[q];
    f.temperature[c] = s.temperature(kin);
  }
  return f;
}

namespace {
std::vector<double>* members(Fields& f, int q) {
  std::vector<double>* m[8] = {&f.phi,    &f.u,   &f.stress_contact, &f.stress_kinetic,
                               &f.stress, &f.spin, &f.temperature,    &f.mass_above};
  return m[q];
}
}  // namespace

Estimate estimate(const Accumulator& a) {
  Estimate e;
  const int cells = a.grid().cells();
  e.mean = derive(a.sum(), a.samples(), cells);
  e.error = derive(std::vector<double>(a.sum().size(), 0.0), 0, cells);
  e.blocks = static_cast<int>(a.block_sums().size());
  if (e.blocks < 2) return e;
  // weighted spread of the block means about the overall mean
  double wsum = 0, w2 = 0;
  std::vector<Fields> bf;
  for (int b = 0; b < e.blocks; ++b) {
    bf.push_back(derive(a.block_sums()[b], a.block_samples()[b], cells));
    const double w = static_cast<double>(a.block_samples()[b]);
    wsum += w, w2 += w * w;
  }
  const double neff = wsum * wsum / w2;  // effective number of blocks
  for (int q = 0; q < 8; ++q) {
    const std::vector<double>& mean = *members(e.mean, q);
    std::vector<double>& err = *members(e.error, q);
    for (std::size_t i = 0; i < mean.size(); ++i) {
      double v = 0;
      for (int b = 0; b < e.blocks; ++b) {
        const double d = (*members(bf[b], q))[i] - mean[i];
        v += static_cast<double>(a.block_samples()[b]) * d * d;
      }
      err[i] = std::sqrt(v / wsum / (neff - 1.0));
    }
  }
  return e;
}

Balance balance(const Fields& f, const Grid& g, V3 gr, double z_from) {
  Balance b;
  const double gnorm = std::sqrt(gr.x * gr.x + gr.y * gr.y + gr.z * gr.z);
  for (int k = 0; k < g.nz; ++k) {
    if (g.z(k) < z_from) continue;
    double w = 0, sxz = 0, szz = 0;  // y-averages
    for (int j = 0; j < g.ny; ++j) {
      const int c = g.cell(k, j);
      w += f.mass_above[c] / g.ny, sxz += f.stress[9 * c + 2] / g.ny, szz += f.stress[9 * c + 8] / g.ny;
    }
    b.z.push_back(g.z(k)), b.weight.push_back(gnorm * w), b.sxz.push_back(sxz), b.szz.push_back(szz);
    b.rx.push_back(sxz - gr.x * w), b.rz.push_back(szz - gr.z * w);
  }
  return b;
}

double momentum_residual(const Accumulator& a, double z_from) {
  const Balance b = balance(derive(a.sum(), a.samples(), a.grid().cells()), a.grid(), a.gravity, z_from);
  double worst = 0, weight = 0;
  for (std::size_t k = 0; k < b.z.size(); ++k)
    worst = std::max({worst, std::fabs(b.rx[k]), std::fabs(b.rz[k])}), weight = std::max(weight, b.weight[k]);
  return weight > 0 ? worst / weight : 0.0;
}

}  // namespace stripes::cg
