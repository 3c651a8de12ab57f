// Faults, files, signals and checkpoints as a user meets them (issue 12). A table of bad inputs
// runs through the real binary: each gives its exit status, exactly one line `stripes: error: …`
// naming what is wrong, and leaves no output, temporary or lock file behind. Then the behaviours
// that need a process to watch: a closed or full stdout, SIGHUP/SIGQUIT/SIGTERM, two runs on one
// output, flipped bits.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <signal.h>
#include <sys/file.h>
#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "../support/run_command.hpp"
#include "stripes/io/error.hpp"
#include "stripes/io/h5.hpp"

namespace fs = std::filesystem;
using namespace stripes;
using stripes::test::count_lines;
using stripes::test::Out;
using stripes::test::slurp;
using stripes::test::tmpdir;

namespace {

const std::string kSrc = STRIPES_SOURCE_DIR;
const std::string kTiny = kSrc + "/cases/dem_tiny.yaml";
const std::string kJop = kSrc + "/cases/jop2006.yaml";
const std::string kDefault = kSrc + "/cases/default.yaml";

std::string dir() { return tmpdir(); }
std::string at(const std::string& name) { return dir() + "/" + name; }

std::string bytes_of(const std::string& path) { return slurp(path); }
void write_bytes(const std::string& path, const std::string& b) { std::ofstream(path, std::ios::binary) << b; }
void copy(const std::string& from, const std::string& to) {
  fs::copy_file(from, to, fs::copy_options::overwrite_existing);
}

// Flips one bit in the first stored chunk of `dataset` (where HDF5 says it lies in the file).
void flip_in(const std::string& path, const std::string& dataset) {
  haddr_t addr = HADDR_UNDEF;
  {
    const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    ASSERT_GE(f, 0) << path;
    const hid_t d = H5Dopen2(f, dataset.c_str(), H5P_DEFAULT);
    ASSERT_GE(d, 0) << dataset;
    hsize_t offset[2] = {0, 0}, size = 0;
    unsigned mask = 0;
    const hid_t space = H5Dget_space(d);
    EXPECT_GE(H5Dget_chunk_info(d, space, 0, offset, &mask, &addr, &size), 0) << dataset << " is not chunked";
    H5Sclose(space);
    EXPECT_GT(size, 8u);
    H5Dclose(d);
    H5Fclose(f);
  }
  ASSERT_NE(addr, HADDR_UNDEF);
  std::string b = bytes_of(path);
  ASSERT_LT(addr + 8, b.size());
  b[addr + 5] ^= 0x10;
  write_bytes(path, b);
}

// Inputs of the table, made once per test process: a tiny base and a checkpoint of a short tiny
// run (150 grains, t = 2.5), and files that are not what they claim.
const std::string& base() {
  static const std::string b = [] {
    const std::string p = at("fx_base.h5");
    const Out o = stripes::test::run("dem base " + kTiny + " -output " + p);
    EXPECT_EQ(o.rc, 0) << o.text;
    return p;
  }();
  return b;
}
std::string result_args() {
  return "dem run " + kTiny + " -dem_base_file " + base() + " -dem_t_end 2.5 -dem_checkpoint_dt 0.5 -output " +
         at("fx_run.h5");
}
Out g_result_run;
const std::string& result() {
  static const std::string r = [] {
    g_result_run = stripes::test::run(result_args());
    EXPECT_EQ(g_result_run.rc, 0) << g_result_run.text;
    return at("fx_run.h5");
  }();
  return r;
}

// The line a run ends with ("dem run: done at t = …: KE/N …, max overlap …").
std::string done_line(const std::string& text) {
  const auto a = text.find("dem run: done");
  return a == std::string::npos ? "" : text.substr(a, text.find('\n', a) - a);
}
std::string checkpoint() { return (void)result(), at("fx_run_checkpoint.h5"); }

void make_inputs() {
  write_bytes(at("in_text.h5"), "this is not HDF5\n");
  {
    io::H5File f(at("in_nobase.h5"), io::H5File::Mode::create);
    f.write("/foo", std::vector<double>{1, 2, 3}, "1", "not a base");
    f.commit();
  }
  {
    io::H5File f(at("in_shape.h5"), io::H5File::Mode::create);
    f.write("/base/x", std::vector<double>{1, 2, 3, 4}, "d", "wrong shape");
    f.attr("/base", "lx", 5.0), f.attr("/base", "ly", 5.0);
    f.commit();
  }
  {
    io::H5File f(at("in_nan.h5"), io::H5File::Mode::create);
    f.write("/base/x", std::vector<double>{1, 2, 0.5, 3, NAN, 0.5}, "d", "a NaN", 2, 3);
    f.attr("/base", "lx", 5.0), f.attr("/base", "ly", 5.0);
    f.commit();
  }
  write_bytes(at("in_table.yaml"),
              "flow:\n  model: I\n  theta: 25\nrheology:\n  mu_law: table\n"
              "  mu_table_I: [0.001, 0.01, 0.1, 0.5]\n  mu_table_mu: [0.38, 0.40, 0.47, 0.6]\n");
}

// The fixture's base with one grain moved by one ulp: another trajectory.
void make_other_base() {
  std::vector<double> x;
  {
    io::H5File f(base(), io::H5File::Mode::read);
    x = f.read_doubles("/base/x");
  }
  x[0] = std::nextafter(x[0], 1e9);
  io::H5File f(at("in_otherbase.h5"), io::H5File::Mode::create);
  f.write("/base/x", x, "d", "moved", x.size() / 3, 3);
  f.attr("/base", "lx", 5.0), f.attr("/base", "ly", 5.0);
  f.commit();
}

// A checkpoint for output `name` made from the fixture's by `spoil`.
void checkpoint_for(const std::string& name, void (*spoil)(const std::string&)) {
  const std::string ck = at(name + "_checkpoint.h5");
  copy(checkpoint(), ck);
  if (spoil) spoil(ck);
}

struct Case {
  std::string name, args;  // args: after "stripes"; {base} is the fixture's base file
  int rc;
  std::vector<std::string> says;
  void (*spoil)(const std::string&) = nullptr;  // makes <name>_checkpoint.h5 for `dem run` cases
  bool with_checkpoint = false;
};

std::string expand(std::string s) {
  for (auto p = s.find("{base}"); p != std::string::npos; p = s.find("{base}")) s.replace(p, 6, base());
  for (auto p = s.find("{dir}"); p != std::string::npos; p = s.find("{dir}")) s.replace(p, 5, dir());
  return s;
}

std::string run_tiny(const std::string& extra) {
  return "dem run " + kTiny + " -dem_base_file {base} -dem_t_end 3 " + extra;
}

void garbage(const std::string& p) { write_bytes(p, "garbage, not a checkpoint\n"); }
void truncate_half(const std::string& p) {
  const std::string b = bytes_of(p);
  write_bytes(p, b.substr(0, b.size() / 2));
}
void flip_x(const std::string& p) { flip_in(p, "/state/x"); }
void flip_series(const std::string& p) { flip_in(p, "/series/t"); }
void old_format(const std::string& p) {
  const hid_t f = H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  EXPECT_GE(H5Adelete(f, "checkpoint_format"), 0);
  H5Fclose(f);
}

const std::vector<Case> kBaseFiles = {
    {"base_missing", run_tiny("-dem_base_file {dir}/none.h5"), 2, {"none.h5", "does not exist"}},
    {"base_text", run_tiny("-dem_base_file {dir}/in_text.h5"), 2, {"-dem_base_file", "not an HDF5 file"}},
    {"base_folder", run_tiny("-dem_base_file {dir}"), 2, {"-dem_base_file", "directory"}},
    {"base_nobase", run_tiny("-dem_base_file {dir}/in_nobase.h5"), 2, {"-dem_base_file", "/base/x"}},
    {"base_shape", run_tiny("-dem_base_file {dir}/in_shape.h5"), 2, {"-dem_base_file", "n x 3"}},
    {"base_nan", run_tiny("-dem_base_file {dir}/in_nan.h5"), 2, {"-dem_base_file", "non-finite"}},
};

const std::vector<Case> kDamagedCheckpoints = {
    {"ck_garbage", run_tiny(""), 2, {"checkpoint", "corrupt", "-dem_fresh"}, garbage, true},
    {"ck_truncated", run_tiny(""), 2, {"checkpoint", "corrupt", "-dem_fresh"}, truncate_half, true},
    {"ck_flip_x", run_tiny(""), 2, {"corrupt", "/state/x", "checksum", "-dem_fresh"}, flip_x, true},
    {"ck_flip_series", run_tiny(""), 2, {"corrupt", "/series/t", "checksum", "-dem_fresh"}, flip_series, true},
    {"ck_format", run_tiny(""), 2, {"format 1", "-dem_fresh"}, old_format, true},
};

const std::vector<Case> kOtherRunsCheckpoints = {
    {"ck_n", run_tiny("-dem_n 100"), 2, {"-dem_n 150", "-dem_n 100", "-dem_fresh"}, nullptr, true},
    {"ck_seed", run_tiny("-dem_seed 2"), 2, {"-dem_seed 1", "-dem_seed 2"}, nullptr, true},
    {"ck_streaming", run_tiny("-dem_list_streaming false"), 2, {"-dem_list_streaming true", "false"}, nullptr, true},
    {"ck_theta", run_tiny("-dem_theta 27"), 2, {"-dem_theta 28", "-dem_theta 27"}, nullptr, true},
    {"ck_kn", run_tiny("-dem_kn 40000"), 2, {"-dem_kn 50000", "-dem_kn 40000"}, nullptr, true},
    {"ck_base", run_tiny("-dem_base_file {dir}/in_otherbase.h5"), 2, {"-dem_base_file", "fnv1a"}, nullptr, true},
    {"ck_cg", run_tiny("-cg_every 10"), 2, {"-cg_every 0", "-cg_every 10"}, nullptr, true},
};

const std::vector<Case> kSizesAndInputs = {
    {"dem_n_memory", run_tiny("-dem_n 2000000000"), 2, {"-dem_n", "bytes", "available"}},
    {"base_memory", "dem base " + kTiny + " -dem_lx 100000 -dem_ly 100000", 2, {"grains", "32-bit"}},
    {"no_folder", "rheology " + kJop + " -output {dir}/no_folder/x.h5", 2, {"-output", "no_folder", "does not exist"}},
    {"deep", "base " + kJop + " -flow_depth 1e300", 2, {"-flow_depth", "1e+300"}},
    {"table_end", "rheology {dir}/in_table.yaml -rheology_I_max 10", 2, {"-rheology_I_max", "valid range"}},
};

// Files in the scratch folder that belong to the output `name` (result, temporaries, lock).
std::vector<std::string> leftovers(const std::string& name, bool keep_checkpoint) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir())) {
    const std::string f = e.path().filename().string();
    if (keep_checkpoint && f == name + "_checkpoint.h5") continue;
    if (f.rfind(name + ".", 0) == 0 || f.rfind(name + "_", 0) == 0 || f.rfind("." + name + ".", 0) == 0) out.push_back(f);
  }
  return out;
}

