#include "stripes/study/flow_problem.hpp"

#include <algorithm>

namespace stripes::study {

SteadyFlow solve_flow(model::Physics physics, const std::string& branch, column::Column col) {
  SteadyFlow f;
  f.branch = base::select_branch(physics, branch);
  base::set_incompressible_density(physics, f.branch);
  f.physics = std::move(physics);
  f.main = solve_on(f, std::move(col));
  return f;
}

Solved solve_on(const SteadyFlow& f, column::Column col) {
  Solved s;
  s.model = std::make_unique<model::ColumnModel>(f.physics, std::move(col));
  s.base = base::steady_state(*s.model, f.branch);
  return s;
}

Solved solve_at_degree(const SteadyFlow& f, int degree) {
  const auto& c = f.main.model->column();
  return solve_on(f, column::Column(degree, f.physics.depth, c.map(), c.method()));
}

SteadyFlow flow_at(const SteadyFlow& f, double theta, double depth) {
  model::Physics ph = f.physics;
  ph.theta = theta;
  if (depth > 0) ph.depth = depth;
  const bool rising = f.branch.chosen < 0 || f.branch.roots[f.branch.chosen].dmu > 0;
  const auto& c = f.main.model->column();
  return solve_flow(std::move(ph), rising ? "rising" : "falling",
                    depth > 0 ? column::Column(c.degree(), depth, c.map(), c.method()) : c);
}

int check_degree(int n) { return stability::next_non_nested(n, std::max(8, (3 * n) / 4)); }

FlowProblem::FlowProblem(SteadyFlow flow, std::vector<int> degrees, stability::DispersionSettings settings)
    : flow_(std::move(flow)),
      ladder_([this](int degree) { return level(degree); }, std::move(degrees)),
      dispersion_(ladder_, std::move(settings)) {}

std::unique_ptr<stability::Level> FlowProblem::level(int degree) const {
  auto lv = std::make_unique<stability::Level>();
  lv->degree = degree;
  if (degree == flow_.main.model->column().degree()) {
    lv->model = std::make_unique<model::ColumnModel>(*flow_.main.model);
    lv->q0 = flow_.main.base.q;
  } else {
    Solved at = solve_at_degree(flow_, degree);
    lv->model = std::move(at.model);
    lv->q0 = at.base.q;
  }
  lv->tangent = std::make_unique<model::Tangent>(*lv->model, lv->q0);
  return lv;
}

}  // namespace stripes::study
