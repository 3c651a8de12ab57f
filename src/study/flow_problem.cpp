#include "stripes/study/flow_problem.hpp"

#include <algorithm>
#include <cmath>

#include "stripes/io/error.hpp"

namespace stripes::study {

namespace {
// The layer map takes over where the surface layer is thinner than h/16 (k >~ 1.4 at h = 20). Wider
// layers leave the bulk too few points for the modes that live there, and the sqrt map resolves
// them (measured, docs/numerics.md: jop2006 C, k = 0.96, the bulk mode −1.29156 converged at 107 on the
// sqrt map, −1.2972 at 107 on the layer map with δ = 1.5; dense_capped C, k = 0.29: stable at 41 on
// the sqrt map, unresolved on the layer map with δ = 3).
constexpr int kFirstBucket = 8;
}  // namespace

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

FlowProblem::FlowProblem(SteadyFlow flow, std::vector<int> degrees, stability::DispersionSettings settings,
                         Following follow)
    : flow_(std::move(flow)),
      follow_(follow),
      ladder_([this](int degree) { return level(degree, 0.0); }, std::move(degrees)),
      dispersion_(ladder_, std::move(settings),
                  follow.on ? stability::LadderFor([this](double kx, double ky) -> const stability::Ladder& {
                    return ladder_at(std::hypot(kx, ky));
                  })
                            : stability::LadderFor{}) {
  if (follow_.on && flow_.main.model->column().map().map != column::Map::sqrt_surface)
    throw io::InputError("a ladder that follows the surface layer needs the sqrt map as the main column's map (-column_map sqrt)");
}

// Quarter octaves of δ below h/4: δ_b = (h/4) 2^(−b/4); 0 (the main ladder) until δ is below h/16.
int FlowProblem::bucket(double k) const {
  if (!follow_.on || !(k > 0)) return 0;
  const double h = flow_.physics.depth;
  const int b = static_cast<int>(std::lround(4.0 * std::log2(0.25 * h / column::layer_for(k, h))));
  return b >= kFirstBucket ? b : 0;
}

double FlowProblem::bucket_layer(int b) const { return b == 0 ? 0.0 : 0.25 * flow_.physics.depth * std::exp2(-0.25 * b); }

double FlowProblem::layer_at(double k) const { return bucket_layer(bucket(k)); }

const stability::Ladder& FlowProblem::ladder_at(double k) const {
  const int b = bucket(k);
  if (b == 0) return ladder_;
  auto& slot = layers_[b];
  if (!slot) {
    const double layer = bucket_layer(b);
    const int cap = std::max(follow_.max_degree, flow_.main.model->column().degree());
    std::vector<int> degrees;
    for (int d : ladder_.degrees())
      if (degrees.size() < 2 || d <= cap) degrees.push_back(d);
    slot = std::make_unique<stability::Ladder>([this, layer](int degree) { return level(degree, layer); }, degrees);
  }
  return *slot;
}

std::unique_ptr<stability::Level> FlowProblem::level(int degree, double layer) const {
  auto lv = std::make_unique<stability::Level>();
  lv->degree = degree;
  base::Result b;
  const auto& c = flow_.main.model->column();
  if (layer > 0) {
    Solved at = solve_on(flow_, column::Column(degree, flow_.physics.depth, {column::Map::layer, layer}, c.method()));
    lv->model = std::move(at.model);
    b = std::move(at.base);
  } else if (degree == c.degree()) {
    lv->model = std::make_unique<model::ColumnModel>(*flow_.main.model);
    b = flow_.main.base;
  } else {
    Solved at = solve_at_degree(flow_, degree);
    lv->model = std::move(at.model);
    b = std::move(at.base);
  }
  lv->q0 = b.q;
  lv->tangent = std::make_unique<model::Tangent>(b.tangent(*lv->model));
  return lv;
}

}  // namespace stripes::study