void expect_one_error_line(const Out& o, int rc, const std::vector<std::string>& says) {
  EXPECT_EQ(o.rc, rc) << o.text;
  EXPECT_EQ(count_lines(o.text), 1) << o.text;
  EXPECT_EQ(o.text.rfind("stripes: error: ", 0), 0u) << o.text;
  EXPECT_EQ(o.text.find("PETSC"), std::string::npos) << o.text;
  for (const auto& s : says) EXPECT_NE(o.text.find(s), std::string::npos) << "missing '" << s << "' in: " << o.text;
}

void run_table(const std::vector<Case>& table) {
  make_inputs();
  for (const Case& c : table) {
    SCOPED_TRACE(c.name);
    std::string before;
    if (c.with_checkpoint) {
      checkpoint_for(c.name, c.spoil);
      before = bytes_of(at(c.name + "_checkpoint.h5"));
    }
    const bool own_output = c.args.find("-output") != std::string::npos;
    const Out o = stripes::test::run(expand(c.args) + (own_output ? "" : " -output " + at(c.name + ".h5")));
    expect_one_error_line(o, c.rc, c.says);
    EXPECT_EQ(leftovers(c.name, c.with_checkpoint), std::vector<std::string>{});
    if (c.with_checkpoint) EXPECT_EQ(bytes_of(at(c.name + "_checkpoint.h5")), before) << "the refused checkpoint was changed";
  }
}

}  // namespace

