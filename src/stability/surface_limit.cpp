// The short-wave limit of model C's surface layer (docs/model.md §15). The equations are written
// here by hand from docs/model.md §4.5 in the layer variables, so that they check the column's
// dual-number tangent rather than repeat it.
#include "stripes/stability/surface_limit.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "stripes/rheology/friction.hpp"

namespace stripes::stability {
namespace {

constexpr double kInfinite = 1e8;
constexpr double kZeroFloor = 1e-7;  // |s| below this is the discrete continuum edge s = 0

// Chebyshev–Gauss–Lobatto points x_j = −cos(π j / N), j = 0..N (x_0 = −1), and d/dx on them.
void chebyshev(int N, Eigen::VectorXd& x, Eigen::MatrixXd& D) {
  x.resize(N + 1);
  for (int j = 0; j <= N; ++j) x(j) = -std::cos(M_PI * j / N);
  D.setZero(N + 1, N + 1);
  auto c = [N](int j) { return (j == 0 || j == N) ? 2.0 : 1.0; };
  for (int i = 0; i <= N; ++i)
    for (int j = 0; j <= N; ++j)
      if (i != j) D(i, j) = c(i) / c(j) * (((i + j) % 2) ? -1.0 : 1.0) / (x(i) - x(j));
  for (int i = 0; i <= N; ++i) D(i, i) = -D.row(i).sum();
}

// The discrete half-line problem A q = s B q, q = (U_j, V_j, W_j, F_j for j = 0..n−1, E); node n
// (t = ∞) carries zero fields and is left out.
struct Discrete {
  int n = 0;
  Eigen::VectorXd t;
  Eigen::MatrixXd A, B;
};

Discrete discretise(const SurfaceLayerCoefficients& k, double eps, int n, double L) {
  if (n < 4) throw std::invalid_argument("surface limit: need at least 4 collocation points");
  if (!(L > 0)) throw std::invalid_argument("surface limit: map scale L must be positive");
  Eigen::VectorXd x;
  Eigen::MatrixXd Dx;
  chebyshev(n, x, Dx);
  Discrete d;
  d.n = n;
  d.t.resize(n);
  Eigen::VectorXd dxdt(n);
  for (int j = 0; j < n; ++j) {
    d.t(j) = L * (1 + x(j)) / (1 - x(j));
    dxdt(j) = (1 - x(j)) * (1 - x(j)) / (2 * L);
  }
  const Eigen::MatrixXd Dt = dxdt.asDiagonal() * Dx.topLeftCorner(n, n);  // d/dt, field zero at t = ∞
  const Eigen::MatrixXd D2 = Dt * Dt;
  const int N = 4 * n + 1, iU = 0, iV = n, iW = 2 * n, iF = 3 * n, iE = 4 * n;
  const double c = std::sqrt(k.phi * std::cos(k.theta));  // sqrt(a), P = a ζ
  const double I = k.I, mu = k.mu, mub = k.mu_b, st = std::sin(k.theta), ct = std::cos(k.theta);
  const Eigen::ArrayXd t = d.t.array(), t2 = t * t;

  // Scaled stresses at the nodes as rows over q (docs/model.md §15.2):
  //   p̂ = −(c/I) U_t − (2c²/(IΦ′)) t² F,   Ŝxz = μ p̂ + (c² μ′/Φ′) t² F,   Ŝyz = (μc/I)(t W − V_t/2),
  //   Ŝzz = −p̂ − (c/2I)(4μ/3 + μ_b) W_t + (c/I)(2μ/3 − μ_b) t V,
  //   Ŝyy = −p̂ − (c/I)(4μ/3 + μ_b) t V + (c/2I)(2μ/3 − μ_b) W_t.
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(n, N), Sxz, Syz = Eigen::MatrixXd::Zero(n, N), Szz, Syy;
  p.middleCols(iU, n) = -(c / I) * Dt;
  p.middleCols(iF, n).diagonal() = (-2 * c * c / (I * k.dphi) * t2).matrix();
  Sxz = mu * p;
  Sxz.middleCols(iF, n).diagonal() += (c * c * k.dmu / k.dphi * t2).matrix();
  Syz.middleCols(iW, n).diagonal() = (mu * c / I * t).matrix();
  Syz.middleCols(iV, n) = -(mu * c / (2 * I)) * Dt;
  Szz = -p;
  Szz.middleCols(iW, n) += -(c / (2 * I)) * (4 * mu / 3 + mub) * Dt;
  Szz.middleCols(iV, n).diagonal() += ((c / I) * (2 * mu / 3 - mub) * t).matrix();
  Syy = -p;
  Syy.middleCols(iV, n).diagonal() += (-(c / I) * (4 * mu / 3 + mub) * t).matrix();
  Syy.middleCols(iW, n) += (c / (2 * I)) * (2 * mu / 3 - mub) * Dt;
  // ∂_Z = (1/2t) ∂_t at interior nodes; the stresses vanish at t = ∞.
  const Eigen::MatrixXd dSxz = Dt * Sxz, dSyz = Dt * Syz, dSzz = Dt * Szz;

  // J q + s B q = 0 rows; A = −J.
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(N, N);
  d.B.setZero(N, N);
  for (int j = 1; j < n; ++j) {
    const double h = 1.0 / (2 * t(j));
    // x: ε Φ (s U + I c t W) = −(μ c t / I) U − ∂_Z Ŝxz + sinθ F
    J.row(iU + j) = -h * dSxz.row(j);
    J(iU + j, iU + j) += -(mu * c / I) * t(j);
    J(iU + j, iF + j) += st;
    J(iU + j, iW + j) += -eps * k.phi * I * c * t(j);
    d.B(iU + j, iU + j) = -eps * k.phi;
    // y: ε Φ s V = Ŝyy − ∂_Z Ŝyz
    J.row(iV + j) = Syy.row(j) - h * dSyz.row(j);
    d.B(iV + j, iV + j) = -eps * k.phi;
    // z: ε Φ s W = −Ŝyz − ∂_Z Ŝzz − cosθ F
    J.row(iW + j) = -Syz.row(j) - h * dSzz.row(j);
    J(iW + j, iF + j) += -ct;
    d.B(iW + j, iW + j) = -eps * k.phi;
    // mass: s F = Φ (V + W_Z)
    J(iF + j, iV + j) = -k.phi;
    J.block(iF + j, iW, 1, n) = -k.phi * h * Dt.row(j);
    d.B(iF + j, iF + j) = 1;
  }
  // Surface t = 0: traction on the deflected surface, mass with W_Z(0) = W_tt(0)/2 (W_t(0) = 0 follows
  // from the x and z traction rows, §15.2), kinematic s E = W(0).
  J.row(iU) = Sxz.row(0);
  J(iU, iE) = -k.phi * st;
  J.row(iV) = Syz.row(0);
  J.row(iW) = Szz.row(0);
  J(iW, iE) = k.phi * ct;
  J(iF, iV) = -k.phi;
  J.block(iF, iW, 1, n) += -k.phi * 0.5 * D2.row(0);
  d.B(iF, iF) = 1;
  J(iE, iW) = -1;
  d.B(iE, iE) = 1;
  d.A = -J;
  return d;
}

std::vector<std::complex<double>> sorted_finite(const Eigen::VectorXcd& ev) {
  std::vector<std::complex<double>> out;
  for (int i = 0; i < ev.size(); ++i)
    if (std::isfinite(ev(i).real()) && std::isfinite(ev(i).imag()) && std::abs(ev(i)) < kInfinite) out.push_back(ev(i));
  std::sort(out.begin(), out.end(), [](auto a, auto b) { return a.real() > b.real(); });
  return out;
}

// At ε = 0 the velocity rows carry no s: eliminate U, V, W and solve the standard problem on (F, E).
// K = A₂₂ − A₂₁ A₁₁⁻¹ A₁₂ with block 1 the momentum rows / velocity columns.
Eigen::MatrixXd reduced(const Discrete& d) {
  const int n = d.n, nv = 3 * n, ns = n + 1;
  const Eigen::MatrixXd A11 = d.A.topLeftCorner(nv, nv), A12 = d.A.topRightCorner(nv, ns);
  const Eigen::MatrixXd A21 = d.A.bottomLeftCorner(ns, nv), A22 = d.A.bottomRightCorner(ns, ns);
  return A22 - A21 * A11.partialPivLu().solve(A12);
}

// At ε > 0 the velocity rows carry ε s: the eigenvalue near `guess` as the fixed point of
// s ↦ the eigenvalue nearest s of K(s) = A₂₂ − A₂₁ (A₁₁ − s B₁₁)⁻¹ A₁₂ (a contraction of size O(ε)),
// which keeps the accuracy of the ε = 0 reduction (dense QZ on the full pencil loses digits to its
// many infinite eigenvalues).
std::complex<double> refined(const Discrete& d, std::complex<double> guess) {
  const int n = d.n, nv = 3 * n, ns = n + 1;
  using M = Eigen::MatrixXcd;
  const M A = d.A.cast<std::complex<double>>(), B = d.B.cast<std::complex<double>>();
  const M A11 = A.topLeftCorner(nv, nv), B11 = B.topLeftCorner(nv, nv), A12 = A.topRightCorner(nv, ns);
  const M A21 = A.bottomLeftCorner(ns, nv), A22 = A.bottomRightCorner(ns, ns);
  // F(s): the eigenvalue of K(s) nearest s; the root of g(s) = F(s) − s by secant steps.
  auto F = [&](std::complex<double> s) {
    const M K = A22 - A21 * (A11 - s * B11).partialPivLu().solve(A12);
    Eigen::ComplexEigenSolver<M> es(K, false);
    std::complex<double> best = s;
    double dist = INFINITY;
    for (int i = 0; i < es.eigenvalues().size(); ++i)
      if (std::abs(es.eigenvalues()(i) - s) < dist) dist = std::abs(es.eigenvalues()(i) - s), best = es.eigenvalues()(i);
    return best;
  };
  std::complex<double> x0 = guess, g0 = F(x0) - x0, x1 = x0 + g0, s = x1;
  for (int it = 0; it < 40; ++it) {
    const std::complex<double> g1 = F(x1) - x1;
    if (std::abs(g1) <= 1e-14 * std::max(1e-3, std::abs(x1)) || g1 == g0) {
      s = x1;
      break;
    }
    const std::complex<double> x2 = x1 - g1 * (x1 - x0) / (g1 - g0);
    x0 = x1, g0 = g1, x1 = x2, s = x2;
  }
  return s;
}

}  // namespace

namespace {

// The limit applies to model C with a degenerate surface only.
void require_degenerate_model_c(const model::Physics& ph) {
  if (ph.kind != model::Kind::compressible)
    throw std::invalid_argument("surface limit: model C only (N and I have no compaction, §12)");
  if (ph.p_min > 0)
    throw std::invalid_argument("surface limit: P0 > 0 removes the surface degeneracy; the k^-1/2 layer scaling does not apply");
}

SurfaceLayerCoefficients coefficients_at(const model::Physics& ph, double I) {
  SurfaceLayerCoefficients c;
  c.theta = ph.theta;
  c.I = I;
  c.mu = ph.friction->mu(I);
  c.dmu = ph.friction->dmu(I);
  c.phi = ph.dilatancy->phi(I);
  c.dphi = ph.dilatancy->dphi(I);
  c.mu_b = ph.mu_b;
  return c;
}

}  // namespace

SurfaceLayerCoefficients surface_layer_coefficients(const model::ColumnModel& m, const Eigen::VectorXd& q0) {
  const auto& ph = m.physics();
  require_degenerate_model_c(ph);
  const Eigen::VectorXd I = m.inertial_number_flux(q0), phi = m.phi_flux(q0);
  const double Im = I.mean(), phim = phi.mean();
  if ((I.array() - Im).abs().maxCoeff() > 1e-6 * Im || (phi.array() - phim).abs().maxCoeff() > 1e-6 * phim)
    throw std::invalid_argument("surface limit: the base state's I is not uniform");
  return coefficients_at(ph, Im);
}

SurfaceLayerCoefficients surface_layer_coefficients(const model::Physics& ph) {
  require_degenerate_model_c(ph);
  double I = NAN;
  for (const auto& r : rheology::solve_mu(*ph.friction, std::tan(ph.theta)))
    if (r.dmu > 0) {
      I = r.I;
      break;
    }
  if (!std::isfinite(I)) throw std::invalid_argument("surface limit: no rising root of mu(I) = tan(theta)");
  return coefficients_at(ph, I);
}

std::vector<std::complex<double>> half_line_eigenvalues(const SurfaceLayerCoefficients& c, double eps, int n, double L) {
  const Discrete d = discretise(c, eps, n, L);
  if (eps == 0) {
    Eigen::EigenSolver<Eigen::MatrixXd> es(reduced(d), false);
    return sorted_finite(es.eigenvalues());
  }
  Eigen::GeneralizedEigenSolver<Eigen::MatrixXd> ges(d.A, d.B, false);
  const Eigen::VectorXcd a = ges.alphas();
  const Eigen::VectorXd b = ges.betas();
  Eigen::VectorXcd ev(a.size());
  for (int i = 0; i < a.size(); ++i)
    ev(i) = std::abs(b(i)) > std::abs(a(i)) / kInfinite ? a(i) / b(i)
                                                         : std::complex<double>(std::numeric_limits<double>::infinity());
  return sorted_finite(ev);
}

std::complex<double> half_line_branch(const SurfaceLayerCoefficients& c, double eps, int n, double L,
                                      std::complex<double> guess) {
  return refined(discretise(c, eps, n, L), guess);
}

HalfLineMode half_line_mode(const SurfaceLayerCoefficients& c, double eps, int n, double L) {
  const Discrete d = discretise(c, eps, n, L);
  HalfLineMode m;
  m.t = d.t;
  Eigen::VectorXcd q;
  // The rightmost eigenvalue, then its null vector of A − s B by a full-pivot LU of the shifted pencil
  // (inverse iteration, two steps).
  const auto ev = half_line_eigenvalues(c, eps, n, L);
  if (ev.empty()) throw std::runtime_error("surface limit: no finite eigenvalue");
  m.s = ev.front();
  const Eigen::MatrixXcd Ac = d.A.cast<std::complex<double>>(), Bc = d.B.cast<std::complex<double>>();
  const Eigen::MatrixXcd shifted = Ac - (m.s * (1 + 1e-12)) * Bc;
  Eigen::PartialPivLU<Eigen::MatrixXcd> lu(shifted);
  q = Eigen::VectorXcd::Ones(d.A.rows());
  for (int it = 0; it < 3; ++it) {
    q = lu.solve(Bc * q);
    q /= q.cwiseAbs().maxCoeff();
  }
  m.U = q.segment(0, n);
  m.V = q.segment(n, n);
  m.W = q.segment(2 * n, n);
  m.F = q.segment(3 * n, n);
  m.E = q(4 * n);
  const double w = m.W.cwiseAbs().maxCoeff();
  if (w > 0) {
    m.U /= w;
    m.V /= w;
    m.W /= w;
    m.F /= w;
    m.E /= w;
  }
  return m;
}

SurfaceLimit surface_limit(const model::ColumnModel& m, const Eigen::VectorXd& q0, const SurfaceLimitSettings& st) {
  SurfaceLimit r;
  SurfaceLayerCoefficients c;
  try {
    c = surface_layer_coefficients(m, q0);
  } catch (const std::invalid_argument& e) {
    r.reason = std::string("not certified: ") + e.what();
    return r;
  }
  return surface_limit(c, st);
}

SurfaceLimit surface_limit(const SurfaceLayerCoefficients& c, const SurfaceLimitSettings& st) {
  SurfaceLimit r;
  const auto& deg = st.degrees;
  if (deg.size() < 2) throw std::invalid_argument("surface limit: need at least two degrees");
  std::vector<std::vector<std::complex<double>>> spectra;
  for (int n : deg) spectra.push_back(half_line_eigenvalues(c, 0.0, n, st.map_scale));
  // Isolated: off the continuum s <= 0 (real), and present at the two finest degrees to agree_tol.
  // (The discrete spectrum holds an exact s = 0, the surface value F(0): a floor keeps its round-off out.)
  auto off_continuum = [](std::complex<double> s) {
    return std::abs(s) > kZeroFloor && (s.real() > 0 || std::abs(s.imag()) > 1e-6 * std::abs(s));
  };
  auto tol = [&](std::complex<double> s) { return st.agree_tol * std::max(std::abs(s), 1e-3); };
  const auto& fine = spectra.back();
  const auto& prev = spectra[spectra.size() - 2];
  for (const auto& s : fine) {
    if (!off_continuum(s)) continue;
    double best = INFINITY;
    for (const auto& q : prev) best = std::min(best, std::abs(s - q));
    // Converged to agree_tol, or moving by less than 1/sign_factor of its size: its sign is certain (the
    // same rule as the column's verdicts, dispersion.hpp; near θ_∞ s₀ ~ 1e-4 converges to ~1e-8
    // only, far from 1e-9).
    if ((best < tol(s) || st.sign_factor * best < std::abs(s)) && (s.imag() >= 0)) r.isolated.push_back(s);
  }
  if (r.isolated.empty()) {
    r.sign = 0;
    std::ostringstream os;
    os << "not certified: no converged isolated limit eigenvalue off s <= 0 (the limit's continuous spectrum); "
       << "rightmost at n = " << deg.back() << ": " << (fine.empty() ? NAN : fine.front().real());
    r.reason = os.str();
    return r;
  }
  r.s0 = r.isolated.front();
  for (size_t i = 0; i < spectra.size(); ++i) {
    double best = INFINITY, val = NAN;
    for (const auto& q : spectra[i])
      if (std::abs(q - r.s0) < best) best = std::abs(q - r.s0), val = q.real();
    r.s0_by_degree.push_back(val);
  }
  r.s0_error = std::abs(r.s0_by_degree.back() - r.s0_by_degree[r.s0_by_degree.size() - 2]);
  if (deg.size() >= 3) {
    const size_t m = deg.size();
    const double e1 = std::abs(r.s0_by_degree[m - 3] - r.s0_by_degree[m - 1]);
    const double e2 = std::abs(r.s0_by_degree[m - 2] - r.s0_by_degree[m - 1]);
    if (e1 > 0 && e2 > 0) r.observed_order = std::log(e1 / e2) / std::log(double(deg[m - 2]) / deg[m - 3]);
  }
  // First correction: s(ε) for the branch of s₀, one-sided second-order difference at ε = h, 2h
  // (ε < 0 reverses the inertia and is not usable).
  auto branch_at = [&](double eps) { return half_line_branch(c, eps, deg.back(), st.map_scale, r.s0); };
  const double h = st.eps_fd;
  const auto s_h = branch_at(h), s_2h = branch_at(2 * h);
  r.s1 = (4 * s_h.real() - s_2h.real() - 3 * r.s0.real()) / (2 * h);
  r.sign = r.s0.real() > 0 ? 1 : -1;
  // k*: the first correction is margin |Re s₀| at k*; beyond, |s₁| k^{-2} < margin |Re s₀|.
  const double a0 = std::abs(r.s0.real());
  r.k_star = r.s1 == 0 ? 0.0 : std::sqrt(std::abs(r.s1) / (st.margin * a0));
  // Check the two-term expansion against the half-line solve at ε* = k*^{-2} and three smaller ε
  // (ε*/4^j): within a quarter of |s₀| and of s₀'s sign at each.
  const double eps_star = 1.0 / (r.k_star * r.k_star);
  bool expansion_ok = true;
  double worst = 0;
  for (int j = 0; j < 4; ++j) {
    const double e = eps_star * std::pow(0.25, j);
    const auto sj = branch_at(e);
    const double dev = std::abs(sj.real() - (r.s0.real() + r.s1 * e));
    worst = std::max(worst, dev);
    if (!(dev < 0.25 * a0) || ((sj.real() > 0) != (r.s0.real() > 0))) expansion_ok = false;
  }
  // The certificate is about the sign: s₀'s movement between the two finest degrees, times the
  // safety factor, must not reach 0 (its digits are reported as s0_error).
  const bool converged = r.s0_error <= tol(r.s0) || st.sign_factor * r.s0_error < std::abs(r.s0.real());
  std::ostringstream os;
  os.precision(6);
  os << "s0 = " << r.s0.real() << (r.s0.imag() != 0 ? " (complex)" : "") << " +- " << r.s0_error << ", s1 = " << r.s1
     << ", k* = " << r.k_star << " (largest |s - s0 - s1/k^2| on k*, 2k*, 4k*, 8k*: " << worst << ")";
  if (!converged)
    r.reason = "not certified: the sign of s0 is not certain (it moves by more than a tenth of itself); " + os.str();
  else if (!expansion_ok)
    r.reason = "not certified: the two-term expansion fails between k* and 8k*; " + os.str();
  else {
    r.certified = true;
    r.reason = std::string(r.sign > 0 ? "certified growing tail: " : "certified decaying tail: ") + os.str();
  }
  return r;
}

}  // namespace stripes::stability

