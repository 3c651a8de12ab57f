// The Point schema (stability/point_schema.hpp): every field of a Point travels through its columns
// bitwise; names are unique; the legends are in enumerator order and serve verdict_name/reason_text.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "stripes/stability/point_schema.hpp"

namespace {

using namespace stripes::stability;

Point sample() {
  Point p;
  p.kx = 0.25, p.ky = 1.5;
  p.sigma = {-0.125, 0.375};
  p.sigma_check = {-0.126, 0.374};
  p.error = 3.5e-7;
  p.physical = true;
  p.converged = true;
  p.sign = -1;
  p.verdict = Verdict::ill_posed;
  p.reason = Reason::tail_grows;
  p.degree = 31, p.check_degree = 23;
  p.candidates = 60, p.continuum = 27;
  p.band_min = -4.5, p.band_max = -0.0625;
  p.rightmost_first = 0.01;
  return p;
}

TEST(PointSchema, EveryFieldTravelsBitwise) {
  const Point a = sample();
  Point b;
  b.physical = false, b.converged = false;
  for (const auto& c : point_columns())
    if (c.set) c.set(b, c.get(a));
  EXPECT_EQ(b.kx, a.kx);
  EXPECT_EQ(b.ky, a.ky);
  EXPECT_EQ(b.sigma, a.sigma);
  EXPECT_EQ(b.sigma_check, a.sigma_check);
  EXPECT_EQ(b.error, a.error);
  EXPECT_EQ(b.physical, a.physical);
  EXPECT_EQ(b.converged, a.converged);
  EXPECT_EQ(b.sign, a.sign);
  EXPECT_EQ(b.verdict, a.verdict);
  EXPECT_EQ(b.reason, a.reason);
  EXPECT_EQ(b.degree, a.degree);
  EXPECT_EQ(b.check_degree, a.check_degree);
  EXPECT_EQ(b.candidates, a.candidates);
  EXPECT_EQ(b.continuum, a.continuum);
  EXPECT_EQ(b.band_min, a.band_min);
  EXPECT_EQ(b.band_max, a.band_max);
  EXPECT_EQ(b.rightmost_first, a.rightmost_first);
}

TEST(PointSchema, DerivedColumnsReportTheAnswer) {
  Point p = sample();
  p.verdict = Verdict::unstable, p.reason = Reason::none;
  EXPECT_EQ(point_column("growth_rate").get(p), reported_sigma(p).real());
  EXPECT_EQ(point_column("frequency").get(p), reported_sigma(p).imag());
  EXPECT_EQ(point_column("growth_rate").set, nullptr);
  EXPECT_EQ(point_column("verdict").word(p), "unstable");
  EXPECT_THROW(point_column("no_such_column"), std::out_of_range);
}

TEST(PointSchema, NamesUniqueAndDescribed) {
  std::set<std::string> names;
  for (const auto& c : point_columns()) {
    EXPECT_TRUE(names.insert(c.name).second) << c.name;
    EXPECT_FALSE(std::string(c.unit).empty()) << c.name;
    EXPECT_FALSE(std::string(c.description).empty()) << c.name;
  }
  for (auto n : dispersion_h5_columns()) EXPECT_NO_THROW(point_column(n)) << n;
  bool word = false;
  for (auto n : dispersion_csv_columns()) {
    const bool w = point_column(n).word != nullptr;
    EXPECT_FALSE(word && !w) << n << ": a number after a word column";
    word = word || w;
  }
}

TEST(PointSchema, LegendsInEnumeratorOrder) {
  for (std::size_t i = 0; i < verdict_legend().size(); ++i) {
    EXPECT_EQ(static_cast<std::size_t>(verdict_legend()[i].value), i);
    EXPECT_EQ(verdict_name(verdict_legend()[i].value), verdict_legend()[i].name);
  }
  for (std::size_t i = 0; i < reason_legend().size(); ++i) {
    EXPECT_EQ(static_cast<std::size_t>(reason_legend()[i].value), i);
    EXPECT_EQ(reason_text(reason_legend()[i].value), reason_legend()[i].text);
  }
  EXPECT_EQ(reason_legend().size(), static_cast<std::size_t>(Reason::tail_grows) + 1);
  EXPECT_EQ(verdict_codes(), "0 stable, 1 unstable, 2 ill-posed, 3 unresolved");
  EXPECT_EQ(point_column("verdict").description, verdict_codes());
  EXPECT_EQ(verdict_name(static_cast<Verdict>(7)), "?");
}

}  // namespace
