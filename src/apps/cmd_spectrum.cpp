// stripes spectrum <case>: the whole finite spectrum at one wave vector, at every resolution of the
// ladder, each eigenvalue classified (physical, continuum, unresolved, infinite); the verdict; the
// eigenvectors of the leading few physical eigenvalues.
#include <cmath>
#include <cstdio>

#include "command.hpp"
#include "modes.hpp"
#include "problem.hpp"
#include "spectral.hpp"
#include "stripes/io/h5.hpp"

namespace stripes::apps {
namespace {

void write_level(io::H5File& f, const std::string& g, const stability::Spectrum& sp) {
  std::vector<double> re, im, drift, spacing, cre, cim;
  std::vector<long long> cls;
  for (const auto& e : sp.eig) {
    re.push_back(e.sigma.real());
    im.push_back(e.sigma.imag());
    cls.push_back(static_cast<long long>(e.cls));
    drift.push_back(e.drift);
    spacing.push_back(e.spacing);
  }
  for (const auto c : sp.check) {
    cre.push_back(c.real());
    cim.push_back(c.imag());
  }
  f.group(g);
  f.write(g + "/sigma_re", re, "sqrt(g/d)", "Re sigma of every finite eigenvalue at this degree, rightmost first");
  f.write(g + "/sigma_im", im, "sqrt(g/d)", "Im sigma");
  f.write(g + "/class", cls, "1", "0 physical (converged), 1 continuum, 2 unresolved, 3 infinite");
  f.write(g + "/drift", drift, "sqrt(g/d)", "distance to the nearest eigenvalue at the check degree");
  f.write(g + "/spacing", spacing, "sqrt(g/d)", "distance to the nearest other eigenvalue at this degree");
  f.write(g + "/check_sigma_re", cre, "sqrt(g/d)", "Re sigma at the check degree");
  f.write(g + "/check_sigma_im", cim, "sqrt(g/d)", "Im sigma at the check degree");
  f.attr(g, "degree", static_cast<long long>(sp.degree));
  f.attr(g, "check_degree", static_cast<long long>(sp.check_degree));
  f.attr(g, "infinite", static_cast<long long>(sp.infinite));
}

void print_level(const stability::Spectrum& sp, int show) {
  int n[4] = {0, 0, 0, 0};
  for (const auto& e : sp.eig) ++n[static_cast<int>(e.cls)];
  std::printf("\ndegree %d against %d: %zu finite eigenvalues: %d physical, %d continuum, %d unresolved; %d infinite\n",
              sp.degree, sp.check_degree, sp.eig.size(), n[0], n[1], n[2], sp.infinite);
  std::printf("%22s %22s %11s %11s %11s %11s  %s\n", "Re sigma", "Im sigma", "drift", "drift_prev", "spacing", "error",
              "class");
  for (int i = 0; i < std::min<int>(show, static_cast<int>(sp.eig.size())); ++i) {
    const auto& e = sp.eig[i];
    std::printf("%22.14e %22.14e %11.3e %11.3e %11.3e %11.3e  %s%s\n", e.sigma.real(), e.sigma.imag(), e.drift, e.drift2,
                e.spacing, e.error, stability::class_name(e.cls).c_str(), e.converged ? " (digits)" : "");
  }
}

int run(Context& ctx) {
  Problem flow = read_problem(ctx);
  Spectral s;
  double kx, ky;
  int show, vectors;
  {
    io::Options o(ctx.comm, "spectrum_", "Spectrum at one wave vector");
    kx = o.real("-kx", "downslope wavenumber k_x [1/d]", 0.0, io::wavenumber(0));
    ky = o.real("-k", "cross-slope wavenumber k_y [1/d]", 1.0, io::wavenumber(2));
    show = static_cast<int>(o.integer("-show", "eigenvalues printed per resolution, rightmost first", 12, io::int_in(0, 100000)));
    vectors = static_cast<int>(o.integer("-vectors", "eigenvectors stored: the leading few physical eigenvalues", 4, io::int_in(0, 100)));
    read_spectral(o, "spectrum_", flow, s);
    o.end();
  }
  ctx.check_options(false);
  if (ctx.help) return 0;
  const study::FlowProblem fp(std::move(flow), s.degrees, s.settings, s.follow);
  const Problem& p = fp.flow();
  const stability::Dispersion& d = fp.dispersion();
  std::vector<stability::Spectrum> levels;
  const stability::Point pt = d.at(kx, ky, &levels);
  if (ctx.rank != 0) return 0;

  print_base(p);
  std::printf("\nspectrum at k_x = %g, k_y = %g [1/d]: dense QZ, every finite eigenvalue\n", kx, ky);
  for (const auto& level : levels) print_level(level, show);
  if (!levels.empty() && levels.back().band.present())
    std::printf("\ncontinuous spectrum (local compaction relaxation, advected): %.6g <= Re sigma <= %.6g\n",
                levels.back().band.re_min, levels.back().band.re_max);
  std::printf("\nleading candidate sigma = %.12e %+.12ei at degree %d (%s, error %.2e)\n", pt.sigma.real(), pt.sigma.imag(),
              pt.degree, pt.converged ? "converged" : pt.physical ? "physical, digits not converged" : "NOT converged",
              pt.error);
  std::printf("verdict: %s\n", verdict_words(pt).c_str());

  io::H5File f(ctx.output_path, io::H5File::Mode::create);
  io::write_provenance(f, {ctx.command, ctx.case_file});
  f.group("/spectrum");
  f.attr("/spectrum", "kx", kx);
  f.attr("/spectrum", "k", ky);
  f.attr("/spectrum", "verdict", stability::verdict_name(pt.verdict));
  f.attr("/spectrum", "reason", stability::reason_text(pt.reason));
  f.attr("/spectrum", "leading_re", pt.sigma.real());
  f.attr("/spectrum", "leading_im", pt.sigma.imag());
  f.attr("/spectrum", "leading_degree", static_cast<long long>(pt.degree));
  f.attr("/spectrum", "levels", static_cast<long long>(levels.size()));
  for (std::size_t i = 0; i < levels.size(); ++i) write_level(f, "/spectrum/level" + std::to_string(i), levels[i]);
  if (!levels.empty() && levels.back().band.present()) {
    std::vector<double> bre, bim;
    for (const auto c : levels.back().band.curve) bre.push_back(c.real()), bim.push_back(c.imag());
    f.write("/spectrum/band_re", bre, "sqrt(g/d)", "continuous spectrum lambda(z) - i kx U(z), base to surface");
    f.write("/spectrum/band_im", bim, "sqrt(g/d)", "its imaginary part");
  }
  // Eigenvectors of the leading physical eigenvalues at the finest level shown.
  if (!levels.empty()) {
    const auto& sp = levels.back();
    int stored = 0;
    for (const auto& e : sp.eig) {
      if (stored >= vectors) break;
      if (e.cls != stability::Class::physical) continue;
      stability::Point q = pt;
      q.sigma = e.sigma;
      q.degree = sp.degree;
      write_mode(f, "/spectrum/modes/" + std::to_string(stored), *d.level_of(q).tangent, kx, ky, d.mode(q), true);
      ++stored;
    }
  }
  write_base(f, p);
  f.commit();
  std::printf("wrote %s\n", ctx.output_path.c_str());
  return 0;
}

const Command reg{"spectrum", "the whole classified spectrum at one wave vector, several resolutions (dense QZ)", &run,
                  {"flow_", "rheology_", "column_", "base_", "spectrum_", "eps_", "st_"}};

}  // namespace
}  // namespace stripes::apps
