#include "stripes/dem/run.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <stdexcept>

#include "stripes/io/error.hpp"
#include "stripes/io/h5.hpp"
#include "stripes/io/signals.hpp"

namespace stripes::dem {

volatile std::sig_atomic_t g_stop_requested = 0, g_snapshot_requested = 0;

namespace {

extern "C" void on_snapshot(int) { g_snapshot_requested = 1; }

std::vector<double> flat(const std::vector<V3>& a) {
  std::vector<double> o(3 * a.size());
  for (std::size_t i = 0; i < a.size(); ++i) o[3 * i] = a[i].x, o[3 * i + 1] = a[i].y, o[3 * i + 2] = a[i].z;
  return o;
}
std::vector<V3> unflat(const std::vector<double>& o) {
  if (o.size() % 3) throw std::runtime_error("dem: checkpoint vector field of wrong shape");
  std::vector<V3> a(o.size() / 3);
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = {o[3 * i], o[3 * i + 1], o[3 * i + 2]};
  return a;
}

void read_series(const io::H5File& f, Series& series) {
  series.rows.clear();
  if (!f.exists("/series/t")) return;
  const char* names[8] = {"t", "kinetic_energy", "ux", "uy", "uz", "flow_height", "packing_fraction", "max_overlap"};
  std::vector<double> c[8];
  for (int k = 0; k < 8; ++k) c[k] = f.read_doubles(std::string("/series/") + names[k]);
  for (std::size_t i = 0; i < c[0].size(); ++i)
    series.rows.push_back({c[0][i], c[1][i], c[2][i], c[3][i], c[4][i], c[5][i], c[6][i], c[7][i]});
}

void write_params(io::H5File& f, const System& s) {
  const ContactParams& c = s.contact();
  const Derived& d = s.derived();
  f.group("/params");
  f.attr("/params", "kn", c.kn);
  f.attr("/params", "e", c.e);
  f.attr("/params", "kt_ratio", c.kt_ratio);
  f.attr("/params", "mu", c.mu);
  f.attr("/params", "gamma_t", c.gamma_t);
  f.attr("/params", "dt_fraction", c.dt_fraction);
  f.attr("/params", "dt", d.dt);
  f.attr("/params", "tc", d.tc);
  f.attr("/params", "gamma_n", d.gamma_n);
  f.attr("/params", "e_base", d.e_base);
  f.attr("/params", "lx", s.box().lx);
  f.attr("/params", "ly", s.box().ly);
  f.attr("/params", "skin", s.neighbour().skin);
  f.attr("/params", "list_streaming", static_cast<long long>(s.neighbour().streaming));
  f.attr("/params", "gx", s.gravity().x);
  f.attr("/params", "gy", s.gravity().y);
  f.attr("/params", "gz", s.gravity().z);
}

// Whatever made the trajectory (cfg.identity: option -> value) is stored with the checkpoint and
// must be the same to resume it: a checkpoint of another case would otherwise continue silently.
void write_identity(io::H5File& f, const RunConfig& cfg) {
  f.attr("/", "checkpoint_format", kCheckpointFormat);
  f.group("/identity");
  for (const auto& [option, value] : cfg.identity) f.attr("/identity", option.substr(1), value);
}

void check_identity(const io::H5File& f, const RunConfig& cfg, const std::string& path) {
  const std::string again = "; resume with the same value, pass -dem_fresh to start over (replacing the checkpoint) or choose another -output";
  long long format = 1;
  if (f.has_attr("/", "checkpoint_format")) format = f.read_attr_integer("/", "checkpoint_format");
  if (format != kCheckpointFormat)
    throw io::InputError("checkpoint '" + path + "' has format " + std::to_string(format) + ", this stripes resumes format " +
                         std::to_string(kCheckpointFormat) + " only; pass -dem_fresh to start over (replacing the checkpoint)");
  for (const auto& [option, value] : cfg.identity) {
    const std::string name = option.substr(1);
    const std::string then = f.has_attr("/identity", name) ? f.read_attr_string("/identity", name) : "(not recorded)";
    if (then != value)
      throw io::InputError("checkpoint '" + path + "' was written with " + option + " " + then + ", this run has " +
                           option + " " + value + again);
  }
}

}  // namespace

void write_series(io::H5File& f, const Series& series) {
  const std::size_t n = series.rows.size();
  std::vector<double> c[8];
  for (auto& v : c) v.reserve(n);
  for (const Sample& r : series.rows) {
    const double row[8] = {r.t, r.ke, r.ux, r.uy, r.uz, r.height, r.phi, r.max_overlap};
    for (int k = 0; k < 8; ++k) c[k].push_back(row[k]);
  }
  f.group("/series");
  f.write("/series/t", c[0], "sqrt(d/g)", "simulated time");
  f.write("/series/kinetic_energy", c[1], "m g d", "kinetic energy per flowing grain (translation + rotation)");
  f.write("/series/ux", c[2], "sqrt(g d)", "mean downslope velocity of the flowing grains");
  f.write("/series/uy", c[3], "sqrt(g d)", "mean cross-slope velocity");
  f.write("/series/uz", c[4], "sqrt(g d)", "mean velocity normal to the base");
  f.write("/series/flow_height", c[5], "d", "2 (z_cm - z_base): flow height of a uniform layer");
  f.write("/series/packing_fraction", c[6], "1", "N (pi/6) / (Lx Ly h)");
  f.write("/series/max_overlap", c[7], "d", "largest overlap at the sampled step");
}

void install_snapshot_handler() { std::signal(SIGUSR1, on_snapshot); }

void install_stop_handlers() { io::catch_stop_signals(&g_stop_requested); }

Sample measure(const System& s, double z_base) {
  Sample r{};
  r.t = s.time();
  std::size_t n = 0;
  double zc = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.frozen()[i]) continue;
    ++n;
    const V3 &v = s.v()[i], &w = s.w()[i];
    r.ke += 0.5 * kMass * (v.x * v.x + v.y * v.y + v.z * v.z) + 0.5 * kInertia * (w.x * w.x + w.y * w.y + w.z * w.z);
    r.ux += v.x, r.uy += v.y, r.uz += v.z;
    zc += s.x()[i].z;
  }
  if (n) {
    r.ke /= n, r.ux /= n, r.uy /= n, r.uz /= n;
    r.height = 2.0 * (zc / n - z_base);
    r.phi = r.height > 0 ? n * kMass / (s.box().lx * s.box().ly * r.height) : 0.0;
  }
  r.max_overlap = s.max_overlap();
  return r;
}

