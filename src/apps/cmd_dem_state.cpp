// stripes dem state <run.h5>: the flow state of a `dem run` output by the rule of docs/dem.md
// ("Flow states"), fixed before the steady-range runs: arrested, steady, accelerating, decelerating
// or unsteady over the run's last window, from the mean velocity and the bulk fields' block means.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "command.hpp"
#include "stripes/cg/fields.hpp"
#include "stripes/cg/stripes.hpp"
#include "stripes/fit/bulk.hpp"
#include "stripes/io/csv.hpp"
#include "stripes/io/error.hpp"
#include "stripes/io/h5.hpp"
#include "stripes/io/options.hpp"

namespace stripes::apps {
namespace {

int state_fn(Context& ctx) {
  io::Options o(ctx.comm, "state_", "Flow state of a DEM run (docs/dem.md, \"Flow states\")");
  cg::FlowRule rule;
  rule.window = o.real("-state_window", "the run's last window the rule looks at [sqrt(d/g)]", rule.window, io::positive());
  rule.tolerance = o.real("-state_tolerance", "steady when the mean velocity changes by at most this fraction over the window",
                          rule.tolerance, io::positive());
  rule.arrest_velocity = o.real("-state_arrest_velocity", "arrested when the mean velocity over the window is below this [sqrt(g d)]",
                                rule.arrest_velocity, io::non_negative());
  rule.trend_sigmas = o.real("-state_trend_sigmas", "a bulk field trends when its change over the window exceeds this many standard errors",
                             rule.trend_sigmas, io::positive());
  const double ex_base = o.real("-state_exclude_base", "bulk cells from this far above the base [d]", 2.0, io::non_negative());
  const double ex_top = o.real("-state_exclude_top", "bulk cells up to this far below the surface [d]", 2.0, io::non_negative());
  o.end();
  ctx.check_options(false);
  if (ctx.help || ctx.rank != 0) return 0;
  const std::string& in = ctx.case_file;
  require_run_file(in);
  io::H5File f(in, io::H5File::Mode::read);
  if (!f.exists("/cg/block_sums")) throw io::InputError("'" + in + "' has no /cg group: run `dem run` with -cg_every n");
  const cg::Accumulator a = cg::read_accumulator(f, "/cg");
  const auto t = f.read_doubles("/series/t"), u = f.read_doubles("/series/ux"), ov = f.read_doubles("/series/max_overlap");
  const double t_end = f.read_attr_double("/final", "time");
  const auto bulk = fit::bulk_series(a, cg::block_mid_times(a, cg::first_sample_time(f, a)), ex_base, ex_top);
  cg::FlowVerdict v;
  try {
    v = cg::classify_flow(t, u, bulk, t_end, rule);
  } catch (const std::invalid_argument& e) {
    throw io::InputError(std::string(e.what()) + " (the run is shorter than the window, or its blocks longer)");
  }
  const std::vector<cg::Trend>& w = v.bulk;
  double max_overlap = 0;
  for (double x : ov) max_overlap = std::max(max_overlap, x);
  const double theta = cg::inclination_deg(a);
  std::printf("dem state: %s, theta %.4g deg, t_end %.6g, window t = %.6g..%.6g\n", in.c_str(), theta, t_end, t_end - rule.window, t_end);
  std::printf("mean velocity %.5g sqrt(g d), change over the window %+.2f%% (steady within +-%.2g%%)\n", v.mean_velocity,
              100 * v.relative_change, 100 * rule.tolerance);
  for (std::size_t i = 0; i < bulk.size(); ++i)
    std::printf("bulk %-3s %.5g, change over the window %+.3g +- %.2g (%zu blocks in the run)\n", bulk[i].name.c_str(),
                w[i].mean, w[i].change, w[i].error, bulk[i].t.size());
  std::printf("largest sampled overlap %.3g d\nflow state: %s%s%s\n", max_overlap, v.state.c_str(),
              v.trending.empty() ? "" : " (trending: ", v.trending.empty() ? "" : (v.trending + ")").c_str());

  io::H5File out(ctx.output_path, io::H5File::Mode::create);
  io::write_provenance(out, {ctx.command, ctx.case_file});
  out.group("/state");
  out.attr("/state", "flow_state", v.state);
  out.attr("/state", "trending", v.trending);
  out.attr("/state", "mean_velocity", v.mean_velocity);
  out.attr("/state", "velocity_change", v.relative_change);
  out.attr("/state", "theta_deg", theta);
  out.attr("/state", "t_end", t_end);
  out.attr("/state", "window", rule.window);
  out.attr("/state", "max_overlap", max_overlap);
  out.attr("/state", "source", in);
  for (std::size_t i = 0; i < bulk.size(); ++i) {
    const std::string g = "/state/" + bulk[i].name;
    out.group(g);
    out.write(g + "/t", bulk[i].t, "sqrt(d/g)", "block mid-times");
    out.write(g + "/value", bulk[i].value, "1", "mean of the bulk cells per block");
    out.attr(g, "window_mean", w[i].mean);
    out.attr(g, "window_change", w[i].change);
    out.attr(g, "window_change_err", w[i].error);
  }
  out.commit();
  if (!ctx.csv_path.empty()) {
    io::Csv c(ctx.csv_path, {"theta_deg", "t_end", "mean_velocity", "velocity_change", "I", "I_change", "I_change_err", "mu",
                             "mu_change", "mu_change_err", "phi", "phi_change", "phi_change_err", "max_overlap", "flow_state"});
    std::vector<double> row = {theta, t_end, v.mean_velocity, v.relative_change};
    for (const auto& x : w) row.insert(row.end(), {x.mean, x.change, x.error});
    row.push_back(max_overlap);
    c.row(row, {v.state});
    c.commit();
  }
  std::printf("wrote %s\n", ctx.output_path.c_str());
  return 0;
}

const Command reg{"dem state", "DEM: the flow state (steady, arrested, accelerating, ...) of a `dem run` output", &state_fn,
                  {"state_"}, Outputs::h5_csv, true};

}  // namespace
}  // namespace stripes::apps
