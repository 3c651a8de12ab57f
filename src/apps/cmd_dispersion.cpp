// stripes dispersion <case>: the leading mode and its verdict over a k-grid (stability/dispersion.hpp).
#include <cmath>
#include <cstdio>

#include "command.hpp"
#include "modes.hpp"
#include "point_table.hpp"
#include "problem.hpp"
#include "stripes/io/h5.hpp"
#include "sweep.hpp"

namespace stripes::apps {
namespace {

using stability::Verdict;

void print_table(const SweepResult& r) {
  // growth_rate/frequency: the answer, NaN where there is none; candidate: the leading candidate's
  // Re σ, what the verdict was decided on (not a growth rate unless converged).
  // error: the estimate of |sigma − sigma_exact| the sign certificate uses; sign: the certified sign.
  std::printf("%14s %20s %20s %10s %10s %5s %14s %7s  %s\n", "k", "growth_rate", "frequency", "error", "converged",
              "sign", "candidate_re", "degree", "verdict");
  for (const auto& pt : r.points) {
    const auto sg = stability::reported_sigma(pt);
    std::printf("%14.6e %20.12e %20.12e %10.2e %10s %5s %14.6e %3d/%-3d  %s\n", pt.ky, sg.real(), sg.imag(), pt.error,
                pt.converged ? "yes" : "NO", pt.sign > 0 ? "+" : pt.sign < 0 ? "-" : "?", pt.sigma.real(), pt.degree,
                pt.check_degree, stability::verdict_name(pt.verdict).c_str());
  }
}

void print_summary(const SweepResult& r, const stability::Summary& sm, const Context& ctx) {
  const auto& pts = r.points;
  std::printf("verdict: %s\n", stability::verdict_name(sm.verdict).c_str());
  if (sm.best >= 0) {
    const auto& b = pts[sm.best];
    std::printf("max growth rate %.12e at k = %.6e (wavelength %.6g d)%s\n", b.sigma.real(), b.ky, 2 * M_PI / b.ky,
                sm.at_edge ? " -- at the edge of the k-grid: the maximum may lie outside it" : "");
  }
  std::printf("points: %d stable, %d unstable, %d ill-posed, %d unresolved; sweep took %.3f s on %d rank(s)\n",
              sm.count[0], sm.count[1], sm.count[2], sm.count[3], r.seconds, ctx.size);
  for (const auto& pt : pts)
    if (pt.reason != stability::Reason::none) {
      std::printf("note: k = %.6e: %s\n", pt.ky, verdict_words(pt).c_str());
    }
}

void write_h5(const Context& ctx, const Problem& p, const SweepOptions& s, const SweepResult& r,
              const stability::Summary& sm, const stability::Dispersion& d,
              const std::vector<stability::Point>& modes) {
  io::H5File f(ctx.output_path, io::H5File::Mode::create);
  io::write_provenance(f, {ctx.command, ctx.case_file});
  f.group("/dispersion");
  write_point_columns(f, "/dispersion", r.points, stability::dispersion_h5_columns());
  f.attr("/dispersion", "verdict", stability::verdict_name(sm.verdict));
  f.attr("/dispersion", "kx", s.kx);
  f.attr("/dispersion", "degree", static_cast<long long>(p.main.model->column().degree()));
  f.attr("/dispersion", "check_degree", static_cast<long long>(s.spectral.degrees.at(0)));
  f.attr("/dispersion", "max_degree", static_cast<long long>(s.spectral.degrees.back()));
  f.attr("/dispersion", "agree_tol", s.spectral.settings.classify.agree_tol);
  f.attr("/dispersion", "drift_tol", s.spectral.settings.classify.drift_tol);
  f.attr("/dispersion", "rate_scale", s.spectral.settings.classify.rate_scale);
  f.attr("/dispersion", "sign_factor", s.spectral.settings.sign_factor);
  f.attr("/dispersion", "margin", s.spectral.settings.classify.margin);
  f.attr("/dispersion", "model", model::kind_name(p.physics.kind));
  write_base(f, p);
  for (std::size_t i = 0; i < modes.size(); ++i) {
    const auto& pt = modes[i];
    write_mode(f, "/modes/" + std::to_string(i), *d.level_of(pt).tangent, pt.kx, pt.ky, d.mode(pt), pt.converged);
    f.attr("/modes/" + std::to_string(i), "verdict", stability::verdict_name(pt.verdict));
  }
  f.commit();
}

int run(Context& ctx) {
  Problem flow = read_problem(ctx);
  SweepOptions s = read_sweep(ctx, flow);
  ctx.check_options(false);
  if (ctx.help) return 0;
  const study::FlowProblem fp(std::move(flow), s.spectral.degrees, s.spectral.settings, s.spectral.follow);
  const Problem& p = fp.flow();
  const stability::Dispersion& d = fp.dispersion();
  const SweepResult r = run_sweep(ctx, d, s);
  const auto sm = stability::summarise(r.points);

  // Eigenmodes, on rank 0, at the requested k (default: the fastest-growing converged point).
  std::vector<stability::Point> modes;
  if (ctx.rank == 0) {
    std::vector<double> mk = s.modes_k;
    if (mk.empty() && sm.best >= 0 && r.points[sm.best].physical) mk.push_back(r.points[sm.best].ky);
    for (double k : mk) {
      const auto pt = d.at(s.kx, k);
      if (std::isfinite(pt.sigma.real())) modes.push_back(pt);
    }
  }
  if (ctx.rank != 0) return 0;

  print_base(p);
  std::printf("\nleading eigenvalue sigma = growth_rate + i frequency [sqrt(g/d)], k_x = %g, whole spectrum by dense QZ\n",
              s.kx);
  std::printf("sign certain when |Re sigma| > %g x error (error: drift over non-nested degrees); digits converged when "
              "|dsigma| <= %.1e max(|sigma|, %.1e) and <= %.1e x the local eigenvalue spacing; ladder",
              s.spectral.settings.sign_factor, s.spectral.settings.classify.agree_tol,
              s.spectral.settings.classify.rate_scale, s.spectral.settings.classify.drift_tol);
  for (int n : s.spectral.degrees) std::printf(" %d", n);
  std::printf("%s\n", s.spectral.settings.auto_refine ? " (auto)" : "");
  if (s.kx == 0.0 && !r.points.empty()) {
    // One direction (k_y): the frozen-coefficient criterion of the whole sweep.
    const auto c = d.local_criterion(0.0, 1.0);
    std::printf("frozen-coefficient short-wave analysis of the base state, direction y: %s\n",
                c == stability::Criterion::well_posed   ? "well-posed"
                : c == stability::Criterion::ill_posed ? "ILL-POSED (growth without bound as |k| -> infinity)"
                                                       : "marginal");
  }
  print_table(r);
  print_summary(r, sm, ctx);

  write_h5(ctx, p, s, r, sm, d, modes);
  if (!ctx.csv_path.empty()) {
    write_point_csv(ctx.csv_path, r.points, stability::dispersion_csv_columns());
  }
  std::printf("wrote %s\n", ctx.output_path.c_str());
  return 0;
}

const Command reg{"dispersion", "leading mode and verdict vs wavenumber of longitudinal rolls (dense QZ, resolution ladder)",
                  &run, {"flow_", "rheology_", "column_", "base_", "dispersion_", "eps_", "st_"}, Outputs::h5_csv};

}  // namespace
}  // namespace stripes::apps
