#include "stripes/cg/stripes.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>

namespace stripes::cg {

namespace {

constexpr double kPi = 3.14159265358979323846;

// c_n = 2/ny sum f_j e^{-2 pi i n j / ny}: f = Re(c_n e^{2 pi i n j/ny}) for a pure mode n
std::complex<double> coefficient(const double* f, int ny, int n) {
  std::complex<double> c = 0;
  for (int j = 0; j < ny; ++j) c += f[j] * std::polar(1.0, -2.0 * kPi * n * j / ny);
  return c * (2.0 / ny);
}

// amplitudes of modes 1..n_max per block, and the noise rms of n_max+1..3 n_max (below Nyquist)
FieldModes modes_of(const std::vector<double>& f, int blocks, int ny, int n_max) {
  FieldModes m;
  m.amplitude.resize(static_cast<std::size_t>(blocks) * n_max);
  m.noise.resize(blocks);
  m.mean.assign(blocks, 0.0);
  const int top = std::min(3 * n_max, (ny - 1) / 2);
  for (int b = 0; b < blocks; ++b) {
    const double* row = f.data() + static_cast<std::size_t>(b) * ny;
    for (int j = 0; j < ny; ++j) m.mean[b] += row[j] / ny;
    for (int n = 1; n <= n_max; ++n) m.amplitude[b * n_max + n - 1] = mode_amplitude(row, ny, n);
    double s = 0;
    int c = 0;
    for (int n = n_max + 1; n <= top; ++n, ++c) s += std::norm(coefficient(row, ny, n));
    m.noise[b] = c ? std::sqrt(s / c) : 0.0;
  }
  return m;
}

// mean over the given blocks of a blocks x ny field
std::vector<double> mean_rows(const std::vector<double>& f, int ny, const std::vector<int>& rows) {
  std::vector<double> m(ny, 0.0);
  for (int b : rows)
    for (int j = 0; j < ny; ++j) m[j] += f[static_cast<std::size_t>(b) * ny + j] / rows.size();
  return m;
}

// correlation over y of the parts of two profiles in modes 1..n_max (Parseval on the coefficients)
double mode_correlation(const std::vector<double>& a, const std::vector<double>& b, int n_max) {
  const int ny = static_cast<int>(a.size());
  double ab = 0, aa = 0, bb = 0;
  for (int n = 1; n <= n_max && 2 * n < ny; ++n) {
    const auto ca = coefficient(a.data(), ny, n), cb = coefficient(b.data(), ny, n);
    ab += std::real(ca * std::conj(cb)), aa += std::norm(ca), bb += std::norm(cb);
  }
  return aa > 0 && bb > 0 ? ab / std::sqrt(aa * bb) : 0.0;
}

}  // namespace

double mode_amplitude(const double* f, int ny, int n) { return std::abs(coefficient(f, ny, n)); }

StripeProfiles stripe_profiles(const Accumulator& a, double t_first, const StripeSpec& s) {
  const Grid& g = a.grid();
  if (g.coords != Grid::Coords::yz) throw std::invalid_argument("stripes: the coarse-graining is not on a y-z grid");
  if (!(s.surface_fraction > 0 && s.surface_fraction < 1)) throw std::invalid_argument("stripes: surface fraction not in (0, 1)");
  StripeProfiles p;
  p.blocks = static_cast<int>(a.block_sums().size());
  p.ny = g.ny, p.ly = g.ly;
  for (int j = 0; j < g.ny; ++j) p.y.push_back(g.y(j));
  const std::size_t n = static_cast<std::size_t>(p.blocks) * g.ny;
  p.h.resize(n), p.u_s.resize(n), p.phi.resize(n), p.mass.resize(n);
  std::vector<double> rho(g.nz), px(g.nz);
  p.t = block_mid_times(a, t_first);
  for (int b = 0; b < p.blocks; ++b) {
    for (int j = 0; j < g.ny; ++j) {
      double top = 0, mass = 0;
      for (int k = 0; k < g.nz; ++k) {
        const CellSums c(a.block_sums()[b], g.cell(k, j), a.block_samples()[b], CellSums::Mean::quotient);
        rho[k] = c.density(), px[k] = c.momentum(0);
        top = std::max(top, rho[k]), mass += rho[k] * g.dz;
      }
      // surface: the crossing of the threshold above the highest node that reaches it
      const double thr = s.surface_fraction * top;
      int k = g.nz - 1;
      while (k > 0 && rho[k] < thr) --k;
      double zs = g.z(k);
      if (k + 1 < g.nz && rho[k] > rho[k + 1]) zs += g.dz * (rho[k] - thr) / (rho[k] - rho[k + 1]);
      // u_s: mass-weighted over the nodes within surface_depth below it (at least the node k)
      double m = 0, q = 0;
      for (int kk = k; kk >= 0 && (kk == k || g.z(kk) >= zs - s.surface_depth); --kk) m += rho[kk], q += px[kk];
      const std::size_t o = static_cast<std::size_t>(b) * g.ny + j;
      p.h[o] = zs - s.z_base;
      p.u_s[o] = m > 0 ? q / m : 0.0;
      p.mass[o] = mass;
      p.phi[o] = p.h[o] > 0 ? mass / p.h[o] : 0.0;
    }
  }
  return p;
}

RateFit fit_growth(const std::vector<double>& t, const std::vector<double>& a, double t_from, double t_to) {
  std::vector<double> x, y;
  for (std::size_t i = 0; i < t.size() && i < a.size(); ++i)
    if (t[i] >= t_from && t[i] <= t_to && a[i] > 0) x.push_back(t[i]), y.push_back(std::log(a[i]));
  RateFit r;
  r.points = static_cast<int>(x.size());
  if (r.points < 2) return r;
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) mx += x[i] / x.size(), my += y[i] / x.size();
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) sxx += (x[i] - mx) * (x[i] - mx), sxy += (x[i] - mx) * (y[i] - my);
  if (!(sxx > 0)) return r;
  r.rate = sxy / sxx;
  if (r.points < 3) return r;
  double rss = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double e = y[i] - my - r.rate * (x[i] - mx);
    rss += e * e;
  }
  r.err = std::sqrt(rss / (r.points - 2) / sxx);
  return r;
}