void write_checkpoint(const std::string& path, const System& s, const Series& series,
                      const std::vector<Observer*>& observers, const RunConfig& cfg) {
  io::H5File f(path, io::H5File::Mode::create);
  if (!cfg.provenance_command.empty()) io::write_provenance(f, {cfg.provenance_command, cfg.provenance_case});
  write_params(f, s);
  write_identity(f, cfg);
  const System::State st = s.state();
  f.group("/state");
  f.attr("/state", "max_overlap", st.max_overlap);
  f.write("/state/counters", std::vector<long long>{st.step, st.rebuilds, cfg.threads, st.build_step}, "1",
          "step, neighbour-list rebuilds, OpenMP threads of the run that wrote it, step of the last build");
  f.write("/state/stream", flat(st.stream), "sqrt(g d)", "mean flow per cell layer at the last build (rebuild test)",
          st.stream.size(), 3);
  f.write("/state/x", flat(st.x), "d", "positions (array order)", st.x.size(), 3);
  f.write("/state/v", flat(st.v), "sqrt(g d)", "velocities", st.v.size(), 3);
  f.write("/state/w", flat(st.w), "sqrt(g/d)", "angular velocities", st.w.size(), 3);
  f.write("/state/f", flat(st.f), "m g", "forces of the last evaluation", st.f.size(), 3);
  f.write("/state/torque", flat(st.t), "m g d", "torques of the last evaluation", st.t.size(), 3);
  f.write("/state/xref", flat(st.xref), "d", "positions at the last neighbour-list build", st.xref.size(), 3);
  f.write("/state/tag", std::vector<long long>(st.tag.begin(), st.tag.end()), "1", "grain identity");
  f.write("/state/frozen", std::vector<long long>(st.frozen.begin(), st.frozen.end()), "1", "1: base grain");
  std::vector<long long> pr(2 * st.pairs.size());
  for (std::size_t k = 0; k < st.pairs.size(); ++k) pr[2 * k] = st.pairs[k].i, pr[2 * k + 1] = st.pairs[k].j;
  f.write("/state/pairs", pr, "1", "neighbour list (i, j) flattened, for verification");
  f.write("/state/shear", flat(st.shear), "d", "tangential springs, in neighbour-list order", st.shear.size(), 3);
  write_series(f, series);
  f.group("/observers");
  for (const Observer* o : observers) {
    f.group("/observers/" + o->name());
    o->save(f, "/observers/" + o->name());
  }
  f.commit();
}

