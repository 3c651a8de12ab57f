#include "stripes/model/residual.hpp"

#include <complex>

#include "stripes/model/pointwise.hpp"

namespace stripes::model {
namespace {

using rheology::Dual;
using cplx = std::complex<double>;

// Base-state gradients: the base flow depends on z only.
template <class T>
Tensor<T> z_gradient(const Vector<double>& dz) {
  Tensor<T> G{};
  for (int c = 0; c < 3; ++c)
    for (int d = 0; d < 3; ++d) G[c][d] = T(d == 2 ? dz[c] : 0.0);
  return G;
}

struct SteadyFields {
  Eigen::MatrixXd u_n, du_n, u_f, du_f;  // (points x 3)
  Eigen::VectorXd s, ds;                 // scalar at flux points and its z-derivative
};

// Derivatives of the velocity slots as stored (in `frame`), values absolute.
SteadyFields unpack(const ColumnModel& m, const Eigen::VectorXd& q, const Frame& frame) {
  const auto& col = m.column();
  const auto& L = m.layout();
  SteadyFields f;
  Eigen::MatrixXd rel(L.nn, 3);
  for (int c = 0; c < 3; ++c) rel.col(c) = q.segment(L.vel(c, 0), L.nn);
  f.du_n = col.node_dz() * rel;
  f.du_f = col.node_to_flux_dz() * rel;
  f.u_n = rel;
  for (int c = 0; c < 3; ++c) f.u_n.col(c).array() += frame[c];
  f.u_f = col.node_to_flux() * rel;
  for (int c = 0; c < 3; ++c) f.u_f.col(c).array() += frame[c];
  f.s = q.segment(L.scalar(0), L.nf);
  f.ds = col.flux_dz() * f.s;
  return f;
}

Vector<double> row3(const Eigen::MatrixXd& M, int i) { return {M(i, 0), M(i, 1), M(i, 2)}; }

// σ_iz (i = x, y, z) from the 3a + b columns of S: what ∇·σ of a z-dependent state needs.
Eigen::MatrixXd z_columns(const Eigen::MatrixXd& S) {
  Eigen::MatrixXd Z(S.rows(), 3);
  for (int i = 0; i < 3; ++i) Z.col(i) = S.col(3 * i + 2);
  return Z;
}

}  // namespace

std::string kind_name(Kind k) {
  switch (k) {
    case Kind::newtonian: return "N";
    case Kind::incompressible: return "I";
    case Kind::compressible: return "C";
  }
  return "?";
}

Kind parse_kind(const std::string& s) {
  if (s == "N" || s == "newtonian") return Kind::newtonian;
  if (s == "I" || s == "incompressible") return Kind::incompressible;
  if (s == "C" || s == "compressible") return Kind::compressible;
  throw std::invalid_argument("model '" + s + "': expected N, I or C");
}

ColumnModel::ColumnModel(Physics physics, column::Column column)
    : ph_(std::move(physics)), col_(std::move(column)) {
  lay_.nn = col_.n_nodes();
  lay_.nf = col_.n_flux();
  bcs_ = column_boundaries(ph_, col_);
  taken_.assign(lay_.size(), false);
  for (const auto& b : bcs_)
    for (int r : boundary_rows(b, lay_)) taken_[r] = true;
}

Eigen::VectorXd ColumnModel::phi_flux(const Eigen::VectorXd& q) const {
  if (ph_.kind == Kind::compressible) return q.segment(lay_.scalar(0), lay_.nf);
  return Eigen::VectorXd::Constant(lay_.nf, ph_.phi_const);
}

Eigen::VectorXd ColumnModel::phi_nodes(const Eigen::VectorXd& q) const {
  if (ph_.kind == Kind::compressible) return col_.flux_to_node() * q.segment(lay_.scalar(0), lay_.nf);
  return Eigen::VectorXd::Constant(lay_.nn, ph_.phi_const);
}

Frame ColumnModel::surface_frame(Eigen::VectorXd& q) const {
  Frame fr{};
  for (int c = 0; c < 3; ++c) {
    fr[c] = q(lay_.vel(c, col_.surface_node()));
    q.segment(lay_.vel(c, 0), lay_.nn).array() -= fr[c];
  }
  return fr;
}

Eigen::VectorXd ColumnModel::absolute(Eigen::VectorXd q, const Frame& frame) const {
  for (int c = 0; c < 3; ++c) q.segment(lay_.vel(c, 0), lay_.nn).array() += frame[c];
  return q;
}

Eigen::VectorXd ColumnModel::pressure_flux(const Eigen::VectorXd& q, const Frame& frame) const {
  const SteadyFields f = unpack(*this, q, frame);
  if (ph_.kind != Kind::compressible) return f.s;
  const auto c = ph_.constitutive();
  Eigen::VectorXd p(lay_.nf);
  for (int m = 0; m < lay_.nf; ++m) {
    Tensor<double> Dd{};
    double trD;
    const double gd = rheology::shear_rate(z_gradient<double>(row3(f.du_f, m)), Dd, trD);
    p(m) = rheology::compressible_pressure(c, gd, f.s(m));
  }
  return p;
}

Eigen::VectorXd ColumnModel::inertial_number_flux(const Eigen::VectorXd& q, const Frame& frame) const {
  const SteadyFields f = unpack(*this, q, frame);
  Eigen::VectorXd I = Eigen::VectorXd::Zero(lay_.nf);
  if (ph_.kind == Kind::newtonian) return I;
  const auto c = ph_.constitutive();
  for (int m = 0; m < lay_.nf; ++m) {
    if (ph_.kind == Kind::compressible) {
      I(m) = ph_.dilatancy->inverse(f.s(m));
    } else {
      Tensor<double> Dd{};
      double trD;
      const double gd = rheology::shear_rate(z_gradient<double>(row3(f.du_f, m)), Dd, trD);
      I(m) = rheology::inertial_number_at(c, gd, f.s(m));
    }
  }
  return I;
}

Eigen::VectorXd ColumnModel::steady_residual(const Eigen::VectorXd& q, const Frame& frame) const {
  const SteadyFields f = unpack(*this, q, frame);
  const auto c = ph_.constitutive();
  const int nn = lay_.nn, nf = lay_.nf;
  Eigen::MatrixXd sig(nf, 9);  // σ_ab (3a + b) at flux points
  for (int m = 0; m < nf; ++m) {
    const auto s = rheology::stress(c, z_gradient<double>(row3(f.du_f, m)), f.s(m));
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) sig(m, 3 * a + b) = s[a][b];
  }
  const Eigen::MatrixXd div = col_.flux_to_node_dz() * z_columns(sig);
  const Eigen::VectorXd phin = phi_nodes(q);
  const Eigen::VectorXd phif = phi_flux(q);

