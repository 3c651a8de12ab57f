// Configuration as a user meets it (issue 12, rows 1, 7, 9 and the minor items on values): case
// files, option values, the layers case file < PETSC_OPTIONS < command line, -help, -dry_run.
// Every refusal: exit 2, one `stripes: error:` line (with the line number where a file is at
// fault), no output file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "../support/run_command.hpp"
#include "stripes/io/h5.hpp"

namespace fs = std::filesystem;
using stripes::test::Out;
using stripes::test::run;
using stripes::test::tmpdir;

namespace {

const std::string jop = std::string(STRIPES_SOURCE_DIR) + "/cases/jop2006.yaml";

std::string text_of(const std::string& path) { return stripes::test::slurp(path); }

std::string write_case(const std::string& name, const std::string& text) {
  const std::string path = tmpdir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

// The command run in `dir` with extra environment assignments ("A=1 B=2"); HOME points to `dir`
// unless env says otherwise, so that no ~/.petscrc of the machine plays a part.
Out run_in(const std::string& dir, const std::string& env, const std::string& args) {
  const std::string cmd = "cd '" + dir + "' && env -u PETSC_OPTIONS -u PETSC_OPTIONS_YAML HOME='" + dir + "' " + env +
                          " " + STRIPES_BINARY + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string text;
  char buf[4096];
  while (fgets(buf, sizeof buf, p)) text += buf;
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text};
}

// The line of the resolved case (-dry_run) for an option, blanks collapsed: " -name value (source)".
std::string resolved(const std::string& text, const std::string& name) {
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    if (l.rfind("  " + name + " ", 0) == 0) {
      std::string c;
      for (char ch : l)
        if (ch != ' ' || c.empty() || c.back() != ' ') c += ch;
      return c;
    }
  return "";
}

// 1-based line of the first line of `path` that starts with `prefix` (read here, not by stripes).
int line_of(const std::string& path, const std::string& prefix) {
  std::ifstream in(path);
  int n = 0;
  for (std::string l; std::getline(in, l);)
    if (++n, l.rfind(prefix, 0) == 0) return n;
  return -1;
}

struct Bad {
  std::string args;  // after the command name; "@" is replaced by the case file written from `text`
  std::string text;  // case file contents ("" = none written)
  std::vector<std::string> must;
};

void run_table(const std::vector<Bad>& table) {
  int i = 0;
  for (const auto& b : table) {
    std::string args = b.args;
    if (const auto at = args.find('@'); at != std::string::npos)
      args.replace(at, 1, write_case("t" + std::to_string(i) + ".yaml", b.text));
    ++i;
    SCOPED_TRACE(args);
    auto must = b.must;
    must.push_back("stripes: error:");
    stripes::test::expect_refusal(args, 2, must);
  }
}

}  // namespace

TEST(Config, BadCaseFiles) {
  const std::string flow = "flow:\n  theta: 30\n";
  run_table({
      {"base @", flow + "  theta: 20\n", {"line 3", "duplicate key 'theta' in section 'flow' (first at line 2)"}},
      {"base @", flow + "column:\n  degree: 8\nflow:\n  depth: 5\n", {"line 5", "duplicate section 'flow'"}},
      {"base @", flow + "---\nflow:\n  theta: 20\n", {"line 4", "2 YAML documents"}},
      {"base @", "flow:\n  theta: [30\n  depth: 3\n", {"line ", "malformed YAML"}},
      {"base @", "flow:\n  theta: 30\n   depth: 3\n", {"line 3", "malformed YAML"}},
      {"base @", "flow:\n  theta:\n", {"line 2", "has no value"}},
      {"base @", "", {"is empty"}},
      {"base @", "help: 1\n", {"line 1", "PETSc run-time option"}},
      {"base " + tmpdir(), "", {"is a directory"}},
  });
}