bool read_checkpoint(const std::string& path, const RunConfig& cfg, System& s, Series& series,
                     const std::vector<Observer*>& observers, int* threads_written) {
  if (!std::filesystem::exists(path)) return false;
  const std::string fresh = "; pass -dem_fresh to start over (replacing the checkpoint)";
  std::unique_ptr<io::H5File> file;
  try {
    file = std::make_unique<io::H5File>(path, io::H5File::Mode::read);
  } catch (const io::InputError& e) {
    throw io::InputError("checkpoint '" + path + "' is corrupt or not a checkpoint (" + e.what() + ")" + fresh);
  }
  const io::H5File& f = *file;
  check_identity(f, cfg, path);
  try {
    System::State st;
    const auto counters = f.read_integers("/state/counters");
    if (counters.size() != 4) throw std::runtime_error("/state/counters has " + std::to_string(counters.size()) + " entries, not 4");
    st.step = counters[0];
    st.rebuilds = counters[1];
    st.build_step = counters[3];
    st.max_overlap = f.read_attr_double("/state", "max_overlap");
    st.stream = unflat(f.read_doubles("/state/stream"));
    if (threads_written) *threads_written = static_cast<int>(counters[2]);
    st.x = unflat(f.read_doubles("/state/x"));
    st.v = unflat(f.read_doubles("/state/v"));
    st.w = unflat(f.read_doubles("/state/w"));
    st.f = unflat(f.read_doubles("/state/f"));
    st.t = unflat(f.read_doubles("/state/torque"));
    st.xref = unflat(f.read_doubles("/state/xref"));
    for (long long t : f.read_integers("/state/tag")) st.tag.push_back(t);
    for (long long t : f.read_integers("/state/frozen")) st.frozen.push_back(static_cast<std::uint8_t>(t));
    const auto pr = f.read_integers("/state/pairs");
    for (std::size_t k = 0; k + 1 < pr.size(); k += 2)
      st.pairs.push_back({static_cast<std::int32_t>(pr[k]), static_cast<std::int32_t>(pr[k + 1])});
    st.shear = unflat(f.read_doubles("/state/shear"));
    s.restore(st);
    read_series(f, series);
    for (Observer* o : observers)
      if (f.exists("/observers/" + o->name())) o->load(f, "/observers/" + o->name());
  } catch (const std::runtime_error& e) {  // io::InputError from the file, or an inconsistent state
    throw io::InputError("checkpoint '" + path + "' is corrupt (" + e.what() + ")" + fresh);
  }
  return true;
}

void write_snapshot(const std::string& path, const System& s, const RunConfig& cfg) {
  io::H5File f(path, io::H5File::Mode::create);
  if (!cfg.provenance_command.empty()) io::write_provenance(f, {cfg.provenance_command, cfg.provenance_case});
  write_params(f, s);
  f.attr("/", "time", s.time());
  f.attr("/", "step", static_cast<long long>(s.step_count()));
  f.write("/x", flat(s.x()), "d", "positions (x downslope, y cross-slope, z normal to the base)", s.size(), 3);
  f.write("/v", flat(s.v()), "sqrt(g d)", "velocities", s.size(), 3);
  f.write("/w", flat(s.w()), "sqrt(g/d)", "angular velocities", s.size(), 3);
  f.write("/tag", std::vector<long long>(s.tag().begin(), s.tag().end()), "1", "grain identity");
  f.write("/frozen", std::vector<long long>(s.frozen().begin(), s.frozen().end()), "1", "1: base grain");
  f.commit();
}

