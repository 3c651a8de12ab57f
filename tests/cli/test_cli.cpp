// The command as a user meets it: bad input gives one line naming key, value and what is allowed,
// exit status 2 and no output file; no steady state gives exit 3; results carry provenance.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "../support/run_command.hpp"
#include "stripes/io/h5.hpp"

namespace fs = std::filesystem;

namespace {

using stripes::test::Out;
using stripes::test::run;
using stripes::test::tmpdir;

std::string write_case(const std::string& name, const std::string& text) {
  const std::string path = tmpdir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

const std::string jop = std::string(STRIPES_SOURCE_DIR) + "/cases/jop2006.yaml";

void expect_input_error(const std::string& args, std::vector<std::string> must_contain) {
  must_contain.push_back("stripes: error:");
  stripes::test::expect_refusal(args, 2, must_contain);
}

}  // namespace

TEST(Cli, MissingCaseFile) { expect_input_error("base /nonexistent/case.yaml", {"/nonexistent/case.yaml", "cannot be read"}); }

TEST(Cli, MalformedYaml) {
  expect_input_error("base " + write_case("bad.yaml", "flow:\n  theta: [30\n  depth: : 3\n"), {"malformed YAML"});
}

TEST(Cli, UnknownKeyInCase) {
  expect_input_error("base " + write_case("typo.yaml", "flow:\n  model: I\n  thetaa: 25\n"), {"-flow_thetaa", "25"});
}

TEST(Cli, UnknownKeyWithoutPrefix) { expect_input_error("base " + jop + " -thetta 30", {"-thetta"}); }

TEST(Cli, UnknownCommand) {
  const Out o = run("frobnicate " + jop);
  EXPECT_EQ(o.rc, 2);
  EXPECT_NE(o.text.find("unknown command 'frobnicate'"), std::string::npos);
}

TEST(Cli, AngleOutOfRange) { expect_input_error("base " + jop + " -flow_theta 95", {"-flow_theta", "'95'", "(0, 90)"}); }
TEST(Cli, NegativeDepth) { expect_input_error("base " + jop + " -flow_depth -3", {"-flow_depth", "'-3'", "positive"}); }
TEST(Cli, NonNumericValue) { expect_input_error("base " + jop + " -flow_depth abc", {"-flow_depth", "'abc'", "not a number"}); }
TEST(Cli, NonPositiveLawParameter) { expect_input_error("rheology " + jop + " -rheology_I_0 0", {"-rheology_I_0", "'0'"}); }
TEST(Cli, UnorderedIRange) {
  expect_input_error("rheology " + jop + " -rheology_I_min 1 -rheology_I_max 0.1", {"I_min", "ordered"});
}
TEST(Cli, UnorderedKRange) {
  expect_input_error("dispersion " + jop + " -dispersion_k_min 2 -dispersion_k_max 1", {"k_min", "ordered"});
}
TEST(Cli, BadChoice) { expect_input_error("base " + jop + " -flow_model X", {"-flow_model", "'X'", "N, I, C"}); }

TEST(Cli, NoSteadyStateExitsThree) {
  Out o = run("base " + jop + " -flow_theta 40 -output " + tmpdir() + "/acc.h5");
  EXPECT_EQ(o.rc, 3) << o.text;
  EXPECT_NE(o.text.find("accelerating"), std::string::npos);
  EXPECT_EQ(o.text.find("surface velocity"), std::string::npos);  // no numbers
  EXPECT_FALSE(fs::exists(tmpdir() + "/acc.h5"));
  o = run("base " + jop + " -flow_theta 15 -output " + tmpdir() + "/arr.h5");
  EXPECT_EQ(o.rc, 3) << o.text;
  EXPECT_NE(o.text.find("arrested"), std::string::npos);
}

TEST(Cli, HelpListsOptionsWithUnits) {
  const Out o = run("base -help");
  EXPECT_EQ(o.rc, 0) << o.text;
  EXPECT_NE(o.text.find("-flow_theta"), std::string::npos);
  EXPECT_NE(o.text.find("[deg]"), std::string::npos);
  EXPECT_NE(o.text.find("-flow_depth"), std::string::npos);
  const Out top = run("--help");
  for (const char* c : {"rheology", "base", "dispersion"}) EXPECT_NE(top.text.find(c), std::string::npos) << c;
}

TEST(Cli, CommandLineOverridesCase) {
  const std::string out = tmpdir() + "/over.h5";
  const Out o = run("base " + jop + " -flow_theta 27 -output " + out);
  ASSERT_EQ(o.rc, 0) << o.text;
  EXPECT_NE(o.text.find("theta = 27.0000 deg"), std::string::npos) << o.text;
}

TEST(Cli, ResultsCarryProvenanceAndUnits) {
  const std::string out = tmpdir() + "/prov.h5", csv = tmpdir() + "/prov.csv";
  const Out o = run("base " + jop + " -output " + out + " -csv " + csv);
  ASSERT_EQ(o.rc, 0) << o.text;
  stripes::io::H5File f(out, stripes::io::H5File::Mode::read);
  EXPECT_FALSE(f.read_attr_string("/", "git_revision").empty());
  EXPECT_NE(f.read_attr_string("/", "options").find("-flow_theta 25"), std::string::npos);
  EXPECT_EQ(f.read_attr_string("/", "created_utc").back(), 'Z');
  EXPECT_EQ(f.read_attr_string("/base/U", "units"), "sqrt(g d)");
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "I_theta,phi,surface_velocity,mean_velocity,froude");
}

