#include "spline.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace stripes::rheology::detail {

namespace {
double sgn(double v) { return (v > 0) - (v < 0); }

// Steffen's one-sided end slope from the first two secants (s0 next to the end).
double end_slope(double s0, double s1, double h0, double h1) {
  const double p = s0 * (1.0 + h0 / (h0 + h1)) - s1 * h0 / (h0 + h1);
  if (p * s0 <= 0.0) return 0.0;
  if (std::abs(p) > 2.0 * std::abs(s0)) return 2.0 * s0;
  return p;
}
}  // namespace

void check_table(const std::string& name, const std::vector<double>& x,
                 const std::vector<double>& y) {
  if (x.size() != y.size()) {
    std::ostringstream m;
    m << name << ": I has " << x.size() << " entries but the values have " << y.size()
      << "; the two columns must have the same length";
    throw std::invalid_argument(m.str());
  }
  if (x.size() < 2) {
    std::ostringstream m;
    m << name << ": " << x.size() << " points given; at least 2 are required";
    throw std::invalid_argument(m.str());
  }
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) {
      std::ostringstream m;
      m << name << ": entry " << i << " (I = " << x[i] << ", value = " << y[i]
        << ") is not finite; all entries must be finite numbers";
      throw std::invalid_argument(m.str());
    }
  }
  if (x.front() < 0.0) {
    std::ostringstream m;
    m << name << ": I[0] = " << x.front() << " is negative; inertial numbers must be >= 0";
    throw std::invalid_argument(m.str());
  }
  for (std::size_t i = 1; i < x.size(); ++i) {
    if (!(x[i] > x[i - 1])) {
      std::ostringstream m;
      m << name << ": I is not strictly increasing at entry " << i << " (I[" << i - 1
        << "] = " << x[i - 1] << ", I[" << i << "] = " << x[i]
        << "); the abscissae must be strictly increasing";
      throw std::invalid_argument(m.str());
    }
  }
}

SteffenSpline::SteffenSpline(std::vector<double> x, std::vector<double> y)
    : x_(std::move(x)), y_(std::move(y)), m_(x_.size(), 0.0) {
  const std::size_t n = x_.size();
  std::vector<double> h(n - 1), s(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    h[i] = x_[i + 1] - x_[i];
    s[i] = (y_[i + 1] - y_[i]) / h[i];
  }
  if (n == 2) {
    m_[0] = m_[1] = s[0];
    return;
  }
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double p = (s[i - 1] * h[i] + s[i] * h[i - 1]) / (h[i - 1] + h[i]);
    m_[i] = (sgn(s[i - 1]) + sgn(s[i])) *
            std::min({std::abs(s[i - 1]), std::abs(s[i]), 0.5 * std::abs(p)});
  }
  m_[0] = end_slope(s[0], s[1], h[0], h[1]);
  m_[n - 1] = end_slope(s[n - 2], s[n - 3], h[n - 2], h[n - 3]);
}

std::size_t SteffenSpline::segment(double x) const {
  const auto it = std::upper_bound(x_.begin(), x_.end(), x);
  std::size_t i = (it == x_.begin()) ? 0 : static_cast<std::size_t>(it - x_.begin()) - 1;
  return std::min(i, x_.size() - 2);
}

SplineEval SteffenSpline::eval(double x) const {
  const double span = x_.back() - x_.front();
  const double tol = 1e-12 * std::max(span, std::abs(x_.back()));
  if (!(x >= x_.front() - tol && x <= x_.back() + tol)) {
    std::ostringstream m;
    m << "tabulated law evaluated at I = " << x << ", outside its table [" << x_.front() << ", "
      << x_.back() << "]; extend the table to cover it";
    throw std::domain_error(m.str());
  }
  const std::size_t i = segment(x);
  const double h = x_[i + 1] - x_[i];
  const double s = (y_[i + 1] - y_[i]) / h;
  const double c2 = (3.0 * s - 2.0 * m_[i] - m_[i + 1]) / h;
  const double c3 = (m_[i] + m_[i + 1] - 2.0 * s) / (h * h);
  const double t = x - x_[i];
  return {y_[i] + t * (m_[i] + t * (c2 + t * c3)), m_[i] + t * (2.0 * c2 + 3.0 * c3 * t),
          2.0 * c2 + 6.0 * c3 * t};
}

}  // namespace stripes::rheology::detail
