#include "stripes/stability/dispersion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "stripes/stability/shortwave.hpp"
#include "stripes/stability/surface_limit.hpp"

namespace stripes::stability {

Criterion Dispersion::local_criterion(double kx, double ky) const {
  const double k = std::hypot(kx, ky);
  const double ux = k > 0 ? kx / k : 0.0, uy = k > 0 ? ky / k : 0.0;
  for (const auto& [dx, dy, c] : criterion_cache_)
    if (dx == ux && dy == uy) return c;
  const Level& lv = main().level(1);
  Criterion c = Criterion::well_posed;
  if (lv.model->physics().kind != model::Kind::newtonian) {
    const double r = shortwave(*lv.model, lv.q0, ux, uy).normalized;
    c = r > s_.criterion_tol ? Criterion::ill_posed : r < -s_.criterion_tol ? Criterion::well_posed : Criterion::unknown;
  }
  criterion_cache_.push_back({ux, uy, c});
  return c;
}

cplx reported_sigma(const Point& p) {
  const bool answer = (p.verdict == Verdict::unstable && (p.physical || p.reason == Reason::unstable_continuum)) ||
                      (p.verdict == Verdict::stable && p.physical);
  return answer ? p.sigma : cplx{NAN, NAN};
}

std::string family_name(Family f) {
  switch (f) {
    case Family::any: return "any";
    case Family::stationary: return "stationary";
    case Family::oscillatory: return "oscillatory";
  }
  return "?";
}

Family parse_family(const std::string& s) {
  if (s == "any") return Family::any;
  if (s == "stationary") return Family::stationary;
  if (s == "oscillatory") return Family::oscillatory;
  throw std::invalid_argument("family '" + s + "': expected any, stationary or oscillatory");
}

Decision decide(const Spectrum& sp, const DispersionSettings& s) {
  Decision d;
  const double F = s.sign_factor;
  const Family fam = sp.kx == 0.0 ? s.family : Family::any;
  // QZ of the real problem returns a real eigenvalue with Im σ exactly 0.
  auto in = [fam](const Eigen1& e) { return fam == Family::any || (e.sigma.imag() == 0.0) == (fam == Family::stationary); };
  int phys = -1, lead = -1;
  for (int i = 0; i < static_cast<int>(sp.eig.size()); ++i) {
    const Eigen1& e = sp.eig[i];
    if (!in(e)) continue;
    if (phys < 0 && e.cls == Class::physical) phys = i;
    if (lead < 0 && (e.cls == Class::physical || e.cls == Class::unresolved)) lead = i;
  }
  if (fam != Family::oscillatory && sp.band.present() && sp.band.re_max > 0) {
    d.verdict = Verdict::unstable, d.reason = Reason::unstable_continuum, d.sign = +1, d.done = true;
    d.report = phys >= 0 && sp.eig[phys].sigma.real() > sp.band.re_max ? phys : -1;
    return d;
  }
  // Everything that is neither continuum nor infinite must lie left of 0 by F times its error, and
  // at the coarser resolutions on the same side: a sequence that crosses 0 has not shown its sign,
  // however small its last step (the linear map, 29.758314°, k = 1: −5.6e-4, +1.39e-4, +1.47e-4 at
  // degrees 25, 32, 41, then +2.2e-5 … −3.1e-4 from 52 to 134; the step 8e-6 at 41 certified growth).
  auto same_side = [](const Eigen1& e, int sign) {
    auto on = [sign](cplx z) { return std::isnan(z.real()) || sign * z.real() > 0; };
    return on(e.partner) && on(e.partner2);
  };
  bool all_left = true;
  for (const auto& e : sp.eig)
    if (in(e) && (e.cls == Class::physical || e.cls == Class::unresolved) && e.sigma.real() > -s.window &&
        !(e.sigma.real() + F * e.error < 0 && same_side(e, -1)))
      all_left = false;
  const bool digits = phys >= 0 && phys == lead && sp.eig[phys].converged;
  if (phys >= 0 && sp.eig[phys].sigma.real() > F * sp.eig[phys].error && same_side(sp.eig[phys], +1)) {
    d.verdict = Verdict::unstable, d.sign = +1, d.report = phys;
    d.reason = lead == phys ? Reason::none : Reason::unexplained_right;
    d.done = digits || (!s.climb_for_digits && lead == phys);
  } else if (all_left) {
    d.verdict = Verdict::stable, d.sign = -1, d.report = lead;
    d.reason = lead < 0 || digits ? Reason::none : Reason::stable_unconverged;
    d.done = lead < 0 || digits || !s.climb_for_digits;
  } else {
    d.verdict = Verdict::unresolved, d.reason = Reason::not_converged, d.report = lead;
  }
  return d;
}

Summary summarise(const std::vector<Point>& points) {
  Summary s;
  for (const auto& p : points) ++s.count[static_cast<int>(p.verdict)];
  auto has = [&](Verdict v) { return s.count[static_cast<int>(v)] > 0; };
  s.verdict = has(Verdict::ill_posed)    ? Verdict::ill_posed
              : has(Verdict::unstable)   ? Verdict::unstable
              : has(Verdict::unresolved) ? Verdict::unresolved
                                         : Verdict::stable;
  const Verdict from = s.verdict == Verdict::unstable ? Verdict::unstable : Verdict::stable;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (points[i].verdict == from && std::isfinite(reported_sigma(points[i]).real()) &&
        (s.best < 0 || points[i].sigma.real() > points[s.best].sigma.real()))
      s.best = static_cast<int>(i);
  s.at_edge = s.best >= 0 && points.size() > 1 && (s.best == 0 || s.best + 1 == static_cast<int>(points.size()));
  return s;
}

Dispersion::Dispersion(const Ladder& ladder, DispersionSettings s, LadderFor digits)
    : main_(ladder), digits_(std::move(digits)), s_(s) {}

Spectrum Dispersion::classified(const Ladder& ladder, int i, double kx, double ky, const Finite& fine,
                                const Finite& other, const Finite* older) const {
  const Level& lv = ladder.level(i);
  Spectrum sp = classify(fine, other, older, continuum_band(*lv.model, lv.q0, kx), s_.classify);
  sp.kx = kx;
  sp.ky = ky;
  sp.degree = lv.degree;
  sp.check_degree = ladder.degree(i - 1);
  sp.older_degree = older ? ladder.degree(i - 2) : 0;
  return sp;
}

Spectrum Dispersion::spectrum(int i, double kx, double ky) const {
  const Ladder& ladder = main_;
  if (i < 1 || i >= ladder.levels()) throw std::out_of_range("spectrum: no such ladder level");
  const double f = s_.classify.infinite_factor;
  Finite older;
  if (i >= 2) older = eigenvalues(*ladder.level(i - 2).tangent, kx, ky, f);
  return classified(ladder, i, kx, ky, eigenvalues(*ladder.level(i).tangent, kx, ky, f),
                    eigenvalues(*ladder.level(i - 1).tangent, kx, ky, f), i >= 2 ? &older : nullptr);
}

Point Dispersion::analyse(const Ladder& ladder, double kx, double ky, std::vector<Spectrum>* levels) const {
  Point p;
  p.kx = kx;
  p.ky = ky;
  const int L = ladder.levels();
  std::vector<Finite> ev(L);
  std::vector<bool> have(L, false);
  const double f = s_.classify.infinite_factor;
  auto eig_at = [&](int i) -> const Finite& {
    if (!have[i]) ev[i] = eigenvalues(*ladder.level(i).tangent, kx, ky, f), have[i] = true;
    return ev[i];
  };
  const Criterion crit = local_criterion(kx, ky);
  Spectrum sp;
  Decision dec;
  std::vector<double> rightmost;
  for (int i = 1; i < L; ++i) {
    try {
      (void)ladder.level(i);
    } catch (const std::exception&) {
      if (i == 1) throw;
      p.reason = Reason::no_level;
      break;
    }
    sp = classified(ladder, i, kx, ky, eig_at(i), eig_at(i - 1), i >= 2 ? &eig_at(i - 2) : nullptr);
    if (levels) levels->push_back(sp);
    rightmost.push_back(sp.rightmost_re());
    dec = decide(sp, s_);
    if (!s_.auto_refine || dec.done) break;
  }
  p.degree = sp.degree;
  p.check_degree = sp.check_degree;
  p.candidates = static_cast<int>(sp.eig.size());
  p.continuum = static_cast<int>(std::count_if(sp.eig.begin(), sp.eig.end(), [](const Eigen1& e) { return e.cls == Class::continuum; }));
  if (sp.band.present()) p.band_min = sp.band.re_min, p.band_max = sp.band.re_max;
  p.rightmost_first = rightmost.empty() ? NAN : rightmost.front();
  const int lead = dec.report;
  if (lead >= 0) {
    const Eigen1& e = sp.eig[lead];
    p.sigma = e.sigma;
    p.sigma_check = e.partner;
    p.error = e.error;
    p.physical = e.cls == Class::physical;
    p.converged = p.physical && e.converged;
  }

  // Rightmost finite Re σ at ladder level i and wave vector s·(kx, ky).
  auto rightmost_at = [&](int i, double scale) {
    return scale == 1.0 ? eig_at(i).rightmost_re() : rightmost_finite(ladder, i, scale * kx, scale * ky);
  };
  auto grows_by_factor = [&](const std::vector<double>& r) {
    bool g = r.size() >= 2 && r.back() > 0;
    for (std::size_t j = 1; g && j < r.size(); ++j) g = r[j] > r[j - 1];
    return g && r.back() >= s_.growth_factor * std::max(r.front(), s_.classify.rate_scale);
  };
  // Growth with the resolution along the ladder (positive, increasing at every step). Where the
  // frozen analysis says ill-posed it is the independent confirmation; otherwise the growth must
  // also show at twice the wave vector (growth through the vertical wavenumbers alone is what an
  // ill-posed vertical direction gives: e.g. the falling branch of a non-monotonic μ(I)).
  const int top = static_cast<int>(rightmost.size());
  bool grows = grows_by_factor(rightmost) && (crit == Criterion::ill_posed || rightmost_at(top, 2.0) > rightmost.back());
  // Where the local criterion does not say well-posed: the short-wave test of the full problem
  // in this direction (short_wave_growth).
  if (!grows && crit != Criterion::well_posed) grows = short_wave_growth(kx, ky);
  judge(p, dec, sp, crit, grows);
  // The limit's mode is real: it speaks for the stationary family.
  if (p.verdict == Verdict::stable && kx == 0.0 && s_.family != Family::oscillatory)
    guard_tail(p, tail_prediction(std::abs(ky)));
  return p;
}

void guard_tail(Point& p, double prediction) {
  if (p.verdict != Verdict::stable || !(prediction > 0)) return;
  p.verdict = Verdict::unresolved;
  p.reason = Reason::tail_grows;
  p.sign = 0;
}

double Dispersion::tail_prediction(double k) const {
  if (!tail_done_) {
    tail_done_ = true;
    const Level& lv = main().level(1);
    const auto& ph = lv.model->physics();
    if (ph.kind == model::Kind::compressible && !(ph.p_min > 0)) {
      try {
        SurfaceLimitSettings ls;
        ls.sign_factor = s_.sign_factor;
        const SurfaceLimit t = surface_limit(*lv.model, lv.q0, ls);
        if (t.sign > 0 && t.s0.imag() == 0.0 && s_.sign_factor * t.s0_error < t.s0.real()) tail_s0_ = t.s0.real(), tail_s1_ = t.s1;
      } catch (const std::exception&) {
        // the limit does not apply (a non-uniform base state): no prediction
      }
    }
  }
  if (!std::isfinite(tail_s0_) || !(k > 0)) return NAN;
  const double k_min = std::isfinite(tail_s1_) && tail_s1_ < 0 ? 2 * std::sqrt(-tail_s1_ / tail_s0_) : 0.0;
  if (k < k_min) return NAN;
  return (tail_s0_ + (std::isfinite(tail_s1_) ? tail_s1_ : 0.0) / (k * k)) / std::sqrt(k);
}

void judge(Point& p, const Decision& dec, const Spectrum& sp, Criterion crit, bool grows) {
  if (grows && crit != Criterion::well_posed) {
    p.verdict = Verdict::ill_posed;
    p.reason = Reason::none;
    p.physical = p.converged = false;
  } else if (grows && dec.sign == 0) {
    // Growth with the resolution, the frozen analysis well-posed, and no certified sign: nothing
    // converged to report. (A certified eigenvalue is not growth with the resolution: its sign stands.)
    p.verdict = Verdict::unresolved;
    p.reason = Reason::grows_with_resolution;
    p.physical = p.converged = false;
  } else if (crit == Criterion::ill_posed) {
    // The short waves of this direction grow without bound by the frozen analysis, but the column
    // problem did not show it at the degrees tried: no growth rate can be trusted.
    p.verdict = Verdict::unresolved;
    p.reason = Reason::frozen_only;
    p.physical = p.converged = false;
  } else {
    p.verdict = dec.verdict;
    p.sign = dec.sign;
    if (dec.reason == Reason::unstable_continuum && dec.report < 0) p.sigma = {sp.band.re_max, 0.0}, p.error = NAN;
    // A level that could not be built explains an unresolved point; a decided one keeps its reason.
    if (!(p.reason == Reason::no_level && dec.verdict == Verdict::unresolved)) p.reason = dec.reason;
  }
}

double Dispersion::rightmost_finite(const Ladder& ladder, int level, double kx, double ky) const {
  return eigenvalues(*ladder.level(level).tangent, kx, ky, s_.classify.infinite_factor).rightmost_re();
}

bool Dispersion::short_wave_growth(double kx, double ky) const {
  const double k = std::hypot(kx, ky);
  if (!(k > 0)) return false;
  const double ux = kx / k, uy = ky / k;
  for (const auto& [dx, dy, g] : short_wave_cache_)
    if (dx == ux && dy == uy) return g;
  const Ladder& ladder = main_;
  auto rightmost = [&](int level, double K) { return rightmost_finite(ladder, level, K * ux, K * uy); };
  const double K0 = std::max(k, 1.0);
  bool g = false;
  if (ladder.levels() > 2) {
    try {
      const double ra = rightmost(1, K0), rb = rightmost(2, K0);
      g = rb > 0 && rb >= s_.growth_factor * std::max(ra, s_.classify.rate_scale) &&
          (local_criterion(kx, ky) == Criterion::ill_posed || rightmost(2, 4 * K0) > rb);
    } catch (const std::exception&) {
      g = false;  // no base state at the raised degree: no evidence
    }
  }
  short_wave_cache_.push_back({ux, uy, g});
  return g;
}

Point Dispersion::at(double kx, double ky, std::vector<Spectrum>* levels) const {
  Point p;
  if (levels) levels->clear();
  try {
    p = analyse(main_, kx, ky, levels);
    refine_digits(p);
  } catch (const std::exception&) {
    if (levels) levels->clear();
    p = Point{};
    p.kx = kx;
    p.ky = ky;
    p.reason = Reason::error;
    return p;
  }
  // A real problem (kx = 0) has σ and conj(σ) together: report the one with Im σ >= 0.
  if (kx == 0.0 && p.sigma.imag() < 0) {
    p.sigma = std::conj(p.sigma);
    p.sigma_check = std::conj(p.sigma_check);
  }
  return p;
}

void Dispersion::refine_digits(Point& p) const {
  if (!digits_ || !s_.climb_for_digits || p.kx != 0.0 || p.verdict != Verdict::unstable || !p.physical || p.converged)
    return;
  const Ladder& other = digits_(p.kx, p.ky);
  if (&other == &main_) return;
  Point q;
  try {
    q = analyse(other, p.kx, p.ky, nullptr);
  } catch (const std::exception&) {
    return;  // no base state on the other ladder: the main ladder's answer stands
  }
  const bool same = std::abs(q.sigma - p.sigma) <= s_.sign_factor * p.error;
  // Only where both ladders give the same verdict and sign: the point is then q, its digits converged.
  if (q.verdict != Verdict::unstable || !q.converged || q.sign != p.sign || !same) return;
  p = q;
  p.layer = other.level(1).model->column().layer();
}

const Level& Dispersion::level_of(const Point& p) const {
  const Ladder& ladder = ladder_of(p);
  const auto& d = ladder.degrees();
  const auto it = std::find(d.begin(), d.end(), p.degree);
  if (it == d.end()) throw std::invalid_argument("no ladder level of degree " + std::to_string(p.degree));
  return ladder.level(static_cast<int>(it - d.begin()));
}

Eigenpair Dispersion::mode(const Point& p) const {
  if (!std::isfinite(p.sigma.real())) throw std::invalid_argument("mode: the point has no candidate");
  const auto all = solve_dense_qz(operators(*level_of(p).tangent, p.kx, p.ky), true);
  const Eigenpair* best = nullptr;
  for (const auto& e : all)
    if (!best || std::abs(e.sigma - p.sigma) < std::abs(best->sigma - p.sigma)) best = &e;
  if (!best) throw std::runtime_error("mode: empty spectrum");
  Eigenpair m = *best;
  if (p.kx == 0.0 && m.sigma.imag() * p.sigma.imag() < 0) {
    m.sigma = std::conj(m.sigma);
    m.q = m.q.conjugate();
  }
  return m;
}

}  // namespace stripes::stability
