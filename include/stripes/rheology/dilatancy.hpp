// Dilatancy laws phi = Phi(I): solid volume fraction as a function of the inertial number.
// Pure C++20, no PETSc. Phi is dimensionless (0 < Phi <= 1). See docs/rheology.md.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "stripes/rheology/friction.hpp"  // Interval

namespace stripes::rheology {

class DilatancyLaw {
 public:
  virtual ~DilatancyLaw() = default;
  virtual double phi(double I) const = 0;
  virtual double dphi(double I) const = 0;      ///< exact dPhi/dI
  virtual double d2phi(double I) const = 0;     ///< exact d^2Phi/dI^2
  /// Phi^{-1}(phi), I in valid_range(); throws std::domain_error when phi is outside
  /// Phi(valid_range()) (the message gives the allowed phi-interval).
  virtual double inverse(double phi) const = 0;
  virtual Interval valid_range() const = 0;
  virtual std::string describe() const = 0;
  virtual LawParameters parameters() const = 0;  ///< the law and its parameters, exactly as made
};

/// Phi(I) = phi_max - slope I on I in [0, phi_max / slope) — in practice [0, I_max] with
/// I_max = phi_max/slope (Phi = 0 there, excluded by inverse). Requires 0 < phi_max <= 1,
/// slope > 0.
std::unique_ptr<DilatancyLaw> make_linear_dilatancy(double phi_max, double slope);

/// Phi(I) = c0 + c1 I + c2 I^2 on `valid` (the PRL's best quadratic fit form). Requires
/// 0 <= valid.lo < valid.hi < inf, finite coefficients, Phi strictly monotone on `valid`
/// (Phi' != 0 inside, so Phi^{-1} exists) and 0 < Phi <= 1 there.
std::unique_ptr<DilatancyLaw> make_quadratic_dilatancy(double c0, double c1, double c2,
                                                       Interval valid);

/// Tabulated Phi(I_k) = phi_k through the shape-preserving Steffen spline (see friction.hpp).
/// Requires >= 2 points, I strictly increasing and >= 0, phi strictly monotone (so that Phi^{-1}
/// exists; the spline is then strictly monotone too), 0 < phi <= 1.
std::unique_ptr<DilatancyLaw> make_tabulated_dilatancy(std::vector<double> I,
                                                       std::vector<double> phi);

}  // namespace stripes::rheology