TEST(Cli, RheologyWindowMatchesIndependentCriterion) {
  // The printed Barker et al. (2015) window for Jop's glass beads against the criterion evaluated
  // here from scratch: C(I) = 4ν² − 4ν + μ²(1 − ν/2)², ν = Iμ'/μ, well-posed where C < 0.
  const Out o = run("rheology " + jop + " -output " + tmpdir() + "/rh.h5");
  ASSERT_EQ(o.rc, 0) << o.text;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(o.text, m, std::regex("\nwell-posed: ([0-9.e+-]+) < I < ([0-9.e+-]+)\n"))) << o.text;
  const double a = std::stod(m[1]), b = std::stod(m[2]);
  const double ms = std::tan(20.9 * M_PI / 180), m2 = std::tan(32.76 * M_PI / 180), I0 = 0.279;
  auto C = [&](double I) {
    const double mu = ms + (m2 - ms) * I / (I0 + I), dmu = (m2 - ms) * I0 / ((I0 + I) * (I0 + I));
    const double nu = I * dmu / mu;
    return 4 * nu * nu - 4 * nu + mu * mu * (1 - nu / 2) * (1 - nu / 2);
  };
  auto root = [&](double lo, double hi) {
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      ((C(lo) < 0) == (C(mid) < 0) ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  EXPECT_NEAR(a, root(1e-4, 0.1), 1e-9);
  EXPECT_NEAR(b, root(0.2, 5.0), 1e-9);
  EXPECT_LT(C(0.5 * (a + b)), 0.0);
}

TEST(Cli, LinksExactlyOneHdf5) {
  const std::string cmd = std::string("ldd ") + STRIPES_BINARY + " | grep -c 'libhdf5[._]'";
  FILE* p = popen(cmd.c_str(), "r");
  int n = -1;
  ASSERT_EQ(fscanf(p, "%d", &n), 1);
  pclose(p);
  EXPECT_EQ(n, 1);
  FILE* q = popen((std::string("ldd ") + STRIPES_BINARY + " | grep 'libhdf5[._]'").c_str(), "r");
  char line[512] = {0};
  ASSERT_TRUE(fgets(line, sizeof(line), q));
  pclose(q);
  EXPECT_NE(std::string(line).find("openmpi"), std::string::npos) << line;
}

TEST(Cli, DispersionRunsOnTheNewtonianFilm) {
  // Model N through the command: the leading mode at k = 1 is the surface roll mode, the root
  // −0.246678328504… of the stream-function determinant (tests/stability/test_newtonian_film.cpp).
  const std::string csv = tmpdir() + "/n.csv";
  const Out o = run("dispersion " + std::string(STRIPES_SOURCE_DIR) +
                    "/cases/newtonian.yaml -dispersion_k_min 1 -dispersion_k_max 1 -dispersion_k_num 1 -output " +
                    tmpdir() + "/n.h5 -csv " + csv);
  ASSERT_EQ(o.rc, 0) << o.text;
  std::ifstream in(csv);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  // The first four columns keep their order; the verdict follows.
  EXPECT_EQ(header.rfind("k,growth_rate,frequency,converged,", 0), 0u) << header;
  EXPECT_EQ(header.substr(header.rfind(',') + 1), "verdict");
  double k, gr, fr, conv;
  ASSERT_EQ(std::sscanf(row.c_str(), "%lf,%lf,%lf,%lf", &k, &gr, &fr, &conv), 4) << row;
  EXPECT_NEAR(gr, -0.2466783285045, 1e-11);
  EXPECT_EQ(fr, 0.0);
  EXPECT_EQ(conv, 1.0);
  EXPECT_EQ(row.substr(row.rfind(',') + 1), "stable");
  EXPECT_NE(o.text.find("\nverdict: stable\n"), std::string::npos) << o.text;
}

TEST(Cli, BenchDispersionPrintsItsTable) {
  // The timing table of issue 3 (timings themselves are not asserted): three solvers on the same
  // sweep at the degree the command picked, each with its error against the reference degree.
  const Out o = run("bench dispersion " + jop + " -flow_model I -bench_k_num 10");
  ASSERT_EQ(o.rc, 0) << o.text;
  const std::regex row(R"((SLEPc shift-invert, dense LU|SLEPc shift-invert, MUMPS|dense QZ \(LAPACK\))\s+([0-9.eE+-]+)\s+([0-9.eE+-]+)\s+([0-9.eE+-]+))");
  int rows = 0;
  for (std::sregex_iterator it(o.text.begin(), o.text.end(), row), end; it != end; ++it, ++rows) {
    const double err = std::stod((*it)[4]);
    // QZ at the chosen degree is within the 1e-8 it was chosen for (every k is checked with 10
    // points); SLEPc adds its own convergence tolerance on top
    EXPECT_LT(err, (*it)[1] == "dense QZ (LAPACK)" ? 1e-8 : 1e-6) << (*it)[0];
  }
  EXPECT_EQ(rows, 3) << o.text;
  EXPECT_NE(o.text.find("speed-up over dense QZ"), std::string::npos) << o.text;
}

TEST(Cli, SpectrumReportsTheHiddenInstability) {
  // Finding 1 of issue 8 through the command: the whole classified spectrum at one k, the verdict
  // line, and the HDF5 file with a level per resolution and the leading eigenvector.
  const std::string h5 = tmpdir() + "/spectrum.h5";
  const Out o = run("spectrum " + jop + " -rheology_phi_max 0.65 -rheology_phi_slope 0.3 -flow_depth 20 -flow_theta 30 "
                    "-spectrum_k 2.1 -output " + h5);
  ASSERT_EQ(o.rc, 0) << o.text;
  EXPECT_NE(o.text.find("\nverdict: unstable\n"), std::string::npos) << o.text;
  stripes::io::H5File f(h5, stripes::io::H5File::Mode::read);
  EXPECT_EQ(f.read_attr_string("/spectrum", "verdict"), "unstable");
  EXPECT_GT(f.read_attr_double("/spectrum", "leading_re"), 0.01);
  EXPECT_EQ(f.read_attr_double("/spectrum", "leading_im"), 0.0);
}

TEST(Cli, DispersionSaysIllPosedAndPrintsNoGrowthRate) {
  // Finding 4: model I outside Barker's window with kx != 0.
  const std::string csv = tmpdir() + "/ill.csv";
  const Out o = run("dispersion " + std::string(STRIPES_SOURCE_DIR) + "/cases/default.yaml -flow_depth 20 -flow_theta 21.5 "
                    "-dispersion_kx 1 -dispersion_k_min 0.01 -dispersion_k_max 0.01 -dispersion_k_num 1 -output " +
                    tmpdir() + "/ill.h5 -csv " + csv);
  ASSERT_EQ(o.rc, 0) << o.text;
  EXPECT_NE(o.text.find("\nverdict: ill-posed\n"), std::string::npos) << o.text;
  std::ifstream in(csv);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  EXPECT_EQ(row.rfind("0.01,nan,nan,0,", 0), 0u) << row;
  EXPECT_EQ(row.substr(row.rfind(',') + 1), "ill-posed");
}

TEST(Cli, NestedCheckDegreeIsRefused) {
  const Out o = run("dispersion " + jop + " -dispersion_check_degree 24 -output " + tmpdir() + "/x.h5");
  EXPECT_EQ(o.rc, 2) << o.text;
  EXPECT_NE(o.text.find("shares grid points with degree 32"), std::string::npos) << o.text;
  EXPECT_FALSE(fs::exists(tmpdir() + "/x.h5"));
}

// The dense glass beads of issue 11 (Φ = 0.65 − 0.3 I, μ_b = 0, h = 20) on a small ladder.
const std::string dense_c = jop + " -rheology_phi_max 0.65 -rheology_phi_slope 0.3 -rheology_mu_b 0 -flow_depth 20"
                                  " -onset_check_degree 25 -onset_max_degree 52 -onset_k_max 2";

TEST(Cli, OnsetRefusesARangeWithoutOnset) {
  // Stable at 27° and 28°: no physical answer in the range, exit 3, one line, no file.
  stripes::test::expect_refusal("onset " + dense_c + " -onset_theta_min 27 -onset_theta_max 28 -onset_k_num 3", 3,
                                {"no onset in [27, 28] deg"});
}

TEST(Cli, OnsetPrintsItsHeadlines) {
  const std::string out = tmpdir() + "/onset.h5";
  // The full ladder (signs only) on the stripe mode's band near its onset, where every angle is decided.
  const std::string dense_full = jop + " -rheology_phi_max 0.65 -rheology_phi_slope 0.3 -rheology_mu_b 0 -flow_depth 20"
                                       " -onset_k_min 0.6 -onset_k_max 1.2";
  const Out o = run("onset " + dense_full + " -onset_theta_min 29.5 -onset_theta_max 30.0 -onset_theta_tol 0.05 -onset_k_num 3"
                    " -onset_k_rtol 1e-2 -onset_flat_steps 2 -onset_width_span 1 -onset_branch_angles 3 -onset_branch_k_num 5"
                    " -onset_branch_steps 1 -onset_oblique_kx 0.2 -output " + out);
  ASSERT_EQ(o.rc, 0) << o.text;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(o.text, m, std::regex(R"(\ntheta_c = ([0-9.]+) deg\n)"))) << o.text;
  const double theta_c = std::stod(m[1]);
  ASSERT_TRUE(std::regex_search(o.text, m, std::regex(R"(\nbracket: \[([0-9.]+), ([0-9.]+)\] deg)"))) << o.text;
  const double lo = std::stod(m[1]), hi = std::stod(m[2]);
  EXPECT_LE(hi - lo, 0.05 + 1e-6);
  EXPECT_GE(theta_c, lo - 1e-6);
  EXPECT_LE(theta_c, hi + 1e-6);
  EXPECT_NE(o.text.find("): certified (every k stable at the lower end"), std::string::npos) << o.text;
  // The short-wave tail's own neutral angle (docs/model.md §15), the lowest of the surface mode's
  // neutral curve, lies below this k-range's unstable end.
  ASSERT_TRUE(std::regex_search(o.text, m, std::regex(R"(\ntheta_inf = ([0-9.]+) deg)"))) << o.text;
  EXPECT_LT(std::stod(m[1]), hi);
  ASSERT_TRUE(std::regex_search(o.text, m, std::regex(R"(\nk_c = ([0-9.eE+-]+) 1/d)"))) << o.text;
  const double k_c = std::stod(m[1]);
  ASSERT_TRUE(std::regex_search(o.text, m, std::regex(R"(\nlambda_c/h = ([0-9.eE+-]+))"))) << o.text;
  EXPECT_NEAR(std::stod(m[1]), 2 * M_PI / (k_c * 20.0), 1e-5 * std::stod(m[1]));
  EXPECT_TRUE(std::regex_search(o.text, std::regex(R"(\nverdict at theta_c: (stable|unstable|unresolved))"))) << o.text;
  // Model C with mu_b = 0 is ill-posed downslope (docs/model.md §10.3): never "the first instability".
  EXPECT_NE(o.text.find("\noblique verdict: ill-posed\n"), std::string::npos) << o.text;
  // W = 120.15: the n nearest k_c is round(k_c W / 2π).
  ASSERT_TRUE(std::regex_search(o.text, m, std::regex(R"(n nearest k_c = ([0-9]+))"))) << o.text;
  EXPECT_EQ(std::stoi(m[1]), static_cast<int>(std::lround(k_c * 120.15 / (2 * M_PI))));
  stripes::io::H5File f(out, stripes::io::H5File::Mode::read);
  EXPECT_FALSE(f.read_attr_string("/", "git_revision").empty());
  EXPECT_NE(f.read_attr_string("/", "options").find("-onset_theta_min 29.5"), std::string::npos);
  EXPECT_NEAR(f.read_attr_double("/onset", "theta_c"), theta_c, 1e-5);
  EXPECT_EQ(f.read_attr_integer("/onset", "certified"), 1);
  EXPECT_LT(f.read_attr_double("/onset", "theta_inf"), hi);
  EXPECT_GE(f.read_doubles("/onset/theta").size(), 3u);
  EXPECT_FALSE(f.read_doubles("/onset/curve/k").empty());
}