StripeResult analyse_stripes(const StripeProfiles& p, const StripeSpec& s) {
  if (s.n_max < 1 || 2 * s.n_max >= p.ny) throw std::invalid_argument("stripes: n_max must be in 1 .. ny/2 - 1");
  StripeResult r;
  for (int b = 0; b < p.blocks; ++b)
    if (p.t[b] >= s.t_from && p.t[b] <= s.t_to) r.window.push_back(b);
  if (r.window.empty()) throw std::invalid_argument("stripes: no time block inside the fit window");
  r.h = modes_of(p.h, p.blocks, p.ny, s.n_max);
  r.u_s = modes_of(p.u_s, p.blocks, p.ny, s.n_max);
  r.phi = modes_of(p.phi, p.blocks, p.ny, s.n_max);
  for (FieldModes* f : {&r.h, &r.u_s, &r.phi})
    for (int n = 1; n <= s.n_max; ++n) {
      std::vector<double> a(p.blocks), rel(p.blocks);
      for (int b = 0; b < p.blocks; ++b)
        a[b] = f->amplitude[b * s.n_max + n - 1], rel[b] = a[b] / std::fabs(f->mean[b]);
      f->growth.push_back(fit_growth(p.t, rel, s.t_from, s.t_to));
      f->growth_abs.push_back(fit_growth(p.t, a, s.t_from, s.t_to));
    }
  const int nl = std::min<int>(std::max(1, s.last_blocks), static_cast<int>(r.window.size()));
  const std::vector<int> last(r.window.end() - nl, r.window.end());
  double best = -1;
  for (int n = 1; n <= s.n_max; ++n) {
    double a = 0;
    for (int b : last) a += r.u_s.amplitude[b * s.n_max + n - 1] / nl;
    if (a > best) best = a, r.dominant_n = n;
  }
  r.amplitude = best;
  for (int b : last) r.noise += r.u_s.noise[b] / nl;
  const std::vector<double> h = mean_rows(p.h, p.ny, last), u = mean_rows(p.u_s, p.ny, last),
                            phi = mean_rows(p.phi, p.ny, last);
  for (int j = 0; j < p.ny; ++j) r.h_mean += h[j] / p.ny, r.u_mean += u[j] / p.ny, r.phi_mean += phi[j] / p.ny;
  r.lambda = p.ly / r.dominant_n;
  r.lambda_over_h = r.h_mean > 0 ? r.lambda / r.h_mean : 0.0;
  r.growth = r.u_s.growth[r.dominant_n - 1];
  r.growth_abs = r.u_s.growth_abs[r.dominant_n - 1];
  r.above_noise = r.amplitude > s.noise_factor * r.noise;
  r.modulation = r.u_mean != 0 ? r.amplitude / std::fabs(r.u_mean) : 0.0;
  r.seen = r.above_noise && r.modulation >= s.min_modulation;
  r.corr_u_h = mode_correlation(u, h, s.n_max);
  r.corr_u_phi = mode_correlation(u, phi, s.n_max);
  // a correlation says something only well away from zero
  constexpr double sign = 0.3;
  if (!r.seen) r.regime = "none";
  else if (r.corr_u_h > sign && r.corr_u_phi > sign) r.regime = "dense";
  else if (r.corr_u_h < -sign) r.regime = "dilute";
  else if (r.corr_u_h > sign) r.regime = "high";
  else r.regime = "mixed";
  return r;
}