TEST(Hardening, BadBaseFiles) { run_table(kBaseFiles); }
TEST(Hardening, DamagedCheckpoints) { run_table(kDamagedCheckpoints); }
TEST(Hardening, CheckpointsOfOtherRuns) {
  make_other_base();
  run_table(kOtherRunsCheckpoints);
}
TEST(Hardening, SizesAndInputs) { run_table(kSizesAndInputs); }

// PETSc's and SLEPc's refusals: their message in one line, no traceback, exit 2.
TEST(Hardening, PetscErrorsAreOneLine) {
  // bench dispersion writes no file (it has no -output): only the one line is at stake
  const std::string bench = "bench dispersion " + kDefault + " -bench_k_num 2";
  expect_one_error_line(stripes::test::run(bench + " -st_type nonsense"), 2, {"PETSc/SLEPc", "ST type nonsense", "STSetType"});
  expect_one_error_line(stripes::test::run(bench + " -eps_nev 0"), 2, {"PETSc/SLEPc", "nev"});
}

// What a bash command line prints (stdout and stderr as it redirects them) and its exit status.
Out shell(const std::string& line) {
  FILE* p = popen(("bash -c '" + line + "'").c_str(), "r");
  std::string text;
  char buf[4096];
  while (fgets(buf, sizeof buf, p)) text += buf;
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text};
}

