#include "stripes/dem/case.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "stripes/dem/setup.hpp"
#include "stripes/io/error.hpp"
#include "stripes/io/memory.hpp"
#include "stripes/io/options.hpp"

namespace stripes::dem {

DemCase read_dem_case(io::Options& o) {
  DemCase c;
  c.box.lx = o.real("-dem_lx", "periodic box length downslope [d]", c.box.lx, io::positive());
  c.box.ly = o.real("-dem_ly", "periodic box width cross-slope [d]", c.box.ly, io::positive());
  c.theta = o.real("-dem_theta", "inclination [deg]", c.theta, io::in_closed(0, 89));
  c.contact.kn = o.real("-dem_kn", "normal stiffness k_n [rho_s g d^2]", c.contact.kn, io::positive());
  c.contact.e = o.real("-dem_e", "grain-grain coefficient of restitution", c.contact.e, io::in_closed(0.01, 1));
  c.contact.kt_ratio = o.real("-dem_kt_ratio", "tangential stiffness k_t / k_n", c.contact.kt_ratio, io::non_negative());
  c.contact.mu = o.real("-dem_mu", "grain friction coefficient mu_p", c.contact.mu, io::non_negative());
  c.contact.gamma_t = o.real("-dem_gamma_t", "tangential damping rate gamma_t [sqrt(g/d)] (0: none)", c.contact.gamma_t,
                             io::non_negative());
  c.contact.dt_fraction =
      o.real("-dem_dt_fraction", "time step / binary collision time", c.contact.dt_fraction, io::in_closed(1e-6, 0.2));
  c.neighbour.skin = o.real("-dem_skin", "Verlet-list skin [d]", c.neighbour.skin, io::in_open(0, 1));
  c.neighbour.streaming = o.flag("-dem_list_streaming",
                                 "keep the list while valid in the mean-flow frame (false: classic skin/2 test only)",
                                 c.neighbour.streaming);
  c.seed = static_cast<std::uint64_t>(o.integer("-dem_seed", "random seed (base pour, flow placement)", 1,
                                                io::int_at_least(0)));
  c.base_layer = o.real("-dem_base_layer", "solid height of the layer poured for the base [d]", c.base_layer,
                        io::in_closed(1, 50));
  c.base_settle = o.real("-dem_base_settle", "settling time of the poured layer [sqrt(d/g)]", c.base_settle,
                         io::positive());
  c.base_keep = o.real("-dem_base_keep", "base = grains with centre below this height [d]", c.base_keep,
                       io::in_open(0.5, 3));
  c.base_file = o.string("-dem_base_file", "base file written by `dem base` (default out/<case>_dem_base.h5)", "");
  c.n = o.integer("-dem_n", "number of flowing grains", c.n, io::int_at_least(1));
  c.t_end = o.real("-dem_t_end", "end time of the run [sqrt(d/g)]", c.t_end, io::positive());
  c.series_dt = o.real("-dem_series_dt", "time-series interval [sqrt(d/g)]", c.series_dt, io::positive());
  c.checkpoint_dt = o.real("-dem_checkpoint_dt", "checkpoint interval [sqrt(d/g)] (0: end and signals only)",
                           c.checkpoint_dt, io::non_negative());
  c.snapshot_dt = o.real("-dem_snapshot_dt", "snapshot interval [sqrt(d/g)] (0: on SIGUSR1 only)", c.snapshot_dt,
                         io::non_negative());
  c.progress = o.real("-dem_progress", "wall seconds between progress lines (0: none)", c.progress,
                      io::non_negative());
  c.overlap_warn = o.real("-dem_overlap_warn", "warn when an overlap exceeds this [d]", c.overlap_warn,
                          io::in_open(0, 1));
  c.overlap_fail = o.real("-dem_overlap_fail", "stop (explosion) when an overlap exceeds this [d]", c.overlap_fail,
                          io::in_open(0, 1));
  c.threads = static_cast<int>(o.integer("-dem_threads", "OpenMP threads (0: OMP_NUM_THREADS or all cores)", 0,
                                         io::int_at_least(0)));
  c.fresh = o.flag("-dem_fresh", "ignore an existing checkpoint and start over", false);
  c.bench_develop = o.real("-dem_bench_develop", "`bench dem`: flow development before timing [sqrt(d/g)]",
                           c.bench_develop, io::non_negative());
  c.bench_steps = o.integer("-dem_bench_steps", "`bench dem`: timed steps per code and core count", c.bench_steps,
                            io::int_at_least(10));
  c.bench_repeat = static_cast<int>(o.integer("-dem_bench_repeat", "`bench dem`: interleaved rounds (best kept)",
                                              c.bench_repeat, io::int_in(1, 20)));
  c.bench_start = o.string("-dem_bench_start", "`bench dem`: a `dem run` output or checkpoint to start from", "");
  c.lammps = o.string("-dem_lammps", "`bench dem`: LAMMPS executable (empty: skip LAMMPS)", c.lammps);
  c.bench_dir = o.string("-dem_bench_dir", "`bench dem`: folder for the LAMMPS deck and data", "");
  if (c.overlap_fail <= c.overlap_warn)
    throw io::InputError("-dem_overlap_fail must exceed -dem_overlap_warn");
  const double rc = 1.0 + c.neighbour.skin;
  if (c.box.lx < 3 * rc || c.box.ly < 3 * rc)
    throw io::InputError("-dem_lx and -dem_ly must be at least 3 (1 + skin) = " + std::to_string(3 * rc));
  return c;
}

void check_fits_memory(long long grains, const std::string& option) {
  if (grains > std::numeric_limits<std::int32_t>::max())
    throw io::InputError(option + ": " + std::to_string(grains) + " grains; at most " +
                         std::to_string(std::numeric_limits<std::int32_t>::max()) + " (32-bit indices)");
  const std::uint64_t need = static_cast<std::uint64_t>(grains) * kBytesPerGrain;
  const std::uint64_t have = io::available_memory();
  if (have > 0 && need > have)
    throw io::InputError(option + ": " + std::to_string(grains) + " grains need about " + std::to_string(need) +
                         " bytes (" + io::format_number(need / 1e9, 3) + " GB at " + std::to_string(kBytesPerGrain) +
                         " per grain); this machine has " + std::to_string(have) + " bytes available");
}

long steps_for(double t, double dt) {
  if (t <= 0) return 0;
  return std::max(1L, std::lround(t / dt));
}

std::vector<V3> pour_base(const DemCase& c, double* ke_end) {
  System s(c.contact, c.box, c.neighbour);
  s.set_theta(0.0);
  s.set_wall(true, 0.0);
  Rng rng(c.seed * 2654435761ULL + 17);
  const auto n = static_cast<std::size_t>(std::ceil(c.base_layer * c.box.lx * c.box.ly / kMass));
  add_lattice(s, n, 0.0, 1.1, 0.04, 0.2, rng);
  s.setup();
  s.run(steps_for(c.base_settle, s.derived().dt));
  if (ke_end) *ke_end = s.kinetic_energy() / n;
  std::vector<V3> base;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.x()[i].z < c.base_keep) base.push_back(s.x()[i]);
  return base;
}