Trend trend(const std::vector<double>& t, const std::vector<double>& y, double t_from, double t_to) {
  double n = 0, mt = 0, my = 0, lo = 1e300, hi = -1e300;
  for (std::size_t i = 0; i < t.size() && i < y.size(); ++i)
    if (t[i] >= t_from && t[i] <= t_to) n += 1, mt += t[i], my += y[i], lo = std::min(lo, t[i]), hi = std::max(hi, t[i]);
  if (n < 3) throw std::invalid_argument("stripes: fewer than three series samples in the window");
  mt /= n, my /= n;
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < t.size() && i < y.size(); ++i)
    if (t[i] >= t_from && t[i] <= t_to) sxx += (t[i] - mt) * (t[i] - mt), sxy += (t[i] - mt) * (y[i] - my);
  const double slope = sxy / sxx;
  double rss = 0;
  for (std::size_t i = 0; i < t.size() && i < y.size(); ++i)
    if (t[i] >= t_from && t[i] <= t_to) {
      const double r = y[i] - my - slope * (t[i] - mt);
      rss += r * r;
    }
  Trend tr;
  tr.change = slope * (hi - lo);
  tr.error = std::sqrt(rss / (n - 2) / sxx) * (hi - lo);
  tr.mean = my;
  return tr;
}

namespace {

// The velocity's trend relative to its mean, and the state it says against ±tolerance.
std::string velocity_state(const Trend& tr, double tolerance, double& relative_change) {
  relative_change = tr.mean != 0 ? tr.change / std::fabs(tr.mean) : 0.0;
  return relative_change > tolerance ? "accelerating" : relative_change < -tolerance ? "decelerating" : "steady";
}

}  // namespace

std::string flow_state(const std::vector<double>& t, const std::vector<double>& u, double t_from, double t_to,
                       double tolerance, double* relative_change) {
  double rel = 0;
  const std::string state = velocity_state(trend(t, u, t_from, t_to), tolerance, rel);
  if (relative_change) *relative_change = rel;
  return state;
}

FlowVerdict classify_flow(const std::vector<double>& t, const std::vector<double>& u, const std::vector<BulkSeries>& bulk,
                          double t_end, const FlowRule& rule) {
  const double from = t_end - rule.window;
  if (t.empty() || t.front() > from)
    throw std::invalid_argument("flow state: the series does not cover the window [" + std::to_string(from) + ", " +
                                std::to_string(t_end) + "]");
  FlowVerdict v;
  const Trend tu = trend(t, u, from, t_end);
  v.state = velocity_state(tu, rule.tolerance, v.relative_change);
  v.mean_velocity = tu.mean;
  for (const auto& b : bulk) v.bulk.push_back(trend(b.t, b.value, from, t_end));
  if (v.mean_velocity < rule.arrest_velocity) {
    v.state = "arrested";
    return v;
  }
  if (v.state != "steady") return v;
  for (std::size_t i = 0; i < bulk.size(); ++i)
    if (std::fabs(v.bulk[i].change) > rule.trend_sigmas * v.bulk[i].error)
      v.trending += (v.trending.empty() ? "" : ",") + bulk[i].name;
  if (!v.trending.empty()) v.state = "unsteady";
  return v;
}

}  // namespace stripes::cg
