// The rheology block (issue 18): written by io::write_rheology (what `stripes fit` writes), read
// back by the solver's own path (the case file into the options database, then
// io::read_rheology), it is the same rheology: every law the case reader knows, every parameter to
// the bit.
#include <gtest/gtest.h>
#include <petscsys.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <numbers>
#include <sstream>
#include <string>

#include "../support/run_command.hpp"
#include "stripes/io/case.hpp"
#include "stripes/io/rheology.hpp"

// A law's parameters in a failure message.
namespace stripes::rheology {
void PrintTo(const LawParameters& p, std::ostream* os) {
  *os << p.law << ":";
  for (const auto& [key, values] : p.values) {
    *os << " " << key << " =";
    for (const double v : values) *os << " " << std::setprecision(17) << v;
  }
}
}  // namespace stripes::rheology

namespace rh = stripes::rheology;
using rh::Kind;

namespace {

std::string scratch(const std::string& name, const std::string& text) {
  const std::string p = stripes::test::tmpdir() + "/" + name;
  std::ofstream(p) << text;
  return p;
}

std::string yaml_of(const rh::Rheology& r, int digits) {
  std::ostringstream s;
  stripes::io::write_rheology(s, r, digits);
  return s.str();
}

// A case file read as the solver reads it: load_case, then read_rheology; every key the file set
// must have been read (io::check_unused_options, as the commands check). The options are cleared
// afterwards.
rh::Rheology read_back(const std::string& path, Kind kind) {
  char name[] = "test_rheology";
  char* args[] = {name, nullptr};
  int argc = 1;
  char** argv = args;
  stripes::io::load_case(path, &argc, &argv);
  rh::Rheology r;
  try {
    r = stripes::io::read_rheology(PETSC_COMM_WORLD, kind, kind != Kind::newtonian);
    stripes::io::check_unused_options({"rheology_"}, {"rheology_"}, false);
  } catch (...) {
    for (const auto& s : stripes::io::option_settings()) PetscOptionsClearValue(nullptr, ("-" + s.name).c_str());
    throw;
  }
  for (const auto& s : stripes::io::option_settings()) PetscOptionsClearValue(nullptr, ("-" + s.name).c_str());
  return r;
}

// The same laws: equal parameters, and equal values wherever they are evaluated.
void expect_same(const rh::Rheology& a, const rh::Rheology& b) {
  EXPECT_EQ(a.eta, b.eta);
  EXPECT_EQ(a.mu_b, b.mu_b);
  EXPECT_EQ(a.p_min, b.p_min);
  ASSERT_EQ(!a.friction, !b.friction);
  ASSERT_EQ(!a.dilatancy, !b.dilatancy);
  if (a.friction) {
    EXPECT_EQ(a.friction->parameters(), b.friction->parameters()) << a.friction->describe();
    const auto v = a.friction->valid_range();
    EXPECT_EQ(v.lo, b.friction->valid_range().lo);
    EXPECT_EQ(v.hi, b.friction->valid_range().hi);
    const double hi = std::isinf(v.hi) ? 2.0 : v.hi;
    for (int i = 0; i <= 20; ++i) {
      const double I = v.lo + (hi - v.lo) * i / 20.0;
      EXPECT_EQ(a.friction->mu(I), b.friction->mu(I)) << I;
      EXPECT_EQ(a.friction->dmu(I), b.friction->dmu(I)) << I;
    }
  }
  if (a.dilatancy) {
    EXPECT_EQ(a.dilatancy->parameters(), b.dilatancy->parameters()) << a.dilatancy->describe();
    const auto v = a.dilatancy->valid_range();
    EXPECT_EQ(v.lo, b.dilatancy->valid_range().lo);
    EXPECT_EQ(v.hi, b.dilatancy->valid_range().hi);
    for (int i = 0; i <= 20; ++i) {
      const double I = v.lo + (v.hi - v.lo) * i / 20.0;
      EXPECT_EQ(a.dilatancy->phi(I), b.dilatancy->phi(I)) << I;
      EXPECT_EQ(a.dilatancy->dphi(I), b.dilatancy->dphi(I)) << I;
    }
  }
}

struct Sample {
  std::string name;
  Kind kind;
  rh::Rheology r;
};

// Every law of the case reader (mu_law jop, barker_gray, poly, table; phi_law linear, quadratic,
// table, none; the Newtonian viscosity), with P_0 and mu_b, in numbers that no short decimal holds.
std::vector<Sample> samples() {
  const double third = 1.0 / 3.0, deg = std::numbers::pi / 180;
  std::vector<Sample> s;
  {
    rh::Rheology r;
    r.eta = 0.1 + 0.2;
    s.push_back({"newtonian", Kind::newtonian, r});
  }
  {
    rh::Rheology r;
    r.friction = rh::make_jop(std::tan(20.9 * deg), std::tan(32.76 * deg), 0.279 * third);
    r.dilatancy = rh::make_linear_dilatancy(0.6 - 1e-17, 0.2 * third);
    r.mu_b = 0.1 * 3, r.p_min = 1.0 / 7;
    s.push_back({"jop_linear", Kind::compressible, r});
  }
  {
    rh::Rheology r;
    r.friction = rh::make_barker_gray(std::tan(20.9 * deg), std::tan(32.76 * deg), 0.279, 0.05 * third, 1.9 - 1e-9);
    r.dilatancy = rh::make_quadratic_dilatancy(0.5830803609 + 1e-13, -0.1113224474 * third, -0.03557259291, {0.01 * third, 0.3});
    s.push_back({"barker_gray_quadratic", Kind::compressible, r});
  }
  {  // the fitted cubic of cases/calibration, perturbed below its ten written digits
    rh::Rheology r;
    r.friction = rh::make_polynomial({0.4028226952 + 1e-12 * third, 0.04783810583, 5.418494198 * (1 + 1e-14), -18.40246774},
                                     {0.02479009689 * (1 + 1e-15), 0.2193390821});
    r.dilatancy = rh::make_quadratic_dilatancy(0.5830803609, -0.1113224474, -0.03557259291 * third,
                                               {0.02479009689, 0.2193390821});
    s.push_back({"cubic_quadratic", Kind::incompressible, r});
  }
  {  // splines: the tabulated laws
    std::vector<double> I, mu, phi;
    for (int k = 0; k < 300; ++k) {
      const double x = 1e-3 * std::exp(k * 0.02 * (1 + third));
      I.push_back(x), mu.push_back(0.38 + 0.26 * x / (0.279 + x)), phi.push_back(0.6 - 0.2 * x / (1 + x));
    }
    rh::Rheology r;
    r.friction = rh::make_tabulated_friction(I, mu);
    r.dilatancy = rh::make_tabulated_dilatancy(I, phi);
    r.p_min = 1e-3 * third, r.mu_b = 2 * third;
    s.push_back({"tables", Kind::compressible, r});
  }
  {
    rh::Rheology r;
    r.friction = rh::make_jop(0.38, 0.64, 0.279);
    r.p_min = 0.3;
    s.push_back({"jop_no_dilatancy", Kind::incompressible, r});
  }
  return s;
}

}  // namespace

