#include "stripes/fit/laws.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace stripes::fit {

namespace {

void check(const Observations& o, int params) {
  if (o.I.size() != o.y.size() || o.I.size() != o.e.size()) throw std::runtime_error("fit: observations of unequal length");
  if (static_cast<int>(o.I.size()) <= params) throw std::runtime_error("fit: fewer observations than parameters + 1");
  for (double e : o.e)
    if (!(e > 0)) throw std::runtime_error("fit: an observation has no positive error");
}

double chi2(const Family& f, const Observations& o, const Eigen::VectorXd& q) {
  double s = 0;
  for (std::size_t i = 0; i < o.I.size(); ++i) {
    const double r = (o.y[i] - f.value(o.I[i], q)) / o.e[i];
    s += r * r;
  }
  return s;
}

Eigen::MatrixXd jtwj(const Family& f, const Observations& o, const Eigen::VectorXd& q) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(f.size(), f.size());
  for (std::size_t i = 0; i < o.I.size(); ++i) {
    const Eigen::VectorXd g = f.gradient(o.I[i], q);
    A += g * g.transpose() / (o.e[i] * o.e[i]);
  }
  return A;
}

}  // namespace

double Polynomial::value(double I, const Eigen::VectorXd& q) const {
  double s = 0;
  for (int k = degree_; k >= 0; --k) s = s * I + q[k];
  return s;
}

Eigen::VectorXd Polynomial::gradient(double I, const Eigen::VectorXd&) const {
  Eigen::VectorXd g(degree_ + 1);
  double p = 1;
  for (int k = 0; k <= degree_; ++k) g[k] = p, p *= I;
  return g;
}

std::vector<std::string> Polynomial::parameter_names() const {
  std::vector<std::string> n;
  for (int k = 0; k <= degree_; ++k) n.push_back("c" + std::to_string(k));
  return n;
}

Eigen::VectorXd Polynomial::solve(const Observations& o) const {
  check(o, size());
  const int n = static_cast<int>(o.I.size());
  Eigen::MatrixXd A(n, size());
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) {
    A.row(i) = gradient(o.I[i], Eigen::VectorXd()).transpose() / o.e[i];
    b[i] = o.y[i] / o.e[i];
  }
  return A.colPivHouseholderQr().solve(b);
}

double Jop::value(double I, const Eigen::VectorXd& q) const { return q[0] + (q[1] - q[0]) / (q[2] / I + 1.0); }

Eigen::VectorXd Jop::gradient(double I, const Eigen::VectorXd& q) const {
  const double a = 1.0 / (q[2] / I + 1.0);
  Eigen::VectorXd g(3);
  g << 1.0 - a, a, -(q[1] - q[0]) * a * a / I;
  return g;
}

Eigen::VectorXd Jop::solve(const Observations& o) const {
  check(o, 3);
  // start: the extremes of the data and the middle of its I-range (log scale)
  const auto [ymin, ymax] = std::minmax_element(o.y.begin(), o.y.end());
  const auto [imin, imax] = std::minmax_element(o.I.begin(), o.I.end());
  if (!(*imin > 0)) throw std::runtime_error("fit jop: inertial numbers must be positive");
  Eigen::VectorXd q(3);
  q << *ymin, *ymax + 0.1 * (*ymax - *ymin) + 1e-3, std::sqrt(*imin * *imax);
  double c = chi2(*this, o, q), lambda = 1e-3;
  for (int it = 0; it < 200; ++it) {
    Eigen::MatrixXd A = jtwj(*this, o, q);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(3);
    for (std::size_t i = 0; i < o.I.size(); ++i)
      g += gradient(o.I[i], q) * (o.y[i] - value(o.I[i], q)) / (o.e[i] * o.e[i]);
    bool improved = false;
    while (lambda < 1e12) {
      Eigen::MatrixXd M = A;
      M.diagonal() *= 1.0 + lambda;
      Eigen::VectorXd step = M.ldlt().solve(g), t = q + step;
      if (t[2] <= 0) t[2] = 0.5 * q[2];  // keep I_0 positive
      const double ct = chi2(*this, o, t);
      if (std::isfinite(ct) && ct < c) {
        const double rel = (c - ct) / std::max(c, 1e-300);
        q = t, c = ct, lambda = std::max(lambda / 10, 1e-12), improved = true;
        if (rel < 1e-12) return q;
        break;
      }
      lambda *= 10;
    }
    if (!improved) return q;  // no descent left: a minimum
  }
  return q;
}

std::string jop_refusal(const Fit& jop) {
  const Eigen::VectorXd& q = jop.q;
  const Eigen::VectorXd sd = jop.sd();
  std::ostringstream m;
  m.precision(4);
  m << "mu_s = " << q[0] << " +- " << sd[0] << ", mu_2 = " << q[1] << " +- " << sd[1] << ", I_0 = " << q[2] << " +- " << sd[2]
    << " over I in [" << jop.I_min << ", " << jop.I_max << "]";
  if (!(q[0] > 0 && q[1] > q[0] && q[2] > 0)) return "the Jop fit is not a valid law (" + m.str() + "; needs 0 < mu_s < mu_2, I_0 > 0)";
  for (int i = 0; i < 3; ++i)
    if (!(sd[i] <= std::abs(q[i])))
      return "the Jop fit leaves " + jop.names[i] + " undetermined (" + m.str() + ": a standard error above its value)";
  return "";
}

Fit fit_with_bootstrap(const Family& fam, const Observations& data,
                       const std::function<Observations(std::mt19937_64&)>& draw, int replicates, std::uint64_t seed) {
  Fit f;
  f.family = fam.name();
  f.names = fam.parameter_names();
  f.q = fam.solve(data);
  f.n = static_cast<int>(data.I.size());
  f.chi2_dof = chi2(fam, data, f.q) / std::max(1, f.n - fam.size());
  f.cov_wls = jtwj(fam, data, f.q).inverse();
  f.I_min = *std::min_element(data.I.begin(), data.I.end());
  f.I_max = *std::max_element(data.I.begin(), data.I.end());
  std::mt19937_64 rng(seed);
  std::vector<Eigen::VectorXd> qs;
  for (int r = 0; r < replicates; ++r) {
    try {
      const Eigen::VectorXd q = fam.solve(draw(rng));
      if (q.allFinite()) qs.push_back(q);
      else ++f.failed;
    } catch (const std::runtime_error&) {
      ++f.failed;
    }
  }
  f.replicates = static_cast<int>(qs.size());
  f.cov = Eigen::MatrixXd::Zero(fam.size(), fam.size());
  if (qs.size() >= 2) {
    Eigen::VectorXd m = Eigen::VectorXd::Zero(fam.size());
    for (const auto& q : qs) m += q / static_cast<double>(qs.size());
    for (const auto& q : qs) f.cov += (q - m) * (q - m).transpose() / static_cast<double>(qs.size() - 1);
  }
  return f;
}

}  // namespace stripes::fit
