#include "stripes/rheology/dilatancy.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "spline.hpp"

namespace stripes::rheology {

namespace {

[[noreturn]] void bad(const std::string& law, const std::string& param, double value,
                      const std::string& allowed) {
  std::ostringstream m;
  m << std::setprecision(17) << law << ": " << param << " = " << value << " is not allowed; "
    << allowed;
  throw std::invalid_argument(m.str());
}

std::string fmt(double v) {
  std::ostringstream s;
  s << std::setprecision(10) << v;
  return s.str();
}

[[noreturn]] void out_of_range(const std::string& law, double phi, double a, double b) {
  std::ostringstream m;
  m << std::setprecision(17) << law << ": inverse of phi = " << phi
    << " requested, but the law only takes values in [" << std::min(a, b) << ", "
    << std::max(a, b) << "] on its valid I-range";
  throw std::domain_error(m.str());
}

// phi inside [min(a,b), max(a,b)] up to a relative 1e-14.
bool within(double phi, double a, double b) {
  const double lo = std::min(a, b), hi = std::max(a, b);
  const double tol = 1e-14 * std::max(1.0, std::abs(hi));
  return phi >= lo - tol && phi <= hi + tol;
}

// ---------------------------------------------------------------------------------------------
class Linear final : public DilatancyLaw {
 public:
  Linear(double phi_max, double slope) : pm_(phi_max), k_(slope) {}
  double phi(double I) const override { return pm_ - k_ * I; }
  double dphi(double) const override { return -k_; }
  double d2phi(double) const override { return 0.0; }
  double inverse(double phi) const override {
    if (!(phi > 0.0) || !within(phi, 0.0, pm_)) out_of_range("linear dilatancy", phi, 0.0, pm_);
    return std::clamp((pm_ - phi) / k_, 0.0, pm_ / k_);
  }
  Interval valid_range() const override { return {0.0, pm_ / k_}; }
  std::string describe() const override {
    return "linear dilatancy: Phi = phi_max - slope I, phi_max = " + fmt(pm_) + ", slope = " +
           fmt(k_) + ", valid for 0 <= I <= " + fmt(pm_ / k_);
  }

  LawParameters parameters() const override { return {"linear", {{"phi_max", {pm_}}, {"phi_slope", {k_}}}}; }

 private:
  double pm_, k_;
};

// ---------------------------------------------------------------------------------------------
class Quadratic final : public DilatancyLaw {
 public:
  Quadratic(double c0, double c1, double c2, Interval v) : c0_(c0), c1_(c1), c2_(c2), v_(v) {}
  double phi(double I) const override { return c0_ + I * (c1_ + I * c2_); }
  double dphi(double I) const override { return c1_ + 2.0 * c2_ * I; }
  double d2phi(double) const override { return 2.0 * c2_; }
  double inverse(double phi) const override {
    const double a = this->phi(v_.lo), b = this->phi(v_.hi);
    if (!within(phi, a, b)) out_of_range("quadratic dilatancy", phi, a, b);
    double I;
    const double c = c0_ - phi;
    if (c2_ == 0.0) {
      I = -c / c1_;
    } else {
      // Stable roots of c2 I^2 + c1 I + c = 0; take the one inside the valid range.
      const double disc = std::max(0.0, c1_ * c1_ - 4.0 * c2_ * c);
      const double q = -0.5 * (c1_ + std::copysign(std::sqrt(disc), c1_));
      const double r1 = q / c2_;
      const double r2 = (q != 0.0) ? c / q : r1;
      const double mid = 0.5 * (v_.lo + v_.hi);
      I = (std::abs(r1 - mid) <= std::abs(r2 - mid)) ? r1 : r2;
    }
    I = std::clamp(I, v_.lo, v_.hi);
    for (int k = 0; k < 2; ++k) {  // Newton polish
      const double d = dphi(I);
      if (d == 0.0) break;
      I = std::clamp(I - (this->phi(I) - phi) / d, v_.lo, v_.hi);
    }
    return I;
  }
  Interval valid_range() const override { return v_; }
  std::string describe() const override {
    return "quadratic dilatancy: Phi = " + fmt(c0_) + " + " + fmt(c1_) + " I + " + fmt(c2_) +
           " I^2, valid for " + fmt(v_.lo) + " <= I <= " + fmt(v_.hi);
  }

  LawParameters parameters() const override {
    return {"quadratic", {{"phi_quad", {c0_, c1_, c2_}}, {"phi_range", {v_.lo, v_.hi}}}};
  }

