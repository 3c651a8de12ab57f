#include "stripes/stability/spectrum.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>
#include <utility>

#include "stripes/rheology/wellposed.hpp"
#include "stripes/stability/solvers.hpp"

namespace stripes::stability {

std::string class_name(Class c) {
  switch (c) {
    case Class::physical: return "physical";
    case Class::continuum: return "continuum";
    case Class::unresolved: return "unresolved";
    case Class::infinite: return "infinite";
  }
  return "?";
}

namespace {
double segment_distance(cplx p, cplx a, cplx b) {
  const cplx ab = b - a;
  const double len2 = std::norm(ab);
  double t = len2 > 0 ? ((p - a) * std::conj(ab)).real() / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::abs(p - (a + t * ab));
}
}  // namespace

double Band::distance(cplx sigma) const {
  if (curve.empty()) return std::numeric_limits<double>::infinity();
  double d = std::abs(sigma - curve.front());
  for (std::size_t i = 1; i < curve.size(); ++i) d = std::min(d, segment_distance(sigma, curve[i - 1], curve[i]));
  return d;
}

Band continuum_band(const model::ColumnModel& m, const Eigen::VectorXd& q0, double kx) {
  Band b;
  const auto& ph = m.physics();
  if (ph.kind != model::Kind::compressible) return b;
  const auto& col = m.column();
  const auto& L = m.layout();
  // A fine z-grid, base to surface; the flux polynomials are extrapolated to both ends.
  constexpr int kSamples = 401;
  Eigen::VectorXd z(kSamples);
  for (int i = 0; i < kSamples; ++i) z(i) = col.depth() * i / (kSamples - 1.0);
  const Eigen::MatrixXd Ff = col.flux_interpolation(z), Fn = col.node_interpolation(z);
  const Eigen::VectorXd P = Ff * m.pressure_flux(q0), phi = Ff * m.phi_flux(q0),
                        I = Ff * m.inertial_number_flux(q0), U = Fn * q0.segment(L.vel(0, 0), L.nn);
  const auto& mu = *ph.friction;
  const auto& Phi = *ph.dilatancy;
  b.re_min = std::numeric_limits<double>::infinity();
  b.re_max = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < kSamples; ++i) {
    const double Ii = std::max(I(i), 1e-12);
    // γ̇/I = sqrt(P + P₀): with P₀ > 0 the band stops short of 0 at the surface.
    const double conf = i == kSamples - 1 || P(i) <= 0 ? ph.p_min : P(i) + ph.p_min;
    const double lam = conf <= 0 ? 0.0
                                 : phi(i) * rheology::nu(mu, Ii) * std::sqrt(conf) /
                                       (Phi.dphi(Ii) * (4.0 / 3.0 * mu.mu(Ii) + ph.mu_b));
    b.curve.emplace_back(lam, -kx * U(i));
    b.re_min = std::min(b.re_min, lam);
    b.re_max = std::max(b.re_max, lam);
  }
  return b;
}

int Spectrum::leading() const {
  for (std::size_t i = 0; i < eig.size(); ++i)
    if (eig[i].cls == Class::physical || eig[i].cls == Class::unresolved) return static_cast<int>(i);
  return -1;
}

double Spectrum::rightmost_re() const {
  const int i = leading();
  return i < 0 ? -std::numeric_limits<double>::infinity() : eig[i].sigma.real();
}

int Spectrum::rightmost_physical() const {
  for (std::size_t i = 0; i < eig.size(); ++i)
    if (eig[i].cls == Class::physical) return static_cast<int>(i);
  return -1;
}

double aitken_limit(double a, double b, double c) {
  const double d1 = b - a, d2 = c - b;
  if (!(d1 * d2 > 0) || !(std::abs(d2) < std::abs(d1))) return NAN;
  return c - d2 * d2 / (d2 - d1);
}

namespace {

// The element of v nearest to x (NaN and +inf when v is empty).
std::pair<cplx, double> nearest(const std::vector<cplx>& v, cplx x) {
  std::pair<cplx, double> best{cplx(NAN, NAN), std::numeric_limits<double>::infinity()};
  for (const cplx c : v)
    if (std::abs(c - x) < best.second) best = {c, std::abs(c - x)};
  return best;
}

// Distance from x to its nearest element of v other than x itself (second: to the second nearest).
double spacing_at(const std::vector<cplx>& v, cplx x, bool second = false) {
  const double inf = std::numeric_limits<double>::infinity();
  double d1 = inf, d2 = inf;
  bool skipped = false;
  for (const cplx c : v) {
    if (!skipped && c == x) {
      skipped = true;
      continue;
    }
    const double d = std::abs(c - x);
    if (d < d1) d2 = d1, d1 = d;
    else d2 = std::min(d2, d);
  }
  return second ? d2 : d1;
}

}  // namespace

