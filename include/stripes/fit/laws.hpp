#pragma once
// Parametrised rheology families and their weighted least-squares fits (docs/cg.md, "Fitting"):
// a family maps a parameter vector to y(I) with its derivatives; polynomials are fitted linearly,
// Jop's mu(I) by Levenberg-Marquardt. Uncertainties come from a bootstrap over time blocks: the
// caller supplies the resampled observations.
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace stripes::fit {

// Observations: y_i at I_i with standard errors e_i (weights 1 / e_i^2).
struct Observations {
  std::vector<double> I, y, e;
};

class Family {
 public:
  virtual ~Family() = default;
  virtual std::string name() const = 0;
  virtual int size() const = 0;
  virtual double value(double I, const Eigen::VectorXd& q) const = 0;
  virtual Eigen::VectorXd gradient(double I, const Eigen::VectorXd& q) const = 0;  // d value / d q
  virtual std::vector<std::string> parameter_names() const = 0;
  // least-squares parameters for the observations (throws std::runtime_error when it fails)
  virtual Eigen::VectorXd solve(const Observations& o) const = 0;
};

// y = c0 + c1 I + ... + c_d I^d
class Polynomial final : public Family {
 public:
  explicit Polynomial(int degree) : degree_(degree) {}
  std::string name() const override { return "poly" + std::to_string(degree_); }
  int size() const override { return degree_ + 1; }
  double value(double I, const Eigen::VectorXd& q) const override;
  Eigen::VectorXd gradient(double I, const Eigen::VectorXd& q) const override;
  std::vector<std::string> parameter_names() const override;
  Eigen::VectorXd solve(const Observations& o) const override;

 private:
  int degree_;
};

// Jop, Forterre & Pouliquen (2006): mu = mu_s + (mu_2 - mu_s) / (I_0 / I + 1); q = (mu_s, mu_2, I_0)
class Jop final : public Family {
 public:
  std::string name() const override { return "jop"; }
  int size() const override { return 3; }
  double value(double I, const Eigen::VectorXd& q) const override;
  Eigen::VectorXd gradient(double I, const Eigen::VectorXd& q) const override;
  std::vector<std::string> parameter_names() const override { return {"mu_s", "mu_2", "I_0"}; }
  Eigen::VectorXd solve(const Observations& o) const override;
};

struct Fit {
  std::string family;
  std::vector<std::string> names;
  Eigen::VectorXd q;        // fit to the full data
  Eigen::MatrixXd cov;      // bootstrap covariance of q
  Eigen::MatrixXd cov_wls;  // (J^T W J)^-1 from the observation errors
  double chi2_dof = 0;      // sum w r^2 / (n - size)
  int n = 0, replicates = 0, failed = 0;
  double I_min = 0, I_max = 0;
  Eigen::VectorXd sd() const { return cov.diagonal().cwiseSqrt(); }
};

// Why a Jop fit (q = μ_s, μ₂, I₀) cannot be written as a law, or "" when it can: not a valid law
// (needs 0 < μ_s < μ₂, I₀ > 0), or a parameter undetermined by the data (bootstrap standard error
// above its value: a single chute spans too few inertial numbers to fix μ₂ and I₀).
std::string jop_refusal(const Fit& jop);

// Fits `data`, then `replicates` bootstrap replicates drawn by `draw(rng)`; replicates whose fit
// fails are counted and left out.
Fit fit_with_bootstrap(const Family& fam, const Observations& data,
                       const std::function<Observations(std::mt19937_64&)>& draw, int replicates, std::uint64_t seed);

}  // namespace stripes::fit