TEST(Config, BadValues) {
  run_table({
      {"base @", "flow:\n  theta: 0x1E\n", {"-flow_theta", "'0x1E'", "hexadecimal"}},
      {"base " + jop + " -flow_theta 0x1E", "", {"-flow_theta", "hexadecimal"}},
      {"base " + jop + " -column_degree 0x20", "", {"-column_degree", "hexadecimal"}},
      {"base " + jop + " -column_degree 32.0", "", {"-column_degree", "not an integer"}},
      {"base " + jop + " -flow_depth 1e400", "", {"-flow_depth", "beyond the range of a double"}},
      {"base " + jop + " -flow_depth 1e-400", "", {"-flow_depth", "below the smallest double"}},
      {"base " + jop + " -flow_depth inf", "", {"-flow_depth", "not a number"}},
      {"dispersion " + jop + " -dispersion_auto yes", "", {"-dispersion_auto", "not a boolean"}},
      // issue 12 row 5: a wavenumber whose k^2 overflows was a LAPACK failure per point (spectrum: exit 4)
      // issue 12 row 8: an option on the command line that this command does not read
      {"bench dispersion " + jop + " -output " + tmpdir() + "/b.h5", "", {"-output", "is not read by this command"}},
      {"dem run " + std::string(STRIPES_SOURCE_DIR) + "/cases/dem_tiny.yaml -csv " + tmpdir() + "/r.csv", "", {"-csv", "is not read by this command"}},
      {"base " + jop + " -cg_every 3", "", {"-cg_every", "command line", "is not read by this command"}},
      {"base " + jop + " -fit_exclude_base 3", "", {"-fit_exclude_base", "is not read by this command"}},
      {"rheology " + jop + " -flow_theta 30", "", {"-flow_theta", "is not read by this command"}},
      {"dispersion " + jop + " -dispersion_kx 1e200", "", {"-dispersion_kx", "a wavenumber in [-1e+10, 1e+10] 1/d"}},
      {"spectrum " + jop + " -spectrum_k 1e200", "", {"-spectrum_k", "a wavenumber in [0, 1e+10] 1/d"}},
      {"base " + jop + " -options_file /dev/null", "", {"-options_file", "not accepted"}},
      {"dem frob " + jop, "", {"unknown subcommand 'dem frob'", "base, run"}},
      // An unknown key is found wherever it stands (a PETSc 3.18 quirk once hid one, see case.cpp).
      {"base " + jop + " -column_degreee 3", "", {"-column_degreee"}},
      {"base " + jop + " -flow_theta 26 -base_brnch x", "", {"-base_brnch"}},
  });
}

// Issue 18: the prefixes a case may hold for other commands were a list of their own, apart from the
// command registry, and it lacked `stripes_` (dem stripes): `PETSC_OPTIONS=-stripes_n_max 3 stripes
// rheology ...` was refused while `-dispersion_k_num 3` passed. Every key that any command's -help
// lists may stand in PETSC_OPTIONS or a case file for a command that does not read its prefix.
TEST(Config, EveryCommandsKeysMayStandInACaseOfAnother) {
  const Out top = run("--help");
  ASSERT_EQ(top.rc, 0) << top.text;
  std::vector<std::string> commands;
  {
    std::istringstream in(top.text);
    bool listing = false;
    std::smatch m;
    for (std::string l; std::getline(in, l);) {
      if (l == "commands:") listing = true;
      else if (listing && l.empty()) break;
      else if (listing && std::regex_search(l, m, std::regex("^  ([a-z]+(?: [a-z]+)?)  "))) commands.push_back(m[1]);
    }
  }
  ASSERT_GE(commands.size(), 13u) << top.text;
  std::map<std::string, std::vector<std::string>> keys;  // command -> the keys its -help lists
  for (const std::string& c : commands) {
    const Out h = run(c + " -help");
    ASSERT_EQ(h.rc, 0) << c << h.text;
    std::istringstream in(h.text);
    std::smatch m;
    for (std::string l; std::getline(in, l);)
      if (std::regex_search(l, m, std::regex("^  (-[A-Za-z][A-Za-z0-9_]*) <"))) keys[c].push_back(m[1]);
    EXPECT_FALSE(keys[c].empty()) << c << h.text;
  }
  auto prefix = [](const std::string& key) { return key.substr(0, key.find('_') + 1); };  // "-dem_", "-output"
  for (const std::string target : {"rheology", "base"}) {
    std::set<std::string> own, used;
    for (const std::string& k : keys[target]) own.insert(prefix(k));
    std::string env;  // one key of every other prefix
    for (const auto& [c, ks] : keys)
      for (const std::string& k : ks)
        if (!own.count(prefix(k)) && used.insert(prefix(k)).second) env += " " + k + " 3";
    EXPECT_NE(env.find(" -stripes_"), std::string::npos) << env;
    EXPECT_NE(env.find(" -dispersion_"), std::string::npos) << env;
    const Out o = run_in(tmpdir(), "PETSC_OPTIONS='" + env + "'", target + " " + jop + " -dry_run");
    EXPECT_EQ(o.rc, 0) << target << ":" << env << "\n" << o.text;
  }
  const std::string with = write_case("with_stripes.yaml", text_of(jop) + "stripes:\n  n_max: 3\n");
  Out o = run_in(tmpdir(), "", "rheology " + with + " -dry_run");
  EXPECT_EQ(o.rc, 0) << o.text;
  // a prefix no command reads is still a typo
  o = run_in(tmpdir(), "PETSC_OPTIONS='-stripez_n_max 3'", "rheology " + jop + " -dry_run");
  EXPECT_EQ(o.rc, 2) << o.text;
  EXPECT_NE(o.text.find("-stripez_n_max"), std::string::npos) << o.text;
}