  Eigen::VectorXd R(lay_.steady_size());
  for (const auto& b : bcs_) steady_boundary_rows(b, {col_, f.u_n, sig, f.s}, lay_, R);
  for (int j = 0; j < nn; ++j) {
    if (momentum_taken(j)) continue;
    const auto r = momentum_residual<double>(ph_, row3(f.u_n, j), z_gradient<double>(row3(f.du_n, j)), {0, 0, 0},
                                             phin(j), row3(div, j));
    for (int i = 0; i < 3; ++i)
      if (!taken_[lay_.vel(i, j)]) R(lay_.vel(i, j)) = r[i];
  }
  for (int m = 0; m < nf; ++m)
    if (!taken_[lay_.scalar(m)])
      R(lay_.scalar(m)) = mass_residual<double>(ph_, row3(f.u_f, m), z_gradient<double>(row3(f.du_f, m)), phif(m),
                                                {0.0, 0.0, f.ds(m)}, 0.0);
  return R;
}

Tangent::Tangent(const ColumnModel& model, const Eigen::VectorXd& q0, const Frame& frame) : model_(model) {
  const auto& ph = model.physics();
  const auto& L = model.layout();
  const auto& col = model.column();
  const auto c = ph.constitutive();
  const SteadyFields f = unpack(model, q0, frame);
  const Eigen::VectorXd phin = model.phi_nodes(q0), phif = model.phi_flux(q0);

  Js_.resize(L.nf);
  Jc_.resize(L.nf);
  Eigen::MatrixXd sig(L.nf, 9);
  for (int m = 0; m < L.nf; ++m) {
    using S = StressSlots;
    using D = Dual<S::count>;
    Tensor<D> G{};
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) G[a][b] = D::variable(b == 2 ? f.du_f(m, a) : 0.0, S::grad(a, b));
    const auto s = rheology::stress(c, G, D::variable(f.s(m), S::s));
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        sig(m, 3 * a + b) = s[a][b].v;
        for (int k = 0; k < S::count; ++k) Js_[m](3 * a + b, k) = s[a][b].d[k];
      }

    using C = MassSlots;
    using E = Dual<C::count>;
    Vector<E> u{};
    Tensor<E> Gm{};
    Vector<E> gphi{};
    for (int a = 0; a < 3; ++a) u[a] = E::variable(f.u_f(m, a), C::u(a));
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) Gm[a][b] = E::variable(b == 2 ? f.du_f(m, a) : 0.0, C::grad(a, b));
    for (int d = 0; d < 3; ++d)
      gphi[d] = E::variable(d == 2 && ph.kind == Kind::compressible ? f.ds(m) : 0.0, C::grad_phi(d));
    const E r = mass_residual<E>(ph, u, Gm, E::variable(phif(m), C::phi), gphi, E::variable(0.0, C::phi_t));
    for (int k = 0; k < C::count; ++k) Jc_[m](0, k) = r.d[k];
  }
  const Eigen::MatrixXd div = col.flux_to_node_dz() * z_columns(sig);

  Jm_.resize(L.nn);
  for (int j = 0; j < L.nn; ++j) {
    Jm_[j].setZero();
    if (model.momentum_taken(j)) continue;
    using M = MomentumSlots;
    using D = Dual<M::count>;
    Vector<D> u{}, ut{}, dv{};
    Tensor<D> G{};
    for (int a = 0; a < 3; ++a) {
      u[a] = D::variable(f.u_n(j, a), M::u(a));
      ut[a] = D::variable(0.0, M::u_t(a));
      dv[a] = D::variable(div(j, a), M::div_sigma(a));
      for (int b = 0; b < 3; ++b) G[a][b] = D::variable(b == 2 ? f.du_n(j, a) : 0.0, M::grad(a, b));
    }
    const auto r = momentum_residual<D>(ph, u, G, ut, D::variable(phin(j), M::phi), dv);
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < M::count; ++k) Jm_[j](i, k) = r[i].d[k];
  }

  for (const auto& b : model.boundaries()) Jb_.push_back(boundary_tangent(b, {col, f.u_n, sig, f.s}));
}

