#pragma once
// The stability problem at one flow configuration: physics on a root branch, its steady base state,
// and the resolution ladder and verdict logic over it. Built in one place so that the commands and
// the verification tests run the same path (the base state through base::steady_state, with its
// continuation along the branch when Newton alone fails).
#include <map>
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

// Resolution that follows the stripe mode's surface layer, for its digits (docs/numerics.md, "The
// ladder follows the layer"): at wavenumber k a second ladder on the layer map with δ =
// column::layer_for(k, h), rounded to a quarter octave so that neighbouring k share their base states,
// once δ is below h/16 (shorter waves). The verdict stays the main ladder's: the layer map resolves the
// surface mode in a few degrees but the bulk modes that a `stable` must account for poorly. Only
// over a main column on the sqrt map.
struct Following {
  bool on = false;
  int max_degree = 67;  // the layer map's ladder stops here unless the main degree is higher
};

class FlowProblem {
 public:
  // degrees: the ladder (check, main, raised...); the main column's degree reuses its base state.
  FlowProblem(SteadyFlow flow, std::vector<int> degrees, stability::DispersionSettings settings,
              Following follow = {});
  // The ladder's factory and the Dispersion refer to this object: it stays where it is built.
  FlowProblem(const FlowProblem&) = delete;
  FlowProblem& operator=(const FlowProblem&) = delete;

  const SteadyFlow& flow() const { return flow_; }
  const model::Physics& physics() const { return flow_.physics; }
  const model::ColumnModel& model() const { return *flow_.main.model; }
  const base::Result& base() const { return flow_.main.base; }
  const stability::Ladder& ladder() const { return ladder_; }
  // The ladder the wave number k is analysed on (the main one unless following the layer).
  const stability::Ladder& ladder_at(double k) const;
  // δ [d] of that ladder's layer map; 0 for the main ladder.
  double layer_at(double k) const;
  const stability::Dispersion& dispersion() const { return dispersion_; }

 private:
  int bucket(double k) const;
  double bucket_layer(int b) const;  // δ of bucket b [d]; 0 for the main ladder (b = 0)
  // A level at `degree` on the main column's map (layer 0) or on the layer map of thickness `layer`.
  std::unique_ptr<stability::Level> level(int degree, double layer) const;
  SteadyFlow flow_;
  Following follow_;
  stability::Ladder ladder_;
  mutable std::map<int, std::unique_ptr<stability::Ladder>> layers_;
  stability::Dispersion dispersion_;
};

}  // namespace stripes::study