RunResult run_loop(System& s, const RunConfig& cfg, Series& series, const std::vector<Observer*>& observers) {
  using clock = std::chrono::steady_clock;
  // Pair forces are stored only in the step that ends at a sampling step of an observer that
  // needs them (chunks end one step before such a sample): the other steps run as without observers.
  auto forces_due = [&](long k) {  // does the step to k need the pair forces?
    for (const Observer* o : observers)
      if (o->needs_pair_forces() && k % o->every() == 0) return true;
    return false;
  };
  const long start = s.step_count();
  const auto t0 = clock::now();
  auto last_progress = t0;
  double warned = cfg.overlap_warn;
  RunResult res;
  auto snapshot = [&] {
    if (cfg.snapshot_prefix.empty()) return;
    char buf[64];
    std::snprintf(buf, sizeof buf, "_%09ld.h5", s.step_count());
    write_snapshot(cfg.snapshot_prefix + buf, s, cfg);
  };
  // Steps run in chunks up to the next step where anything is due (a sample, a checkpoint, the
  // health scan every 10 steps): System::run fuses the steps of a chunk.
  auto next_due = [&](long k) {
    auto up = [k](long every) { return every > 0 ? (k / every + 1) * every : std::numeric_limits<long>::max(); };
    long next = std::min(up(10), cfg.end_step);
    for (const Observer* o : observers) {
      next = std::min(next, up(o->every()));
      if (o->needs_pair_forces() && up(o->every()) - 1 > k) next = std::min(next, up(o->every()) - 1);
    }
    next = std::min({next, up(cfg.series_every), up(cfg.snapshot_every), up(cfg.checkpoint_every)});
    return next;
  };
  while (s.step_count() < cfg.end_step) {
    const long k0 = s.step_count(), k1 = next_due(k0);
    s.set_keep_pair_forces(k1 == k0 + 1 && forces_due(k1));
    s.run(k1 - k0);
    const long k = s.step_count();
    // explosion detection: the largest overlap of every step (computed anyway), a full scan every
    // 10 steps (chunks end on multiples of 10)
    if (s.peak_overlap() > cfg.overlap_fail || !std::isfinite(s.peak_overlap())) {
      const std::string what = s.check_health(cfg.overlap_fail, cfg.z_base - 2.0);
      char buf[160];
      std::snprintf(buf, sizeof buf, "overlap %.4f d exceeded %.4f d between steps %ld and %ld", s.peak_overlap(),
                    cfg.overlap_fail, k0, k);
      return {RunResult::End::explosion, what.empty() ? std::string(buf) : what, k};
    }
    if (s.peak_overlap() > warned) {
      std::fprintf(stderr, "dem run: warning: overlap %.4f d exceeds %.3f d at t = %.4f (stiffness too low?)\n",
                   s.peak_overlap(), cfg.overlap_warn, s.time());
      warned = std::max(warned * 1.5, s.peak_overlap());
    }
    if (k % 10 == 0) {
      const std::string what = s.check_health(cfg.overlap_fail, cfg.z_base - 2.0);
      if (!what.empty()) return {RunResult::End::explosion, what, k};
    }
    for (Observer* o : observers)
      if (k % o->every() == 0) o->sample(s);
    if (cfg.series_every > 0 && k % cfg.series_every == 0) series.rows.push_back(measure(s, cfg.z_base));
    if (cfg.snapshot_every > 0 && k % cfg.snapshot_every == 0) snapshot();
    if (g_snapshot_requested) g_snapshot_requested = 0, snapshot();
    if (cfg.checkpoint_every > 0 && k % cfg.checkpoint_every == 0 && !cfg.checkpoint_path.empty())
      write_checkpoint(cfg.checkpoint_path, s, series, observers, cfg);
    if (g_stop_requested) {
      if (!cfg.checkpoint_path.empty()) write_checkpoint(cfg.checkpoint_path, s, series, observers, cfg);
      return {RunResult::End::signal, "interrupted: checkpoint written at step " + std::to_string(k), k};
    }
    if (cfg.progress_seconds > 0) {
      const auto now = clock::now();
      if (std::chrono::duration<double>(now - last_progress).count() >= cfg.progress_seconds) {
        last_progress = now;
        const double el = std::chrono::duration<double>(now - t0).count();
        const double rate = static_cast<double>(k - start) * s.size() / el;
        const double eta = static_cast<double>(cfg.end_step - k) * el / static_cast<double>(k - start);
        const Sample m = measure(s, cfg.z_base);
        std::printf("dem run: t = %.2f / %.2f  step %ld  %.3g particle-steps/s  ETA %02d:%02d:%02d  "
                    "KE/N %.4g  u %.4g  h %.3g  phi %.3f  max overlap %.2e\n",
                    s.time(), cfg.end_step * s.derived().dt, k, rate, static_cast<int>(eta / 3600),
                    static_cast<int>(std::fmod(eta, 3600) / 60), static_cast<int>(std::fmod(eta, 60)), m.ke, m.ux,
                    m.height, m.phi, m.max_overlap);
        std::fflush(stdout);
      }
    }
  }
  res.step = s.step_count();
  return res;
}

}  // namespace stripes::dem
