#include "stripes/rheology/friction.hpp"

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "sampling.hpp"
#include "spline.hpp"
#include "stripes/rheology/wellposed.hpp"

namespace stripes::rheology {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

[[noreturn]] void bad(const std::string& law, const std::string& param, double value,
                      const std::string& allowed) {
  std::ostringstream m;
  m << std::setprecision(17) << law << ": " << param << " = " << value << " is not allowed; "
    << allowed;
  throw std::invalid_argument(m.str());
}

void check_mu_s_mu_2_I0(const std::string& law, double mu_s, double mu_2, double I_0) {
  if (!std::isfinite(mu_s) || !(mu_s > 0.0)) bad(law, "mu_s", mu_s, "need 0 < mu_s < inf");
  if (!std::isfinite(mu_2) || !(mu_2 > mu_s))
    bad(law, "mu_2", mu_2, "need mu_s < mu_2 < inf (mu_s = " + std::to_string(mu_s) + ")");
  if (!std::isfinite(I_0) || !(I_0 > 0.0)) bad(law, "I_0", I_0, "need 0 < I_0 < inf");
}

std::string fmt(double v) {
  std::ostringstream s;
  s << std::setprecision(10) << v;
  return s.str();
}

// ---------------------------------------------------------------------------------------------
class Jop final : public FrictionLaw {
 public:
  Jop(double mu_s, double mu_2, double I_0) : mu_s_(mu_s), mu_2_(mu_2), dmu_(mu_2 - mu_s), I0_(I_0) {}
  double mu(double I) const override { return mu_s_ + dmu_ * I / (I0_ + I); }
  double dmu(double I) const override { return dmu_ * I0_ / ((I0_ + I) * (I0_ + I)); }
  double d2mu(double I) const override {
    const double a = I0_ + I;
    return -2.0 * dmu_ * I0_ / (a * a * a);
  }
  Interval valid_range() const override { return {0.0, kInf}; }
  std::string describe() const override {
    return "Jop et al. 2006: mu = mu_s + (mu_2 - mu_s) I/(I_0 + I), mu_s = " + fmt(mu_s_) +
           ", mu_2 = " + fmt(mu_s_ + dmu_) + ", I_0 = " + fmt(I0_);
  }
  LawParameters parameters() const override { return {"jop", {{"mu_s", {mu_s_}}, {"mu_2", {mu_2_}}, {"I_0", {I0_}}}}; }

 private:
  double mu_s_, mu_2_, dmu_, I0_;  // mu_2 as given: mu_s + (mu_2 - mu_s) need not round to it
};

// ---------------------------------------------------------------------------------------------
// Upper branch of Barker & Gray (2017): (mu_s I_0 + mu_2 I + mu_inf I^2) / (I_0 + I).
struct BGUpper {
  double mu_s, mu_2, I0, mu_inf;
  double mu(double I) const { return (mu_s * I0 + mu_2 * I + mu_inf * I * I) / (I0 + I); }
  double dmu(double I) const {
    const double a = I0 + I;
    return ((mu_2 - mu_s) * I0 + mu_inf * I * (2.0 * I0 + I)) / (a * a);
  }
  double d2mu(double I) const {
    const double a = I0 + I;
    return 2.0 * I0 * (mu_inf * I0 - (mu_2 - mu_s)) / (a * a * a);
  }
};

class BarkerGray final : public FrictionLaw {
 public:
  BarkerGray(BGUpper up, double alpha, double I1, double A)
      : up_(up), alpha_(alpha), I1_(I1), A_(A) {}
  double mu(double I) const override {
    if (I >= I1_) return up_.mu(I);
    if (I <= 0.0) return 0.0;
    return std::sqrt(alpha_ / std::log(A_ / I));
  }
  double dmu(double I) const override {
    if (I >= I1_) return up_.dmu(I);
    if (I <= 0.0) return kInf;
    const double L = std::log(A_ / I);
    return std::sqrt(alpha_ / L) / (2.0 * L * I);
  }
  double d2mu(double I) const override {
    if (I >= I1_) return up_.d2mu(I);
    if (I <= 0.0) return -kInf;
    const double L = std::log(A_ / I);
    return 0.5 * std::sqrt(alpha_) / (I * I * L * std::sqrt(L)) * (1.5 / L - 1.0);
  }
  Interval valid_range() const override { return {0.0, kInf}; }
  std::string describe() const override {
    return "Barker & Gray 2017 partially regularised: mu_s = " + fmt(up_.mu_s) +
           ", mu_2 = " + fmt(up_.mu_2) + ", I_0 = " + fmt(up_.I0) + ", mu_inf = " +
           fmt(up_.mu_inf) + ", alpha = " + fmt(alpha_) + ", I_1^N = " + fmt(I1_) +
           ", A_minus = " + fmt(A_);
  }
  LawParameters parameters() const override {
    return {"barker_gray",
            {{"mu_s", {up_.mu_s}}, {"mu_2", {up_.mu_2}}, {"I_0", {up_.I0}}, {"mu_inf", {up_.mu_inf}}, {"alpha", {alpha_}}}};
  }

