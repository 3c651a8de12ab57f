// Friction laws mu(I) of the mu(I) rheology. Pure C++20, no PETSc.
//
// I is the inertial number I = gamma_dot d / sqrt(p / rho_s) (dimensionless, see
// docs/conventions.md); mu is the effective friction tau/p (dimensionless). Every law gives its
// exact first and second derivatives and the closed I-interval where it is defined/trusted.
// Parameters are validated in the factories: a bad value throws std::invalid_argument whose
// message names the parameter, the value and what is allowed. See docs/rheology.md.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace stripes::rheology {

/// Closed interval [lo, hi] of inertial numbers. hi may be +infinity (laws defined for all I >= lo).
struct Interval {
  double lo, hi;
};

/// A law's parameters as a case names them (the -rheology_* keys of docs/cli.md, without the
/// prefix): the law (the value of mu_law or phi_law) and each parameter's key with its value(s),
/// exactly as the law was made. io writes a rheology block from these (stripes/io/rheology.hpp).
struct LawParameters {
  std::string law;                                                  ///< "jop", "poly", "linear", ...
  std::vector<std::pair<std::string, std::vector<double>>> values;  ///< {"mu_s", {0.38}}, {"mu_range", {0, 1}}
  bool operator==(const LawParameters&) const = default;
};

/// mu(I): effective friction as a function of the inertial number.
class FrictionLaw {
 public:
  virtual ~FrictionLaw() = default;
  virtual double mu(double I) const = 0;
  virtual double dmu(double I) const = 0;   ///< exact d mu / dI
  virtual double d2mu(double I) const = 0;  ///< exact d^2 mu / dI^2
  virtual Interval valid_range() const = 0; ///< where the law is defined / trusted
  virtual std::string describe() const = 0; ///< one line with the parameters
  virtual LawParameters parameters() const = 0;  ///< the law and its parameters, exactly as made
};

/// Jop, Forterre & Pouliquen, Nature 441, 727 (2006):
///   mu(I) = mu_s + (mu_2 - mu_s) I / (I_0 + I),   I in [0, inf).
/// Requires 0 < mu_s < mu_2 (finite), I_0 > 0.
std::unique_ptr<FrictionLaw> make_jop(double mu_s, double mu_2, double I_0);

/// Barker & Gray, J. Fluid Mech. 828, 5 (2017), partially regularised mu(I):
///   mu(I) = sqrt(alpha / ln(A_minus / I))                        for I <  I_1^N,
///   mu(I) = (mu_s I_0 + mu_2 I + mu_inf I^2) / (I_0 + I)          for I >= I_1^N,
/// with I_1^N the lower root of the Barker et al. (2015) criterion C(I) = 0 for the upper branch
/// and A_minus = I_1^N exp(alpha / mu(I_1^N)^2) chosen so that mu is continuous at I_1^N (mu' is
/// not). mu(0) = 0 (limit). Requires 0 < mu_s < mu_2, I_0 > 0, mu_inf >= 0, 0 < alpha < 2
/// (alpha < 2 keeps the low-I branch well-posed as I -> 0; Barker & Gray use alpha = 1.9).
/// Throws std::invalid_argument if the upper branch has no lower well-posedness bound.
std::unique_ptr<FrictionLaw> make_barker_gray(double mu_s, double mu_2, double I_0,
                                              double mu_inf = 0.0, double alpha = 1.9);

/// Polynomial mu(I) = c0 + c1 I + c2 I^2 + ... on the closed interval `valid` (0 <= lo < hi < inf).
/// The PRL (Borzsonyi, Ecke & McElwaine 2009) fits a cubic. Requires at least one coefficient,
/// all finite, and mu > 0 on `valid` (checked on a fine grid and at the ends).
std::unique_ptr<FrictionLaw> make_polynomial(std::vector<double> coeffs, Interval valid);

/// Tabulated mu(I_k) = mu_k through a shape-preserving (Steffen 1990, A&A 239, 443) C^1 cubic
/// Hermite spline: no spurious extrema between data, monotone wherever the data are. mu, mu' and
/// mu'' are those of the spline (mu'' jumps at the knots). valid_range = [I.front(), I.back()].
/// Requires >= 2 points, I strictly increasing and >= 0, all mu > 0, same lengths, all finite.
std::unique_ptr<FrictionLaw> make_tabulated_friction(std::vector<double> I, std::vector<double> mu);

/// One root of mu(I) = m, with the sign-carrying slope mu'(I) there (branch of a
/// non-monotonic law: dmu > 0 is the usual, stable-looking branch).
struct Root {
  double I;
  double dmu;
};

/// Every root of mu(I) = m inside law.valid_range(), ascending. Roots are bracketed by sampling
/// (logarithmic in I plus the interval ends, ~300 points per decade over [1e-12, 1e12] clipped to
/// the range) and then bisected to |dI| <= 1e-14 (1 + I). Tangential (double) roots where mu - m
/// does not change sign are found only if they hit a sample exactly.
std::vector<Root> solve_mu(const FrictionLaw& law, double m);

}  // namespace stripes::rheology