TEST(Cli, OnsetJustBelowTheEndOfSteadyFlow) {
  // The striped-state rheology (cases/stripes/striped_fit) has no steady flow above atan(max mu);
  // its onset lies 0.1 deg below. The width's modes, asked for 0.2 deg above theta_c, are compared at
  // the bracket's unstable end instead of ending the command (it used to exit 3, "accelerating").
  const std::string c = std::string(STRIPES_SOURCE_DIR) + "/cases/stripes/striped_fit/t36_w120.yaml";
  const std::string out = tmpdir() + "/onset_top.h5";
  const Out o = run("onset " + c + " -onset_theta_min 32.2 -onset_theta_max 32.3 -onset_branches 0 -onset_oblique_kx 0.2"
                    " -onset_k_min 0.05 -onset_k_num 5 -onset_width_dtheta 0.2 -output " + out);
  ASSERT_EQ(o.rc, 0) << o.text;
  // max of the case's cubic mu(I) on its range, independently: the root of mu' = c1 + 2 c2 I + 3 c3 I^2
  const double c1 = 2.84728549, c2 = -2.618073302, c3 = 0.7892038128, c0 = -0.3862087914;
  const double I = (-2 * c2 - std::sqrt(4 * c2 * c2 - 12 * c3 * c1)) / (6 * c3);
  const double top = std::atan(c0 + c1 * I + c2 * I * I + c3 * I * I * I) * 180 / M_PI;
  stripes::io::H5File f(out, stripes::io::H5File::Mode::read);
  const double theta_c = f.read_attr_double("/onset", "theta_c"), at = f.read_attr_double("/onset", "n_first_theta");
  EXPECT_GT(theta_c, 32.2);
  EXPECT_LT(theta_c, top);
  EXPECT_GT(theta_c + 0.2, top);  // the asked angle has no steady flow ...
  EXPECT_EQ(at, f.read_attr_double("/onset", "bracket_hi"));  // ... so the bracket's unstable end is used
  EXPECT_LT(at, top);
  EXPECT_NE(o.text.find("at theta = "), std::string::npos) << o.text;
}

