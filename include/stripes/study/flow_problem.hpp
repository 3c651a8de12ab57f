#pragma once
// The stability problem at one flow configuration: physics on a root branch, its steady base state,
// and the resolution ladder and verdict logic over it. Built in one place so that the commands and
// the verification tests run the same path (the base state through base::steady_state, with its
// continuation along the branch when Newton alone fails).
#include <memory>
#include <string>
#include <vector>

#include "stripes/base/base_state.hpp"
#include "stripes/column/column.hpp"
#include "stripes/stability/dispersion.hpp"

namespace stripes::study {

// A column model with its base state.
struct Solved {
  std::unique_ptr<model::ColumnModel> model;
  base::Result base;
};

// Physics on a root branch, solved on the main column. Apart from the ladder because a command
// solves it before it reads the ladder's options: the base solver's options must have been read
// when the command checks for unused ones.
struct SteadyFlow {
  model::Physics physics;  // model I: the density of the chosen root
  base::Branch branch;
  Solved main;
};

// branch: base::select_branch's `which`. Throws io::NoSolution / io::InputError.
SteadyFlow solve_flow(model::Physics physics, const std::string& branch, column::Column col);
// The same physics and branch on another column.
Solved solve_on(const SteadyFlow& f, column::Column col);
// ... of another degree (same map and method).
Solved solve_at_degree(const SteadyFlow& f, int degree);
// At another angle [rad], and depth > 0 another depth (the main column's degree, map and method),
// on the root of the same sign (a root's index may change with the angle).
SteadyFlow flow_at(const SteadyFlow& f, double theta, double depth = 0);

// The default check level of main degree n: the first degree >= 3n/4 non-nested with n.
int check_degree(int n);

class FlowProblem {
 public:
  // degrees: the ladder (check, main, raised...); the main column's degree reuses its base state.
  FlowProblem(SteadyFlow flow, std::vector<int> degrees, stability::DispersionSettings settings);
  // The ladder's factory and the Dispersion refer to this object: it stays where it is built.
  FlowProblem(const FlowProblem&) = delete;
  FlowProblem& operator=(const FlowProblem&) = delete;

  const SteadyFlow& flow() const { return flow_; }
  const model::Physics& physics() const { return flow_.physics; }
  const model::ColumnModel& model() const { return *flow_.main.model; }
  const base::Result& base() const { return flow_.main.base; }
  const stability::Ladder& ladder() const { return ladder_; }
  const stability::Dispersion& dispersion() const { return dispersion_; }

 private:
  std::unique_ptr<stability::Level> level(int degree) const;
  SteadyFlow flow_;
  stability::Ladder ladder_;
  stability::Dispersion dispersion_;
};

}  // namespace stripes::study