long count_holes(const std::vector<V3>& base, const Box& box) {
  const int bx = std::max(1, static_cast<int>(box.lx)), by = std::max(1, static_cast<int>(box.ly));
  const double cx = box.lx / bx, cy = box.ly / by;
  std::vector<std::vector<int>> bins(bx * by);
  for (std::size_t i = 0; i < base.size(); ++i) {
    const int ix = std::clamp(static_cast<int>(base[i].x / cx), 0, bx - 1);
    const int iy = std::clamp(static_cast<int>(base[i].y / cy), 0, by - 1);
    bins[iy * bx + ix].push_back(static_cast<int>(i));
  }
  long holes = 0;
  const int gx = static_cast<int>(box.lx / 0.1), gy = static_cast<int>(box.ly / 0.1);
  for (int a = 0; a < gx; ++a)
    for (int b = 0; b < gy; ++b) {
      const double px = (a + 0.5) * box.lx / gx, py = (b + 0.5) * box.ly / gy;
      const int ix = std::min(static_cast<int>(px / cx), bx - 1), iy = std::min(static_cast<int>(py / cy), by - 1);
      bool covered = false;
      for (int dy = -1; dy <= 1 && !covered; ++dy)
        for (int dx = -1; dx <= 1 && !covered; ++dx)
          for (int i : bins[((iy + dy + by) % by) * bx + (ix + dx + bx) % bx]) {
            double ddx = px - base[i].x, ddy = py - base[i].y;
            ddx -= box.lx * std::round(ddx / box.lx);
            ddy -= box.ly * std::round(ddy / box.ly);
            if (ddx * ddx + ddy * ddy < 1.0) {
              covered = true;
              break;
            }
          }
      holes += !covered;
    }
  return holes;
}

double place_flow(System& s, const std::vector<V3>& base, long n, std::uint64_t seed) {
  double zb = 0, zmax = 0;
  for (const V3& p : base) s.add(p, {}, true), zb += p.z, zmax = std::max(zmax, p.z);
  zb = base.empty() ? 0.0 : zb / base.size();
  Rng rng(seed * 0x9E3779B97F4A7C15ULL + 101);
  add_lattice(s, static_cast<std::size_t>(n), zmax + 0.55, 1.1, 0.04, 0.1, rng);
  return zb + 0.5;
}

}  // namespace stripes::dem
