#include "problem.hpp"

#include <cstdio>

#include "stripes/io/options.hpp"
#include "stripes/model/options.hpp"
#include "wellposedness.hpp"

namespace stripes::apps {

Problem read_problem(const Context& ctx) {
  model::Physics physics = model::read_physics(ctx.comm);
  column::Column col = model::read_column(ctx.comm, physics);
  std::string branch;
  {
    io::Options o(ctx.comm, "base_", "Base state");
    branch = o.string("-branch", "root of mu(I) = tan(theta): rising (mu' > 0), falling (mu' < 0), or a root index", "rising");
    o.end();
  }
  if (ctx.help) {
    Problem p;
    p.physics = std::move(physics);
    return p;
  }
  return study::solve_flow(std::move(physics), branch, std::move(col));
}

void print_base(const Problem& p) {
  const auto& ph = p.physics;
  const auto& r = p.main.base;
  std::printf("model %s, theta = %.4f deg, h = %.4g d, column degree %d (%s, %s map)\n", model::kind_name(ph.kind).c_str(),
              ph.theta * 180.0 / M_PI, ph.depth, p.main.model->column().degree(),
              column::method_name(p.main.model->column().method()).c_str(),
              column::map_name(p.main.model->column().map()).c_str());
  if (ph.kind != model::Kind::newtonian) {
    std::printf("roots of mu(I) = tan(theta) = %.10g:", std::tan(ph.theta));
    for (std::size_t i = 0; i < p.branch.roots.size(); ++i)
      std::printf(" [%zu] I = %.10g (mu' %s 0)%s", i, p.branch.roots[i].I, p.branch.roots[i].dmu > 0 ? ">" : "<",
                  static_cast<int>(i) == p.branch.chosen ? " <- used" : "");
    std::printf("\nI_theta = %.12g\n", p.branch.I_theta);
    const Verdict v = verdict_at(ph, p.branch.I_theta);
    std::printf("well-posedness at I_theta = %.6g: %s\n", p.branch.I_theta, v.barker.c_str());
    if (v.compressible) std::printf("well-posedness at I_theta = %.6g: %s\n", p.branch.I_theta, v.heyman.c_str());
  }
  std::printf("phi = %.12g (depth mean)\n", r.phi_mean);
  std::printf("surface velocity = %.12g sqrt(g d)\n", r.surface_velocity);
  std::printf("mean velocity = %.12g sqrt(g d)\n", r.mean_velocity);
  std::printf("Froude number = %.12g (mean velocity / sqrt(g h cos theta))\n", r.froude);
  std::printf("Newton: %d iterations, |F| = %.2e, last step %.1e of the state (%s)", static_cast<int>(r.iterations),
              r.residual_norm, r.accuracy, r.reason.c_str());
  if (r.continuation_steps > 0)
    std::printf(", after continuation along the branch from theta = %.4f deg in %d steps",
                r.continuation_from_theta * 180.0 / M_PI, r.continuation_steps);
  std::printf("\n");
}

void write_base(io::H5File& f, const Problem& p) {
  const auto& m = *p.main.model;
  const auto& L = m.layout();
  const auto& q = p.main.base.q;
  f.group("/base");
  f.write("/base/z_nodes", to_std(m.column().z_nodes()), "d", "height of the column nodes above the base");
  f.write("/base/z_flux", to_std(m.column().z_flux()), "d", "height of the flux points");
  f.write("/base/U", to_std(q.segment(L.vel(0, 0), L.nn)), "sqrt(g d)", "downslope velocity at the nodes");
  f.write("/base/Phi", to_std(m.phi_flux(q)), "1", "solid volume fraction at the flux points");
  const auto& b = p.main.base;
  f.write("/base/P", to_std(m.pressure_flux(b.q_rel, b.frame)), "rho_s g d", "pressure at the flux points");
  f.write("/base/I", to_std(m.inertial_number_flux(b.q_rel, b.frame)), "1",
          "inertial number at the flux points (0 for model N)");
  f.attr("/base", "model", model::kind_name(p.physics.kind));
  f.attr("/base", "theta_deg", p.physics.theta * 180.0 / M_PI);
  f.attr("/base", "depth", p.physics.depth);
  f.attr("/base", "I_theta", p.branch.I_theta);
  f.attr("/base", "phi_mean", p.main.base.phi_mean);
  f.attr("/base", "surface_velocity", p.main.base.surface_velocity);
  f.attr("/base", "mean_velocity", p.main.base.mean_velocity);
  f.attr("/base", "froude", p.main.base.froude);
  f.attr("/base", "newton_accuracy", p.main.base.accuracy);
  if (p.physics.kind != model::Kind::newtonian) {
    const Verdict v = verdict_at(p.physics, p.branch.I_theta);
    f.attr("/base", "barker2015_margin", v.barker_margin);
    f.attr("/base", "barker2015_verdict", v.barker);
    if (v.compressible) {
      f.attr("/base", "heyman2017_margin", v.heyman_margin);
      f.attr("/base", "heyman2017_verdict", v.heyman);
    }
  }
  std::vector<double> roots, slopes;
  for (const auto& r : p.branch.roots) {
    roots.push_back(r.I);
    slopes.push_back(r.dmu);
  }
  f.write("/base/roots_I", roots, "1", "every root of mu(I) = tan(theta)");
  f.write("/base/roots_dmu", slopes, "1", "mu'(I) at each root");
}

}  // namespace stripes::apps