 private:
  BGUpper up_;
  double alpha_, I1_, A_;
};

// ---------------------------------------------------------------------------------------------
class Polynomial final : public FrictionLaw {
 public:
  Polynomial(std::vector<double> c, Interval v) : c_(std::move(c)), v_(v) {}
  double mu(double I) const override {
    double s = 0.0;
    for (std::size_t k = c_.size(); k-- > 0;) s = s * I + c_[k];
    return s;
  }
  double dmu(double I) const override {
    double s = 0.0;
    for (std::size_t k = c_.size(); k-- > 1;) s = s * I + static_cast<double>(k) * c_[k];
    return s;
  }
  double d2mu(double I) const override {
    double s = 0.0;
    for (std::size_t k = c_.size(); k-- > 2;)
      s = s * I + static_cast<double>(k) * static_cast<double>(k - 1) * c_[k];
    return s;
  }
  Interval valid_range() const override { return v_; }
  std::string describe() const override {
    std::string s = "polynomial: mu = ";
    for (std::size_t k = 0; k < c_.size(); ++k) {
      if (k) s += " + ";
      s += fmt(c_[k]);
      if (k == 1) s += " I";
      if (k > 1) s += " I^" + std::to_string(k);
    }
    return s + ", valid for " + fmt(v_.lo) + " <= I <= " + fmt(v_.hi);
  }
  LawParameters parameters() const override { return {"poly", {{"mu_poly", c_}, {"mu_range", {v_.lo, v_.hi}}}}; }

 private:
  std::vector<double> c_;
  Interval v_;
};

// ---------------------------------------------------------------------------------------------
class TabulatedFriction final : public FrictionLaw {
 public:
  TabulatedFriction(std::vector<double> I, std::vector<double> mu)
      : s_(std::move(I), std::move(mu)) {}
  double mu(double I) const override { return s_.eval(I).f; }
  double dmu(double I) const override { return s_.eval(I).df; }
  double d2mu(double I) const override { return s_.eval(I).d2f; }
  Interval valid_range() const override { return {s_.x().front(), s_.x().back()}; }
  std::string describe() const override {
    return "tabulated mu(I), Steffen monotone cubic spline through " +
           std::to_string(s_.x().size()) + " points, " + fmt(s_.x().front()) + " <= I <= " +
           fmt(s_.x().back());
  }

  LawParameters parameters() const override { return {"table", {{"mu_table_I", s_.x()}, {"mu_table_mu", s_.y()}}}; }

 private:
  detail::SteffenSpline s_;
};

}  // namespace

// ---------------------------------------------------------------------------------------------
std::unique_ptr<FrictionLaw> make_jop(double mu_s, double mu_2, double I_0) {
  check_mu_s_mu_2_I0("Jop friction law", mu_s, mu_2, I_0);
  return std::make_unique<Jop>(mu_s, mu_2, I_0);
}