TEST(Cli, IntegersThatDoNotFitAreRefused) {
  // Issue 12, row 2: 4294967320 used to wrap to 24.
  const Out o = run("base " + jop + " -column_degree 4294967320 -output " + tmpdir() + "/wrap.h5");
  EXPECT_EQ(o.rc, 2) << o.text;
  EXPECT_NE(o.text.find("does not fit a 32-bit integer"), std::string::npos) << o.text;
  EXPECT_FALSE(fs::exists(tmpdir() + "/wrap.h5"));
}

TEST(Cli, AnOutputNeverReplacesAnInput) {
  // Issue 12, row 3: -output = the case file, -csv = -output.
  const std::string c = tmpdir() + "/mine.yaml";
  fs::copy_file(jop, c, fs::copy_options::overwrite_existing);
  const auto before = fs::file_size(c);
  Out o = run("base " + c + " -output " + c);
  EXPECT_EQ(o.rc, 2) << o.text;
  EXPECT_NE(o.text.find("is the case file"), std::string::npos) << o.text;
  EXPECT_EQ(fs::file_size(c), before);
  o = run("base " + c + " -output " + tmpdir() + "/same.h5 -csv " + tmpdir() + "/./same.h5");
  EXPECT_EQ(o.rc, 2) << o.text;
  EXPECT_NE(o.text.find("is also the -output file"), std::string::npos) << o.text;
}

