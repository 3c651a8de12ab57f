#include "sweep.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "stripes/io/options.hpp"
#include "stripes/stability/point_schema.hpp"

namespace stripes::apps {

std::vector<double> spaced_grid(double lo, double hi, int num, bool log) {
  std::vector<double> k(num);
  for (int i = 0; i < num; ++i) {
    const double t = num > 1 ? static_cast<double>(i) / (num - 1) : 0.0;
    k[i] = log ? lo * std::pow(hi / lo, t) : lo + (hi - lo) * t;
  }
  return k;
}

SweepOptions read_sweep(const Context& ctx, const Problem& p) {
  SweepOptions s;
  io::Options o(ctx.comm, "dispersion_", "Dispersion sweep: growth rate vs wavenumber");
  const double kmin = o.real("-k_min", "smallest cross-slope wavenumber k_y [1/d]", 0.01, io::wavenumber(1));
  const double kmax = o.real("-k_max", "largest cross-slope wavenumber k_y [1/d]", 3.0, io::wavenumber(1));
  const PetscInt num = o.integer("-k_num", "number of wavenumbers", 40, io::int_in(1, 100000));
  const std::string spacing = o.choice("-k_spacing", "k-grid spacing", {"log", "linear"}, "log");
  s.kx = o.real("-kx", "downslope wavenumber k_x [1/d] (0: longitudinal rolls)", 0.0, io::wavenumber(0));
  // The verdict needs every finite eigenvalue (the certificate that nothing lies to the right of
  // the leading mode): dense QZ. SLEPc's shift-and-invert sees only eigenvalues near its target.
  o.choice("-solver", "eigensolver of the verdicts: qz (dense LAPACK, the whole finite spectrum)", {"qz"}, "qz");
  read_spectral(o, "dispersion_", p, s.spectral);
  s.modes_k = o.reals("-modes_k", "wavenumbers at which to store the leading eigenmode [1/d] (default: fastest-growing)",
                      {}, io::wavenumber(1));
  o.end();
  if (!(kmax > kmin) && num > 1)
    throw io::InputError("options -dispersion_k_min/-dispersion_k_max: values '" + io::format_number(kmin, 6) + "', '" +
                         io::format_number(kmax, 6) + "' are not ordered; expected k_min < k_max");
  const int n = p.main.model ? p.main.model->column().degree() : 24;
  // The continuous spectrum of model C puts about one eigenvalue per flux point near the target.
  s.slepc.nev = p.physics.kind == model::Kind::compressible ? n + 8 : 8;
  s.k = spaced_grid(kmin, kmax, static_cast<int>(num), spacing == "log");
  return s;
}

namespace {
// A point travels as the doubles of its schema's transported columns (those with a setter, in the
// schema's order; point_schema.hpp): every value reads back bitwise.
std::vector<const stability::PointColumn*> transported() {
  std::vector<const stability::PointColumn*> cols;
  for (const auto& c : stability::point_columns())
    if (c.set) cols.push_back(&c);
  return cols;
}

void pack(const std::vector<const stability::PointColumn*>& cols, const stability::Point& p, double* x) {
  for (std::size_t j = 0; j < cols.size(); ++j) x[j] = cols[j]->get(p);
}

stability::Point unpack(const std::vector<const stability::PointColumn*>& cols, const double* x, double kx, double ky) {
  stability::Point p;
  for (std::size_t j = 0; j < cols.size(); ++j) cols[j]->set(p, x[j]);
  p.kx = kx;  // from the grid, as every rank has it
  p.ky = ky;
  return p;
}
}  // namespace

SweepResult run_sweep(const Context& ctx, const stability::Dispersion& d, const SweepOptions& s) {
  using clk = std::chrono::steady_clock;
  const std::size_t n = s.k.size();
  const auto cols = transported();
  const std::size_t width = cols.size();
  std::vector<double> local(width * n, 0.0), global(width * n, 0.0);
  const auto t0 = clk::now();
  auto last = t0;
  std::size_t done = 0, mine = 0;
  for (std::size_t i = static_cast<std::size_t>(ctx.rank); i < n; i += static_cast<std::size_t>(ctx.size)) ++mine;
  for (std::size_t i = static_cast<std::size_t>(ctx.rank); i < n; i += static_cast<std::size_t>(ctx.size)) {
    pack(cols, d.at(s.kx, s.k[i]), &local[width * i]);
    ++done;
    const auto now = clk::now();
    const double el = std::chrono::duration<double>(now - t0).count();
    if (ctx.rank == 0 && el > 3.0 && std::chrono::duration<double>(now - last).count() > 2.0 && done < mine) {
      std::fprintf(stderr, "sweep: %zu of %zu points on rank 0, %.1f s, ETA %.0f s\n", done, mine, el,
                   el * static_cast<double>(mine - done) / static_cast<double>(done));
      last = now;
    }
  }
  MPI_Allreduce(local.data(), global.data(), static_cast<int>(width * n), MPI_DOUBLE, MPI_SUM, ctx.comm);
  SweepResult r;
  r.seconds = std::chrono::duration<double>(clk::now() - t0).count();
  for (std::size_t i = 0; i < n; ++i) r.points.push_back(unpack(cols, &global[width * i], s.kx, s.k[i]));
  return r;
}

}  // namespace stripes::apps