std::vector<Eigen::MatrixXcd> Tangent::stress_rows(double kx, double ky) const {
  const auto& L = model_.layout();
  const auto& col = model_.column();
  const int nn = L.nn, nf = L.nf, N = L.size();
  const cplx ikx(0.0, kx), iky(0.0, ky);
  const Eigen::MatrixXcd n2f = col.node_to_flux().cast<cplx>();
  const Eigen::MatrixXcd opF[3] = {ikx * n2f, iky * n2f, col.node_to_flux_dz().cast<cplx>()};
  std::vector<Eigen::MatrixXcd> sig(9, Eigen::MatrixXcd::Zero(nf, N));
  for (int ab = 0; ab < 9; ++ab) {
    for (int cidx = 0; cidx < 3; ++cidx)
      for (int d = 0; d < 3; ++d) {
        Eigen::VectorXd w(nf);
        for (int m = 0; m < nf; ++m) w(m) = Js_[m](ab, StressSlots::grad(cidx, d));
        if (w.cwiseAbs().maxCoeff() == 0.0) continue;
        sig[ab].block(0, L.vel(cidx, 0), nf, nn) += w.asDiagonal() * opF[d];
      }
    for (int m = 0; m < nf; ++m) sig[ab](m, L.scalar(m)) += Js_[m](ab, StressSlots::s);
  }
  return sig;
}

