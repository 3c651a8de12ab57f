// stripes dem stripes <run.h5>: the lateral Fourier modes of the y-z coarse-grained fields of a
// `dem run -cg_every n -cg_coordinates yz` output, per time block: amplitudes, growth rates, the
// dominant wavelength and the regime (docs/stripes_dem.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "command.hpp"
#include "stripes/cg/stripes.hpp"
#include "stripes/io/csv.hpp"
#include "stripes/io/error.hpp"
#include "stripes/io/h5.hpp"
#include "stripes/io/options.hpp"

namespace stripes::apps {
namespace {

void write_modes(io::H5File& f, const std::string& g, const std::string& name, const cg::FieldModes& m,
                 const std::string& units, int blocks, int n_max) {
  f.write(g + "/amplitude_" + name, m.amplitude, units, "amplitude of mode n (column n-1) of " + name + " per block",
          blocks, n_max);
  f.write(g + "/noise_" + name, m.noise, units, "rms amplitude of modes n_max+1..3 n_max of " + name + " per block");
  std::vector<double> r, e, ra, ea;
  for (const auto& x : m.growth) r.push_back(x.rate), e.push_back(x.err);
  for (const auto& x : m.growth_abs) ra.push_back(x.rate), ea.push_back(x.err);
  f.write(g + "/growth_rate_abs_" + name, ra, "sqrt(g/d)", "slope of ln amplitude of " + name + " against t, mode n = 1..n_max");
  f.write(g + "/growth_rate_abs_err_" + name, ea, "sqrt(g/d)", "standard error of that slope");
  f.write(g + "/growth_rate_" + name, r, "sqrt(g/d)", "slope of ln(amplitude / mean) of " + name + " against t, mode n = 1..n_max");
  f.write(g + "/growth_rate_err_" + name, e, "sqrt(g/d)", "standard error of that slope");
}

int stripes_fn(Context& ctx) {
  io::Options o(ctx.comm, "stripes_", "Stripe analysis of a coarse-grained DEM run (docs/stripes_dem.md)");
  cg::StripeSpec s;
  s.t_from = o.real("-stripes_t_from", "start of the growth-rate fit window (block mid-times) [sqrt(d/g)]", 0.0, io::non_negative());
  s.t_to = o.real("-stripes_t_to", "end of the fit window [sqrt(d/g)] (0: the last block)", 0.0, io::non_negative());
  s.n_max = static_cast<int>(o.integer("-stripes_n_max", "largest mode n considered (wavelength ly/n)", s.n_max, io::int_at_least(1)));
  s.surface_fraction = o.real("-stripes_surface_fraction", "surface: highest z where phi reaches this fraction of its column maximum",
                              s.surface_fraction, io::in_closed(0.01, 0.99));
  s.surface_depth = o.real("-stripes_surface_depth", "surface velocity: mass-weighted u_x this deep below the surface [d]",
                           s.surface_depth, io::non_negative());
  s.last_blocks = static_cast<int>(o.integer("-stripes_last_blocks", "blocks at the window's end for the dominant mode and signs",
                                             s.last_blocks, io::int_at_least(1)));
  s.noise_factor = o.real("-stripes_noise_factor", "stripes seen when the dominant u_s amplitude exceeds this times the noise rms",
                          s.noise_factor, io::positive());
  s.min_modulation = o.real("-stripes_min_modulation", "stripes seen only when the dominant u_s amplitude is at least this fraction of the mean u_s",
                            s.min_modulation, io::non_negative());
  const double tol = o.real("-stripes_flow_tolerance", "steady when the mean velocity changes by less than this fraction over the window",
                            0.05, io::positive());
  const long yz_every = o.integer("-stripes_yz_every", "also store the y-z phi and u_x of every n-th block (0: none)", 4, io::int_at_least(0));
  o.end();
  ctx.check_options(false);
  if (ctx.help || ctx.rank != 0) return 0;
  const std::string& in = ctx.case_file;
  require_run_file(in);
  io::H5File f(in, io::H5File::Mode::read);
  if (!f.exists("/cg/block_sums"))
    throw io::InputError("'" + in + "' has no /cg group: run `dem run` with -cg_every n -cg_coordinates yz");
  if (f.read_attr_string("/cg", "coordinates") != "yz")
    throw io::InputError("'" + in + "' is coarse-grained in z only: the stripes need -cg_coordinates yz");
  const cg::Accumulator a = cg::read_accumulator(f, "/cg");
  const double t_first = cg::first_sample_time(f, a);
  s.z_base = f.read_attr_double("/final", "z_base");
  if (s.t_to == 0) s.t_to = 1e300;
  if (2 * s.n_max >= a.grid().ny)
    throw io::InputError("option -stripes_n_max: value " + std::to_string(s.n_max) + " needs ny > 2 n_max; the grid has ny = " +
                         std::to_string(a.grid().ny));
  const cg::StripeProfiles p = cg::stripe_profiles(a, t_first, s);
  cg::StripeResult r;
  try {
    r = cg::analyse_stripes(p, s);
  } catch (const std::invalid_argument& e) {
    throw io::InputError(e.what());
  }
  const double t0 = p.t[r.window.front()], t1 = p.t[r.window.back()];
  const auto st = f.read_doubles("/series/t"), ux = f.read_doubles("/series/ux"), ov = f.read_doubles("/series/max_overlap");
  double rel = 0;
  const double half_block = 0.5 * a.block() * a.sample_dt;
  const std::string state = cg::flow_state(st, ux, t0 - half_block, t1 + half_block, tol, &rel);
  double u_first = NAN, u_last = NAN;
  for (std::size_t i = 0; i < st.size() && i < ux.size(); ++i)
    if (st[i] >= t0 - half_block && st[i] <= t1 + half_block) u_last = ux[i], u_first = std::isnan(u_first) ? ux[i] : u_first;
  // the overlap rule matters where the result comes from: up to the window's last block
  double max_overlap = 0, max_overlap_run = 0;
  for (std::size_t i = 0; i < ov.size() && i < st.size(); ++i) {
    max_overlap_run = std::max(max_overlap_run, ov[i]);
    if (st[i] <= t1 + half_block) max_overlap = std::max(max_overlap, ov[i]);
  }
  const auto frozen = f.read_integers("/final/frozen");
  const long grains = static_cast<long>(std::count(frozen.begin(), frozen.end(), 0LL));
  const double theta = cg::inclination_deg(a);
  const double kn = io::provenance_number(f, "-dem_kn"), dt = f.read_attr_double("/final", "dt"),
               t_end = f.read_attr_double("/final", "time");

  std::printf("dem stripes: %d blocks of %.4g (t = %.4g..%.4g), grid ny %d x nz %d; fit window t = %.4g..%.4g (%zu blocks)\n",
              p.blocks, a.block() * a.sample_dt, p.t.front(), p.t.back(), a.grid().ny, a.grid().nz, t0, t1, r.window.size());
  const int nl = std::min<int>(s.last_blocks, static_cast<int>(r.window.size()));
  for (int n = 1; n <= s.n_max; ++n) {
    double au = 0, ah = 0, ap = 0;
    for (int k = 0; k < nl; ++k) {
      const int b = r.window[r.window.size() - 1 - k];
      au += r.u_s.amplitude[b * s.n_max + n - 1] / nl, ah += r.h.amplitude[b * s.n_max + n - 1] / nl,
          ap += r.phi.amplitude[b * s.n_max + n - 1] / nl;
    }
    const auto &gu = r.u_s.growth[n - 1], &gh = r.h.growth[n - 1], &gp = r.phi.growth[n - 1];
    const auto& ga = r.u_s.growth_abs[n - 1];
    std::printf("mode n = %d: lambda = %.4g d; amplitude u_s %.3g, h %.3g d, phi %.3g; growth rate (relative) u_s %.4g +- %.2g, "
                "h %.4g +- %.2g, phi %.4g +- %.2g; of the u_s amplitude %.4g +- %.2g\n",
                n, p.ly / n, au, ah, ap, gu.rate, gu.err, gh.rate, gh.err, gp.rate, gp.err, ga.rate, ga.err);
  }
  std::printf("dominant n = %d, lambda = %.4g d, lambda/h = %.3g (h = %.3g d), growth_rate = %.4g +- %.2g sqrt(g/d) "
              "(u_s amplitude / mean u_s; of the amplitude itself %.4g +- %.2g)\n",
              r.dominant_n, r.lambda, r.lambda_over_h, r.h_mean, r.growth.rate, r.growth.err, r.growth_abs.rate,
              r.growth_abs.err);
  std::printf("stripes seen: %s (u_s amplitude %.3g = %.2g x noise %.3g: %s; modulation %.2g%% of u_s %.4g, threshold %.2g%%); "
              "regime: %s (corr(u_s, h) = %.2f, corr(u_s, phi) = %.2f)\n",
              r.seen ? "yes" : "no", r.amplitude, r.noise > 0 ? r.amplitude / r.noise : 0.0, r.noise,
              r.above_noise ? "above the noise" : "at the noise", 100 * r.modulation, r.u_mean, 100 * s.min_modulation,
              r.regime.c_str(), r.corr_u_h, r.corr_u_phi);
  std::printf("flow: %s over the window (mean u_x changes by %+.1f%%, %.4g to %.4g); max sampled overlap %.3g d up to the "
              "window's end, %.3g d in the whole run\n",
              state.c_str(), 100 * rel, u_first, u_last, max_overlap, max_overlap_run);

  io::H5File w(ctx.output_path, io::H5File::Mode::create);
  io::write_provenance(w, {ctx.command, ctx.case_file});
  const std::string g = "/stripes";
  w.group(g);
  const std::size_t B = static_cast<std::size_t>(p.blocks), Y = static_cast<std::size_t>(p.ny);
  w.write(g + "/t", p.t, "sqrt(d/g)", "block mid-times");
  w.write(g + "/y", p.y, "d", "cross-slope node positions");
  w.write(g + "/h", p.h, "d", "surface height above the base per block", B, Y);
  w.write(g + "/u_s", p.u_s, "sqrt(g d)", "surface downslope velocity per block", B, Y);
  w.write(g + "/phi", p.phi, "1", "depth-averaged packing fraction (mass / h) per block", B, Y);
  w.write(g + "/mass", p.mass, "rho_s d", "mass per area (integral of phi dz) per block", B, Y);
  std::vector<long long> ns;
  for (int n = 1; n <= s.n_max; ++n) ns.push_back(n);
  w.write(g + "/n", ns, "1", "mode numbers (wavelength ly/n)");
  write_modes(w, g, "h", r.h, "d", p.blocks, s.n_max);
  write_modes(w, g, "u_s", r.u_s, "sqrt(g d)", p.blocks, s.n_max);
  write_modes(w, g, "phi", r.phi, "1", p.blocks, s.n_max);
  w.attr(g, "dominant_n", static_cast<long long>(r.dominant_n));
  w.attr(g, "lambda", r.lambda);
  w.attr(g, "lambda_over_h", r.lambda_over_h);
  w.attr(g, "h_mean", r.h_mean);
  w.attr(g, "u_s_mean", r.u_mean);
  w.attr(g, "phi_mean", r.phi_mean);
  w.attr(g, "growth_rate", r.growth.rate);
  w.attr(g, "growth_rate_err", r.growth.err);
  w.attr(g, "growth_rate_abs", r.growth_abs.rate);
  w.attr(g, "growth_rate_abs_err", r.growth_abs.err);
  w.attr(g, "amplitude", r.amplitude);
  w.attr(g, "noise", r.noise);
  w.attr(g, "stripes_seen", static_cast<long long>(r.seen));
  w.attr(g, "above_noise", static_cast<long long>(r.above_noise));
  w.attr(g, "modulation", r.modulation);
  w.attr(g, "min_modulation", s.min_modulation);
  w.attr(g, "corr_u_h", r.corr_u_h);
  w.attr(g, "corr_u_phi", r.corr_u_phi);
  w.attr(g, "regime", r.regime);
  w.attr(g, "flow_state", state);
  w.attr(g, "velocity_change", rel);
  w.attr(g, "t_from", t0);
  w.attr(g, "t_to", t1);
  w.attr(g, "theta_deg", theta);
  w.attr(g, "kn", kn);
  w.attr(g, "dt", dt);
  w.attr(g, "t_end", t_end);
  w.attr(g, "lx", a.grid().lx);
  w.attr(g, "ly", a.grid().ly);
  w.attr(g, "n_grains", static_cast<long long>(grains));
  w.attr(g, "max_overlap", max_overlap);
  w.attr(g, "max_overlap_run", max_overlap_run);
  w.attr(g, "z_base", s.z_base);
  w.attr(g, "source", in);
  w.group("/series");
  w.write("/series/t", st, "sqrt(d/g)", "simulated time (copied from the run)");
  w.write("/series/ux", ux, "sqrt(g d)", "mean downslope velocity of the flowing grains");
  w.write("/series/flow_height", f.read_doubles("/series/flow_height"), "d", "2 (z_cm - z_base)");
  w.write("/series/max_overlap", ov, "d", "largest overlap at the sampled step");
  if (yz_every > 0) {
    // a few whole y-z fields, to draw the pattern's cross-section
    const cg::Grid& gr = a.grid();
    const std::size_t C = static_cast<std::size_t>(gr.cells());
    std::vector<double> tb, phi, u;
    for (std::size_t b = yz_every - 1; b < B; b += yz_every) {
      tb.push_back(p.t[b]);
      for (std::size_t c = 0; c < C; ++c) {
        const cg::CellSums s(a.block_sums()[b], static_cast<int>(c), a.block_samples()[b], cg::CellSums::Mean::quotient);
        phi.push_back(s.density());
        u.push_back(s.velocity()[0]);
      }
    }
    std::vector<double> z(gr.nz);
    for (int k = 0; k < gr.nz; ++k) z[k] = gr.z(k);
    w.group(g + "/yz");
    w.write(g + "/yz/t", tb, "sqrt(d/g)", "mid-times of the stored blocks");
    w.write(g + "/yz/z", z, "d", "node heights (cells z-major: cell = k ny + j)");
    w.write(g + "/yz/phi", phi, "1", "packing fraction per stored block", tb.size(), C);
    w.write(g + "/yz/u", u, "sqrt(g d)", "downslope velocity per stored block", tb.size(), C);
  }
  w.commit();
  if (!ctx.csv_path.empty()) {
    io::Csv c(ctx.csv_path, {"theta_deg", "lx", "ly", "n_grains", "kn", "dt", "t_end", "max_overlap", "flow_state", "dominant_n",
                             "lambda_over_h", "growth_rate", "growth_rate_err", "h_mean", "stripes_seen", "t_fit_from", "t_fit_to"});
    // a word (flow_state) sits mid-row: every field goes in as text, in the header's order
    auto num = [](double x) {
      char b[32];
      std::snprintf(b, sizeof b, "%.6g", x);
      return std::string(b);
    };
    c.row({}, {num(theta), num(a.grid().lx), num(a.grid().ly), std::to_string(grains), num(kn), num(dt), num(t_end),
               num(max_overlap), state, std::to_string(r.dominant_n), num(r.lambda_over_h), num(r.growth.rate),
               num(r.growth.err), num(r.h_mean), r.seen ? "1" : "0", num(t0), num(t1)});
    c.commit();
  }
  std::printf("wrote %s\n", ctx.output_path.c_str());
  return 0;
}

const Command reg{"dem stripes", "DEM: lateral modes (stripes) of a y-z coarse-grained `dem run` output", &stripes_fn,
                  {"stripes_"}, Outputs::h5_csv, true};

}  // namespace
}  // namespace stripes::apps