// A reader that stops early (`| head -1`) stops nothing: no "Caught signal", exit 0, the result written.
TEST(Hardening, ClosedPipeIsQuiet) {
  const std::string out = at("pipe.h5");
  const std::string cmd = std::string(STRIPES_BINARY) + " rheology " + kJop + " -rheology_I_num 20000 -output " + out;
  const Out o = shell(cmd + " 2>&1 | head -1; exit ${PIPESTATUS[0]}");
  const std::string& text = o.text;
  EXPECT_EQ(o.rc, 0) << text;
  EXPECT_EQ(count_lines(text), 1) << text;
  EXPECT_EQ(text.find("signal"), std::string::npos) << text;
  EXPECT_TRUE(fs::exists(out));
  io::H5File f(out, io::H5File::Mode::read);
  EXPECT_EQ(f.read_doubles("/rheology/I").size(), 20000u);
}

// A standard output that cannot be written fails the run in one line and leaves no result.
TEST(Hardening, FullStdoutFails) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  const std::string out = at("full.h5");
  const Out o = shell(std::string(STRIPES_BINARY) + " rheology " + kJop + " -output " + out + " 2>&1 >/dev/full");
  expect_one_error_line(o, 4, {"standard output", "No space left"});
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(leftovers("full", false), std::vector<std::string>{});
}

