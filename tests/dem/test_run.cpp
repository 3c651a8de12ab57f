// The commands: base file, flow run, checkpoints with bitwise resume after SIGKILL and SIGTERM,
// explosion detection, and a tiny chute reaching a steady state.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../support/run_command.hpp"
#include "stripes/dem/case.hpp"
#include "stripes/dem/run.hpp"
#include "stripes/io/h5.hpp"

namespace fs = std::filesystem;
using namespace stripes;

namespace {

const std::string kCase = std::string(STRIPES_SOURCE_DIR) + "/cases/dem_tiny.yaml";

struct TempDir {
  fs::path path;
  TempDir() : path(fs::temp_directory_path() / ("stripes_dem_test_" + std::to_string(::getpid()))) {
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

fs::path workdir() {
  static const TempDir d;
  return d.path;
}

using stripes::test::spawn;
using stripes::test::wait_for;

int run(const std::vector<std::string>& args, const std::string& logname) {
  return wait_for(spawn(args, workdir() / logname));
}

using stripes::test::slurp;

const std::string& base_file() {
  static const std::string b = [] {
    const std::string p = (workdir() / "tiny_base.h5").string();
    EXPECT_EQ(run({"dem", "base", kCase, "-output", p}, "base.log"), 0) << slurp(workdir() / "base.log");
    return p;
  }();
  return b;
}

std::vector<std::string> run_args(const std::string& out, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> a = {"dem", "run", kCase, "-dem_base_file", base_file(), "-output", out};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

void expect_same_final(const std::string& a, const std::string& b) {
  io::H5File fa(a, io::H5File::Mode::read), fb(b, io::H5File::Mode::read);
  for (const char* d : {"/final/x", "/final/v", "/final/w", "/series/t", "/series/kinetic_energy", "/series/ux",
                        "/series/flow_height", "/series/max_overlap"}) {
    const auto va = fa.read_doubles(d), vb = fb.read_doubles(d);
    ASSERT_EQ(va.size(), vb.size()) << d;
    EXPECT_EQ(0, std::memcmp(va.data(), vb.data(), va.size() * sizeof(double))) << d << " differs";
  }
}

// A run killed (SIGKILL) mid-way once a checkpoint exists, then resumed to the end: its output.
std::string killed_and_resumed(const std::string& name, const std::vector<std::string>& args) {
  const std::string k = (workdir() / (name + ".h5")).string();
  const fs::path ck = workdir() / (name + "_checkpoint.h5");
  const pid_t pid = spawn(run_args(k, args), workdir() / (name + ".log"));
  for (int i = 0; i < 2000 && !fs::exists(ck); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  ::kill(pid, SIGKILL);
  EXPECT_EQ(wait_for(pid), 128 + SIGKILL);
  EXPECT_TRUE(fs::exists(ck));
  EXPECT_FALSE(fs::exists(k)) << "the run finished before it was killed: lengthen it";
  EXPECT_EQ(run(run_args(k, args), name + "2.log"), 0) << slurp(workdir() / (name + "2.log"));
  EXPECT_NE(slurp(workdir() / (name + "2.log")).find("resuming from"), std::string::npos);
  return k;
}

}  // namespace

TEST(DemRun, BaseFileIsRoughWithoutHolesAndSeeded) {
  io::H5File f(base_file(), io::H5File::Mode::read);
  const auto x = f.read_doubles("/base/x");
  const std::size_t n = x.size() / 3;
  // the bottom of a settled random pour (centres below 1.5 d): 1.3-2 grains per d^2, no holes
  EXPECT_GT(n / 25.0, 1.3);
  EXPECT_LT(n / 25.0, 2.0);
  std::vector<dem::V3> b(n);
  for (std::size_t i = 0; i < n; ++i) {
    b[i] = {x[3 * i], x[3 * i + 1], x[3 * i + 2]};
    EXPECT_GT(x[3 * i + 2], 0.45);
    EXPECT_LT(x[3 * i + 2], 1.5);
  }
  EXPECT_EQ(dem::count_holes(b, {5, 5}), 0);
  // a single grain in the box leaves holes
  EXPECT_GT(dem::count_holes({{2.5, 2.5, 0.5}}, {5, 5}), 2000);
  EXPECT_LT(f.read_attr_double("/base", "settle_ke_per_grain"), 1e-3);
  // deterministic from the seed
  const std::string again = (workdir() / "tiny_base2.h5").string();
  ASSERT_EQ(run({"dem", "base", kCase, "-output", again}, "base2.log"), 0);
  io::H5File g(again, io::H5File::Mode::read);
  EXPECT_EQ(g.read_doubles("/base/x"), x);
}

// Coarse-graining in the run (docs/cg.md): its sums survive SIGKILL and resume bit for bit, and
// sampling (which keeps the pair forces of the sampled steps) leaves the trajectory's bits alone.
TEST(DemRun, CoarseGrainingSumsSurviveResumeBitwise) {
  const std::vector<std::string> plain = {"-dem_t_end", "30", "-dem_checkpoint_dt", "1.0"};
  std::vector<std::string> cg = plain;
  cg.insert(cg.end(), {"-cg_every", "23", "-cg_block_dt", "3", "-cg_t_start", "5", "-cg_coordinates", "yz"});
  const std::string ref = (workdir() / "cg_ref.h5").string(), off = (workdir() / "cg_off.h5").string();
  ASSERT_EQ(run(run_args(ref, cg), "cg_ref.log"), 0) << slurp(workdir() / "cg_ref.log");
  ASSERT_EQ(run(run_args(off, plain), "cg_off.log"), 0) << slurp(workdir() / "cg_off.log");
  expect_same_final(ref, off);
  expect_same_final(ref, killed_and_resumed("cg_killed", cg));
  io::H5File fa(ref, io::H5File::Mode::read), fb((workdir() / "cg_killed.h5").string(), io::H5File::Mode::read);
  for (const char* d : {"/cg/sum", "/cg/sum_sq", "/cg/block_sums", "/cg/mean/stress"}) {
    const auto va = fa.read_doubles(d), vb = fb.read_doubles(d);
    ASSERT_EQ(va.size(), vb.size()) << d;
    EXPECT_EQ(0, std::memcmp(va.data(), vb.data(), va.size() * sizeof(double))) << d << " differs";
  }
  EXPECT_EQ(fa.read_integers("/cg/block_samples"), fb.read_integers("/cg/block_samples"));
  // every 23rd step from t = 5 on
  const double dt = fa.read_attr_double("/final", "dt");
  const long end = dem::steps_for(30, dt), start = dem::steps_for(5, dt);
  EXPECT_EQ(fa.read_integers("/cg/samples").at(0), end / 23 - (start + 22) / 23 + 1);
}

TEST(DemRun, ResumeAfterSigkillAndSigtermIsBitwise) {
  const std::vector<std::string> common = {"-dem_t_end", "40", "-dem_checkpoint_dt", "1.0"};
  const std::string ref = (workdir() / "ref.h5").string();
  ASSERT_EQ(run(run_args(ref, common), "ref.log"), 0) << slurp(workdir() / "ref.log");

  // SIGKILL once a checkpoint exists, mid-run; then resume to the end.
  expect_same_final(ref, killed_and_resumed("killed", common));

  // SIGTERM: checkpoint at that step, clean exit; resume continues bit for bit.
  const std::string t = (workdir() / "term.h5").string();
  const pid_t p2 = spawn(run_args(t, {"-dem_t_end", "40", "-dem_checkpoint_dt", "0"}), workdir() / "term.log");
  for (int i = 0; i < 2000 && slurp(workdir() / "term.log").find("grains") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  // a snapshot on request (SIGUSR1), then SIGTERM
  ::kill(p2, SIGUSR1);
  fs::path snap;
  for (int i = 0; i < 2000 && snap.empty(); ++i) {
    for (const auto& e : fs::directory_iterator(workdir()))
      if (e.path().filename().string().rfind("term_snapshot_", 0) == 0 &&
          e.path().extension() == ".h5")
        snap = e.path();
    if (snap.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ::kill(p2, SIGTERM);
  ASSERT_FALSE(snap.empty()) << "no snapshot after SIGUSR1";
  EXPECT_EQ(wait_for(p2), 0) << slurp(workdir() / "term.log");
  EXPECT_NE(slurp(workdir() / "term.log").find("interrupted"), std::string::npos) << slurp(workdir() / "term.log");
  ASSERT_FALSE(fs::exists(t));
  {
    io::H5File f(snap.string(), io::H5File::Mode::read), r(ref, io::H5File::Mode::read);
    EXPECT_EQ(f.shape("/x"), r.shape("/final/x"));  // all grains, base included
    EXPECT_EQ(f.read_integers("/tag").size(), r.shape("/final/x")[0]);
    EXPECT_GT(f.read_attr_double("/", "time"), 0.0);
  }
  ASSERT_EQ(run(run_args(t, {"-dem_t_end", "40", "-dem_checkpoint_dt", "0"}), "term2.log"), 0);
  expect_same_final(ref, t);
}

// The AVX-512 distance test and its scalar twin do the same arithmetic in the same order: a run
// gives the same bits with either (STRIPES_DEM_NO_AVX512 selects the scalar one; on a machine
// without AVX-512 both runs take the scalar path and the test holds trivially).
TEST(DemRun, VectorAndScalarPairScansGiveTheSameBits) {
  const std::string a = (workdir() / "simd.h5").string(), b = (workdir() / "scalar.h5").string();
  ASSERT_EQ(run(run_args(a, {"-dem_t_end", "10", "-dem_fresh", "-dem_checkpoint_dt", "0"}), "simd.log"), 0)
      << slurp(workdir() / "simd.log");
  ::setenv("STRIPES_DEM_NO_AVX512", "1", 1);
  const int rc = run(run_args(b, {"-dem_t_end", "10", "-dem_fresh", "-dem_checkpoint_dt", "0"}), "scalar.log");
  ::unsetenv("STRIPES_DEM_NO_AVX512");
  ASSERT_EQ(rc, 0) << slurp(workdir() / "scalar.log");
  expect_same_final(a, b);
}

// `-dem_threads 1` and `-dem_threads 2` give the same trajectory, bit for bit: every grain's force
// is summed in one order whatever the thread split (docs/dem.md, threading). 641 grains, so that
// the run takes the parallel path (below 512 it is serial on any thread count), at 20 deg, so that
// the column lands into a dense pile whose grains at the thread boundary have several contacts
// (the former static split's order, measured: 1 and 2 threads part at t = 3.5, by 9e-8 d at t = 4).
TEST(DemRun, OneAndTwoThreadsGiveTheSameBits) {
  const std::string a = (workdir() / "threads1.h5").string(), b = (workdir() / "threads2.h5").string();
  const std::vector<std::string> common = {"-dem_n", "600", "-dem_theta", "20", "-dem_t_end", "4",
                                           "-dem_fresh", "-dem_checkpoint_dt", "0"};
  auto with = [&](const char* nt) {
    std::vector<std::string> x = common;
    x.insert(x.end(), {"-dem_threads", nt});
    return x;
  };
  ASSERT_EQ(run(run_args(a, with("1")), "threads1.log"), 0) << slurp(workdir() / "threads1.log");
  ASSERT_EQ(run(run_args(b, with("2")), "threads2.log"), 0) << slurp(workdir() / "threads2.log");
  expect_same_final(a, b);
  // the split kept at equal estimated work instead of following the cores: the same bits again
  const std::string c = (workdir() / "threads2_static.h5").string();
  ::setenv("STRIPES_DEM_STATIC_SPLIT", "1", 1);
  const int rc = run(run_args(c, with("2")), "threads2_static.log");
  ::unsetenv("STRIPES_DEM_STATIC_SPLIT");
  ASSERT_EQ(rc, 0) << slurp(workdir() / "threads2_static.log");
  expect_same_final(a, c);
}

// The peer code as the reference: from the same developed start (written by `bench dem` as a LAMMPS
// data file), LAMMPS's gran/hooke/history and our DEM agree on the kinetic energy of the flowing
// grains to 10 digits after 300 steps, on 1 and 2 cores (measured: all 10 printed digits; chaos
// separates them only later, 6e-9 after 1000 steps). Skipped where LAMMPS (`lmp`) is not installed.
TEST(DemRun, AgreesWithLammpsFromTheSameStart) {
  const fs::path dir = workdir() / "bench";
  const std::string log = "bench.log";
  ASSERT_EQ(run({"bench", "dem", kCase, "-dem_bench_develop", "2", "-dem_bench_steps", "300", "-dem_bench_repeat", "1",
                 "-dem_bench_dir", dir.string(), "-dem_base_file", (workdir() / "bench_base.h5").string()},
                log),
            0)
      << slurp(workdir() / log);
  const std::string out = slurp(workdir() / log);
  const bool have_lammps = out.find(") or mpirun not found") == std::string::npos;
  // rows: cores code wall rate rate/core builds KE_flow [ratio]
  std::map<std::string, double> ke;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream l(line);
    int cores = 0;
    std::string code;
    double wall, rate, per_core, e;
    long builds;
    if (l >> cores >> code >> wall >> rate >> per_core >> builds >> e && (code == "stripes" || code == "LAMMPS"))
      ke[code + std::to_string(cores)] = e;
  }
  // our side of the table always (150 grains run serially: 1 and 2 cores give the same bits)
  ASSERT_TRUE(ke.count("stripes1") && ke.count("stripes2")) << out;
  EXPECT_EQ(ke["stripes2"], ke["stripes1"]);
  if (!have_lammps) GTEST_SKIP() << "no LAMMPS here: our rows checked, the comparison skipped";
  ASSERT_EQ(ke.size(), 4u) << out;
  std::printf("KE_flow after 300 steps: stripes %.10g / %.10g, LAMMPS %.10g / %.10g (1 / 2 cores)\n", ke["stripes1"],
              ke["stripes2"], ke["LAMMPS1"], ke["LAMMPS2"]);
  for (const char* k : {"LAMMPS1", "LAMMPS2"}) EXPECT_NEAR(ke[k], ke["stripes1"], 1e-8 * ke["stripes1"]) << k;
}

TEST(DemRun, ExplosionStopsWithAMessage) {
  // far too soft: overlaps pass the failure bound while the grains land on the base
  const std::string out = (workdir() / "soft.h5").string();
  const int rc = run(run_args(out, {"-dem_kn", "20", "-dem_fresh"}), "soft.log");
  const std::string log = slurp(workdir() / "soft.log");
  EXPECT_EQ(rc, 1) << log;
  EXPECT_NE(log.find("overlap"), std::string::npos) << log;
  EXPECT_NE(log.find("between grains"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(out));
}

TEST(DemRun, SmallChuteReachesASteadyState) {
  // 380 grains (~6 d of flow) in an 8 x 8 box on the rough base at 27 deg (inside the steady-flow
  // range of a 6 d layer for mu_p = 0.5, e = 0.8): the flow accelerates, then its mean velocity and
  // kinetic energy level off. Below 512 grains the code runs serially, so this test gives the same
  // bits on any machine with the same compiler.
  //
  // A box this small fluctuates: 50-time-unit means of u wander by up to 9% at 25-27 deg, and the
  // least-squares slope over 150 units is +-16% of u (measured at 25, 27, 29, 31 deg: all steady in
  // this box). Steady is therefore judged against the start: the late acceleration (slope over
  // t = 100..400) must be below 2% of the acceleration of the first 10 time units (measured: 0.5%
  // at 27 deg, 0.1% at 25 deg; a flow that keeps accelerating, like the 37 deg PRL box, keeps a
  // third of it), with every 50-unit mean of u within 15% of the late mean.
  const std::string base8 = (workdir() / "base8.h5").string();
  ASSERT_EQ(run({"dem", "base", kCase, "-dem_lx", "8", "-dem_ly", "8", "-output", base8}, "base8.log"), 0);
  const std::string out = (workdir() / "steady.h5").string();
  ASSERT_EQ(run({"dem", "run", kCase, "-dem_lx", "8", "-dem_ly", "8", "-dem_n", "380", "-dem_theta", "27",
                 "-dem_base_file", base8, "-output", out, "-dem_t_end", "400", "-dem_checkpoint_dt", "0",
                 "-dem_series_dt", "1"},
                "steady.log"),
            0)
      << slurp(workdir() / "steady.log");
  io::H5File f(out, io::H5File::Mode::read);
  const auto t = f.read_doubles("/series/t"), ke = f.read_doubles("/series/kinetic_energy"),
             u = f.read_doubles("/series/ux"), h = f.read_doubles("/series/flow_height"),
             ov = f.read_doubles("/series/max_overlap");
  ASSERT_GE(t.size(), 399u);
  auto mean = [](const std::vector<double>& v, std::size_t a, std::size_t b) {
    double s = 0;
    for (std::size_t i = a; i < b; ++i) s += v[i];
    return s / (b - a);
  };
  const std::size_t a = 100, e = 400;
  const double a_early = mean(u, 5, 10) / 7.5;  // mean u over t = 5..10 over the mean time
  const double u_late = mean(u, a, e), k1 = mean(ke, a, 250), k2 = mean(ke, 250, e);
  double st = 0, su = 0, stt = 0, stu = 0;
  const double m = static_cast<double>(e - a);
  for (std::size_t i = a; i < e; ++i) st += t[i], su += u[i], stt += t[i] * t[i], stu += t[i] * u[i];
  const double slope = (m * stu - st * su) / (m * stt - st * st);
  double wlo = 1e300, whi = 0;
  for (std::size_t w = a; w < e; w += 50) wlo = std::min(wlo, mean(u, w, w + 50)), whi = std::max(whi, mean(u, w, w + 50));
  std::printf("steady: early acceleration %.3e, late du/dt %.2e (ratio %.4f), u %.4f (50-unit means %.4f..%.4f), "
              "KE/N %.4f -> %.4f, h %.3f\n",
              a_early, slope, std::fabs(slope) / a_early, u_late, wlo, whi, k1, k2, mean(h, a, e));
  EXPECT_GT(u_late, 0.5) << "flowing";
  EXPECT_LT(std::fabs(slope), 0.02 * a_early) << "still accelerating";
  EXPECT_GT(wlo, 0.85 * u_late);
  EXPECT_LT(whi, 1.15 * u_late);
  EXPECT_NEAR(k2 / k1, 1.0, 0.2);
  EXPECT_GT(mean(h, a, e), 4.0);
  for (double o : ov) EXPECT_LT(o, 0.01);
}