TEST(Config, SubnormalIsANumber) {
  // 1e-310 used to be "not a number": it is one (subnormal); the range check decides.
  const Out o = run("base " + jop + " -flow_depth 1e-310 -dry_run");
  ASSERT_EQ(o.rc, 0) << o.text;
  EXPECT_NE(resolved(o.text, "-flow_depth").find(" 1e-310 "), std::string::npos) << o.text;
}

TEST(Config, YamlBooleans) {
  const std::string base = text_of(jop);
  for (const auto& [word, value] : std::vector<std::pair<std::string, std::string>>{
           {"True", "true"}, {"TRUE", "true"}, {"true", "true"}, {"False", "false"}, {"false", "false"}}) {
    const std::string c = write_case("bool.yaml", base + "  auto: " + word + "\n");  // last section: dispersion
    const Out o = run("dispersion " + c + " -dry_run");
    ASSERT_EQ(o.rc, 0) << o.text;
    const std::string l = resolved(o.text, "-dispersion_auto");
    EXPECT_NE(l.find(" " + value + " "), std::string::npos) << word << ": " << l;
    EXPECT_NE(l.find("line " + std::to_string(line_of(c, "  auto:"))), std::string::npos) << l;
  }
}

TEST(Config, ThreeHundredPointTableIsReadInFull) {
  // Issue 12 row 1: 300 points (> 4095 characters) were cut to 256 without a word.
  std::ostringstream I, mu;
  I.precision(17);
  mu.precision(17);
  for (int i = 0; i < 300; ++i) {
    const double x = 1e-3 * std::pow(3e3, i / 299.0);
    I << (i ? ", " : "") << x;
    mu << (i ? ", " : "") << 0.38 + 0.26 * x / (0.279 + x);
  }
  const std::string c = write_case("table.yaml", "flow:\n  model: I\n  theta: 25\nrheology:\n  mu_law: table\n"
                                                 "  phi_law: none\n  mu_table_I: [" + I.str() + "]\n  mu_table_mu: [" +
                                                     mu.str() + "]\n");
  ASSERT_GT(I.str().size(), 4096u);
  const Out o = run("rheology " + c + " -dry_run");
  ASSERT_EQ(o.rc, 0) << o.text;
  for (const char* key : {"-rheology_mu_table_I", "-rheology_mu_table_mu"}) {
    const std::string l = resolved(o.text, key);
    EXPECT_EQ(std::count(l.begin(), l.end(), ','), 299) << key;
  }
}

