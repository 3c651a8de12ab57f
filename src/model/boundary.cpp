#include "stripes/model/boundary.hpp"

#include <type_traits>

#include "stripes/model/pointwise.hpp"

namespace stripes::model {
namespace {

using rheology::Dual;
using cplx = std::complex<double>;

// The one evaluation of a law serves both: with doubles it is the residual, with duals seeded at
// the slots its tangent.
template <class T>
T seed(double value, int slot) {
  if constexpr (std::is_same_v<T, double>)
    return value;
  else
    return T::variable(value, slot);
}

// The tensor whose components 3a + b are the columns of S (values at the flux points), taken to
// the surface by the row w (the extrapolation or its z-derivative).
Tensor<double> at_surface(const Eigen::RowVectorXd& w, const Eigen::MatrixXd& S) {
  Tensor<double> t{};
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) t[a][b] = (w * S.col(3 * a + b)).value();
  return t;
}

// What a slot reads of the perturbation, as a row over the unknowns: of J, or of B for a rate.
struct SlotRow {
  Eigen::RowVectorXcd row;
  bool rate = false;
};

SlotRow unknown(const BoundarySymbols& y, int column, cplx factor = 1.0, bool rate = false) {
  SlotRow s{Eigen::RowVectorXcd::Zero(y.L.size()), rate};
  s.row(column) = factor;
  return s;
}

std::vector<int> velocity_rows(const Layout& L, int node) { return {L.vel(0, node), L.vel(1, node), L.vel(2, node)}; }

// Per law: its slots, whether the steady problem has its rows, the rows, the evaluation, and what
// each slot reads of a perturbation.
template <class Law>
struct Rule;

template <>
struct Rule<NoSlip> {
  using Slots = NoSlipSlots;
  static constexpr bool steady = true;
  static std::vector<int> rows(const NoSlip& b, const Layout& L) { return velocity_rows(L, b.node); }
  template <class T>
  static Vector<T> evaluate(const NoSlip& b, const BoundaryState& q) {
    Vector<T> u{};
    for (int a = 0; a < 3; ++a) u[a] = seed<T>(q.u_n(b.node, a), Slots::u(a));
    return no_slip_residual<T>(u);
  }
  static SlotRow reads(const NoSlip& b, int k, const BoundarySymbols& y) { return unknown(y, y.L.vel(k, b.node)); }
};

template <>
struct Rule<Traction> {
  using Slots = TractionSlots;
  static constexpr bool steady = true;
  static std::vector<int> rows(const Traction& b, const Layout& L) { return velocity_rows(L, b.node); }
  template <class T>
  static Vector<T> evaluate(const Traction&, const BoundaryState& q) {
    const Tensor<double> sh = at_surface(q.col.flux_to_surface(), q.sigma);
    const Tensor<double> dsh = at_surface(q.col.flux_to_surface_dz(), q.sigma);
    Tensor<T> sd{}, dsd{};
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        sd[a][b] = seed<T>(sh[a][b], Slots::sigma(a, b));
        dsd[a][b] = seed<T>(dsh[a][b], Slots::dz_sigma(a, b));
      }
    // About the flat surface of the steady state: η = ∂x η = ∂y η = 0.
    return surface_traction_residual<T>(sd, dsd, seed<T>(0.0, Slots::eta),
                                        {seed<T>(0.0, Slots::grad_eta(0)), seed<T>(0.0, Slots::grad_eta(1))});
  }
  // δσ(h) and δ(∂z σ)(h) are the flux rows of δσ extrapolated.
  static SlotRow reads(const Traction&, int k, const BoundarySymbols& y) {
    if (k < Slots::dz_sigma(0, 0)) return {y.col.flux_to_surface().cast<cplx>() * y.sigma[k]};
    if (k < Slots::eta) return {y.col.flux_to_surface_dz().cast<cplx>() * y.sigma[k - Slots::dz_sigma(0, 0)]};
    if (k == Slots::eta) return unknown(y, y.L.eta());
    return unknown(y, y.L.eta(), y.ik[k - Slots::grad_eta(0)]);
  }
};

