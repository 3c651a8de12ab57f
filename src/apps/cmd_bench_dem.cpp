// stripes bench dem <case>: the same developed chute in our DEM and in LAMMPS, side by side, on 1
// and 2 cores: particle-steps per second per core and their ratio (a benchmark: it prints).
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "command.hpp"
#include "stripes/io/process.hpp"
#include "stripes/dem/case.hpp"
#include "stripes/dem/lammps.hpp"
#include "stripes/dem/run.hpp"
#include "stripes/io/h5.hpp"
#include "stripes/io/options.hpp"

namespace stripes::apps {
namespace {

namespace fs = std::filesystem;

struct Start {
  std::vector<dem::V3> x, v, w;
  std::vector<std::uint8_t> frozen;
};

std::vector<dem::V3> v3(const std::vector<double>& a) {
  std::vector<dem::V3> o(a.size() / 3);
  for (std::size_t i = 0; i < o.size(); ++i) o[i] = {a[3 * i], a[3 * i + 1], a[3 * i + 2]};
  return o;
}

// The developed state of a `dem run` output (/final) or checkpoint (/state).
Start read_start(const std::string& path) {
  if (!fs::exists(path)) throw io::InputError("-dem_bench_start '" + path + "' does not exist");
  io::H5File f(path, io::H5File::Mode::read);
  const std::string g = f.exists("/final/x") ? "/final" : "/state";
  Start s;
  s.x = v3(f.read_doubles(g + "/x"));
  s.v = v3(f.read_doubles(g + "/v"));
  s.w = v3(f.read_doubles(g + "/w"));
  for (long long k : f.read_integers(g + "/frozen")) s.frozen.push_back(static_cast<std::uint8_t>(k));
  return s;
}

Start develop(const dem::DemCase& c, const std::string& base_file) {
  std::vector<dem::V3> base;
  if (fs::exists(base_file)) {
    io::H5File f(base_file, io::H5File::Mode::read);
    base = v3(f.read_doubles("/base/x"));
    std::printf("bench dem: base from %s (%zu grains)\n", base_file.c_str(), base.size());
  } else {
    std::printf("bench dem: no base file %s: pouring one (seed %llu)\n", base_file.c_str(),
                static_cast<unsigned long long>(c.seed));
    std::fflush(stdout);
    base = dem::pour_base(c, nullptr);
  }
  dem::System s(c.contact, c.box, c.neighbour);
  s.set_theta(c.theta);
  const double zb = dem::place_flow(s, base, c.n, c.seed);
  s.setup();
  const long steps = dem::steps_for(c.bench_develop, s.derived().dt);
  std::printf("bench dem: developing the flow for t = %.3g (%ld steps, %d threads)\n", c.bench_develop, steps,
              omp_get_max_threads());
  std::fflush(stdout);
  dem::RunConfig cfg;
  cfg.end_step = steps;
  cfg.series_every = 0;
  cfg.progress_seconds = 30;
  cfg.overlap_warn = c.overlap_warn;
  cfg.overlap_fail = c.overlap_fail;
  cfg.z_base = zb;
  dem::Series series;
  const dem::RunResult r = dem::run_loop(s, cfg, series, {});
  if (r.end != dem::RunResult::End::done) throw std::runtime_error("bench dem: flow development failed: " + r.message);
  const dem::Sample m = dem::measure(s, zb);
  std::printf("bench dem: developed: KE/N %.4g, u %.4g, h %.3g, phi %.3f\n", m.ke, m.ux, m.height, m.phi);
  Start st{s.x(), s.v(), s.w(), s.frozen()};
  return st;
}

// A System holding the start in its (spatially sorted) order, contact history empty: exactly what
// LAMMPS reads from the data file.
dem::System make(const dem::DemCase& c, const Start& st) {
  dem::System s(c.contact, c.box, c.neighbour);
  s.set_theta(c.theta);
  for (std::size_t i = 0; i < st.x.size(); ++i) s.add(st.x[i], st.v[i], st.frozen[i], st.w[i]);
  return s;
}

struct Timing {
  double seconds = 0, rate = 0, ke = 0;
  long rebuilds = 0;
  bool ok = false;
};

Timing time_ours(const dem::DemCase& c, const Start& st, int threads, long steps) {
  omp_set_num_threads(threads);
  dem::System s = make(c, st);
  s.setup();
  const long r0 = s.rebuilds();
  const auto t0 = std::chrono::steady_clock::now();
  s.run(steps);
  Timing t;
  t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  t.rate = static_cast<double>(s.size()) * steps / t.seconds;
  t.rebuilds = s.rebuilds() - r0;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (!s.frozen()[i]) {
      const dem::V3 v = s.v()[i];
      t.ke += 0.5 * dem::kMass * (v.x * v.x + v.y * v.y + v.z * v.z);
    }
  t.ok = true;
  return t;
}

// Runs the deck on `procs` MPI ranks; parses "Loop time of X on P procs for N steps with M atoms",
// the neighbour-list build count and the final translational KE of the flowing grains.
Timing time_lammps(const std::string& lmp, const fs::path& dir, int procs) {
  Timing t;
  // Absolute: the command below changes into `dir` first, so a relative -output would double the path.
  const fs::path log = fs::absolute(dir / ("log." + std::to_string(procs)));
  // A clean environment: this process is an MPI singleton whose variables must not reach mpirun.
  // An argument vector, never a shell: -dem_lammps comes from a case file.
  const char* path = std::getenv("PATH");
  const char* home = std::getenv("HOME");
  const std::vector<std::string> argv{"mpirun", "-np", std::to_string(procs), "--bind-to", "core", lmp,
                                      "-in", "in.dem", "-log", log.string(), "-screen", "none"};
  const std::vector<std::string> env{std::string("PATH=") + (path ? path : "/usr/bin:/bin"),
                                     std::string("HOME=") + (home ? home : "/"), "OMPI_ALLOW_RUN_AS_ROOT=1",
                                     "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1", "OMP_NUM_THREADS=1"};
  if (io::run_process(argv, env, fs::absolute(dir).string()) != 0) {
    std::fprintf(stderr, "bench dem: LAMMPS run failed: mpirun -np %d %s -in in.dem in %s (see %s)\n", procs, lmp.c_str(),
                 fs::absolute(dir).c_str(), log.c_str());
    return t;
  }
  std::ifstream in(log);
  std::string line, last_thermo;
  long atoms = 0, steps = 0;
  while (std::getline(in, line)) {
    if (line.rfind("Loop time of", 0) == 0) {
      int p = 0;
      std::sscanf(line.c_str(), "Loop time of %lf on %d procs for %ld steps with %ld atoms", &t.seconds, &p, &steps,
                  &atoms);
    } else if (line.rfind("Neighbor list builds =", 0) == 0) {
      std::sscanf(line.c_str(), "Neighbor list builds = %ld", &t.rebuilds);
    } else {
      long st = 0, na = 0;
      double ke = 0;
      if (std::sscanf(line.c_str(), " %ld %ld %lf", &st, &na, &ke) == 3 && steps > 0 && st == steps) t.ke = ke;
      if (std::sscanf(line.c_str(), " %ld %ld %lf", &st, &na, &ke) == 3 && steps == 0) t.ke = ke;
    }
  }
  if (t.seconds > 0) {
    t.rate = static_cast<double>(atoms) * steps / t.seconds;
    t.ok = true;
  }
  return t;
}

// The machine's own ceiling for 2 cores: two independent single-thread copies of our run at the
// same time (no shared work, no synchronisation). Their summed throughput over one copy alone is
// what a perfect 2-thread code could reach here (shared caches, memory, other users' load).
double two_copies(const dem::DemCase& c, const Start& st, long steps) {
  Timing a, b;
  std::thread t1([&] { a = time_ours(c, st, 1, steps); });
  std::thread t2([&] { b = time_ours(c, st, 1, steps); });
  t1.join();
  t2.join();
  return a.rate + b.rate;
}

bool have(const std::string& exe) { return io::on_path(exe); }

// The LAMMPS side's input: the start as a data file and the deck that runs it.
dem::LammpsDeck write_lammps_inputs(const dem::DemCase& c, const dem::System& s0, const fs::path& dir) {
  const fs::path data = fs::absolute(dir / "data.dem");
  dem::write_lammps_data(s0, data.string());
  dem::LammpsDeck deck;
  deck.data_file = data.string();
  deck.theta_deg = c.theta;
  deck.steps = c.bench_steps;
  deck.thermo = static_cast<int>(c.bench_steps);
  deck.sort_every = 1000;
  {
    std::ofstream f(dir / "in.dem");
    f << dem::lammps_deck(s0, deck);
  }
  return deck;
}

void print_setup(const dem::DemCase& c, const Start& st, const dem::System& s0, const dem::LammpsDeck& deck, const fs::path& dir) {
  const dem::Derived& d = s0.derived();
  std::size_t nfrozen = 0;
  for (auto fr : st.frozen) nfrozen += fr;
  std::printf("\nbench dem: %zu grains (%zu frozen base), box %.4g x %.4g, theta %.3g deg, k_n %.4g, k_t %.4g, "
              "e %.3g, gamma_n %.6g, gamma_t %.4g, mu %.3g, dt %.6g (t_c/%.3g), %ld steps per run\n",
              s0.size(), nfrozen, c.box.lx, c.box.ly, c.theta, d.kn, d.kt, c.contact.e, d.gamma_n, d.gamma_t, d.mu,
              d.dt, 1.0 / c.contact.dt_fraction, c.bench_steps);
  std::printf("bench dem: same start for both: %s, spatially sorted, no contact history\n", deck.data_file.c_str());
  std::printf("bench dem: stripes: Verlet half list, skin %.3g d, linked cells of %.3g d, arrays sorted by cell at every "
              "build, base-base pairs never listed; checked every step, rebuilt only when %s\n",
              c.neighbour.skin, 1.0 + c.neighbour.skin,
              c.neighbour.streaming ? "neither 'no grain moved skin/2' nor the mean-flow-frame test (docs/dem.md) holds"
                                    : "a grain moved skin/2 (-dem_list_streaming false)");
  std::printf("bench dem: LAMMPS:  neighbor %.3g bin, neigh_modify delay 0 every 1 check yes exclude type 2 2, "
              "atom_modify sort %d, newton on, comm_modify vel yes, fix freeze on the base (deck: %s)\n",
              c.neighbour.skin, deck.sort_every, (dir / "in.dem").c_str());
}

struct Row {
  int cores;
  Timing ours, lmp;
  std::vector<double> ours_rounds, lmp_rounds;  // rate of every round (a shared machine wanders)
};

// The rows (1 and 2 cores where the machine has them) and the machine's ceiling (two 1-thread
// copies side by side) of every round.
struct Measured {
  std::vector<Row> rows;
  double ceiling = 0;
  std::vector<double> ceiling_rounds;
};

// Best of `repeat` interleaved rounds (the least disturbed run of each code and core count).
Measured measure_rounds(const dem::DemCase& c, const Start& st, const fs::path& dir, bool lmp, int ncores) {
  Measured m;
  for (int cores : {1, 2})
    if (cores <= ncores) m.rows.push_back({cores, {}, {}, {}, {}});
  for (int rep = 0; rep < c.bench_repeat; ++rep) {
    for (Row& r : m.rows) {
      const Timing o = time_ours(c, st, r.cores, c.bench_steps);
      r.ours_rounds.push_back(o.rate);
      if (o.rate > r.ours.rate) r.ours = o;
      if (lmp) {
        const Timing l = time_lammps(c.lammps, dir, r.cores);
        if (l.ok) r.lmp_rounds.push_back(l.rate);
        if (l.ok && l.rate > r.lmp.rate) r.lmp = l;
      }
    }
    if (m.rows.size() == 2) {
      m.ceiling_rounds.push_back(two_copies(c, st, c.bench_steps));
      m.ceiling = std::max(m.ceiling, m.ceiling_rounds.back());
    }
  }
  return m;
}

void print_best(const Measured& m) {
  const std::vector<Row>& rows = m.rows;
  std::printf("%-6s %-8s %10s %14s %16s %9s %14s %14s\n", "cores", "code", "wall [s]", "p-steps/s",
              "p-steps/s/core", "builds", "KE_flow", "ours/LAMMPS");
  for (const Row& r : rows) {
    std::printf("%-6d %-8s %10.3f %14.4g %16.4g %9ld %14.10g %14s\n", r.cores, "stripes", r.ours.seconds, r.ours.rate,
                r.ours.rate / r.cores, r.ours.rebuilds, r.ours.ke, "");
    if (r.lmp.ok) {
      char ratio[32];
      std::snprintf(ratio, sizeof ratio, "%.2f", r.ours.rate / r.lmp.rate);
      std::printf("%-6d %-8s %10.3f %14.4g %16.4g %9ld %14.10g %14s\n", r.cores, "LAMMPS", r.lmp.seconds, r.lmp.rate,
                  r.lmp.rate / r.cores, r.lmp.rebuilds, r.lmp.ke, ratio);
    }
  }
  if (rows.size() == 2) {
    std::printf("\nspeed-up 1 -> 2 cores: stripes %.2f", rows[1].ours.rate / rows[0].ours.rate);
    if (rows[0].lmp.ok && rows[1].lmp.ok) std::printf(", LAMMPS %.2f", rows[1].lmp.rate / rows[0].lmp.rate);
    std::printf("; machine ceiling %.2f (two independent 1-thread copies side by side: %.4g p-steps/s in all)\n",
                m.ceiling / rows[0].ours.rate, m.ceiling);
  }
}

void print_round(const char* what, const std::vector<double>& v) {
  std::printf("  %-22s", what);
  for (double x : v) std::printf(" %10.4g", x);
  std::printf("\n");
}

// every round, and each round's own 1 -> 2 core speed-up (the two runs minutes apart at most)
void print_rounds(const Measured& m) {
  const std::vector<Row>& rows = m.rows;
  std::printf("\nevery round [p-steps/s]:\n");
  for (const Row& r : rows) {
    print_round((std::string("stripes, ") + std::to_string(r.cores) + " core" + (r.cores > 1 ? "s" : "")).c_str(),
                r.ours_rounds);
    if (!r.lmp_rounds.empty())
      print_round((std::string("LAMMPS, ") + std::to_string(r.cores) + " core" + (r.cores > 1 ? "s" : "")).c_str(),
                  r.lmp_rounds);
  }
  if (rows.size() == 2) {
    print_round("two 1-thread copies", m.ceiling_rounds);
    std::vector<double> su;
    for (std::size_t k = 0; k < rows[1].ours_rounds.size(); ++k) su.push_back(rows[1].ours_rounds[k] / rows[0].ours_rounds[k]);
    print_round("stripes speed-up", su);
    if (rows[0].lmp_rounds.size() == rows[1].lmp_rounds.size() && !rows[0].lmp_rounds.empty()) {
      su.clear();
      for (std::size_t k = 0; k < rows[1].lmp_rounds.size(); ++k) su.push_back(rows[1].lmp_rounds[k] / rows[0].lmp_rounds[k]);
      print_round("LAMMPS speed-up", su);
    }
  }
}

int bench_fn(Context& ctx) {
  io::Options o(ctx.comm, "dem_", "DEM (bench dem)");
  dem::DemCase c = dem::read_dem_case(o);
  o.end();
  ctx.check_options(false);
  if (ctx.help || ctx.rank != 0) return 0;
  const std::string stem = ctx.case_file.empty() ? "stripes" : fs::path(ctx.case_file).stem().string();
  if (c.base_file.empty()) c.base_file = "out/" + stem + "_dem_base.h5";
  const fs::path dir = c.bench_dir.empty() ? fs::path("out") / (stem + "_bench_dem") : fs::path(c.bench_dir);
  fs::create_directories(dir);
  const int ncores = omp_get_num_procs();
  omp_set_num_threads(c.threads > 0 ? c.threads : ncores);

  const Start st = c.bench_start.empty() ? develop(c, c.base_file) : read_start(c.bench_start);
  dem::System s0 = make(c, st);
  const dem::LammpsDeck deck = write_lammps_inputs(c, s0, dir);
  print_setup(c, st, s0, deck, dir);
  const bool lmp = !c.lammps.empty() && have(c.lammps) && have("mpirun");
  if (!lmp) std::printf("bench dem: LAMMPS (%s) or mpirun not found: our side only\n", c.lammps.c_str());
  std::printf("bench dem: %d interleaved rounds (ours 1, LAMMPS 1, ours 2, LAMMPS 2, two 1-thread copies of ours), "
              "best of each kept; wall-clock, on a machine that may be shared\n\n",
              c.bench_repeat);
  std::fflush(stdout);
  const Measured m = measure_rounds(c, st, dir, lmp, ncores);
  print_best(m);
  print_rounds(m);
  std::printf("(KE_flow: translational kinetic energy of the flowing grains after the run, both codes: the same "
              "physics diverges only chaotically)\n");
  return 0;
}

const Command reg{"bench dem", "DEM speed: the same chute in stripes and LAMMPS, 1 and 2 cores (prints)", &bench_fn,
                  {"dem_"}, Outputs::none};

}  // namespace
}  // namespace stripes::apps