TEST(Cli, StrayArgumentsAreRefused) {
  // Issue 12, row 8: a second case file, a second value.
  Out o = run("base " + jop + " " + jop);
  EXPECT_EQ(o.rc, 2) << o.text;
  EXPECT_NE(o.text.find("unexpected argument"), std::string::npos) << o.text;
  o = run("base " + jop + " -flow_theta 30 35");
  EXPECT_EQ(o.rc, 2) << o.text;
  EXPECT_NE(o.text.find("unexpected argument '35'"), std::string::npos) << o.text;
  // A negative value is a value, not an option.
  o = run("dispersion " + std::string(STRIPES_SOURCE_DIR) + "/cases/default.yaml -dispersion_kx -0.5 -dispersion_k_num 1 "
          "-dispersion_k_min 1 -dispersion_k_max 1 -output " + tmpdir() + "/neg.h5");
  EXPECT_EQ(o.rc, 0) << o.text;
}

TEST(Cli, UnwritableOutputsAreRefusedBeforeAnyWork) {
  // Issue 12, rows 4 and 10: a bad -csv or -output used to fail (exit 1) after the computation, the
  // HDF5 already renamed into place.
  const std::string h5 = tmpdir() + "/early.h5";
  fs::remove(h5);
  Out o = run("dispersion " + jop + " -output " + h5 + " -csv /proc/x.csv");
  EXPECT_EQ(o.rc, 2) << o.text;
  EXPECT_NE(o.text.find("option -csv: value '/proc/x.csv': cannot create a file"), std::string::npos) << o.text;
  EXPECT_EQ(o.text.find("verdict"), std::string::npos) << "the sweep ran before the refusal";
  EXPECT_FALSE(fs::exists(h5));
  o = run("base " + jop + " -output " + tmpdir());
  EXPECT_EQ(o.rc, 2) << o.text;
  EXPECT_NE(o.text.find("is a directory"), std::string::npos) << o.text;
}

TEST(Cli, SlepcOptionsAreNotSilentlyIgnoredByDispersion) {
  // The verdicts use dense QZ: an -eps_* option would change nothing, so it is an error, not a no-op.
  const Out o = run("dispersion " + jop + " -eps_nev 20 -output " + tmpdir() + "/eps.h5");
  EXPECT_EQ(o.rc, 2) << o.text;
  EXPECT_NE(o.text.find("-eps_nev"), std::string::npos) << o.text;
  EXPECT_FALSE(fs::exists(tmpdir() + "/eps.h5"));
}
