#pragma once
#include <memory>

#include "../model/fixtures.hpp"
#include "stripes/stability/dispersion.hpp"
#include "stripes/stability/solvers.hpp"
#include "stripes/study/flow_problem.hpp"

namespace stripes::test {

// A model with its base state solved as the commands solve it (study::solve_flow, rising branch),
// and its tangent.
struct Solved {
  model::Physics ph;
  std::unique_ptr<model::ColumnModel> m;
  base::Result base;
  std::unique_ptr<model::Tangent> t;
};

inline Solved solved(model::Physics ph, int degree, column::Map map,
                     column::Method method = column::Method::chebyshev) {
  const double depth = ph.depth;
  study::SteadyFlow f = study::solve_flow(std::move(ph), "rising", column::Column(degree, depth, map, method));
  Solved s;
  s.ph = std::move(f.physics);
  s.m = std::move(f.main.model);
  s.base = std::move(f.main.base);
  s.t = std::make_unique<model::Tangent>(s.base.tangent(*s.m));
  return s;
}

// Jop's glass beads with Φ = 0.65 − 0.3 I, μ_b = 0, h = 20: the compressible case of issue 8's
// finding 1, unstable to stripes at 30°.
inline model::Physics dense_c(double theta_deg, double mu_b = 0.0) {
  auto ph = glass_beads(model::Kind::compressible, theta_deg, 20.0);
  ph.dilatancy = rheology::make_linear_dilatancy(0.65, 0.3);
  ph.mu_b = mu_b;
  return ph;
}

inline std::vector<stability::Eigenpair> qz(const Solved& s, double kx, double ky) {
  return stability::solve_dense_qz(stability::operators(*s.t, kx, ky), true);
}

// The stability problem over ph as the commands build it (study::FlowProblem): main column at
// degrees[1], the other levels solved on first use.
struct Verdicts {
  std::unique_ptr<study::FlowProblem> problem;
  const stability::Ladder* ladder = nullptr;
  stability::DispersionSettings settings;
  const stability::Dispersion* d = nullptr;
};

inline Verdicts verdicts(model::Physics ph, std::vector<int> degrees, column::Map map = column::Map::sqrt_surface,
                         const std::string& branch = "rising", stability::DispersionSettings settings = {},
                         study::Following follow = {}) {
  const double depth = ph.depth;
  column::Column col(degrees.at(1), depth, map);
  Verdicts v;
  v.problem = std::make_unique<study::FlowProblem>(study::solve_flow(std::move(ph), branch, std::move(col)),
                                                   std::move(degrees), settings, follow);
  v.ladder = &v.problem->ladder();
  v.settings = settings;
  v.d = &v.problem->dispersion();
  return v;
}

}  // namespace stripes::test
