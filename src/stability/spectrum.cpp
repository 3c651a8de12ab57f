#include "stripes/stability/spectrum.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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

Spectrum classify(const Finite& fine, const Finite& other, const Band& band, const ClassifySettings& s) {
  Spectrum sp;
  sp.band = band;
  sp.check = other.sigma;
  auto right = [](cplx a, cplx b) { return a.real() > b.real() || (a.real() == b.real() && a.imag() > b.imag()); };
  std::sort(sp.check.begin(), sp.check.end(), right);
  std::vector<cplx> f = fine.sigma;
  std::sort(f.begin(), f.end(), right);
  sp.infinite = fine.size - static_cast<int>(f.size());
  double band_scale = s.rate_scale;
  for (const cplx c : band.curve) band_scale = std::max(band_scale, std::abs(c - band.curve.back()));
  for (std::size_t i = 0; i < f.size(); ++i) {
    Eigen1 e;
    e.sigma = f[i];
    e.drift = std::numeric_limits<double>::infinity();
    for (const cplx c : sp.check)
      if (std::abs(c - f[i]) < e.drift) {
        e.drift = std::abs(c - f[i]);
        e.partner = c;
      }
    e.spacing = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < f.size(); ++j)
      if (j != i) e.spacing = std::min(e.spacing, std::abs(f[j] - f[i]));
    const bool agrees = e.drift <= s.agree_tol * std::max(std::abs(f[i]), s.rate_scale);
    const bool isolated = e.drift <= s.drift_tol * e.spacing;
    if (agrees && isolated)
      e.cls = Class::physical;
    // Never right of the band's own maximum here (the band edge: second pass below).
    else if (band.present() && f[i].real() <= band.re_max && band.distance(f[i]) <= s.band_tol * band_scale)
      e.cls = Class::continuum;
    else
      e.cls = Class::unresolved;
    sp.eig.push_back(e);
  }
  // The discretised band edge at the free surface (λ → 0) puts one unconverged eigenvalue slightly
  // right of the band's maximum, at about the distance of the first continuum eigenvalue left of
  // it, shrinking like n⁻² (measured, C, Φ = 0.65 − 0.3 I, 27°, k = 8: +6.1e-3, 4.4e-3, 3.2e-3, 2.1e-3,
  // 1.5e-3, 9.6e-4, 6.4e-4 at degrees 32 … 120, mirroring −7.6e-3 … −5.5e-4). It is continuum when
  // within twice that gap of the band (in the complex plane: it is real at k_x = 0, as the band is;
  // a growing oscillatory mode beside the edge is not it) and moving towards the band as the degree
  // grows; the gap shrinks with the degree, so an eigenvalue of fixed positive growth is never absorbed.
  if (band.present()) {
    double edge = -std::numeric_limits<double>::infinity();
    for (const auto& e : sp.eig)
      if (e.cls == Class::continuum) edge = std::max(edge, e.sigma.real());
    const double gap = band.re_max - edge;
    if (std::isfinite(gap) && gap > 0)
      for (auto& e : sp.eig)
        if (e.cls == Class::unresolved && e.sigma.real() > band.re_max && e.sigma.real() <= band.re_max + 2 * gap &&
            e.partner.real() > e.sigma.real() && band.distance(e.sigma) <= 2 * gap)
          e.cls = Class::continuum;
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