TEST(Config, AFullTableFitsTheResultsProvenance) {
  // The largest table an option takes (4096 points, ~170 kB of text) is repeated in the result's
  // `options` and `option_sources` attributes, past HDF5's 64 kB compact-attribute limit: the
  // 1.8 file format stores them densely, and they read back whole.
  std::ostringstream I, mu;
  I.precision(17);
  mu.precision(17);
  constexpr int n = 4096;
  double last = 0;
  for (int i = 0; i < n; ++i) {
    const double x = 1e-3 * std::pow(2e3, i / (n - 1.0));
    I << (i ? ", " : "") << x;
    mu << (i ? ", " : "") << (last = 0.38 + 0.26 * x / (0.279 + x));
  }
  const std::string c = write_case("big.yaml", "flow:\n  model: I\n  theta: 25\nrheology:\n  mu_law: table\n"
                                               "  phi_law: none\n  mu_table_I: [" + I.str() + "]\n  mu_table_mu: [" +
                                                   mu.str() + "]\n");
  const std::string out = tmpdir() + "/big_base.h5";
  const Out o = run("base " + c + " -output " + out);
  ASSERT_EQ(o.rc, 0) << o.text.substr(0, 2000);
  stripes::io::H5File f(out, stripes::io::H5File::Mode::read);
  const std::string opts = f.read_attr_string("/", "options");
  ASSERT_GT(opts.size(), 65536u);
  std::ostringstream tail;
  tail.precision(17);
  tail << last;
  EXPECT_NE(opts.find(tail.str()), std::string::npos) << "the table's last value is missing";
  EXPECT_GT(f.read_attr_string("/", "option_sources").size(), 65536u);
}

TEST(Config, ManyKeys) {
  // Issue 12 row 7: past ~490 keys PETSc said "Out of memory" (its database holds 512 options in
  // all): 400 keys of another module are read, 600 are refused in one line that says why.
  auto many = [](int n) {
    std::string text = stripes::test::slurp(jop) + "dem:\n";
    for (int i = 0; i < n; ++i) text += "  key" + std::to_string(i) + ": " + std::to_string(i) + "\n";
    return write_case("many.yaml", text);
  };
  const Out o = run("base " + many(400) + " -dry_run");
  EXPECT_EQ(o.rc, 0) << o.text.substr(0, 2000);
  EXPECT_NE(o.text.find("-dem_key399"), std::string::npos);
  stripes::test::expect_refusal("base " + many(600), 2, {"stripes: error:", "line ", "at most 512 options"});
}

TEST(Config, PetscrcFilesAreNotRead) {
  // Issue 12 row 9: a .petscrc (here or in HOME) changed the case silently.
  const std::string dir = tmpdir() + "/rc";
  fs::create_directories(dir);
  std::ofstream(dir + "/.petscrc") << "-column_degree 40\n";
  std::ofstream(dir + "/petscrc") << "-column_degree 44\n";
  const Out o = run_in(dir, "", "base " + jop + " -dry_run");
  ASSERT_EQ(o.rc, 0) << o.text;
  const std::string l = resolved(o.text, "-column_degree");
  EXPECT_NE(l.find(" 32 "), std::string::npos) << l;
  EXPECT_NE(l.find("line " + std::to_string(line_of(jop, "  degree:"))), std::string::npos) << l;
}

TEST(Config, LayersAndTheirSourcesInTheProvenance) {
  // case file < PETSC_OPTIONS < command line, each value recorded with its source.
  const std::string dir = tmpdir();
  Out o = run_in(dir, "PETSC_OPTIONS='-column_degree 40'", "base " + jop + " -dry_run");
  ASSERT_EQ(o.rc, 0) << o.text;
  EXPECT_NE(resolved(o.text, "-column_degree").find(" 40 (environment PETSC_OPTIONS)"), std::string::npos) << o.text;
  o = run_in(dir, "PETSC_OPTIONS='-column_degree 40'", "base " + jop + " -column_degree 36 -dry_run");
  ASSERT_EQ(o.rc, 0) << o.text;
  EXPECT_NE(resolved(o.text, "-column_degree").find(" 36 (command line)"), std::string::npos) << o.text;

  const std::string h5 = dir + "/layers.h5";
  o = run_in(dir, "PETSC_OPTIONS='-column_degree 40'", "base " + jop + " -flow_theta 26 -output " + h5);
  ASSERT_EQ(o.rc, 0) << o.text;
  EXPECT_NE(o.text.find("column degree 40"), std::string::npos) << o.text;
  stripes::io::H5File f(h5, stripes::io::H5File::Mode::read);
  const std::string src = f.read_attr_string("/", "option_sources");
  EXPECT_NE(src.find("-column_degree 40  (environment PETSC_OPTIONS)"), std::string::npos) << src;
  EXPECT_NE(src.find("-flow_theta 26  (command line)"), std::string::npos) << src;
  EXPECT_NE(src.find("-flow_depth 10.0  (case file '" + jop + "' line " + std::to_string(line_of(jop, "  depth:")) + ")"),
            std::string::npos)
      << src;
}