namespace {

// Waits until the log of a spawned run shows it has started its steps.
void wait_for_start(const fs::path& log) {
  for (int i = 0; i < 4000 && slurp(log).find("grains") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
}

}  // namespace

// SIGHUP and SIGQUIT stop `dem run` like SIGTERM: checkpoint, exit 0, the rerun resumes.
TEST(Hardening, HangupAndQuitCheckpoint) {
  const std::string out = at("hup.h5"), ck = at("hup_checkpoint.h5");
  const std::vector<std::string> args = {"dem", "run", kTiny, "-dem_base_file", base(), "-dem_t_end", "200",
                                         "-dem_checkpoint_dt", "0", "-output", out};
  long step = 0;
  for (int sig : {SIGHUP, SIGQUIT}) {
    SCOPED_TRACE(sig);
    const fs::path log = at("hup_" + std::to_string(sig) + ".log");
    const pid_t pid = stripes::test::spawn(args, log);
    wait_for_start(log);
    ::kill(pid, sig);
    EXPECT_EQ(stripes::test::wait_for(pid), 0) << slurp(log);
    EXPECT_NE(slurp(log).find("interrupted: checkpoint written at step"), std::string::npos) << slurp(log);
    ASSERT_TRUE(fs::exists(ck));
    EXPECT_FALSE(fs::exists(out));
    EXPECT_FALSE(fs::exists(out + ".lock"));
    io::H5File f(ck, io::H5File::Mode::read);
    const long now = f.read_integers("/state/counters").at(0);
    EXPECT_GT(now, step);  // the second leg resumed from the first and went on
    step = now;
  }
  EXPECT_NE(slurp(at("hup_" + std::to_string(SIGQUIT) + ".log")).find("resuming from"), std::string::npos);
}

// A signal during the set-up (here: placing and listing a 100 000-grain column on the tiny base,
// which takes many seconds) ends the run at once, in one line, with nothing left behind.
TEST(Hardening, SigtermDuringSetUpEndsAtOnce) {
  const std::string out = at("setup.h5");
  const fs::path log = at("sig_setup.log");
  const pid_t pid = stripes::test::spawn({"dem", "run", kTiny, "-dem_base_file", base(), "-dem_n", "100000",
                                          "-dem_t_end", "1", "-output", out},
                                         log);
  // the lock is taken once the signal handlers are in place and the command has started
  for (int i = 0; i < 4000 && !fs::exists(out + ".lock"); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto t0 = std::chrono::steady_clock::now();
  ::kill(pid, SIGTERM);
  EXPECT_EQ(stripes::test::wait_for(pid), 128 + SIGTERM) << slurp(log);
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(waited, 2.0) << "the signal was seen only after the set-up";
  EXPECT_EQ(slurp(log).find("grains ("), std::string::npos) << "the set-up finished before the signal: " << slurp(log);
  EXPECT_EQ(slurp(log), "stripes: stopped by signal 15\n");
  EXPECT_EQ(leftovers("setup", false), std::vector<std::string>{});
}

// Two runs on one output: the second is refused at once; a lock left by a dead run is taken over.
TEST(Hardening, OneRunPerOutput) {
  const std::string out = at("twice.h5");
  const std::vector<std::string> args = {"dem", "run", kTiny, "-dem_base_file", base(), "-dem_t_end", "200",
                                         "-dem_checkpoint_dt", "0", "-output", out};
  const fs::path log = at("twice.log");
  const pid_t first = stripes::test::spawn(args, log);
  wait_for_start(log);
  const auto t0 = std::chrono::steady_clock::now();
  const Out second = stripes::test::run("dem run " + kTiny + " -dem_base_file " + base() + " -output " + out);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
  expect_one_error_line(second, 2, {"in use by another stripes run", "pid " + std::to_string(first), "twice.h5.lock"});
  ::kill(first, SIGTERM);
  EXPECT_EQ(stripes::test::wait_for(first), 0) << slurp(log);
  EXPECT_FALSE(fs::exists(out + ".lock"));

  // a lock file whose process is gone (no flock held on it) is taken over with a note
  const std::string out2 = at("stale.h5");
  write_bytes(out2 + ".lock", "999999999 somewhere\n");
  const Out o = stripes::test::run("rheology " + kJop + " -output " + out2);
  EXPECT_EQ(o.rc, 0) << o.text;
  EXPECT_NE(o.text.find("stripes: note: took over the lock file"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("pid 999999999"), std::string::npos) << o.text;
  EXPECT_TRUE(fs::exists(out2));
  EXPECT_FALSE(fs::exists(out2 + ".lock"));
}

// A flipped bit in a result is an error when it is read, not a number.
TEST(Hardening, FlippedBitInAResultIsDetected) {
  const std::string copy_path = at("flipped_result.h5");
  copy(result(), copy_path);
  flip_in(copy_path, "/series/t");
  io::H5File f(copy_path, io::H5File::Mode::read);
  EXPECT_NO_THROW(f.read_doubles("/series/ux"));  // the other datasets are intact
  try {
    f.read_doubles("/series/t");
    ADD_FAILURE() << "read a corrupt dataset";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("/series/t"), std::string::npos) << e.what();
  }
}

// A resume with nothing left to do reports the state it resumed, the largest overlap included (it
// said "max overlap 0"): the same end line as the run that got there.
TEST(Hardening, ResumeWithNothingToDoReportsTheState) {
  (void)result();
  const Out again = stripes::test::run(result_args());
  EXPECT_EQ(again.rc, 0) << again.text;
  EXPECT_NE(again.text.find("resuming from"), std::string::npos) << again.text;
  EXPECT_NE(done_line(g_result_run.text), "");
  EXPECT_EQ(done_line(again.text), done_line(g_result_run.text));
}