void Tangent::assemble(double kx, double ky, Eigen::MatrixXcd& J, Eigen::MatrixXcd& B) const {
  const auto& ph = model_.physics();
  const auto& L = model_.layout();
  const auto& col = model_.column();
  const int nn = L.nn, nf = L.nf, N = L.size();
  const bool comp = ph.kind == Kind::compressible;
  const cplx ikx(0.0, kx), iky(0.0, ky);
  J.setZero(N, N);
  B.setZero(N, N);

  // Derivative symbols: d = x, y, z.
  const Eigen::MatrixXcd n2f = col.node_to_flux().cast<cplx>();
  const Eigen::MatrixXcd f2n = col.flux_to_node().cast<cplx>();
  const Eigen::MatrixXcd opF[3] = {ikx * n2f, iky * n2f, col.node_to_flux_dz().cast<cplx>()};
  const Eigen::MatrixXcd div_op[3] = {ikx * f2n, iky * f2n, col.flux_to_node_dz().cast<cplx>()};
  const Eigen::MatrixXcd opN[3] = {ikx * Eigen::MatrixXcd::Identity(nn, nn), iky * Eigen::MatrixXcd::Identity(nn, nn),
                                   col.node_dz().cast<cplx>()};
  const Eigen::MatrixXcd opS[3] = {ikx * Eigen::MatrixXcd::Identity(nf, nf), iky * Eigen::MatrixXcd::Identity(nf, nf),
                                   col.flux_dz().cast<cplx>()};

  const std::vector<Eigen::MatrixXcd> sig = stress_rows(kx, ky);
  // δ(∇·σ)_a at the nodes.
  std::vector<Eigen::MatrixXcd> ddiv(3, Eigen::MatrixXcd::Zero(nn, N));
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) ddiv[a] += div_op[b] * sig[3 * a + b];

  // Momentum at interior nodes.
  using M = MomentumSlots;
  for (int j = 0; j < nn; ++j)
    for (int i = 0; i < 3; ++i) {
      const int row = L.vel(i, j);
      if (model_.boundary_row(row)) continue;
      const auto& Jm = Jm_[j];
      for (int cidx = 0; cidx < 3; ++cidx) {
        J(row, L.vel(cidx, j)) += Jm(i, M::u(cidx));
        B(row, L.vel(cidx, j)) += Jm(i, M::u_t(cidx));
        for (int d = 0; d < 3; ++d)
          if (Jm(i, M::grad(cidx, d)) != 0.0)
            J.row(row).segment(L.vel(cidx, 0), nn) += Jm(i, M::grad(cidx, d)) * opN[d].row(j);
      }
      if (comp) J.row(row).segment(L.scalar(0), nf) += Jm(i, M::phi) * f2n.row(j);
      for (int a = 0; a < 3; ++a) J.row(row) += Jm(i, M::div_sigma(a)) * ddiv[a].row(j);
    }

  // Mass / continuity at the flux points.
  using C = MassSlots;
  for (int m = 0; m < nf; ++m) {
    const int row = L.scalar(m);
    if (model_.boundary_row(row)) continue;
    const auto& Jc = Jc_[m];
    for (int cidx = 0; cidx < 3; ++cidx) {
      J.row(row).segment(L.vel(cidx, 0), nn) += Jc(0, C::u(cidx)) * n2f.row(m);
      for (int d = 0; d < 3; ++d)
        if (Jc(0, C::grad(cidx, d)) != 0.0)
          J.row(row).segment(L.vel(cidx, 0), nn) += Jc(0, C::grad(cidx, d)) * opF[d].row(m);
    }
    if (comp) {
      J(row, L.scalar(m)) += Jc(0, C::phi);
      for (int d = 0; d < 3; ++d) J.row(row).segment(L.scalar(0), nf) += Jc(0, C::grad_phi(d)) * opS[d].row(m);
      B(row, L.scalar(m)) += Jc(0, C::phi_t);
    }
  }

  const BoundarySymbols symbols{L, col, sig, {ikx, iky}};
  const auto& bcs = model_.boundaries();
  for (std::size_t b = 0; b < bcs.size(); ++b) assemble_boundary(bcs[b], Jb_[b], symbols, J, B);
}

}  // namespace stripes::model
