// Case files (yaml-cpp) and option values (public PETSc API): what is read, what is refused, and
// where each refusal points (issue 12, rows 1 and 7 and the minor items on values).
#include <gtest/gtest.h>
#include <petscsys.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "stripes/io/case.hpp"
#include "stripes/io/error.hpp"
#include "stripes/io/options.hpp"

namespace fs = std::filesystem;
using stripes::io::CaseEntry;
using stripes::io::InputError;

namespace {

std::string scratch(const std::string& name, const std::string& text) {
  const fs::path d = fs::temp_directory_path() / ("stripes_case_" + std::to_string(::getpid()));
  fs::create_directories(d);
  const std::string p = (d / name).string();
  std::ofstream(p) << text;
  return p;
}

std::map<std::string, std::string> as_map(const std::vector<CaseEntry>& e) {
  std::map<std::string, std::string> m;
  for (const auto& x : e) m[x.option] = x.value;
  return m;
}

// The message of the InputError that parsing `text` throws (empty when none).
std::string refusal(const std::string& text) {
  try {
    stripes::io::parse_case(scratch("bad.yaml", text));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// An independent reader of the shipped cases' simple form: "section:" lines, then "  key: value"
// lines, '#' comments; a flow list [a, b] or a bare a,b list stays comma-joined without blanks.
std::map<std::string, std::string> simple_reader(const std::string& path) {
  std::map<std::string, std::string> m;
  std::ifstream in(path);
  std::string section;
  for (std::string line; std::getline(in, line);) {
    line = line.substr(0, line.find('#'));
    while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.pop_back();
    if (line.empty()) continue;
    const auto colon = line.find(':');
    std::string key = line.substr(0, colon), value = line.substr(colon + 1);
    const bool indented = key[0] == ' ';
    key.erase(0, key.find_first_not_of(' '));
    value.erase(0, value.find_first_not_of(' '));
    if (!indented && value.empty()) {
      section = key + "_";
      continue;
    }
    std::string v;
    for (char c : value)
      if (c != ' ' && c != '[' && c != ']') v += c;
    m[(indented ? section : "") + key] = v;
  }
  return m;
}

}  // namespace

TEST(Case, ShippedCasesReadAsTheirTextSays) {
  int files = 0;
  for (const auto& dir : {"cases", "cases/calibration"})
    for (const auto& f : fs::directory_iterator(fs::path(STRIPES_SOURCE_DIR) / dir)) {
      if (f.path().extension() != ".yaml") continue;
      const auto parsed = as_map(stripes::io::parse_case(f.path().string()));
      EXPECT_EQ(parsed, simple_reader(f.path().string())) << f.path();
      EXPECT_FALSE(parsed.empty()) << f.path();
      ++files;
    }
  EXPECT_GE(files, 8);
}

TEST(Case, ListsNestingAndLines) {
  const auto e = stripes::io::parse_case(scratch(
      "ok.yaml", "# comment\nrheology:\n  mu_range: [0, 3.5]\n  mu_poly:\n    - 0.38\n    - -0.03\nbase:\n  snes:\n"
                 "    rtol: 1e-9\noutput: x.h5\n"));
  const auto m = as_map(e);
  EXPECT_EQ(m.at("rheology_mu_range"), "0,3.5");
  EXPECT_EQ(m.at("rheology_mu_poly"), "0.38,-0.03");
  EXPECT_EQ(m.at("base_snes_rtol"), "1e-9");
  EXPECT_EQ(m.at("output"), "x.h5");
  ASSERT_EQ(e.size(), 4u);
  EXPECT_EQ(e[0].line, 3);  // mu_range
  EXPECT_EQ(e[0].column, 3);
  EXPECT_EQ(e[2].line, 9);  // rtol
}

TEST(Case, ThreeHundredValuesAreReadInFull) {
  std::string list;
  for (int i = 0; i < 300; ++i) {
    std::ostringstream v;
    v.precision(17);
    v << 0.001 * (i + 1) + 1e-12;
    list += (i ? ", " : "") + v.str();
  }
  const auto m = as_map(stripes::io::parse_case(scratch("long.yaml", "rheology:\n  mu_table_I: [" + list + "]\n")));
  const std::string v = m.at("rheology_mu_table_I");
  EXPECT_GT(v.size(), 4096u);
  EXPECT_EQ(std::count(v.begin(), v.end(), ','), 299);
}

TEST(Case, ManyKeys) {
  // Issue 12 row 7: PETSc's reader ran "Out of memory" past ~490 keys.
  std::string text = "dem:\n";
  for (int i = 0; i < 2000; ++i) text += "  k" + std::to_string(i) + ": " + std::to_string(i) + "\n";
  EXPECT_EQ(stripes::io::parse_case(scratch("many.yaml", text)).size(), 2000u);
}

TEST(Case, RefusalsNameTheLine) {
  // input -> what the one line must hold
  const std::vector<std::pair<std::string, std::vector<std::string>>> table = {
      {"flow:\n  theta: 30\n  theta: 20\n", {"line 3 column 3", "duplicate key 'theta' in section 'flow' (first at line 2)"}},
      {"flow:\n  theta: 30\n  Theta: 20\n", {"line 3", "duplicate key 'Theta'"}},
      {"flow:\n  theta: 30\ncolumn:\n  degree: 8\nflow:\n  depth: 5\n", {"line 5", "duplicate section 'flow' (first at line 1)"}},
      {"flow:\n  theta: 30\nflow_theta: 20\n", {"line 3", "sets -flow_theta again (first at line 2)"}},
      {"flow:\n  theta: 30\n---\nflow:\n  theta: 20\n", {"line 4", "holds 2 YAML documents"}},
      {"flow:\n  theta: 30\n---\n", {"line 3", "holds 2 YAML documents"}},
      {"flow:\n  theta: [30\n  depth: 3\n", {"line ", "malformed YAML"}},
      {"flow:\n  theta: 30\n   depth: 3\n", {"line 3", "malformed YAML"}},
      {"flow:\n\ttheta: 30\n", {"line 2", "malformed YAML"}},
      {"flow:\n  theta:\n", {"line 2", "key 'theta' in section 'flow' has no value"}},
      {"flow:\n", {"line 1", "key 'flow' has no value"}},
      {"- 1\n- 2\n", {"line 1", "found a list"}},
      {"just words\n", {"line 1", "found a scalar"}},
      {"flow:\n  the ta: 3\n", {"line 2", "is not an option name"}},
      {"flow:\n  [a]: 3\n", {"line 2", "a key must be a word"}},
      {"flow:\n  theta: []\n", {"line 2", "empty list"}},
      {"flow:\n  theta: [[1, 2]]\n", {"line 2", "a list entry must be a number or a word"}},
      {"flow:\n  theta: ['1,2']\n", {"line 2", "holds a comma"}},
      {"help: 1\n", {"line 1", "PETSc run-time option"}},
      {"options_file: x\n", {"line 1", "PETSc run-time option"}},
      {"", {"is empty"}},
      {"# only a comment\n\n", {"is empty"}},
  };
  for (const auto& [text, must] : table) {
    const std::string msg = refusal(text);
    ASSERT_FALSE(msg.empty()) << "accepted: " << text;
    EXPECT_EQ(msg.rfind("case file '", 0), 0u) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    for (const auto& s : must) EXPECT_NE(msg.find(s), std::string::npos) << "'" << s << "' not in: " << msg;
  }
}

TEST(Case, DirectoryAndMissingFile) {
  const std::string dir = fs::path(scratch("x", "")).parent_path().string();
  try {
    stripes::io::parse_case(dir);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
  EXPECT_THROW(stripes::io::parse_case(dir + "/none.yaml"), InputError);
}

// Option values through the PETSc database, read with io::Options.
namespace {

template <class F>
std::string value_refusal(const std::string& value, F read) {
  PetscOptionsSetValue(nullptr, "-casetest_x", value.c_str());
  try {
    stripes::io::Options o(PETSC_COMM_WORLD, "casetest_", "test");
    read(o);
  } catch (const InputError& e) {
    PetscOptionsClearValue(nullptr, "-casetest_x");
    return e.what();
  }
  PetscOptionsClearValue(nullptr, "-casetest_x");
  return "";
}

double real_of(const std::string& value) {
  PetscOptionsSetValue(nullptr, "-casetest_x", value.c_str());
  stripes::io::Options o(PETSC_COMM_WORLD, "casetest_", "test");
  const double v = o.real("-x", "x [-]", -1, stripes::io::any_real());
  PetscOptionsClearValue(nullptr, "-casetest_x");
  return v;
}

}  // namespace

TEST(OptionValues, Reals) {
  EXPECT_EQ(real_of("30"), 30.0);
  EXPECT_EQ(real_of("-2.5e-3"), -2.5e-3);
  EXPECT_EQ(real_of(".5"), 0.5);
  EXPECT_EQ(real_of("5."), 5.0);
  // A subnormal is a number (below DBL_MIN, above the smallest denormal).
  const double sub = real_of("1e-310");
  EXPECT_GT(sub, 0.0);
  EXPECT_LT(sub, 2.2250738585072014e-308);
  EXPECT_NEAR(sub / 1e-310, 1.0, 1e-6);
  auto real = [](stripes::io::Options& o) { o.real("-x", "x [-]", 0, stripes::io::any_real()); };
  EXPECT_NE(value_refusal("0x1E", real).find("hexadecimal"), std::string::npos);
  EXPECT_NE(value_refusal("1e400", real).find("beyond the range of a double"), std::string::npos);
  EXPECT_NE(value_refusal("1e-400", real).find("below the smallest double"), std::string::npos);
  for (const char* bad : {"inf", "nan", ".inf", "30deg", " 30", "1e", "e5", "--1", "1.2.3", ""})
    EXPECT_NE(value_refusal(bad, real).find("is not a number"), std::string::npos) << bad;
}

TEST(OptionValues, Integers) {
  auto integer = [](stripes::io::Options& o) { o.integer("-x", "x [-]", 0, stripes::io::int_at_least(0)); };
  EXPECT_EQ(value_refusal("32", integer), "");
  EXPECT_NE(value_refusal("0x1E", integer).find("hexadecimal"), std::string::npos);
  for (const char* bad : {"30.0", "1e3", "3 ", "+", "thirty"})
    EXPECT_NE(value_refusal(bad, integer).find("is not an integer"), std::string::npos) << bad;
  EXPECT_NE(value_refusal("4294967320", integer).find("does not fit"), std::string::npos);
}

TEST(OptionValues, BooleansFollowYaml12) {
  auto flag_of = [](const std::string& v) {
    PetscOptionsSetValue(nullptr, "-casetest_x", v.c_str());
    stripes::io::Options o(PETSC_COMM_WORLD, "casetest_", "test");
    const bool b = o.flag("-x", "x", !(v == "" || v[0] == 't' || v[0] == 'T' || v == "1"));
    PetscOptionsClearValue(nullptr, "-casetest_x");
    return b;
  };
  for (const char* t : {"true", "True", "TRUE", "1", ""}) EXPECT_TRUE(flag_of(t)) << t;
  for (const char* f : {"false", "False", "FALSE", "0"}) EXPECT_FALSE(flag_of(f)) << f;
  auto flag = [](stripes::io::Options& o) { o.flag("-x", "x", false); };
  for (const char* bad : {"yes", "no", "on", "off", "tRUE", "2"})
    EXPECT_NE(value_refusal(bad, flag).find("is not a boolean"), std::string::npos) << bad;
}

TEST(OptionValues, LongListsAreReadInFull) {
  // Issue 12 row 1: a 300-entry table (> 4095 characters) was cut to 256 entries without a word.
  std::vector<double> want;
  std::string text;
  for (int i = 0; i < 300; ++i) {
    want.push_back(0.0123456789012345 * (i + 1));
    std::ostringstream s;
    s.precision(17);
    s << want.back();
    text += (i ? "," : "") + s.str();
  }
  ASSERT_GT(text.size(), 4096u);
  PetscOptionsSetValue(nullptr, "-casetest_x", text.c_str());
  stripes::io::Options o(PETSC_COMM_WORLD, "casetest_", "test");
  const auto got = o.reals("-x", "x [-]", {}, stripes::io::positive(), 4096);
  PetscOptionsClearValue(nullptr, "-casetest_x");
  EXPECT_EQ(got, want);
  EXPECT_NE(value_refusal(text, [](stripes::io::Options& p) { p.reals("-x", "x", {}, stripes::io::positive(), 256); })
                .find("300 entries; at most 256"),
            std::string::npos);
}

TEST(OptionValues, RegistryKnowsDefaultsAndSources) {
  stripes::io::Options o(PETSC_COMM_WORLD, "casetest_", "test");
  o.real("-declared", "a length [d]", 2.5, stripes::io::positive());
  const auto& reg = stripes::io::declared_options();
  const auto it = std::find_if(reg.begin(), reg.end(), [](const auto& d) { return d.name == "-casetest_declared"; });
  ASSERT_NE(it, reg.end());
  EXPECT_EQ(it->def, "2.5");
  EXPECT_EQ(it->source, "default");
  EXPECT_EQ(it->help, "a length [d]");
  EXPECT_EQ(it->type, "real");
}
