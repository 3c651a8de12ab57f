#include "stripes/rheology/conventions.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace stripes::rheology {

namespace {
double ddot(const Mat3& A, const Mat3& B) { return (A.array() * B.array()).sum(); }
void need_positive(const char* fn, const char* what, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    std::ostringstream m;
    m << fn << ": " << what << " = " << v << " is not allowed; need 0 < " << what << " < inf";
    throw std::invalid_argument(m.str());
  }
}
void need_phi(const char* fn, double phi) {
  if (!(phi > 0.0 && phi <= 1.0)) {
    std::ostringstream m;
    m << fn << ": phi = " << phi << " is not allowed; need 0 < phi <= 1";
    throw std::invalid_argument(m.str());
  }
}
}  // namespace

Mat3 strain_rate(const Mat3& grad_u) { return 0.5 * (grad_u + grad_u.transpose()); }

Mat3 deviator(const Mat3& A) { return A - (A.trace() / 3.0) * Mat3::Identity(); }

double gamma_dot(const Mat3& D) {
  const Mat3 Dp = deviator(D);
  return std::sqrt(2.0 * ddot(Dp, Dp));
}

double inertial_number(double gdot, double p, double d, double rho_s) {
  need_positive("inertial_number", "p", p);
  need_positive("inertial_number", "d", d);
  need_positive("inertial_number", "rho_s", rho_s);
  return gdot * d / std::sqrt(p / rho_s);
}

Mat3 mu_i_stress(double mu, double p, const Mat3& D) {
  const double g = gamma_dot(D);
  need_positive("mu_i_stress", "gamma_dot", g);
  return -p * Mat3::Identity() + (2.0 * mu * p / g) * deviator(D);
}

double pressure(const Mat3& sigma) { return -sigma.trace() / 3.0; }

double friction(const Mat3& sigma, const Mat3& D) {
  return ddot(deviator(sigma), deviator(D)) / (pressure(sigma) * gamma_dot(D));
}

double prl_norm(const Mat3& A) { return std::sqrt((A * A.transpose()).trace() / 2.0); }

double prl_inertial_number(const Mat3& D, double p, double rho_bulk, double d) {
  need_positive("prl_inertial_number", "p", p);
  return d * std::sqrt(rho_bulk) * prl_norm(deviator(D)) / std::sqrt(p);
}

double prl_friction_printed(const Mat3& sigma, const Mat3& D) {
  const Mat3 Dp = deviator(D);
  return -(deviator(sigma) * Dp).trace() / (pressure(sigma) * prl_norm(Dp));
}

double prl_residual(const Mat3& sigma, const Mat3& D, double mu) {
  const double p = pressure(sigma);
  const Mat3 Dp = deviator(D);
  return prl_norm(deviator(sigma) + mu * p * Dp / prl_norm(Dp)) / p;
}

double prl_friction(const Mat3& sigma, const Mat3& D) {
  return friction_from_prl_printed(prl_friction_printed(sigma, D));
}

double inertial_number_from_prl(double I_prl, double phi) {
  need_phi("inertial_number_from_prl", phi);
  return 2.0 * I_prl / std::sqrt(phi);
}

double prl_inertial_number_from_ours(double I, double phi) {
  need_phi("prl_inertial_number_from_ours", phi);
  return 0.5 * I * std::sqrt(phi);
}

double friction_from_prl_printed(double mu_prl_printed) { return -0.5 * mu_prl_printed; }

}  // namespace stripes::rheology