template <>
struct Rule<Kinematic> {
  using Slots = KinematicSlots;
  static constexpr bool steady = false;
  static std::vector<int> rows(const Kinematic&, const Layout& L) { return {L.eta()}; }
  template <class T>
  static std::array<T, 1> evaluate(const Kinematic& b, const BoundaryState& q) {
    Vector<T> u{};
    for (int a = 0; a < 3; ++a) u[a] = seed<T>(q.u_n(b.node, a), Slots::u(a));
    return {kinematic_residual<T>(u, seed<T>(0.0, Slots::eta_t),
                                  {seed<T>(0.0, Slots::grad_eta(0)), seed<T>(0.0, Slots::grad_eta(1))})};
  }
  static SlotRow reads(const Kinematic& b, int k, const BoundarySymbols& y) {
    if (k < Slots::eta_t) return unknown(y, y.L.vel(k, b.node));
    if (k == Slots::eta_t) return unknown(y, y.L.eta(), 1.0, true);
    return unknown(y, y.L.eta(), y.ik[k - Slots::grad_eta(0)]);
  }
};

template <>
struct Rule<TopClosure> {
  using Slots = ClosureSlots;
  static constexpr bool steady = true;
  static std::vector<int> rows(const TopClosure& b, const Layout& L) { return {L.scalar(b.flux)}; }
  template <class T>
  static std::array<T, 1> evaluate(const TopClosure& b, const BoundaryState& q) {
    return {top_closure_residual<T>(seed<T>(q.s(b.flux), Slots::phi),
                                    seed<T>((q.col.flux_top_from_below() * q.s).value(), Slots::predicted))};
  }
  static SlotRow reads(const TopClosure& b, int k, const BoundarySymbols& y) {
    if (k == Slots::phi) return unknown(y, y.L.scalar(b.flux));
    SlotRow s{Eigen::RowVectorXcd::Zero(y.L.size())};
    s.row.segment(y.L.scalar(0), y.L.nf) = y.col.flux_top_from_below().cast<cplx>();
    return s;
  }
};

template <class F>
decltype(auto) with_rule(const Boundary& b, F&& f) {
  return std::visit([&](const auto& law) { return f(law, Rule<std::decay_t<decltype(law)>>{}); }, b);
}

}  // namespace

std::vector<Boundary> column_boundaries(const Physics& ph, const column::Column& col) {
  std::vector<Boundary> b{NoSlip{col.base_node()}, Traction{col.surface_node()}, Kinematic{col.surface_node()}};
  // The flux point nearest the surface (docs/model.md §7, "The top closure").
  if (ph.kind == Kind::compressible) b.push_back(TopClosure{col.n_flux() - 1});
  return b;
}

std::vector<int> boundary_rows(const Boundary& b, const Layout& L) {
  return with_rule(b, [&](const auto& law, auto rule) { return decltype(rule)::rows(law, L); });
}

void steady_boundary_rows(const Boundary& b, const BoundaryState& q, const Layout& L, Eigen::VectorXd& R) {
  with_rule(b, [&](const auto& law, auto rule) {
    using Ru = decltype(rule);
    if constexpr (Ru::steady) {
      const auto r = Ru::template evaluate<double>(law, q);
      const std::vector<int> rows = Ru::rows(law, L);
      for (std::size_t i = 0; i < rows.size(); ++i) R(rows[i]) = r[i];
    }
  });
}

Eigen::MatrixXd boundary_tangent(const Boundary& b, const BoundaryState& q) {
  return with_rule(b, [&](const auto& law, auto rule) {
    using Ru = decltype(rule);
    constexpr int n = Ru::Slots::count;
    const auto r = Ru::template evaluate<Dual<n>>(law, q);
    Eigen::MatrixXd t(static_cast<int>(r.size()), n);
    for (int i = 0; i < t.rows(); ++i)
      for (int k = 0; k < n; ++k) t(i, k) = r[i].d[k];
    return t;
  });
}

void assemble_boundary(const Boundary& b, const Eigen::MatrixXd& tangent, const BoundarySymbols& y,
                       Eigen::MatrixXcd& J, Eigen::MatrixXcd& B) {
  with_rule(b, [&](const auto& law, auto rule) {
    using Ru = decltype(rule);
    const std::vector<int> rows = Ru::rows(law, y.L);
    for (int k = 0; k < tangent.cols(); ++k) {
      if ((tangent.col(k).array() == 0.0).all()) continue;
      const SlotRow s = Ru::reads(law, k, y);
      for (int i = 0; i < tangent.rows(); ++i)
        if (tangent(i, k) != 0.0) (s.rate ? B : J).row(rows[i]) += tangent(i, k) * s.row;
    }
  });
}

}  // namespace stripes::model