TEST(RheologyYaml, EveryLawReadsBackExactly) {
  for (const Sample& x : samples()) {
    SCOPED_TRACE(x.name);
    const std::string text = yaml_of(x.r, 17);
    const std::string path = scratch(x.name + ".yaml", text);
    rh::Rheology back;
    ASSERT_NO_THROW(back = read_back(path, x.kind)) << text;
    expect_same(x.r, back);
    EXPECT_EQ(yaml_of(back, 17), text);
  }
}

TEST(RheologyYaml, TheFitsTenDigitsAreAFixedPoint) {
  // `stripes fit` writes ten significant digits: what the solver reads back writes the same text.
  for (const Sample& x : samples()) {
    SCOPED_TRACE(x.name);
    const std::string text = yaml_of(x.r, 10);
    rh::Rheology back;
    ASSERT_NO_THROW(back = read_back(scratch(x.name + "_10.yaml", text), x.kind)) << text;
    EXPECT_EQ(yaml_of(back, 10), text);
  }
}

TEST(RheologyYaml, TheShippedFitsAreWhatTheWriterWrites) {
  // Every block `stripes fit` wrote and a case ships (cases/calibration/make.sh,
  // cases/stripes/striped_fit/make.sh): read as the solver reads it and written again, the block is
  // the file's, byte for byte; and the cases that copied them hold the same block.
  auto block_of = [](const std::string& path) {
    std::ifstream in(path);
    std::string block;
    bool on = false;
    for (std::string l; std::getline(in, l);) {
      if (on && l.rfind("  ", 0) != 0) break;
      if (on || (on = l == "rheology:")) block += l + "\n";
    }
    return block;
  };
  const std::string root = std::string(STRIPES_SOURCE_DIR) + "/cases/";
  for (const char* file :
       {"calibration/rheology.yaml", "stripes/striped_fit/t34_rheology.yaml", "stripes/striped_fit/t36_w120_rheology.yaml"}) {
    SCOPED_TRACE(file);
    const std::string block = block_of(root + file);
    ASSERT_FALSE(block.empty());
    EXPECT_EQ(yaml_of(read_back(root + file, Kind::compressible), 10), block);
  }
  EXPECT_EQ(block_of(root + "calibration/dem_fitted.yaml"), block_of(root + "calibration/rheology.yaml"));
  EXPECT_EQ(block_of(root + "stripes/striped_fit/t34.yaml"), block_of(root + "stripes/striped_fit/t34_rheology.yaml"));
  EXPECT_EQ(block_of(root + "stripes/striped_fit/t36_w120.yaml"), block_of(root + "stripes/striped_fit/t36_w120_rheology.yaml"));
}

TEST(RheologyYaml, KeysOnlyWhereTheModelReadsThem) {
  // a Newtonian block holds the viscosity alone; no P_0 or mu_b line when they are 0
  for (const Sample& x : samples()) {
    const std::string text = yaml_of(x.r, 17);
    EXPECT_EQ(text.find("viscosity") != std::string::npos, x.kind == Kind::newtonian) << text;
    EXPECT_EQ(text.find("p_min") != std::string::npos, x.r.p_min != 0) << text;
    EXPECT_EQ(text.find("mu_b") != std::string::npos, x.r.mu_b != 0) << text;
  }
}
