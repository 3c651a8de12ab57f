// stripes fit <case> -fit_input <cg.h5>: mu(I) and Phi(I) from coarse-grained DEM fields (the /cg
// group of `dem run -cg_every n` or `stripes cg`), with block-bootstrap uncertainties; writes the
// per-cell scatter (HDF5) and a rheology block a case includes as is (YAML). docs/cg.md.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>

#include "command.hpp"
#include "stripes/fit/cells.hpp"
#include "stripes/fit/laws.hpp"
#include "stripes/fit/source.hpp"
#include "stripes/io/h5.hpp"
#include "stripes/io/options.hpp"
#include "stripes/io/rheology.hpp"

namespace stripes::apps {
namespace {

// The block the fit writes: mu(I) a Jop law (q = mu_s, mu_2, I_0) or a polynomial on the fitted
// I-range, Phi(I) linear (q = phi_max, -slope) or quadratic on its range. A law that no case would
// accept is no answer: refused before anything is written.
rheology::Rheology fitted_rheology(const fit::Fit& mu, const fit::Fit& phi) {
  rheology::Rheology r;
  try {
    if (mu.family == "jop")
      r.friction = rheology::make_jop(mu.q[0], mu.q[1], mu.q[2]);
    else
      r.friction = rheology::make_polynomial({mu.q.data(), mu.q.data() + mu.q.size()}, {mu.I_min, mu.I_max});
    if (phi.q.size() == 2)
      r.dilatancy = rheology::make_linear_dilatancy(phi.q[0], -phi.q[1]);
    else
      r.dilatancy = rheology::make_quadratic_dilatancy(phi.q[0], phi.q[1], phi.q[2], {phi.I_min, phi.I_max});
  } catch (const std::invalid_argument& e) {
    throw io::NoSolution(std::string("the fitted rheology is not a law a case accepts: ") + e.what());
  }
  return r;
}

struct FitSettings {
  std::string input;  // comma-separated
  double ex_base = 2, ex_top = 2;
  int reps = 200;
  long seed = 1;
  std::string mu_law, phi_law;
  double t_from = 0, t_to = 0;
  std::string yaml;
};

FitSettings read_settings(Context& ctx) {
  io::Options o(ctx.comm, "fit_", "Rheology fits of coarse-grained fields (docs/cg.md)");
  FitSettings s;
  s.input = o.string("-fit_input", "HDF5 file(s) with a /cg group (dem run -cg_every, stripes cg), comma-separated", "");
  s.ex_base = o.real("-fit_exclude_base", "cells kept from this far above the base [d]", 2.0, io::non_negative());
  s.ex_top = o.real("-fit_exclude_top", "cells kept up to this far below the surface [d]", 2.0, io::non_negative());
  s.reps = static_cast<int>(o.integer("-fit_bootstrap", "block-bootstrap replicates", 200, io::int_at_least(2)));
  s.seed = o.integer("-fit_seed", "bootstrap random seed", 1, io::int_at_least(0));
  s.mu_law = o.choice("-fit_mu_law", "mu(I) written to the YAML block", {"jop", "poly"}, "jop");
  s.phi_law = o.choice("-fit_phi_law", "Phi(I) written to the YAML block", {"quadratic", "linear"}, "quadratic");
  s.t_from = o.real("-fit_t_from", "first block used: mid-time at or after this [sqrt(d/g)] (dem run outputs)", 0.0,
                    io::non_negative());
  s.t_to = o.real("-fit_t_to", "last block used: mid-time at or before this [sqrt(d/g)] (0: the run's end)", 0.0,
                  io::non_negative());
  s.yaml = o.string("-fit_yaml", "rheology YAML block (default: the output with _rheology.yaml)", "");
  o.end();
  return s;
}

std::string default_yaml(const std::string& output_path) {
  std::string yaml = output_path;
  if (yaml.size() > 3 && yaml.compare(yaml.size() - 3, 3, ".h5") == 0) yaml.resize(yaml.size() - 3);
  return yaml + "_rheology.yaml";
}

std::vector<std::string> split_commas(const std::string& input) {
  std::vector<std::string> inputs;
  for (std::size_t at = 0; at <= input.size();) {
    const std::size_t comma = std::min(input.find(',', at), input.size());
    if (comma > at) inputs.push_back(input.substr(at, comma - at));
    at = comma + 1;
  }
  return inputs;
}

// The inputs' cells: each file's accumulator (the sources refer to them) and its source.
struct Inputs {
  std::vector<std::unique_ptr<cg::Accumulator>> accs;
  std::vector<fit::Source> sources;
};

Inputs read_inputs(const FitSettings& s) {
  Inputs d;
  for (const std::string& in : split_commas(s.input)) try {
      io::H5File h(in, io::H5File::Mode::read);
      d.accs.push_back(std::make_unique<cg::Accumulator>(cg::read_accumulator(h, "/cg")));
      const bool window = s.t_from > 0 || s.t_to > 0;
      d.sources.emplace_back(*d.accs.back(), s.ex_base, s.ex_top,
                             window ? cg::block_mid_times(*d.accs.back(), cg::first_sample_time(h, *d.accs.back())) : std::vector<double>{},
                             s.t_from, s.t_to > 0 ? s.t_to : 1e300);
    } catch (const std::runtime_error& e) {
      throw io::InputError("'" + in + "': " + e.what());
    }
  return d;
}

// The four fits (mu: Jop, cubic; phi: linear, quadratic), in this order, with their families.
struct Fits {
  const fit::Jop jop;
  const fit::Polynomial cubic{3}, linear{1}, quadratic{2};
  const fit::Family* families[4] = {&jop, &cubic, &linear, &quadratic};
  fit::Fit fit[4];
};

// Each fit on the observations, its errors from block-bootstrap replicates: in every input its
// blocks drawn with replacement.
void fit_all(const std::vector<fit::Source>& sources, const FitSettings& s, Fits& fits) {
  fit::Observations mu_obs, phi_obs;
  for (const fit::Source& src : sources) src.observe(mu_obs, phi_obs);
  if (mu_obs.I.size() < 6) throw io::NoSolution("only " + std::to_string(mu_obs.I.size()) + " cells flow between the base and surface exclusions");
  const int reps = s.reps;
  std::mt19937_64 rng(static_cast<std::uint64_t>(s.seed));
  std::vector<fit::Observations> rep_mu(reps), rep_phi(reps);
  for (int r = 0; r < reps; ++r)
    for (const fit::Source& src : sources) src.draw(rng, rep_mu[r], rep_phi[r]);
  auto run = [&](const fit::Family& fam, bool mu) {
    int next = 0;
    const auto& reps_of = mu ? rep_mu : rep_phi;
    return fit::fit_with_bootstrap(fam, mu ? mu_obs : phi_obs, [&](std::mt19937_64&) { return reps_of[next++]; }, reps,
                                   static_cast<std::uint64_t>(s.seed));
  };
  try {
    for (int k = 0; k < 4; ++k) fits.fit[k] = run(*fits.families[k], k < 2);
  } catch (const std::runtime_error& e) {
    throw io::NoSolution(e.what());
  }
}

// The law of the YAML block. A Jop block that no case accepts, or whose parameters the data do not
// fix, is no answer: refuse before writing anything rather than ship numbers that look like a law.
rheology::Rheology chosen_law(const FitSettings& s, const Fits& fits) {
  if (s.mu_law == "jop")
    if (const std::string why = fit::jop_refusal(fits.fit[0]); !why.empty())
      throw io::NoSolution(why + ": fit several angles together (-fit_input a.h5,b.h5) or use -fit_mu_law poly");
  return fitted_rheology(s.mu_law == "jop" ? fits.fit[0] : fits.fit[1], s.phi_law == "linear" ? fits.fit[2] : fits.fit[3]);
}

// the per-cell scatter of every input
void write_cells(io::H5File& f, const std::vector<fit::Source>& sources) {
  f.group("/fit/cells");
  std::vector<double> col[16];
  std::vector<long long> sel;
  for (std::size_t k = 0; k < sources.size(); ++k) {
    const fit::Source& src = sources[k];
    std::vector<long long> s(src.cells().size(), 0);
    for (int c : src.selected()) s[c] = 1;
    sel.insert(sel.end(), s.begin(), s.end());
    for (std::size_t c = 0; c < src.cells().size(); ++c) {
      const fit::Cell& x = src.cells()[c];
      const double v[16] = {x.z, x.y, x.phi, src.phi_error()[c], x.p, x.gamma_dot, x.I, x.I_prl, x.mu, src.mu_error()[c],
                            x.mu_prl, x.n1, x.n2, x.misalignment, x.valid ? 1.0 : 0.0, static_cast<double>(k)};
      for (int q = 0; q < 16; ++q) col[q].push_back(v[q]);
    }
  }
  const char* names[16][3] = {{"z", "d", "node height"}, {"y", "d", "node cross-slope position"},
                              {"phi", "1", "packing fraction"}, {"phi_error", "1", "its block error"},
                              {"p", "rho_s g d", "pressure -tr(sigma)/3"}, {"gamma_dot", "sqrt(g/d)", "shear rate sqrt(2 D':D')"},
                              {"I", "1", "inertial number (ours, docs/conventions.md)"}, {"I_prl", "1", "the PRL's inertial number"},
                              {"mu", "1", "friction tau:D'/(p gamma_dot)"}, {"mu_error", "1", "its block error"},
                              {"mu_prl", "1", "the PRL's least-squares friction"}, {"n1", "1", "(sigma_xx - sigma_zz)/p"},
                              {"n2", "1", "(sigma_zz - sigma_yy)/p"}, {"misalignment", "deg", "angle between tau and D'"},
                              {"valid", "1", "p > 0 and gamma_dot > 0"}, {"input", "1", "index of the input file"}};
  for (int k = 0; k < 16; ++k) f.write(std::string("/fit/cells/") + names[k][0], col[k], names[k][1], names[k][2]);
  f.write("/fit/cells/selected", sel, "1", "1: used by the fits (exclusion rule of docs/cg.md)");
}

// one fit: its parameters and covariances, and the curve with its one-sigma band (linear
// propagation of the bootstrap covariance)
void write_fit(io::H5File& f, const std::string& h, const fit::Fit& x, const fit::Family& fam) {
  f.group(h);
  f.write(h + "/q", std::vector<double>(x.q.data(), x.q.data() + x.q.size()), "1", "parameters");
  f.write(h + "/cov", std::vector<double>(x.cov.data(), x.cov.data() + x.cov.size()), "1", "bootstrap covariance", x.q.size(), x.q.size());
  f.write(h + "/cov_wls", std::vector<double>(x.cov_wls.data(), x.cov_wls.data() + x.cov_wls.size()), "1",
          "(J^T W J)^-1 from the cell errors", x.q.size(), x.q.size());
  std::string nm;
  for (const auto& s : x.names) nm += (nm.empty() ? "" : ",") + s;
  std::vector<double> ci, cv, cs;
  for (int i = 0; i < 101; ++i) {
    const double I = x.I_min + (x.I_max - x.I_min) * i / 100.0;
    const Eigen::VectorXd gr = fam.gradient(I, x.q);
    ci.push_back(I), cv.push_back(fam.value(I, x.q)), cs.push_back(std::sqrt(std::max(0.0, gr.dot(x.cov * gr))));
  }
  f.write(h + "/curve_I", ci, "1", "inertial numbers over the fitted range");
  f.write(h + "/curve", cv, "1", "the fitted law there");
  f.write(h + "/curve_sd", cs, "1", "its one-sigma band (bootstrap covariance, linearised)");
  f.attr(h, "names", nm);
  f.attr(h, "chi2_dof", x.chi2_dof);
  f.attr(h, "cells", static_cast<long long>(x.n));
  f.attr(h, "replicates", static_cast<long long>(x.replicates));
  f.attr(h, "I_min", x.I_min);
  f.attr(h, "I_max", x.I_max);
}

void write_h5(const Context& ctx, const FitSettings& s, const std::vector<fit::Source>& sources, const Fits& fits, int nb) {
  io::H5File f(ctx.output_path, io::H5File::Mode::create);
  io::write_provenance(f, {ctx.command, ctx.case_file});
  write_cells(f, sources);
  for (int k = 0; k < 4; ++k)
    write_fit(f, std::string("/fit/") + (k < 2 ? "mu_" : "phi_") + fits.fit[k].family, fits.fit[k], *fits.families[k]);
  f.attr("/fit", "input", s.input);
  f.attr("/fit", "blocks", static_cast<long long>(nb));
  f.attr("/fit", "t_from", s.t_from);
  f.attr("/fit", "t_to", s.t_to);
  f.attr("/fit", "exclude_base", s.ex_base);
  f.attr("/fit", "exclude_top", s.ex_top);
  f.commit();
}

// the YAML block, its provenance and every fit in comments
std::string yaml_block(const FitSettings& s, const Fits& fits, const rheology::Rheology& law, int nb) {
  const char* what[4] = {"mu", "mu", "phi", "phi"};
  std::ostringstream y;
  y.precision(10);
  y << "# stripes fit of " << s.input << ": " << fits.fit[0].n << " cells (" << s.ex_base << " d above the base, " << s.ex_top
     << " d below the surface), " << nb << " time blocks"
    << (s.t_from > 0 || s.t_to > 0 ? " with mid-times in [" + std::to_string(s.t_from) + ", " + (s.t_to > 0 ? std::to_string(s.t_to) : std::string("end")) + "]" : std::string())
    << ", " << s.reps << " block-bootstrap replicates\n";
  for (int k = 0; k < 4; ++k) {
    const fit::Fit& x = fits.fit[k];
    y << "#   " << what[k] << " " << x.family << ":";
    for (int i = 0; i < x.q.size(); ++i) y << " " << x.names[i] << " = " << x.q[i] << " +- " << std::sqrt(x.cov(i, i));
    y << "; chi2/dof " << x.chi2_dof << "; I in [" << x.I_min << ", " << x.I_max << "]\n";
  }
  io::write_rheology(y, law, 10);  // ten significant digits, as the fit has always written (shipped cases)
  return y.str();
}

int fit_fn(Context& ctx) {
  FitSettings s = read_settings(ctx);
  ctx.check_options(false);
  if (ctx.help || ctx.rank != 0) return 0;
  if (s.input.empty()) throw io::InputError("option -fit_input: missing; expected an HDF5 file with a /cg group");
  if (s.yaml.empty()) s.yaml = default_yaml(ctx.output_path);
  const Inputs in = read_inputs(s);
  Fits fits;
  fit_all(in.sources, s, fits);
  const rheology::Rheology law = chosen_law(s, fits);
  int nb = 0;
  for (const fit::Source& src : in.sources) nb += src.blocks();
  write_h5(ctx, s, in.sources, fits, nb);
  const std::string y = yaml_block(s, fits, law, nb);
  std::ofstream(s.yaml) << y;
  std::printf("%s", y.c_str());
  std::printf("wrote %s and %s\n", ctx.output_path.c_str(), s.yaml.c_str());
  return 0;
}

const Command reg{"fit", "fit mu(I), Phi(I) to coarse-grained DEM fields (block bootstrap); rheology YAML + scatter",
                  &fit_fn, {"fit_"}};

}  // namespace
}  // namespace stripes::apps
