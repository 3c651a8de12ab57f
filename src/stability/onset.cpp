#include "stripes/stability/onset.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "stripes/io/error.hpp"

namespace stripes::stability {
namespace {

constexpr double kNone = -std::numeric_limits<double>::infinity();

// A growth rate is claimed only for a converged physical mode (not for an ill-posed point, whose
// rightmost eigenvalue reflects the resolution).
bool usable(const Point& p) {
  return p.physical && (p.verdict == Verdict::stable || p.verdict == Verdict::unstable) &&
         std::isfinite(p.sigma.real());
}
double growth_of(const Point& p) { return usable(p) ? p.sigma.real() : kNone; }

std::string fmt(double v, const char* f = "%.6g") {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

enum class Side { stable, unstable, ill_posed, undecided };

}  // namespace

KMax max_growth(const PointSource& d, double theta, const OnsetSettings& s) {
  KMax m;
  m.theta = theta;
  auto eval = [&](double lk) {
    m.points.push_back(d.at(0.0, std::exp(lk)));
    return growth_of(m.points.back());
  };
  const int n = std::max(1, s.k_grid);
  const double a0 = std::log(s.k_min), b0 = std::log(s.k_max);
  std::vector<double> lk(n), g(n);
  int best = -1;
  bool ill = false;
  for (int i = 0; i < n; ++i) {
    lk[i] = n == 1 ? a0 : a0 + (b0 - a0) * i / (n - 1);
    g[i] = eval(lk[i]);
    ill = ill || m.points.back().verdict == Verdict::ill_posed;
    if (g[i] > kNone && (best < 0 || g[i] > g[best])) best = i;
  }
  // Near an ill-posed wavenumber the growth rate has no limit to maximise.
  if (best >= 0 && n > 1 && !ill) {
    // Golden section in ln k on the neighbours of the best grid point.
    const double r = (std::sqrt(5.0) - 1) / 2;
    double a = lk[std::max(best - 1, 0)], b = lk[std::min(best + 1, n - 1)];
    double c = b - r * (b - a), e = a + r * (b - a);
    double gc = eval(c), ge = eval(e);
    while (b - a > s.k_rtol) {
      if (gc >= ge) {
        b = e, e = c, ge = gc;
        c = b - r * (b - a);
        gc = eval(c);
      } else {
        a = c, c = e, gc = ge;
        e = a + r * (b - a);
        ge = eval(e);
      }
    }
  }
  std::sort(m.points.begin(), m.points.end(), [](const Point& p, const Point& q) { return p.ky < q.ky; });
  const Summary sm = summarise(m.points);
  m.verdict = sm.verdict;
  std::copy(sm.count, sm.count + 4, m.count);
  const Point* top = nullptr;
  for (const auto& p : m.points) {
    if (usable(p) && (!top || p.sigma.real() > top->sigma.real())) top = &p;
    if (p.verdict == Verdict::ill_posed && !std::isfinite(m.ill_posed_k)) m.ill_posed_k = p.ky;
    if (p.verdict == Verdict::unresolved && std::isfinite(p.sigma.real()) &&
        !(p.sigma.real() <= m.unresolved_growth))
      m.unresolved_growth = p.sigma.real(), m.unresolved_k = p.ky;
  }
  if (top) {
    m.k = top->ky;
    m.growth = top->sigma.real();
    m.frequency = top->sigma.imag();
    const double lkt = std::log(m.k);
    m.at_edge = lkt - a0 <= s.k_rtol || b0 - lkt <= s.k_rtol;
  }
  return m;
}

FlatRange flat_range(const PointSource& d, const KMax& m, const OnsetSettings& s) {
  FlatRange r;
  if (!std::isfinite(m.k)) return r;
  const double thr = m.growth - s.flat_tol;
  const auto& pts = m.points;
  const int np = static_cast<int>(pts.size());
  const int ic = static_cast<int>(std::find_if(pts.begin(), pts.end(), [&](const Point& p) { return p.ky == m.k; }) -
                                  pts.begin());
  // From the last point known above the threshold toward the next point out; an unresolved
  // point there leaves the edge open (no growth rate says where Re σ falls below it).
  auto edge = [&](int step, bool& open) {
    int j = ic;
    while (j + step >= 0 && j + step < np && growth_of(pts[j + step]) >= thr) j += step;
    if (j + step < 0 || j + step >= np) return open = true, pts[j].ky;
    if (!usable(pts[j + step])) return open = true, pts[j].ky;
    double in = std::log(pts[j].ky), out = std::log(pts[j + step].ky);
    for (int i = 0; i < s.flat_steps; ++i) {
      const double mid = (in + out) / 2;
      const Point p = d.at(0.0, std::exp(mid));
      if (!usable(p)) return open = true, std::exp(in);
      (p.sigma.real() >= thr ? in : out) = mid;
    }
    return std::exp((in + out) / 2);
  };
  r.lo = edge(-1, r.lo_open);
  r.hi = edge(+1, r.hi_open);
  return r;
}

Onset find_onset(const SourceAt& at, double theta_lo, double theta_hi, const OnsetSettings& s) {
  if (!(theta_lo < theta_hi)) throw io::InputError("onset: the angle range [" + fmt(theta_lo) + ", " + fmt(theta_hi) + "] is empty");
  Onset o;
  std::shared_ptr<const PointSource> last;
  auto eval = [&](double th) -> KMax {  // a copy: history grows
    last = at(th);
    o.history.push_back(max_growth(*last, th, s));
    return o.history.back();
  };
  auto where = [](const KMax& m) {
    return std::isfinite(m.k) ? "max Re sigma " + fmt(m.growth) + " at k = " + fmt(m.k) : std::string("no converged mode");
  };
  // An angle decides the bracket only with a certified verdict: stable at every k tried, or a
  // certified growing mode at some k (or ill-posed). An unresolved angle decides nothing.
  auto side = [&](const KMax& m) {
    switch (m.verdict) {
      case Verdict::stable: return Side::stable;
      case Verdict::unstable: return Side::unstable;
      case Verdict::ill_posed: return Side::ill_posed;
      case Verdict::unresolved: break;
    }
    return Side::undecided;
  };
  auto undecided_words = [&](const KMax& m) {
    std::string n = "theta = " + fmt(m.theta, "%.6f") + " deg: " + std::to_string(m.count[3]) +
                    " unresolved point(s), no certified growing mode";
    if (std::isfinite(m.unresolved_growth))
      n += " (largest unresolved candidate Re sigma " + fmt(m.unresolved_growth) + " at k = " + fmt(m.unresolved_k) + ")";
    return n;
  };

  // The range ends where steady uniform flow (a base state) ends: below that angle, not at it.
  double lo = theta_lo, hi = theta_hi;
  KMax mhi;
  try {
    mhi = eval(hi);
  } catch (const io::NoSolution& e) {
    double ok = lo, bad = hi;
    try {
      (void)at(lo);
    } catch (const io::NoSolution&) {
      throw io::NoSolution("onset: no steady state at either end of [" + fmt(lo) + ", " + fmt(hi) + "] deg: " + e.what());
    }
    while (bad - ok > s.theta_tol / 4) {
      const double mid = (ok + bad) / 2;
      try {
        (void)at(mid);
        ok = mid;
      } catch (const io::NoSolution&) {
        bad = mid;
      }
    }
    o.steady_end = bad, o.steady_last = ok;
    hi = ok;
    o.notes.push_back("no steady uniform flow above " + fmt(ok, "%.6f") + " deg (none at " + fmt(bad, "%.6f") +
                      " deg): the search range is capped there");
    mhi = eval(hi);
  }
  const Side shi0 = side(mhi);
  const KMax mlo = eval(lo);
  const Side slo = side(mlo);
  if (slo == Side::unstable)
    throw io::NoSolution("onset: unstable already at theta = " + fmt(lo) + " deg (" + where(mlo) +
                         "): the onset lies below the range");
  if (slo == Side::ill_posed)
    throw io::NoSolution("onset: ill-posed already at theta = " + fmt(lo) + " deg (k = " + fmt(mlo.ill_posed_k) +
                         "): the range holds no stable angle");
  if (slo == Side::undecided)
    throw io::NoSolution("onset: the stable end cannot be certified: " + undecided_words(mlo) +
                         " (raise -onset_max_degree, or move -onset_theta_min)");
  double gl = mlo.growth;
  if (shi0 == Side::stable)
    throw io::NoSolution("onset: no onset in [" + fmt(lo) + ", " + fmt(hi) + "] deg: stable at both ends (at " +
                         fmt(hi) + " deg " + where(mhi) + ")");
  Side shi0u = shi0;
  if (shi0 == Side::undecided) {
    // The top of the range decides nothing (near the end of steady flow Φ(I_θ) → 0 and every mode is
    // ill-conditioned): step down, 0.01° at first and three times further each time, to the first
    // angle that certifies a sign. A certified growing mode there is the unstable end; a stable one
    // leaves no certified crossing in the range.
    const std::string top = undecided_words(mhi);
    for (double d = 0.01; hi - d > lo; d *= 3) {
      const KMax m = eval(hi - d);
      const Side x = side(m);
      if (x == Side::undecided) continue;
      if (x == Side::stable)
        throw io::NoSolution("onset: no certified onset in [" + fmt(lo) + ", " + fmt(hi) + "] deg: stable at " +
                             fmt(hi - d, "%.6f") + " deg, undecided above (" + top + ")");
      o.notes.push_back("the top of the range decides nothing (" + top + "): the unstable end is " +
                        fmt(hi - d, "%.6f") + " deg, the first angle below it with a certified sign");
      hi -= d, mhi = m, shi0u = x;
      break;
    }
    if (shi0u == Side::undecided)
      throw io::NoSolution("onset: the unstable end cannot be certified: " + top + ", nor at any angle tried below it");
  }
  Side shi = shi0u;
  double gh = mhi.growth, ill_k = mhi.ill_posed_k;
  auto unstable_side = [](Side x) { return x == Side::unstable || x == Side::ill_posed; };
  auto take_lo = [&](double t, const KMax& m) { lo = t, gl = m.growth; };
  auto take_hi = [&](double t, const KMax& m, Side x) { hi = t, gh = m.growth, shi = x, ill_k = m.ill_posed_k; };

  // Illinois false position on g(θ) while both ends carry a growth rate of the right sign,
  // bisection on the verdict otherwise. wl, wh: the Illinois weights of a retained end.
  double wl = 1, wh = 1;
  int kept = 0;  // +1: hi was replaced last, −1: lo
  while (hi - lo > s.theta_tol) {
    const bool secant = shi == Side::unstable && gl < 0 && gh > 0 && std::isfinite(gl) && std::isfinite(gh);
    double t = secant ? hi - wh * gh * (hi - lo) / (wh * gh - wl * gl) : (lo + hi) / 2;
    // A step of at least tol/2 from either end: the bracket then closes to tol next time.
    t = std::clamp(t, lo + s.theta_tol / 2, hi - s.theta_tol / 2);
    const KMax m = eval(t);
    const Side st = side(m);
    if (st == Side::undecided) {
      // t lies where no sign is certain (at the neutral angle itself the growth rate is 0 within its
      // error): try half a tolerance either side; what certifies narrows the bracket.
      const double tm = std::max(lo + s.theta_tol / 4, t - s.theta_tol / 2),
                   tp = std::min(hi - s.theta_tol / 4, t + s.theta_tol / 2);
      const KMax mm = eval(tm);
      const Side sm = side(mm);
      if (sm == Side::stable) take_lo(tm, mm), wl = 1;
      const KMax mp = eval(tp);
      const Side sp = side(mp);
      if (unstable_side(sp)) take_hi(tp, mp, sp), wh = 1;
      if (sm != Side::stable && !unstable_side(sp)) {
        // Nothing certifies either side of t: an undecided zone. Its edges are found by bisection
        // from the certified ends (stable below, unstable above), so the bracket hugs the zone; it is
        // certified at both ends but not narrowed to the tolerance. An undecided midpoint moves the
        // end on the zone's side: b on the lower edge, a on the upper.
        auto edge = [&](double a, double b, bool lower) {
          while (b - a > s.theta_tol / 2) {
            const double mid = (a + b) / 2;
            const KMax mb = eval(mid);
            const Side sb = side(mb);
            if (sb == Side::stable)
              a = mid, take_lo(mid, mb);
            else if (unstable_side(sb))
              b = mid, take_hi(mid, mb, sb);
            else
              (lower ? b : a) = mid;
          }
        };
        edge(lo, tm, true);
        edge(std::max(tp, lo), hi, false);
        if (hi - lo > s.theta_tol) {
          o.certified = false;
          o.notes.push_back("the bracket could not be narrowed below " + fmt(hi - lo, "%.2e") + " deg: " + undecided_words(m) +
                            "; likewise at " + fmt(tm, "%.6f") + " and " + fmt(tp, "%.6f") +
                            " deg, and the bracket's ends were moved to the edges of that undecided zone");
        }
        break;
      }
      kept = 0;
      continue;
    }
    if (st == Side::stable) {
      take_lo(t, m), wl = 1;
      if (kept == -1) wh /= 2;
      kept = -1;
    } else {
      take_hi(t, m, st), wh = 1;
      if (kept == +1) wl /= 2;
      kept = +1;
    }
  }
  o.lo = lo, o.hi = hi;
  if (shi == Side::ill_posed)
    throw io::NoSolution("onset: ill-posed before unstable: ill-posed from theta = " + fmt(hi, "%.6f") + " deg (k = " +
                         fmt(ill_k) + "), stable at " + fmt(lo, "%.6f") + " deg");
  o.theta_c = gl < 0 && gh > 0 && std::isfinite(gl) ? lo - gl * (hi - lo) / (gh - gl) : (lo + hi) / 2;
  o.at_c = eval(o.theta_c);
  o.k_c = o.at_c.k;
  const FlatRange fr = flat_range(*last, o.at_c, s);
  o.k_lo = fr.lo, o.k_hi = fr.hi, o.lo_open = fr.lo_open, o.hi_open = fr.hi_open;
  if (o.at_c.verdict == Verdict::unresolved)
    o.notes.push_back("the verdict at theta_c is unresolved (" + std::to_string(o.at_c.count[3]) + " point(s))");
  return o;
}

Quantised quantise(const Dispersion& d, double k_c, double width, int span) {
  Quantised q;
  const double dk = 2 * M_PI / width;
  q.n_nearest = std::max(1, static_cast<int>(std::lround(k_c / dk)));
  for (int n = std::max(1, q.n_nearest - span); n <= q.n_nearest + span; ++n) {
    q.n.push_back(n);
    q.points.push_back(d.at(0.0, n * dk));
    const double g = growth_of(q.points.back());
    if (g > kNone && (q.n_first == 0 || g > q.growth_first)) q.n_first = n, q.growth_first = g;
  }
  return q;
}

RankedPoint ranked(const Dispersion& d, double theta, double k, int ranks) {
  RankedPoint r;
  r.theta = theta, r.k = k;
  std::vector<Spectrum> levels;  // the last is the spectrum at p.degree: no second QZ
  const Point p = d.at(0.0, k, &levels);
  if (!usable(p) || levels.empty() || levels.back().degree != p.degree) return r;
  r.usable = true, r.degree = p.degree, r.leading = p.sigma.real();
  const Spectrum& sp = levels.back();
  const double tol = 1e-8 * std::max(1.0, std::abs(p.sigma));
  for (const auto& e : sp.eig) {  // rightmost first
    if (e.cls != Class::physical || e.sigma.imag() < -tol) continue;
    const int f = e.sigma.imag() > tol ? 1 : 0;
    auto& list = r.family[f];
    if (static_cast<int>(list.size()) >= ranks) continue;
    bool seen = false;
    for (const cplx c : list) seen = seen || std::abs(c - e.sigma) <= tol;
    if (!seen) list.push_back(f == 0 ? cplx(e.sigma.real(), 0.0) : e.sigma);
  }
  return r;
}

ModeLocation locate_rank(const Dispersion& d, const RankedPoint& p, int family, int rank, double surface_depth) {
  const auto& list = p.family[family];
  if (rank < 1 || rank > static_cast<int>(list.size())) throw std::invalid_argument("locate_rank: no such rank");
  Point pt;
  pt.kx = 0.0, pt.ky = p.k, pt.sigma = list[rank - 1], pt.degree = p.degree;
  return locate_point(d, pt, surface_depth);
}

ModeLocation locate_point(const Dispersion& d, const Point& p, double surface_depth) {
  const Eigenpair e = d.mode(p);
  return locate(*d.level_of(p).model, e.q, surface_depth);
}

Branches find_branches(const DispersionAt& at, double theta_lo, double theta_hi, const BranchSettings& b) {
  Branches out;
  const int nk = std::max(2, b.k_grid), na = std::max(2, b.angles), J = std::max(1, b.ranks);
  std::vector<double> ks(nk);
  for (int i = 0; i < nk; ++i) ks[i] = std::exp(std::log(b.k_min) + (std::log(b.k_max) - std::log(b.k_min)) * i / (nk - 1));
  auto growth = [](const std::vector<RankedPoint>& row, int f, int j, int* arg) {
    double g = kNone;
    for (int i = 0; i < static_cast<int>(row.size()); ++i) {
      const auto& l = row[i].family[f];
      if (static_cast<int>(l.size()) > j && l[j].real() > g) g = l[j].real(), *arg = i;
    }
    return g;
  };
  auto scan = [&](double th, std::shared_ptr<const Dispersion>* dk) {
    const auto d = at(th);
    std::vector<RankedPoint> row;
    for (double k : ks) row.push_back(ranked(*d, th, k, J));
    if (dk) *dk = d;
    return row;
  };
  std::vector<double> th;
  std::vector<std::vector<RankedPoint>> rows;
  for (int a = 0; a < na; ++a) {
    const double t = theta_lo + (theta_hi - theta_lo) * a / (na - 1);
    try {
      rows.push_back(scan(t, nullptr));
    } catch (const io::NoSolution&) {
      break;  // no steady flow from here up: the scan ends
    }
    th.push_back(t);
    out.map.insert(out.map.end(), rows.back().begin(), rows.back().end());
    int bands = 0;
    bool in = false;
    for (const auto& r : rows.back()) {
      const bool up = r.usable && r.leading > 0;
      bands += up && !in;
      in = up;
    }
    out.bands.push_back(bands), out.band_theta.push_back(t);
  }
  const int na_done = static_cast<int>(rows.size());
  for (int f = 0; f < 2; ++f)
    for (int j = 0; j < J; ++j) {
      int arg = -1, a = 1;
      while (a < na_done && !(growth(rows[a], f, j, &arg) > 0 && !(growth(rows[a - 1], f, j, &arg) > 0))) ++a;
      if (a >= na_done) continue;
      double lo = th[a - 1], hi = th[a];
      double glo = growth(rows[a - 1], f, j, &arg);
      std::vector<RankedPoint> row_hi = rows[a];
      std::shared_ptr<const Dispersion> d_hi;
      for (int it = 0; it < b.steps; ++it) {
        const double mid = (lo + hi) / 2;
        std::shared_ptr<const Dispersion> dm;
        auto row = scan(mid, &dm);
        const double g = growth(row, f, j, &arg);
        if (g > 0)
          hi = mid, row_hi = std::move(row), d_hi = dm;
        else
          lo = mid, glo = g;
      }
      if (!d_hi) d_hi = at(hi);
      const double ghi = growth(row_hi, f, j, &arg);
      BranchCrossing c;
      c.oscillatory = f == 1, c.rank = j + 1, c.lo = lo, c.hi = hi;
      c.theta_c = std::isfinite(glo) && glo < 0 ? lo - glo * (hi - lo) / (ghi - glo) : hi;
      const RankedPoint& best = row_hi[arg];
      const cplx sg = best.family[f][j];
      c.k_c = best.k, c.growth = sg.real(), c.frequency = sg.imag(), c.degree = best.degree;
      c.at_edge = arg == 0 || arg == nk - 1;
      try {
        c.where = locate_rank(*d_hi, best, f, j + 1, b.surface_depth);
      } catch (const std::exception&) {
        // no eigenvector: the location stays NaN
      }
      out.crossings.push_back(c);
    }
  std::sort(out.crossings.begin(), out.crossings.end(),
            [](const BranchCrossing& x, const BranchCrossing& y) { return x.theta_c < y.theta_c; });
  return out;
}

Oblique oblique(const Dispersion& d, double ky, double growth, const std::vector<double>& kx) {
  Oblique o;
  for (double x : kx) {
    if (x == 0.0) continue;
    for (double y : {0.0, ky}) {
      o.points.push_back(d.at(x, y));
      o.criterion.push_back(d.local_criterion(x, y));
      o.frozen_ill_posed = o.frozen_ill_posed || o.criterion.back() == Criterion::ill_posed;
    }
  }
  const Summary sm = summarise(o.points);
  o.verdict = sm.verdict;
  for (int i = 0; i < static_cast<int>(o.points.size()); ++i)
    if (usable(o.points[i]) && (o.fastest < 0 || o.points[i].sigma.real() > o.points[o.fastest].sigma.real())) o.fastest = i;
  o.beaten = o.verdict == Verdict::ill_posed || o.frozen_ill_posed ||
             (o.fastest >= 0 && o.points[o.fastest].sigma.real() > growth);
  return o;
}

}  // namespace stripes::stability