namespace stripes::stability {

SurfaceLimitOnset surface_limit_onset(model::Physics ph, double theta_lo, double theta_hi, double tol,
                                      const SurfaceLimitSettings& st) {
  // Existence of a converged real s₀ > 0 at the two finest degrees (not the full certificate: near
  // θ_∞ s₀ → 0 and k* → ∞).
  const int n1 = st.degrees[st.degrees.size() - 2], n2 = st.degrees.back();
  auto s0_at = [&](double th) {
    ph.theta = th;
    const auto c = surface_layer_coefficients(ph);
    const auto a = half_line_eigenvalues(c, 0.0, n1, st.map_scale), b = half_line_eigenvalues(c, 0.0, n2, st.map_scale);
    const auto s = b.front();
    if (!(s.real() > kZeroFloor) || std::abs(s.imag()) > 1e-6 * std::abs(s)) return double(NAN);
    double best = INFINITY;
    for (const auto& q : a) best = std::min(best, std::abs(q - s));
    return best <= st.agree_tol * std::max(std::abs(s), 1e-3) || st.sign_factor * best < s.real() ? s.real() : double(NAN);
  };
  SurfaceLimitOnset o;
  double lo = theta_lo, hi = theta_hi, s_hi = s0_at(hi);
  if (std::isfinite(s0_at(lo)) || !std::isfinite(s_hi))
    throw std::runtime_error("surface limit onset: need no isolated s0 at theta_lo and s0 > 0 at theta_hi");
  while (hi - lo > tol) {
    const double mid = 0.5 * (lo + hi), s = s0_at(mid);
    if (std::isfinite(s))
      hi = mid, s_hi = s;
    else
      lo = mid;
  }
  o.lo = lo;
  o.hi = hi;
  o.s0_hi = s_hi;
  // s₀ → 0 at θ_∞ with its φ′ concentrated in √Z ~ s₀ (the continuum edge at the surface), so the
  // collocation loses s₀ slightly above θ_∞: take the root of the parabola through s₀ at hi + j δ,
  // j = 1, 2, 3, δ = 25 tol (where s₀ is resolved), clamped to [lo − 25 tol, hi].
  const double dl = 25 * tol;
  double x[3], y[3];
  for (int j = 0; j < 3; ++j) x[j] = hi + (j + 1) * dl, y[j] = s0_at(x[j]);
  if (!(std::isfinite(y[0]) && std::isfinite(y[1]) && std::isfinite(y[2]))) {
    o.theta = 0.5 * (lo + hi);
    return o;
  }
  // Newton form: y = y0 + a (θ − x0) + b (θ − x0)(θ − x1).
  const double a = (y[1] - y[0]) / dl, b = ((y[2] - y[1]) / dl - a) / (2 * dl);
  o.slope = a - b * dl;  // dy/dθ at x0
  double th = x[0] - y[0] / o.slope;
  for (int it = 0; it < 20; ++it) {
    const double f = y[0] + a * (th - x[0]) + b * (th - x[0]) * (th - x[1]);
    const double df = a + b * (2 * th - x[0] - x[1]);
    th -= f / df;
  }
  o.theta = std::clamp(th, lo - dl, hi);
  return o;
}

}  // namespace stripes::stability