TEST(Config, PetscOptionsYamlIsRefused) {
  const Out o = run_in(tmpdir(), "PETSC_OPTIONS_YAML='column_degree: 40'", "base " + jop + " -dry_run");
  EXPECT_EQ(o.rc, 2) << o.text;
  EXPECT_EQ(stripes::test::count_lines(o.text), 1) << o.text;
  EXPECT_NE(o.text.find("PETSC_OPTIONS_YAML"), std::string::npos) << o.text;
}

TEST(Config, HelpIsOursFirst) {
  Out o = run("base -help");
  ASSERT_EQ(o.rc, 0) << o.text;
  EXPECT_NE(o.text.find("-flow_theta <real>  inclination angle [deg]"), std::string::npos) << o.text;
  EXPECT_EQ(o.text.find("-snes_type"), std::string::npos);
  EXPECT_EQ(o.text.find("Options for all PETSc programs"), std::string::npos);
  EXPECT_EQ(o.text.find("----"), std::string::npos);
  o = run("base -help petsc");
  ASSERT_EQ(o.rc, 0);
  const auto ours = o.text.find("-flow_theta"), theirs = o.text.find("-snes_type");
  ASSERT_NE(theirs, std::string::npos);
  EXPECT_LT(ours, theirs);
  EXPECT_NE(o.text.find("-eps_nev"), std::string::npos);
  // After a case file, with its values.
  for (const char* h : {"--help", "-h", "-help"}) {
    o = run("base " + jop + " " + h);
    EXPECT_EQ(o.rc, 0) << h << o.text;
    EXPECT_NE(o.text.find("now 25 (case file"), std::string::npos) << h << o.text;
  }
}

TEST(Config, DryRunListsTheResolvedCaseAndDoesNoWork) {
  const std::string out = tmpdir() + "/dry/x.h5";
  fs::remove_all(tmpdir() + "/dry");
  const Out o = run("dispersion " + jop + " -flow_theta 27 -dry_run -output " + out);
  ASSERT_EQ(o.rc, 0) << o.text;
  EXPECT_FALSE(fs::exists(tmpdir() + "/dry"));  // not even the folder
  EXPECT_EQ(o.text.find("verdict"), std::string::npos);
  EXPECT_NE(resolved(o.text, "-flow_theta").find(" 27 (command line)"), std::string::npos) << o.text;
  EXPECT_NE(resolved(o.text, "-flow_depth").find("line " + std::to_string(line_of(jop, "  depth:")) + ")"),
            std::string::npos)
      << o.text;
  EXPECT_NE(resolved(o.text, "-column_method").find("chebyshev (default)"), std::string::npos) << o.text;
  EXPECT_NE(resolved(o.text, "-output").find(out), std::string::npos);
  // A dry run judges the options as a run would.
  stripes::test::expect_refusal("dispersion " + jop + " -dry_run -flow_thetaa 3", 2, {"-flow_thetaa"});
}

TEST(Config, GroupsListTheirSubcommands) {
  Out o = run("dem");
  EXPECT_EQ(o.rc, 2);
  for (const char* s : {"dem base", "dem run"}) EXPECT_NE(o.text.find(s), std::string::npos) << o.text;
  o = run("dem --help");
  EXPECT_EQ(o.rc, 0);
  EXPECT_NE(o.text.find("dem run"), std::string::npos);
  o = run("bench");
  EXPECT_EQ(o.rc, 2);
  EXPECT_NE(o.text.find("bench accuracy"), std::string::npos) << o.text;
}
