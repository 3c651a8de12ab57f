// stripes dem base <case>: pour and settle a thick layer, keep its bottom layer frozen as the base.
// stripes dem run <case>:  N grains above that base at theta: time series, checkpoints, resume.
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "command.hpp"
#include "stripes/cg/dem_observer.hpp"
#include "stripes/dem/case.hpp"
#include "stripes/dem/run.hpp"
#include "stripes/io/h5.hpp"
#include "stripes/io/options.hpp"

namespace stripes::apps {
namespace {

std::string stem_of(const Context& ctx) {
  return ctx.case_file.empty() ? "stripes" : std::filesystem::path(ctx.case_file).stem().string();
}

std::string default_base_file(const Context& ctx) { return "out/" + stem_of(ctx) + "_dem_base.h5"; }

std::string with_suffix(const std::string& path, const std::string& suffix) {
  std::string p = path;
  if (p.size() > 3 && p.compare(p.size() - 3, 3, ".h5") == 0) p.resize(p.size() - 3);
  return p + suffix;
}

dem::DemCase read_case(Context& ctx) {
  io::Options o(ctx.comm, "dem_", "DEM (stripes dem base / dem run / bench dem)");
  dem::DemCase c = dem::read_dem_case(o);
  o.end();
  if (c.base_file.empty()) c.base_file = default_base_file(ctx);
  if (c.threads > 0) omp_set_num_threads(c.threads);
  return c;
}

// The frozen base of `dem run`: a file written by `dem base` for this box, refused in one line when
// it is missing, not HDF5, damaged, or holds no usable base.
std::vector<dem::V3> read_base(const std::string& path, const dem::DemCase& c) {
  const std::string expected = "; expected a base file written by `stripes dem base <case>` (-dem_base_file)";
  if (!std::filesystem::exists(path))
    throw io::InputError("base file '" + path + "' does not exist: run `stripes dem base <case>` first (or set -dem_base_file)");
  std::vector<double> x;
  double lx = 0, ly = 0;
  std::vector<std::size_t> shape;
  try {
    io::H5File f(path, io::H5File::Mode::read);
    if (!f.exists("/base/x")) throw io::InputError("'" + path + "' holds no /base/x");
    lx = f.read_attr_double("/base", "lx"), ly = f.read_attr_double("/base", "ly");
    shape = f.shape("/base/x");
    x = f.read_doubles("/base/x");
  } catch (const io::InputError& e) {
    throw io::InputError(std::string("option -dem_base_file: ") + e.what() + expected);
  }
  if (shape.size() != 2 || shape[1] != 3 || shape[0] == 0)
    throw io::InputError("option -dem_base_file: /base/x of '" + path + "' is not a list of grain centres (n x 3)" + expected);
  for (double v : x)
    if (!std::isfinite(v)) throw io::InputError("option -dem_base_file: '" + path + "' holds a non-finite position" + expected);
  if (lx != c.box.lx || ly != c.box.ly)
    throw io::InputError("base file '" + path + "' is for a box " + std::to_string(lx) + " x " + std::to_string(ly) +
                         ", the case has " + std::to_string(c.box.lx) + " x " + std::to_string(c.box.ly));
  std::vector<dem::V3> b(x.size() / 3);
  for (std::size_t i = 0; i < b.size(); ++i) b[i] = {x[3 * i], x[3 * i + 1], x[3 * i + 2]};
  return b;
}

// A number as the checkpoint's identity records it: every bit.
std::string exact(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// The base as the trajectory sees it: its grains, bit for bit (FNV-1a of the positions), wherever
// the file lies now.
std::string base_identity(const std::vector<dem::V3>& base) {
  std::uint64_t h = 1469598103934665603ULL;
  for (const dem::V3& p : base)
    for (double v : {p.x, p.y, p.z}) {
      unsigned char bytes[sizeof v];
      std::memcpy(bytes, &v, sizeof v);
      for (unsigned char b : bytes) h = (h ^ b) * 1099511628211ULL;
    }
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%zu grains, fnv1a %016llx)", base.size(), static_cast<unsigned long long>(h));
  return buf;
}

// Every option the trajectory, its series or its coarse-grained sums depend on.
std::vector<std::pair<std::string, std::string>> run_identity(const dem::DemCase& c, const cg::Spec& g,
                                                              const std::vector<dem::V3>& base) {
  return {{"-dem_n", std::to_string(c.n)},
          {"-dem_seed", std::to_string(c.seed)},
          {"-dem_base_file", base_identity(base)},
          {"-dem_lx", exact(c.box.lx)},
          {"-dem_ly", exact(c.box.ly)},
          {"-dem_theta", exact(c.theta)},
          {"-dem_kn", exact(c.contact.kn)},
          {"-dem_e", exact(c.contact.e)},
          {"-dem_kt_ratio", exact(c.contact.kt_ratio)},
          {"-dem_mu", exact(c.contact.mu)},
          {"-dem_gamma_t", exact(c.contact.gamma_t)},
          {"-dem_dt_fraction", exact(c.contact.dt_fraction)},
          {"-dem_skin", exact(c.neighbour.skin)},
          {"-dem_list_streaming", c.neighbour.streaming ? "true" : "false"},
          {"-dem_series_dt", exact(c.series_dt)},
          {"-cg_every", std::to_string(g.every)},
          {"-cg_coordinates", g.coords == cg::Grid::Coords::z ? "z" : "yz"},
          {"-cg_kernel", g.kernel},
          {"-cg_dz", exact(g.dz)},
          {"-cg_z_min", exact(g.z_min)},
          {"-cg_z_max", exact(g.z_max)},
          {"-cg_dy", exact(g.dy)},
          {"-cg_y0", exact(g.y0)},
          {"-cg_width_z", exact(g.width_z)},
          {"-cg_width_y", exact(g.width_y)},
          {"-cg_block_dt", exact(g.block_dt)},
          {"-cg_t_start", exact(g.t_start)}};
}

int base_fn(Context& ctx) {
  dem::DemCase c = read_case(ctx);
  ctx.check_options(false);
  if (ctx.help || ctx.rank != 0) return 0;
  const long long poured = static_cast<long long>(std::ceil(c.base_layer * c.box.lx * c.box.ly / dem::kMass));
  dem::check_fits_memory(poured, "-dem_base_layer x -dem_lx x -dem_ly");
  const dem::Derived d = dem::derive(c.contact);
  std::printf("dem base: box %.4g x %.4g, pour %.3g d of solid (%ld grains), settle %.3g (%ld steps of dt = %.4g)\n",
              c.box.lx, c.box.ly, c.base_layer,
              static_cast<long>(std::ceil(c.base_layer * c.box.lx * c.box.ly / dem::kMass)), c.base_settle,
              dem::steps_for(c.base_settle, d.dt), d.dt);
  std::fflush(stdout);
  double ke = 0;
  const std::vector<dem::V3> base = dem::pour_base(c, &ke);
  const double coverage = base.size() / (c.box.lx * c.box.ly);
  std::printf("dem base: kept %zu grains below z = %.3g (%.3f per d^2; hexagonal monolayer 1.155), KE/N at end %.2e\n",
              base.size(), c.base_keep, coverage, ke);
  const long holes = dem::count_holes(base, c.box);
  if (holes > 0)
    throw io::InputError("the base has holes a grain can fall through (" + std::to_string(holes) +
                         " points of a 0.1 d grid): raise -dem_base_keep (now " + std::to_string(c.base_keep) + ")");
  if (ke > 1e-3) std::fprintf(stderr, "dem base: warning: layer not settled (KE/N = %.2e): raise -dem_base_settle\n", ke);
  std::vector<double> x;
  double zmax = 0, zmean = 0;
  for (const auto& p : base) x.insert(x.end(), {p.x, p.y, p.z}), zmax = std::max(zmax, p.z), zmean += p.z;
  zmean /= std::max<std::size_t>(1, base.size());
  io::H5File f(ctx.output_path, io::H5File::Mode::create);
  io::write_provenance(f, {ctx.command, ctx.case_file});
  f.group("/base");
  f.write("/base/x", x, "d", "centres of the frozen base grains (diameter 1)", base.size(), 3);
  f.attr("/base", "lx", c.box.lx);
  f.attr("/base", "ly", c.box.ly);
  f.attr("/base", "seed", static_cast<long long>(c.seed));
  f.attr("/base", "z_mean", zmean);
  f.attr("/base", "z_max", zmax);
  f.attr("/base", "coverage", coverage);
  f.attr("/base", "settle_ke_per_grain", ke);
  f.attr("/base", "keep_below", c.base_keep);
  f.commit();
  std::printf("wrote %s\n", ctx.output_path.c_str());
  return 0;
}

void write_output(const std::string& path, const dem::System& s, const dem::Series& series, const Context& ctx,
                  double z_base, const cg::DemObserver* cgo) {
  io::H5File f(path, io::H5File::Mode::create);
  io::write_provenance(f, {ctx.command, ctx.case_file});
  dem::write_series(f, series);
  std::vector<double> x, v, w;
  for (std::size_t i = 0; i < s.size(); ++i) {
    x.insert(x.end(), {s.x()[i].x, s.x()[i].y, s.x()[i].z});
    v.insert(v.end(), {s.v()[i].x, s.v()[i].y, s.v()[i].z});
    w.insert(w.end(), {s.w()[i].x, s.w()[i].y, s.w()[i].z});
  }
  f.group("/final");
  f.write("/final/x", x, "d", "positions at the end", s.size(), 3);
  f.write("/final/v", v, "sqrt(g d)", "velocities at the end", s.size(), 3);
  f.write("/final/w", w, "sqrt(g/d)", "angular velocities at the end", s.size(), 3);
  f.write("/final/tag", std::vector<long long>(s.tag().begin(), s.tag().end()), "1", "grain identity");
  f.write("/final/frozen", std::vector<long long>(s.frozen().begin(), s.frozen().end()), "1", "1: base grain");
  f.attr("/final", "time", s.time());
  f.attr("/final", "step", static_cast<long long>(s.step_count()));
  f.attr("/final", "z_base", z_base);
  f.attr("/final", "dt", s.derived().dt);
  f.attr("/final", "tc", s.derived().tc);
  if (cgo) cg::write_fields(f, "/cg", cgo->accumulator());
  f.commit();
}

void refuse_base_as_output(const Context& ctx, const dem::DemCase& c) {
  std::error_code e1, e2;
  const auto out = std::filesystem::weakly_canonical(ctx.output_path, e1), in = std::filesystem::weakly_canonical(c.base_file, e2);
  if (!e1 && !e2 && out == in)
    throw io::InputError("option -output: value '" + ctx.output_path + "' is the base file (-dem_base_file); expected another path");
}

dem::RunConfig run_config(const Context& ctx, const dem::DemCase& c, const cg::Spec& spec, const std::vector<dem::V3>& base,
                          const dem::Derived& d, double z_base) {
  dem::RunConfig cfg;
  cfg.end_step = dem::steps_for(c.t_end, d.dt);
  cfg.series_every = dem::steps_for(c.series_dt, d.dt);
  cfg.checkpoint_every = dem::steps_for(c.checkpoint_dt, d.dt);
  cfg.snapshot_every = dem::steps_for(c.snapshot_dt, d.dt);
  cfg.progress_seconds = c.progress;
  cfg.overlap_warn = c.overlap_warn;
  cfg.overlap_fail = c.overlap_fail;
  cfg.z_base = z_base;
  cfg.checkpoint_path = with_suffix(ctx.output_path, "_checkpoint.h5");
  cfg.snapshot_prefix = with_suffix(ctx.output_path, "_snapshot");
  cfg.provenance_command = ctx.command;
  cfg.provenance_case = ctx.case_file;
  cfg.threads = omp_get_max_threads();
  cfg.identity = run_identity(c, spec, base);
  return cfg;
}

// The coarse-graining during the run (none where -cg_every is 0).
std::unique_ptr<cg::DemObserver> cg_observer(const cg::Spec& spec, const dem::DemCase& c, const dem::System& s, double z_base) {
  if (spec.every <= 0) return nullptr;
  const dem::Derived& d = s.derived();
  // default top: well above a layer of the case's grains at packing 0.5
  const double z_max = spec.z_max != 0 ? spec.z_max : z_base + 2.0 + c.n * dem::kMass / (0.5 * c.box.lx * c.box.ly);
  return std::make_unique<cg::DemObserver>(
      cg::make_accumulator(spec, c.box.lx, c.box.ly, z_max, spec.every * d.dt, s.gravity()), spec.every,
      dem::steps_for(spec.t_start, d.dt));
}

void print_run_start(const dem::System& s, const dem::DemCase& c, const std::vector<dem::V3>& base, const dem::RunConfig& cfg,
                     bool resumed) {
  const dem::Derived& d = s.derived();
  std::printf("dem run: %zu grains (%zu base), box %.4g x %.4g, theta %.3g deg; k_n %.4g, e %.3g (base %.4f), mu %.3g, "
              "k_t/k_n %.4g, gamma_t %.4g; t_c %.5g, dt %.5g; skin %.3g; %d threads\n",
              s.size(), base.size(), c.box.lx, c.box.ly, c.theta, c.contact.kn, c.contact.e, d.e_base, c.contact.mu,
              c.contact.kt_ratio, c.contact.gamma_t, d.tc, d.dt, c.neighbour.skin, cfg.threads);
  if (resumed) {
    std::printf("dem run: resuming from %s at step %ld (t = %.4f)\n", cfg.checkpoint_path.c_str(), s.step_count(),
                s.time());
  }
  std::fflush(stdout);
}

void print_run_end(const Context& ctx, const dem::System& s, const std::vector<dem::V3>& base, const cg::DemObserver* cgo,
                   double z_base) {
  if (cgo) {
    // the balance with the flowing grains' weight holds where no base grain is within reach
    double base_top = -1e300;
    for (const auto& p : base) base_top = std::max(base_top, p.z);
    const cg::Accumulator& a = cgo->accumulator();
    std::printf("dem run: coarse-grained %ld samples in %zu blocks; momentum balance: max |residual| / weight = %.3g\n",
                a.samples(), a.block_sums().size(), cg::momentum_residual(a, base_top + a.kernel_z().reach()));
  }
  const dem::Sample m = dem::measure(s, z_base);
  std::printf("dem run: done at t = %.4f: KE/N %.5g, u %.5g, h %.4g, phi %.4f, max overlap %.3e\nwrote %s\n",
              s.time(), m.ke, m.ux, m.height, m.phi, m.max_overlap, ctx.output_path.c_str());
}

int run_fn(Context& ctx) {
  dem::DemCase c = read_case(ctx);
  io::Options co(ctx.comm, "cg_", "Coarse-graining during the run (docs/cg.md)");
  const cg::Spec spec = cg::read_spec(co);
  co.end();
  ctx.check_options(false);
  if (ctx.help || ctx.rank != 0) return 0;
  refuse_base_as_output(ctx, c);
  dem::install_snapshot_handler();
  const std::vector<dem::V3> base = read_base(c.base_file, c);
  dem::check_fits_memory(static_cast<long long>(base.size()) + c.n, "-dem_n");
  dem::System s(c.contact, c.box, c.neighbour);
  s.set_theta(c.theta);
  const double z_base = dem::place_flow(s, base, c.n, c.seed);
  dem::RunConfig cfg = run_config(ctx, c, spec, base, s.derived(), z_base);
  dem::Series series;
  std::vector<dem::Observer*> observers;
  std::unique_ptr<cg::DemObserver> cgo = cg_observer(spec, c, s, z_base);
  if (cgo) observers.push_back(cgo.get());
  bool resumed = false;
  if (!c.fresh) resumed = dem::read_checkpoint(cfg.checkpoint_path, cfg, s, series, observers, nullptr);
  if (!resumed) s.setup();
  print_run_start(s, c, base, cfg, resumed);
  dem::install_stop_handlers();  // from here a signal means "checkpoint and stop"; before, nothing was lost
  const dem::RunResult r = dem::run_loop(s, cfg, series, observers);
  if (r.end == dem::RunResult::End::explosion) {
    std::fprintf(stderr, "stripes: error: dem run stopped: %s; the last good checkpoint is %s\n", r.message.c_str(),
                 std::filesystem::exists(cfg.checkpoint_path) ? cfg.checkpoint_path.c_str() : "(none yet)");
    return 1;
  }
  if (r.end == dem::RunResult::End::signal) {
    std::printf("dem run: %s (%s); run the same command again to resume\n", r.message.c_str(),
                cfg.checkpoint_path.c_str());
    return 0;
  }
  dem::write_checkpoint(cfg.checkpoint_path, s, series, observers, cfg);
  write_output(ctx.output_path, s, series, ctx, z_base, cgo.get());
  print_run_end(ctx, s, base, cgo.get(), z_base);
  return 0;
}

const Command reg_base{"dem base", "DEM: pour and settle a layer; its frozen bottom layer is the rough base", &base_fn,
                       {"dem_"}};
const Command reg_run{"dem run", "DEM: chute flow over the base at theta (checkpointed, resumable)", &run_fn,
                      {"dem_", "cg_"}};

}  // namespace
}  // namespace stripes::apps
