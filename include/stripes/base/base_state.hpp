#pragma once
// The steady, fully developed base state, solved with PETSc SNES on the same residual as the
// stability problem (model::ColumnModel). The uniform-I structure (μ(I_θ) = tan θ) is used only to
// pick the root branch and to start Newton; the state itself is whatever SNES converges to.
#include <petscsys.h>

#include <Eigen/Dense>
#include <stdexcept>
#include <string>
#include <vector>

#include "stripes/model/residual.hpp"
#include "stripes/rheology/friction.hpp"

namespace stripes::base {

// Which root of μ(I) = tan θ the base state sits on.
struct Branch {
  std::vector<rheology::Root> roots;  // every root, ascending
  int chosen = -1;                    // index into roots
  double I_theta = 0;                 // roots[chosen].I (0 for the Newtonian model)
};

// Throws io::NoSolution when no physical steady state exists: μ(I) = tan θ has no root
// ("accelerating" / "arrested", also for a root where μ is flat to round-off, ν = Iμ'/μ <= 1e-12,
// e.g. I = 0), or the dilatancy law gives no positive
// volume fraction at the root ("no physical steady state"); io::InputError when `which` asks for a
// branch that does not exist.
// which: "rising" (the first root with μ' > 0), "falling" (the first with μ' < 0), or a root index.
Branch select_branch(const model::Physics& ph, const std::string& which);

// For model I the density of the layer is Φ(I_θ) when a dilatancy law is given.
void set_incompressible_density(model::Physics& ph, const Branch& b);

struct Result {
  Eigen::VectorXd q;      // steady unknowns, absolute velocities
  Eigen::VectorXd q_rel;  // the same in `frame`, as solved: what a tangent about the state should take
  model::Frame frame{};   // the start's surface velocity
  model::Tangent tangent(const model::ColumnModel& m) const { return model::Tangent(m, q_rel, frame); }
  PetscInt iterations = 0;
  double residual_norm = 0;
  std::string reason;
  double accuracy = 0;  // the last Newton step relative to the state (max norm, block by block)
  // Continuation along the branch (steady_state): steps taken, and the angle it started from.
  int continuation_steps = 0;
  double continuation_from_theta = 0;
  // Headline numbers.
  double surface_velocity = 0, mean_velocity = 0, froude = 0, phi_mean = 0;
};

// Newton did not converge from the start it was given. `stalled`: its steps stopped shrinking at a
// round-off floor above what it accepts, a property of the state that no other start changes.
class NewtonFailure : public std::runtime_error {
 public:
  NewtonFailure(const std::string& what, bool stalled) : std::runtime_error(what), stalled(stalled) {}
  bool stalled;
};

// The uniform-I state of the continuum problem: φ = Φ(I_θ) (model C) or the layer's density,
// lithostatic pressure p = φ cos θ (h − z), and Bagnold's velocity (with P₀ if set); zero for model N (linear).
Eigen::VectorXd initial_guess(const model::ColumnModel& m, const Branch& b);

// One damped Newton solve with options prefix `prefix` (-base_snes_stol, -base_snes_monitor, ...).
// Every step is shortened so that the iterate stays inside the laws' domain (γ̇ > 0, p > 0, φ in
// Φ's range). Converged when the Newton step is below stol (1e-9) of the velocity block and of the
// scalar block separately, or, for an ill-conditioned state, when the steps stop shrinking below
// 1e-6 of it (reason CONVERGED_TO_ROUNDOFF_FLOOR, accuracy says how far). Throws NewtonFailure.
Result solve(const model::ColumnModel& m, const Eigen::VectorXd& guess, const std::string& prefix = "base_");

// The base state for the command: Newton from `guess`; if that fails, continuation along the
// branch (in I, hence in θ = atan μ(I)) from a moderate-I state. Throws io::NoSolution
// ("no converged steady state: ...") when both fail.
Result steady_state(const model::ColumnModel& m, const Branch& b, const Eigen::VectorXd& guess,
                    const std::string& prefix = "base_");
inline Result steady_state(const model::ColumnModel& m, const Branch& b) { return steady_state(m, b, initial_guess(m, b)); }

// Bagnold's profile for the local μ(I) law: U(z) = (2/3) I_θ sqrt(φ cos θ)(h^{3/2} − (h − z)^{3/2});
// with a minimum confining pressure P₀ > 0 (U' = I_θ sqrt(P + P₀), P = φ cos θ (h − z), a = φ cos θ):
// U(z) = (2/3) (I_θ/a) ((a h + P₀)^{3/2} − (a (h − z) + P₀)^{3/2}).
double bagnold_velocity(double z, double h, double theta, double I_theta, double phi, double p_min = 0.0);

}  // namespace stripes::base
