// stripes onset <case>: the neutral angle of longitudinal rolls (k_x = 0), its wavenumber and
// wavelength, and the mode a periodic width admits first (stability/onset.hpp, docs/onset.md).
#include <cmath>
#include <algorithm>
#include <cstdio>
#include <string>

#include "command.hpp"
#include "problem.hpp"
#include "spectral.hpp"
#include "stripes/io/csv.hpp"
#include "stripes/io/h5.hpp"
#include "stripes/stability/onset.hpp"
#include "stripes/stability/onset_tail.hpp"
#include "stripes/stability/point_schema.hpp"
#include "stripes/stability/surface_limit.hpp"

namespace stripes::apps {
namespace {

using stability::KMax;
using stability::Verdict;

constexpr double kDeg = M_PI / 180.0;

// depth <= 0: the case's own.
std::shared_ptr<const study::FlowProblem> at_angle(const Problem& p0, const Spectral& s0, double theta_deg, double depth = 0) {
  return std::make_shared<const study::FlowProblem>(study::flow_at(p0, theta_deg * kDeg, depth), s0.degrees, s0.settings,
                                                    s0.follow);
}

using stability::Tail;

struct Opts {
  double theta_min, theta_max;
  stability::OnsetSettings onset;
  double width, width_dtheta;
  int width_span;
  stability::BranchSettings branches;
  std::vector<double> oblique_kx;
  std::vector<double> depths;  // of the neutral curve (empty: none)
  Spectral spectral;
};

// The neutral curve θ_c(h): the whole search at each depth; a depth without an onset in the range
// keeps NaN and its reason.
struct NeutralPoint {
  double depth, theta_c = NAN, k_c = NAN;
  std::string why;
};

std::vector<double> ky_of(const std::vector<stability::Point>& pts) {
  std::vector<double> k;
  for (const auto& pt : pts) k.push_back(pt.ky);
  return k;
}

// The verdict columns of a table of points at theta_c: the answer (NaN where none), the candidate it
// was decided on, whether it converged, the verdict.
void write_points(io::H5File& f, const std::string& g, const std::vector<stability::Point>& pts) {
  std::vector<double> gr, fr, cre, conv;
  std::vector<long long> verdict;
  for (const auto& pt : pts) {
    const auto sg = stability::reported_sigma(pt);
    gr.push_back(sg.real()), fr.push_back(sg.imag()), cre.push_back(pt.sigma.real());
    conv.push_back(pt.converged), verdict.push_back(static_cast<long long>(pt.verdict));
  }
  f.write(g + "/growth_rate", gr, "sqrt(g/d)", "Re sigma of the converged leading eigenvalue at theta_c (NaN: no converged answer)");
  f.write(g + "/frequency", fr, "sqrt(g/d)", "Im sigma of the same");
  f.write(g + "/candidate_re", cre, "sqrt(g/d)", "Re sigma of the leading candidate (converged or not)");
  f.write(g + "/converged", conv, "1", "1 when the leading candidate is converged");
  f.write(g + "/verdict", verdict, "1", stability::verdict_codes());
}

// Everything the command computes: the search, its tail, the width's modes a little above θ_c,
// the branch scan, the mode's location, the oblique check and the neutral curve.
struct OnsetStudy {
  stability::Onset r;
  Tail tail;
  std::shared_ptr<const study::FlowProblem> at_c;  // its base state for the output
  double theta_w = NAN;                              // where the width's modes are compared
  stability::Quantised q;
  stability::Branches br;
  stability::ModeLocation where_c;
  stability::Oblique ob;
  std::vector<NeutralPoint> neutral;
};

void write_search(io::H5File& f, const stability::Onset& r) {
  std::vector<double> th, g, k, edge;
  std::vector<long long> verdict;
  for (const auto& m : r.history) {
    th.push_back(m.theta);
    g.push_back(m.growth);
    k.push_back(m.k);
    edge.push_back(m.at_edge);
    verdict.push_back(static_cast<long long>(m.verdict));
  }
  f.group("/onset");
  f.write("/onset/theta", th, "deg", "every angle evaluated, in the order of the search");
  f.write("/onset/max_growth", g, "sqrt(g/d)", "max over k of the converged Re sigma at k_x = 0 (NaN: none converged)");
  f.write("/onset/k_max", k, "1/d", "its wavenumber k_y");
  f.write("/onset/at_edge", edge, "1", "1 when k_max sits at an end of the k-range");
  f.write("/onset/verdict", verdict, "1", stability::verdict_codes() + " (over the points evaluated)");
  f.group("/onset/curve");
  write_points(f, "/onset/curve", r.at_c.points);
  f.write("/onset/curve/k", ky_of(r.at_c.points), "1/d", "wavenumbers evaluated at theta_c, ascending");
}

void write_tail(io::H5File& f, const Tail& tail) {
  // The k -> infinity tail (docs/model.md §15): NaN where no growing limit mode exists.
  f.attr("/onset", "theta_inf", tail.theta_inf);
  f.attr("/onset", "theta_inf_lo", tail.lo);
  f.attr("/onset", "theta_inf_hi", tail.hi);
  f.attr("/onset", "tail_sign_lo", static_cast<long long>(tail.at_lo.sign));
  f.attr("/onset", "tail_sign_hi", static_cast<long long>(tail.at_hi.sign));
  f.attr("/onset", "tail_s0_hi", tail.at_hi.s0.real());
}

void write_onset_attrs(io::H5File& f, const Opts& op, const OnsetStudy& y) {
  const stability::Onset& r = y.r;
  const study::FlowProblem& c = *y.at_c;
  f.attr("/onset", "theta_c", r.theta_c);
  f.attr("/onset", "family", stability::family_name(op.spectral.settings.family));
  f.attr("/onset", "certified", static_cast<long long>(r.certified));
  if (y.tail.applies) write_tail(f, y.tail);
  f.attr("/onset", "steady_flow_last", r.steady_last);
  f.attr("/onset", "steady_flow_end", r.steady_end);
  f.attr("/onset", "bracket_lo", r.lo);
  f.attr("/onset", "bracket_hi", r.hi);
  f.attr("/onset", "theta_tol", op.onset.theta_tol);
  f.attr("/onset", "k_c", r.k_c);
  f.attr("/onset", "k_c_lo", r.k_lo);
  f.attr("/onset", "k_c_hi", r.k_hi);
  f.attr("/onset", "flat_tol", op.onset.flat_tol);
  f.attr("/onset", "k_c_lo_open", static_cast<long long>(r.lo_open));
  f.attr("/onset", "k_c_hi_open", static_cast<long long>(r.hi_open));
  f.attr("/onset", "lambda_c_over_h", 2 * M_PI / (r.k_c * c.physics().depth));
  f.attr("/onset", "verdict_at_theta_c", stability::verdict_name(r.at_c.verdict));
  f.attr("/onset", "width", op.width);
  f.attr("/onset", "n_nearest", static_cast<long long>(y.q.n_nearest));
  f.attr("/onset", "n_first", static_cast<long long>(y.q.n_first));
  f.attr("/onset", "n_first_growth", y.q.growth_first);
  f.attr("/onset", "n_first_theta", y.theta_w);
  f.attr("/onset", "model", model::kind_name(c.physics().kind));
  f.attr("/onset", "surface_depth", op.branches.surface_depth);
  f.attr("/onset", "centroid_velocity", y.where_c.velocity.centroid);
  f.attr("/onset", "top_fraction_velocity", y.where_c.velocity.top_fraction);
  f.attr("/onset", "centroid_scalar", y.where_c.scalar.centroid);
  f.attr("/onset", "top_fraction_scalar", y.where_c.scalar.top_fraction);
}

// The scan: one row per (theta, k, rank) with a physical eigenvalue.
void write_map(io::H5File& f, const stability::Branches& br) {
  std::vector<double> mt, mk, mg, mf;
  std::vector<long long> mr, mo;
  for (const auto& pt : br.map)
    for (int fam = 0; fam < 2; ++fam)
      for (std::size_t j = 0; j < pt.family[fam].size(); ++j)
        mt.push_back(pt.theta), mk.push_back(pt.k), mr.push_back(static_cast<long long>(j + 1)), mo.push_back(fam),
            mg.push_back(pt.family[fam][j].real()), mf.push_back(pt.family[fam][j].imag());
  std::vector<double> lt, lk, lg;
  for (const auto& pt : br.map) lt.push_back(pt.theta), lk.push_back(pt.k), lg.push_back(pt.usable ? pt.leading : NAN);
  f.group("/onset/map");
  f.write("/onset/map/theta", mt, "deg", "angle of the branch scan (one row per theta, k, family, rank)");
  f.write("/onset/map/k", mk, "1/d", "cross-slope wavenumber k_y (k_x = 0)");
  f.write("/onset/map/oscillatory", mo, "1", "family: 0 stationary (real sigma), 1 oscillatory (Im sigma > 0)");
  f.write("/onset/map/rank", mr, "1", "j: the j-th rightmost converged physical eigenvalue of its family");
  f.write("/onset/map/growth_rate", mg, "sqrt(g/d)", "Re sigma");
  f.write("/onset/map/frequency", mf, "sqrt(g/d)", "Im sigma");
  f.group("/onset/grid");
  f.write("/onset/grid/theta", lt, "deg", "angle of the scan (one row per theta, k)");
  f.write("/onset/grid/k", lk, "1/d", "cross-slope wavenumber k_y");
  f.write("/onset/grid/growth_rate", lg, "sqrt(g/d)", "Re sigma of the leading candidate where it is a converged physical mode (else NaN)");
  f.write("/onset/map/band_theta", br.band_theta, "deg", "the scan angles");
  std::vector<long long> nb(br.bands.begin(), br.bands.end());
  f.write("/onset/map/bands", nb, "1", "disjoint k-bands of the scan grid with Re sigma_1 > 0, per scan angle");
}

void write_branches(io::H5File& f, const stability::Branches& br) {
  std::vector<double> bt, blo, bhi, bk, bg, bf, bcv, btv, bcs, bts;
  std::vector<long long> brk, bos, bed;
  for (const auto& c : br.crossings) {
    bos.push_back(c.oscillatory), bed.push_back(c.at_edge);
    brk.push_back(c.rank), bt.push_back(c.theta_c), blo.push_back(c.lo), bhi.push_back(c.hi), bk.push_back(c.k_c);
    bg.push_back(c.growth), bf.push_back(c.frequency);
    bcv.push_back(c.where.velocity.centroid), btv.push_back(c.where.velocity.top_fraction);
    bcs.push_back(c.where.scalar.centroid), bts.push_back(c.where.scalar.top_fraction);
  }
  f.group("/onset/branches");
  f.write("/onset/branches/oscillatory", bos, "1", "family of the branch: 0 stationary, 1 oscillatory");
  f.write("/onset/branches/rank", brk, "1", "rank j of the branch within its family");
  f.write("/onset/branches/at_edge", bed, "1", "1 when k_c sits at an end of the scan's k-grid");
  f.write("/onset/branches/theta_c", bt, "deg", "its neutral angle (zero of g_j interpolated in the bracket)");
  f.write("/onset/branches/bracket_lo", blo, "deg", "g_j <= 0 here");
  f.write("/onset/branches/bracket_hi", bhi, "deg", "g_j > 0 here");
  f.write("/onset/branches/k_c", bk, "1/d", "argmax over k of Re sigma_j at bracket_hi");
  f.write("/onset/branches/growth_rate", bg, "sqrt(g/d)", "Re sigma_j there");
  f.write("/onset/branches/frequency", bf, "sqrt(g/d)", "Im sigma_j there");
  f.write("/onset/branches/centroid_velocity", bcv, "d", "depth below the surface of the centroid of |u'|^2+|v'|^2+|w'|^2");
  f.write("/onset/branches/top_fraction_velocity", btv, "1", "fraction of that norm within surface_depth of the surface");
  f.write("/onset/branches/centroid_scalar", bcs, "d", "the same for |phi'|^2 (model C) or |p'|^2 (N, I)");
  f.write("/onset/branches/top_fraction_scalar", bts, "1", "the same for the scalar field");
}

void write_oblique(io::H5File& f, const stability::Oblique& ob) {
  std::vector<double> ox;
  std::vector<long long> ocr;
  for (std::size_t i = 0; i < ob.points.size(); ++i)
    ox.push_back(ob.points[i].kx), ocr.push_back(static_cast<long long>(ob.criterion[i]));
  f.group("/onset/oblique");
  write_points(f, "/onset/oblique", ob.points);
  f.write("/onset/oblique/kx", ox, "1/d", "downslope wavenumber");
  f.write("/onset/oblique/ky", ky_of(ob.points), "1/d", "cross-slope wavenumber (0 or k_c)");
  f.write("/onset/oblique/criterion", ocr, "1", "frozen-coefficient criterion of the direction: 0 well-posed, 1 ill-posed, 2 unknown");
  f.attr("/onset/oblique", "verdict", ob.frozen_ill_posed ? std::string("ill-posed") : stability::verdict_name(ob.verdict));
  f.attr("/onset/oblique", "stripes_first", static_cast<long long>(!ob.beaten));
}

void write_neutral(io::H5File& f, const std::vector<NeutralPoint>& neutral) {
  std::vector<double> nd, nt, nk, nl;
  for (const auto& n : neutral)
    nd.push_back(n.depth), nt.push_back(n.theta_c), nk.push_back(n.k_c), nl.push_back(2 * M_PI / (n.k_c * n.depth));
  f.group("/onset/neutral");
  f.write("/onset/neutral/depth", nd, "d", "depth h");
  f.write("/onset/neutral/theta_c", nt, "deg", "neutral angle of the search at that depth (NaN: none in the range)");
  f.write("/onset/neutral/k_c", nk, "1/d", "its k_c");
  f.write("/onset/neutral/lambda_c_over_h", nl, "1", "2 pi / (k_c h)");
}

void write_h5(const Context& ctx, const Opts& op, const OnsetStudy& y) {
  io::H5File f(ctx.output_path, io::H5File::Mode::create);
  io::write_provenance(f, {ctx.command, ctx.case_file});
  write_search(f, y.r);
  write_onset_attrs(f, op, y);
  write_map(f, y.br);
  write_branches(f, y.br);
  write_oblique(f, y.ob);
  if (!y.neutral.empty()) write_neutral(f, y.neutral);
  write_base(f, y.at_c->flow());  // at theta_c
  f.commit();
}

void write_csv(const std::string& path, const stability::Onset& r) {
  io::Csv csv(path, {"theta", "max_growth_rate", "k_max", "at_edge", "verdict"});
  for (const auto& m : r.history) csv.row({m.theta, m.growth, m.k, m.at_edge ? 1.0 : 0.0}, {stability::verdict_name(m.verdict)});
  csv.commit();
}

// The options of the angle search and of the periodic width.
void read_search(io::Options& o, Opts& op) {
  auto& os = op.onset;
  op.theta_min = o.real("-theta_min", "lower end of the angle range, expected stable [deg]", 25.0, io::in_open(0.0, 90.0));
  op.theta_max = o.real("-theta_max", "upper end of the angle range, expected unstable [deg]", 32.0, io::in_open(0.0, 90.0));
  os.theta_tol = o.real("-theta_tol", "bracket width that stops the angle search [deg]", 0.005, io::positive());
  os.k_min = o.real("-k_min", "smallest cross-slope wavenumber searched [1/d]", 0.1, io::wavenumber(1));
  os.k_max = o.real("-k_max", "largest cross-slope wavenumber searched [1/d]", 10.0, io::wavenumber(1));
  os.k_grid = static_cast<int>(o.integer("-k_num", "points of the coarse log k-grid at each angle", 9, io::int_in(1, 10000)));
  os.k_rtol = o.real("-k_rtol", "golden-section stop: bracket width in ln k [-]", 1e-3, io::positive());
  os.flat_tol = o.real("-flat_tol", "k_c's range: where Re sigma at theta_c is within this of its max [sqrt(g/d)]", 1e-4,
                       io::positive());
  os.flat_steps = static_cast<int>(o.integer("-flat_steps", "bisections in ln k of each end of k_c's range", 5, io::int_in(0, 60)));
  op.width = o.real("-width", "periodic cross-slope width W: only k = 2 pi n / W exist [d]", 120.15, io::positive());
  op.width_dtheta = o.real("-width_dtheta", "the modes k = 2 pi n / W are compared at theta_c + this [deg]", 0.05,
                           io::positive());
  op.width_span = static_cast<int>(o.integer("-width_span", "modes tried either side of the n nearest k_c", 3, io::int_in(0, 1000)));
}

void read_branch_scan(io::Options& o, stability::BranchSettings& b) {
  b.ranks = static_cast<int>(o.integer("-branches", "ranks per family (stationary, oscillatory) of the branch scan; 0: no scan", 2,
                                       io::int_in(0, 20)));
  b.angles = static_cast<int>(o.integer("-branch_angles", "angles of the branch scan, uniform on [theta_min, theta_max]", 9,
                                        io::int_in(2, 1000)));
  b.k_min = o.real("-branch_k_min", "smallest wavenumber of the branch scan [1/d]", 0.02, io::wavenumber(1));
  b.k_max = o.real("-branch_k_max", "largest wavenumber of the branch scan [1/d]", 10.0, io::wavenumber(1));
  b.k_grid = static_cast<int>(o.integer("-branch_k_num", "points of the branch scan's log k-grid", 15, io::int_in(2, 10000)));
  b.steps = static_cast<int>(o.integer("-branch_steps", "bisections of each branch's crossing", 5, io::int_in(0, 60)));
  b.surface_depth = o.real("-surface_depth", "surface layer of the mode-location metric: fraction of the norm within this of the surface [d]",
                           3.0, io::positive());
}

Opts read_opts(Context& ctx, Problem& p) {
  Opts op;
  {
    io::Options o(ctx.comm, "onset_", "Onset of longitudinal rolls (k_x = 0)");
    read_search(o, op);
    read_branch_scan(o, op.branches);
    op.oblique_kx = o.reals("-oblique_kx", "downslope wavenumbers checked at theta_c, at k_y = 0 and k_y = k_c [1/d]",
                            {0.01, 0.05, 0.2, 1.0}, io::wavenumber(1));
    op.depths = o.reals("-depths", "depths of the neutral curve theta_c(h), each a whole search (empty: none) [d]", {}, io::positive());
    read_spectral(o, "onset_", p, op.spectral);
    o.end();
  }
  if (!(op.theta_min < op.theta_max))
    throw io::InputError("option -onset_theta_max: value '" + std::to_string(op.theta_max) +
                         "' is not above -onset_theta_min; expected a non-empty angle range");
  if (!(op.onset.k_min < op.onset.k_max) && op.onset.k_grid > 1)
    throw io::InputError("option -onset_k_max: value '" + std::to_string(op.onset.k_max) +
                         "' is not above -onset_k_min; expected a non-empty k-range");
  return op;
}

// The dispersion relation at an angle (and depth: 0, the case's own), as find_onset asks for it.
auto dispersion_at(const Problem& p, const Spectral& s, double depth = 0) {
  return [&p, &s, depth](double deg) {
    const auto h = at_angle(p, s, deg, depth);
    return std::shared_ptr<const stability::Dispersion>(h, &h->dispersion());
  };
}

// The width's modes are compared a little above θ_c; where no steady flow exists there (θ_c just
// below the angle where tan θ reaches the top of μ(I)), at the bracket's unstable end instead.
void width_modes(const Problem& p, const Opts& op, OnsetStudy& y) {
  y.theta_w = y.r.theta_c + op.width_dtheta;
  std::shared_ptr<const study::FlowProblem> above;
  try {
    above = at_angle(p, op.spectral, y.theta_w);
  } catch (const io::NoSolution&) {
    y.theta_w = y.r.hi;
    above = at_angle(p, op.spectral, y.theta_w);
  }
  y.q = stability::quantise(above->dispersion(), y.r.k_c, op.width, op.width_span);
}

std::vector<NeutralPoint> neutral_curve(const Problem& p, const Opts& op) {
  std::vector<NeutralPoint> neutral;
  for (double hd : op.depths) {
    NeutralPoint n{hd};
    try {
      const auto rn = stability::find_onset(dispersion_at(p, op.spectral, hd), op.theta_min, op.theta_max, op.onset);
      n.theta_c = rn.theta_c, n.k_c = rn.k_c;
    } catch (const io::NoSolution& e) {
      n.why = e.what();
    }
    neutral.push_back(n);
  }
  return neutral;
}

OnsetStudy compute(const Problem& p, const Opts& op) {
  OnsetStudy y;
  const auto at = dispersion_at(p, op.spectral);
  y.r = stability::find_onset(at, op.theta_min, op.theta_max, op.onset);
  y.tail = stability::short_wave_tail(p.physics, y.r, op.theta_min, op.spectral.settings.family);
  y.at_c = at_angle(p, op.spectral, y.r.theta_c);
  width_modes(p, op, y);
  if (op.branches.ranks > 0) y.br = stability::find_branches(at, op.theta_min, op.theta_max, op.branches);
  try {
    y.where_c = stability::locate_point(y.at_c->dispersion(), y.at_c->dispersion().at(0.0, y.r.k_c), op.branches.surface_depth);
  } catch (const std::invalid_argument&) {
    // no candidate at k_c: the location stays NaN
  }
  y.ob = stability::oblique(y.at_c->dispersion(), y.r.k_c, y.r.at_c.growth, op.oblique_kx);
  y.neutral = neutral_curve(p, op);
  return y;
}

void print_search(const Problem& p, const Opts& op, const stability::Onset& r) {
  const auto& os = op.onset;
  std::printf("onset of longitudinal rolls (k_x = 0): model %s, h = %.4g d, column degree %d; ladder",
              model::kind_name(p.physics.kind).c_str(), p.physics.depth, p.main.model->column().degree());
  for (int n : op.spectral.degrees) std::printf(" %d", n);
  std::printf("\nmax over k in [%g, %g] 1/d of the converged growth rate: %d-point log grid, then golden section to "
              "%.1e in ln k\n", os.k_min, os.k_max, os.k_grid, os.k_rtol);
  std::printf("%12s %20s %14s %6s  %s\n", "theta [deg]", "max growth_rate", "k_max", "edge", "verdict");
  for (const auto& m : r.history)
    std::printf("%12.6f %20.12e %14.6e %6s  %s\n", m.theta, m.growth, m.k, m.at_edge ? "EDGE" : "", 
                stability::verdict_name(m.verdict).c_str());
  if (std::isfinite(r.steady_end))
    std::printf("steady uniform flow ends between %.6f and %.6f deg: the search is capped there\n", r.steady_last, r.steady_end);
  if (op.spectral.settings.family == stability::Family::any)
    std::printf("theta_c = %.6f deg\n", r.theta_c);
  else
    std::printf("theta_c = %.6f deg (the %s family only: -onset_family)\n", r.theta_c,
                stability::family_name(op.spectral.settings.family).c_str());
  std::printf("bracket: [%.6f, %.6f] deg (width %.2e deg; tolerance %.2e): %s\n", r.lo, r.hi, r.hi - r.lo, os.theta_tol,
              r.certified ? "certified (every k stable at the lower end, a certified growing mode at the upper)"
                          : "ends certified, NOT narrowed to the tolerance (see the notes)");
}

void print_tail(const Opts& op, const stability::Onset& r, const Tail& tail) {
  const auto& os = op.onset;
  std::printf("short-wave tail (k -> infinity, surface layer, docs/model.md 15): at %.6f deg %s; at %.6f deg %s\n", r.lo,
              tail.at_lo.sign > 0 ? "GROWS" : tail.at_lo.sign < 0 ? "decays" : "no isolated limit mode", r.hi,
              tail.at_hi.sign > 0 ? "grows" : tail.at_hi.sign < 0 ? "decays" : "no isolated limit mode");
  if (std::isfinite(tail.theta_inf)) {
    std::printf("theta_inf = %.6f deg (limit solver: no isolated mode at %.6f, s0 > 0 from %.6f, extrapolated to s0 = 0): "
                "above it every k beyond k* grows like s0 k^-1/2\n",
                tail.theta_inf, tail.lo, tail.hi);
    if (tail.theta_inf < r.lo)
      std::printf("neutral angle over all k: theta_inf = %.6f deg, approached as k -> infinity (k_c is not finite): the "
                  "bracket below holds for k in [%g, %g] only\n",
                  tail.theta_inf, os.k_min, os.k_max);
    else if (tail.at_lo.sign == 0 && r.lo < tail.hi && tail.hi < r.hi)
      // Stable at lo for every k of the range with no growing limit mode, and the limit's s₀ > 0 (a
      // growing tail) from tail.hi: the neutral angle over all k lies between, approached as k -> inf.
      std::printf("neutral angle over all k: [%.6f, %.6f] deg (width %.2e; every k in [%g, %g] stable and no growing "
                  "limit mode at the lower end, a growing short-wave tail at the upper), at theta_inf = %.6f deg, "
                  "approached as k -> infinity (k_c is not finite)\n",
                  r.lo, tail.hi, tail.hi - r.lo, os.k_min, os.k_max, tail.theta_inf);
  } else if (!tail.why.empty()) {
    std::printf("theta_inf: none (%s)\n", tail.why.c_str());
  }
}

void print_critical(const Problem& p, const Opts& op, const OnsetStudy& y) {
  const stability::Onset& r = y.r;
  const stability::Quantised& q = y.q;
  const double h = p.physics.depth, theta_w = y.theta_w;
  std::printf("verdict at theta_c: %s (max growth rate %.3e at k = %.6g)\n", stability::verdict_name(r.at_c.verdict).c_str(),
              r.at_c.growth, r.at_c.k);
  std::printf("k_c = %.6g 1/d (argmax of Re sigma at theta_c; within %.1e of the max for k in %s%.6g, %.6g%s)%s\n", r.k_c,
              op.onset.flat_tol, r.lo_open ? "(" : "[", r.k_lo, r.k_hi, r.hi_open ? ")" : "]",
              r.at_c.at_edge ? " -- at the edge of the k-range: the maximum may lie outside it" : "");
  if (r.lo_open || r.hi_open)
    std::printf("note: an open end of the k_c range is bounded by an unresolved point or the k-range's end, not by the tolerance\n");
  std::printf("lambda_c/h = %.6g (range [%.6g, %.6g])\n", 2 * M_PI / (r.k_c * h), 2 * M_PI / (r.k_hi * h),
              2 * M_PI / (r.k_lo * h));
  std::printf("width W = %g d (k_n = 2 pi n / W): n nearest k_c = %d (k = %.6g)\n", op.width, q.n_nearest,
              2 * M_PI * q.n_nearest / op.width);
  if (q.n_first > 0)
    std::printf("at theta = %.6g deg (theta_c + %.3g), of n = %d..%d the fastest is n = %d (k = %.6g, Re sigma = %.3e: %s)\n", theta_w, theta_w - r.theta_c,
                q.n.front(), q.n.back(), q.n_first, 2 * M_PI * q.n_first / op.width, q.growth_first,
                q.growth_first > 0 ? "unstable" : "not yet unstable");
  else
    std::printf("at theta = %.6g deg (theta_c + %.3g) no mode of n = %d..%d is converged\n", theta_w, theta_w - r.theta_c, q.n.front(), q.n.back());
  for (const auto& n : r.notes) std::printf("note: %s\n", n.c_str());
}

std::string where_text(const stability::ModeLocation& w, double surface_depth, model::Kind kind) {
  char b[256];
  std::snprintf(b, sizeof b, "velocity centroid %.3g d below the surface, %.3g of its norm within %g d; %s centroid %.3g d, %.3g within",
                w.velocity.centroid, w.velocity.top_fraction, surface_depth,
                kind == model::Kind::compressible ? "phi'" : "p'", w.scalar.centroid, w.scalar.top_fraction);
  return std::string(b);
}

void print_branches(const Problem& p, const Opts& op, const stability::Branches& br) {
  const double h = p.physics.depth;
  std::printf("branches (family stationary/oscillatory, rank j within it; %d angles in [%g, %g] deg, %d k in [%g, %g]): "
              "%zu cross zero\n", op.branches.angles, op.theta_min, op.theta_max, op.branches.k_grid, op.branches.k_min,
              op.branches.k_max, br.crossings.size());
  for (const auto& c : br.crossings)
    std::printf("branch %s %d: theta_c = %.4f deg (bracket [%.4f, %.4f]), k_c = %.4g 1/d%s, lambda_c/h = %.4g, frequency = %.4g, "
                "growth %.3e at the bracket's upper end; %s\n",
                c.oscillatory ? "oscillatory" : "stationary", c.rank, c.theta_c, c.lo, c.hi, c.k_c, c.at_edge ? " (EDGE)" : "",
                2 * M_PI / (c.k_c * h), c.frequency, c.growth,
                where_text(c.where, op.branches.surface_depth, p.physics.kind).c_str());
  int most = 0;
  for (std::size_t a = 0; a < br.bands.size(); ++a) most = std::max(most, br.bands[a]);
  if (most > 1) std::printf("note: rank 1 has up to %d disjoint unstable k-bands on the scan grid (branches in distinct k-ranges)\n", most);
}

void print_oblique(const Opts& op, const stability::Oblique& ob) {
  std::printf("oblique/downslope at theta_c (k_x =");
  for (double x : op.oblique_kx) std::printf(" %g", x);
  std::printf("; k_y = 0 and k_c):\n");
  for (std::size_t i = 0; i < ob.points.size(); ++i) {
    const auto& pt = ob.points[i];
    std::printf("  kx = %-8.4g ky = %-8.4g %-10s Re sigma %s  frozen criterion %s\n", pt.kx, pt.ky,
                stability::verdict_name(pt.verdict).c_str(),
                std::isfinite(stability::reported_sigma(pt).real()) ? std::to_string(pt.sigma.real()).c_str()
                : pt.verdict == Verdict::ill_posed                   ? "(none)"
                                                                     : ("(none; unconverged candidate " + std::to_string(pt.sigma.real()) + ")").c_str(),
                ob.criterion[i] == stability::Criterion::ill_posed ? "ill-posed" : ob.criterion[i] == stability::Criterion::well_posed ? "well-posed" : "unknown");
  }
  std::printf("oblique verdict: %s\n", ob.frozen_ill_posed ? "ill-posed" : stability::verdict_name(ob.verdict).c_str());
  std::printf("stripes the first instability: %s\n",
              !ob.beaten ? "yes (no k_x != 0 point tried grows faster)"
              : ob.frozen_ill_posed || ob.verdict == Verdict::ill_posed ? "no: the problem is ill-posed at k_x != 0 (unbounded short-wave growth)"
              : "no: a k_x != 0 mode grows faster");
}

void print_neutral(const std::vector<NeutralPoint>& neutral) {
  for (const auto& n : neutral) {
    if (std::isfinite(n.theta_c))
      std::printf("neutral: h = %g d, theta_c = %.4f deg, k_c = %.4g 1/d, lambda_c/h = %.4g\n", n.depth, n.theta_c, n.k_c,
                  2 * M_PI / (n.k_c * n.depth));
    else
      std::printf("neutral: h = %g d, no theta_c: %s\n", n.depth, n.why.c_str());
  }
}

void print_report(const Problem& p, const Opts& op, const OnsetStudy& y) {
  print_search(p, op, y.r);
  if (y.tail.applies) print_tail(op, y.r, y.tail);
  print_critical(p, op, y);
  std::printf("mode at theta_c, k_c: %s\n", where_text(y.where_c, op.branches.surface_depth, p.physics.kind).c_str());
  if (op.branches.ranks > 0) print_branches(p, op, y.br);
  print_oblique(op, y.ob);
  print_neutral(y.neutral);
}

int run(Context& ctx) {
  Problem p = read_problem(ctx);
  const Opts op = read_opts(ctx, p);
  ctx.check_options(false);
  if (ctx.help) return 0;
  const OnsetStudy y = compute(p, op);
  if (ctx.rank != 0) return 0;
  print_report(p, op, y);
  write_h5(ctx, op, y);
  if (!ctx.csv_path.empty()) write_csv(ctx.csv_path, y.r);
  std::printf("wrote %s\n", ctx.output_path.c_str());
  return 0;
}

const Command reg{"onset", "neutral angle, wavenumber and wavelength of longitudinal rolls (k_x = 0)",
                  &run, {"flow_", "rheology_", "column_", "base_", "onset_"}, Outputs::h5_csv};

}  // namespace
}  // namespace stripes::apps