Spectrum classify(const Finite& fine, const Finite& other, const Finite* older, const Band& band,
                  const ClassifySettings& s) {
  Spectrum sp;
  sp.band = band;
  sp.check = other.sigma;
  auto right = [](cplx a, cplx b) { return a.real() > b.real() || (a.real() == b.real() && a.imag() > b.imag()); };
  std::sort(sp.check.begin(), sp.check.end(), right);
  std::vector<cplx> f = fine.sigma;
  std::sort(f.begin(), f.end(), right);
  const std::vector<cplx> old = older ? older->sigma : std::vector<cplx>{};
  const bool three = !old.empty();
  sp.infinite = fine.size - static_cast<int>(f.size());
  double band_scale = s.rate_scale;
  for (const cplx c : band.curve) band_scale = std::max(band_scale, std::abs(c - band.curve.back()));
  const double inf = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < f.size(); ++i) {
    Eigen1 e;
    e.sigma = f[i];
    std::tie(e.partner, e.drift) = nearest(sp.check, f[i]);
    e.spacing = spacing_at(f, f[i]);
    double spacing_prev = inf;
    if (three && std::isfinite(e.drift)) {
      double d2 = inf;
      std::tie(e.partner2, d2) = nearest(old, e.partner);
      e.drift2 = d2;
      spacing_prev = spacing_at(sp.check, e.partner);
    }
    const double to_band = band.distance(f[i]);  // +inf without a band
    const bool agrees = e.drift <= s.agree_tol * std::max(std::abs(f[i]), s.rate_scale);
    const bool isolated = e.drift <= s.drift_tol * e.spacing;
    // The same eigenvalue at three resolutions: each step small against the spacing there. (Not
    // required to contract: at the round-off floor the steps stop shrinking; the error below is
    // then the larger step.)
    const bool converging = three && isolated && e.drift2 <= s.drift_tol * spacing_prev;
    if (agrees && isolated) {
      e.cls = Class::physical;
      e.converged = true;
      e.error = e.drift;
      sp.eig.push_back(e);
      continue;
    }
    // Isolated and converging: physical off the band (its steps small against the distance to it);
    // on the band too when the steps contract, since a member slides along the band by about its
    // spacing at every step (an eigenvalue embedded in the continuum: jop2006 C, k = 0.01, the
    // surface-height mode −2.6106e-3, drift 4.8e-7 then 9e-8 against spacings of 1e-3).
    // On the band the older step's isolation is judged against the second-nearest eigenvalue: members
    // slide past an embedded mode, and one passing close at one resolution must not hide it (the
    // example at degree 52: a member 3.5e-5 away).
    const bool off_band = e.drift <= s.drift_tol * to_band && e.drift2 <= s.drift_tol * band.distance(e.partner);
    const bool embedded = three && std::isfinite(e.drift2) && e.drift < e.drift2 && isolated &&
                          e.drift2 <= s.drift_tol * spacing_at(sp.check, e.partner, true);
    if ((converging && off_band) || embedded) {
      e.cls = Class::physical;
      const double r = e.drift / e.drift2;
      e.error = r < 1 ? e.drift * std::max(1.0, r / (1.0 - r)) : e.drift;
      sp.eig.push_back(e);
      continue;
    }
    e.error = three ? std::max(e.drift, e.drift2) : e.drift;
    e.cls = Class::unresolved;
    if (band.present() && !converging) {
      const double re = f[i].real();
      if (re <= band.re_max && to_band <= s.band_tol * band_scale) {
        // On the band. Far from Re σ = 0 a member can hide no growth, but an eigenvalue that barely
        // moves against its spacing and its distance from the band is no member (members slide
        // along the band by its local spacing): it stays a candidate, so that the reported mode is
        // the rightmost one (prl2009 C, k = 0.098: −0.02232 ± 0.02729i, drift 3e-7, 0.027 off the
        // real band). Near 0 a member moves along the band, while an under-resolved mode heading
        // right of the band's end would be a monotone, contracting sequence whose limit lies beyond it.
        if (re < -s.margin) {
          if (!(isolated && e.drift <= s.drift_tol * to_band)) e.cls = Class::continuum;
        } else if (three) {
          const double a = e.partner2.real(), b = e.partner.real(), c = re;
          const double lim = aitken_limit(a, b, c);
          const bool heads_out = c > b && std::isfinite(lim) && (c - b) <= 0.5 * (b - a) &&
                                 lim > band.re_max + 0.5 * (band.re_max - c);
          // and it slides: an eigenvalue that stays put (isolated: its step small against its spacing)
          // while the members around it move by theirs is embedded in the band, not of it: it stays a
          // candidate until its steps show it converging (above).
          const bool slides = !isolated;
          if (!heads_out && slides) e.cls = Class::continuum;
        }
      } else if (re > band.re_max && three) {
        // Right of the band's maximum: the discretised band edge (the free surface end, λ → 0) puts
        // an eigenvalue there that approaches the band like n^-2 … n^-3 (measured, C, Φ = 0.65 − 0.3 I,
        // 29.78°, k = 1.5: +6.3e-4, 3.4e-4, 1.7e-4, 8.1e-5, 3.9e-5 at degrees 52 … 134); a mode that is
        // still converging approaches a limit at a finite distance from it.
        const double da = band.distance(e.partner2), db = band.distance(e.partner), dc = to_band;
        const double lim = aitken_limit(da, db, dc);
        if (da > db && db > dc && std::isfinite(lim) && lim <= 0.5 * dc) e.cls = Class::continuum;
      }
    }
    sp.eig.push_back(e);
  }
  return sp;
}

double Finite::rightmost_re() const {
  double r = -std::numeric_limits<double>::infinity();
  for (const cplx e : sigma) r = std::max(r, e.real());
  return r;
}

double infinite_bound(const Operators& op, double infinite_factor) {
  return infinite_factor * op.A.cwiseAbs().rowwise().sum().maxCoeff() / std::max(op.B.cwiseAbs().maxCoeff(), 1e-300);
}

Finite finite_part(const std::vector<Eigenpair>& ev, int size, double bound) {
  Finite out;
  out.size = size;
  out.bound = bound;
  for (const auto& e : ev)
    if (std::isfinite(std::abs(e.sigma)) && std::abs(e.sigma) <= bound) out.sigma.push_back(e.sigma);
  return out;
}

Finite eigenvalues(const model::Tangent& t, double kx, double ky, double infinite_factor) {
  const Operators op = operators(t, kx, ky);
  return finite_part(solve_dense_qz(op, false), static_cast<int>(op.A.rows()), infinite_bound(op, infinite_factor));
}

}  // namespace stripes::stability