 private:
  double c0_, c1_, c2_;
  Interval v_;
};

// ---------------------------------------------------------------------------------------------
class TabulatedDilatancy final : public DilatancyLaw {
 public:
  TabulatedDilatancy(std::vector<double> I, std::vector<double> phi)
      : s_(std::move(I), std::move(phi)) {}
  double phi(double I) const override { return s_.eval(I).f; }
  double dphi(double I) const override { return s_.eval(I).df; }
  double d2phi(double I) const override { return s_.eval(I).d2f; }
  double inverse(double phi) const override {
    const auto& x = s_.x();
    const auto& y = s_.y();
    if (!within(phi, y.front(), y.back()))
      out_of_range("tabulated dilatancy", phi, y.front(), y.back());
    const bool decreasing = y.back() < y.front();
    // Segment holding phi (data strictly monotone, spline monotone on each segment).
    std::size_t i = 0;
    while (i + 2 < x.size() && (decreasing ? phi < y[i + 1] : phi > y[i + 1])) ++i;
    double a = x[i], b = x[i + 1];
    auto g = [&](double I) { return decreasing ? phi - s_.eval(I).f : s_.eval(I).f - phi; };
    // g increasing on [a, b]
    for (int k = 0; k < 200 && b - a > 1e-16 * std::max(1.0, b); ++k) {
      const double m = 0.5 * (a + b);
      if (g(m) < 0.0) a = m; else b = m;
    }
    return 0.5 * (a + b);
  }
  Interval valid_range() const override { return {s_.x().front(), s_.x().back()}; }
  std::string describe() const override {
    return "tabulated Phi(I), Steffen monotone cubic spline through " +
           std::to_string(s_.x().size()) + " points, " + fmt(s_.x().front()) + " <= I <= " +
           fmt(s_.x().back());
  }

  LawParameters parameters() const override { return {"table", {{"phi_table_I", s_.x()}, {"phi_table_phi", s_.y()}}}; }

 private:
  detail::SteffenSpline s_;
};

void check_phi_value(const std::string& law, const std::string& what, double v) {
  if (!(v > 0.0 && v <= 1.0)) bad(law, what, v, "a volume fraction must satisfy 0 < phi <= 1");
}

}  // namespace

std::unique_ptr<DilatancyLaw> make_linear_dilatancy(double phi_max, double slope) {
  const std::string law = "linear dilatancy";
  if (!std::isfinite(phi_max) || !(phi_max > 0.0 && phi_max <= 1.0))
    bad(law, "phi_max", phi_max, "need 0 < phi_max <= 1");
  if (!std::isfinite(slope) || !(slope > 0.0))
    bad(law, "slope", slope, "need 0 < slope < inf (Phi decreases with I)");
  return std::make_unique<Linear>(phi_max, slope);
}

std::unique_ptr<DilatancyLaw> make_quadratic_dilatancy(double c0, double c1, double c2,
                                                       Interval valid) {
  const std::string law = "quadratic dilatancy";
  if (!std::isfinite(c0)) bad(law, "c0", c0, "need a finite number");
  if (!std::isfinite(c1)) bad(law, "c1", c1, "need a finite number");
  if (!std::isfinite(c2)) bad(law, "c2", c2, "need a finite number");
  if (!std::isfinite(valid.lo) || !(valid.lo >= 0.0))
    bad(law, "I_min", valid.lo, "need 0 <= I_min < I_max < inf");
  if (!std::isfinite(valid.hi) || !(valid.hi > valid.lo))
    bad(law, "I_max", valid.hi, "need I_min < I_max < inf (I_min = " + fmt(valid.lo) + ")");
  if (c1 == 0.0 && c2 == 0.0)
    bad(law, "c1", c1, "Phi is constant (c1 = c2 = 0); it must be strictly monotone in I");
  if (c2 != 0.0) {
    const double Iv = -c1 / (2.0 * c2);  // Phi' = 0 there
    if (Iv > valid.lo && Iv < valid.hi) {
      std::ostringstream m;
      m << law << ": Phi' = c1 + 2 c2 I vanishes at I = " << Iv << " inside the valid range ["
        << valid.lo << ", " << valid.hi << "], so Phi is not monotone and Phi^-1 is not defined; "
        << "restrict I_min/I_max to one side of it";
      throw std::invalid_argument(m.str());
    }
  }
  const double pa = c0 + valid.lo * (c1 + valid.lo * c2);
  const double pb = c0 + valid.hi * (c1 + valid.hi * c2);
  check_phi_value(law, "Phi(I_min)", pa);
  check_phi_value(law, "Phi(I_max)", pb);
  return std::make_unique<Quadratic>(c0, c1, c2, valid);
}

std::unique_ptr<DilatancyLaw> make_tabulated_dilatancy(std::vector<double> I,
                                                       std::vector<double> phi) {
  const std::string law = "tabulated dilatancy";
  detail::check_table(law, I, phi);
  for (std::size_t k = 0; k < phi.size(); ++k)
    check_phi_value(law, "phi[" + std::to_string(k) + "]", phi[k]);
  const double s = phi[1] - phi[0];
  for (std::size_t k = 1; k < phi.size(); ++k) {
    const double d = phi[k] - phi[k - 1];
    if (!(d * s > 0.0)) {
      std::ostringstream m;
      m << law << ": phi is not strictly monotone at entry " << k << " (phi[" << k - 1
        << "] = " << phi[k - 1] << ", phi[" << k << "] = " << phi[k]
        << "); Phi must be strictly monotone so that Phi^-1 exists";
      throw std::invalid_argument(m.str());
    }
  }
  return std::make_unique<TabulatedDilatancy>(std::move(I), std::move(phi));
}

}  // namespace stripes::rheology