std::unique_ptr<FrictionLaw> make_barker_gray(double mu_s, double mu_2, double I_0,
                                              double mu_inf, double alpha) {
  const std::string law = "Barker-Gray friction law";
  check_mu_s_mu_2_I0(law, mu_s, mu_2, I_0);
  if (!std::isfinite(mu_inf) || !(mu_inf >= 0.0)) bad(law, "mu_inf", mu_inf, "need 0 <= mu_inf < inf");
  if (!std::isfinite(alpha) || !(alpha > 0.0 && alpha < 2.0))
    bad(law, "alpha", alpha,
        "need 0 < alpha < 2 (alpha >= 2 makes the low-I branch ill-posed as I -> 0)");
  const BGUpper up{mu_s, mu_2, I_0, mu_inf};
  auto margin = [&](double I) {
    return barker2015_margin(up.mu(I), I * up.dmu(I) / up.mu(I));
  };
  // The criterion is ill-posed at I = 0 (margin = -mu_s^2); I_1^N is where it first turns positive.
  const auto windows = wellposed_windows(margin, {0.0, 1e4});
  if (windows.empty()) {
    std::ostringstream m;
    m << law << ": with mu_s = " << mu_s << ", mu_2 = " << mu_2 << ", I_0 = " << I_0
      << ", mu_inf = " << mu_inf
      << " the upper branch is nowhere well-posed (Barker et al. 2015), so there is no I_1^N to "
         "regularise below; choose parameters with a well-posed window";
    throw std::invalid_argument(m.str());
  }
  const double I1 = windows.front().lo;
  const double mu1 = up.mu(I1);
  const double A = I1 * std::exp(alpha / (mu1 * mu1));
  return std::make_unique<BarkerGray>(up, alpha, I1, A);
}

std::unique_ptr<FrictionLaw> make_polynomial(std::vector<double> coeffs, Interval valid) {
  const std::string law = "polynomial friction law";
  if (coeffs.empty())
    throw std::invalid_argument(law + ": no coefficients given; need c0 [c1 c2 ...]");
  for (std::size_t k = 0; k < coeffs.size(); ++k)
    if (!std::isfinite(coeffs[k])) {
      std::ostringstream name;
      name << 'c' << k;
      bad(law, name.str(), coeffs[k], "need a finite number");
    }
  if (!std::isfinite(valid.lo) || !(valid.lo >= 0.0))
    bad(law, "I_min", valid.lo, "need 0 <= I_min < I_max < inf");
  if (!std::isfinite(valid.hi) || !(valid.hi > valid.lo))
    bad(law, "I_max", valid.hi, "need I_min < I_max < inf (I_min = " + fmt(valid.lo) + ")");
  auto p = std::make_unique<Polynomial>(std::move(coeffs), valid);
  for (double I : detail::sample_grid(valid, 50, 2001)) {
    if (!(p->mu(I) > 0.0)) {
      std::ostringstream m;
      m << law << ": mu(" << I << ") = " << p->mu(I) << " <= 0 inside the valid range [" << valid.lo
        << ", " << valid.hi << "]; a friction law must be positive there (narrow the range or "
        << "change the coefficients)";
      throw std::invalid_argument(m.str());
    }
  }
  return p;
}

std::unique_ptr<FrictionLaw> make_tabulated_friction(std::vector<double> I, std::vector<double> mu) {
  detail::check_table("tabulated friction law", I, mu);
  for (std::size_t k = 0; k < mu.size(); ++k)
    if (!(mu[k] > 0.0))
      bad("tabulated friction law", "mu[" + std::to_string(k) + "]", mu[k], "need mu > 0");
  return std::make_unique<TabulatedFriction>(std::move(I), std::move(mu));
}

std::vector<Root> solve_mu(const FrictionLaw& law, double m) {
  std::vector<Root> out;
  if (!std::isfinite(m)) return out;
  const auto grid = detail::sample_grid(law.valid_range(), 300, 4001);
  auto f = [&](double I) { return law.mu(I) - m; };
  for (double I : detail::all_roots(f, grid, 0.0, 1e-15)) out.push_back({I, law.dmu(I)});
  return out;
}

}  // namespace stripes::rheology
