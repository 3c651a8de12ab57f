#pragma once
// The y–z equations at one point, written once for any scalar type T (double: the residual;
// Dual<N>: its exact tangent). The residual form is R(q, ∂t q) = 0 with
//   momentum (column nodes):  φ (∂t u + (∇u) u) − ∇·σ − φ g
//   mass (flux points):       N, I: ∇·u        C: ∂t φ + u·∇φ + φ ∇·u, except at the top flux point:
//   top closure (C):          φ − (φ predicted from the flux points below)
//   no slip (base node):      u
//   traction (surface node):  σ(h + η) n,  n = (−∂x η, −∂y η, 1)
//   kinematic (surface):      ∂t η + u ∂x η + v ∂y η − w
// ∇·σ, and σ and ∂z σ at the surface, are inputs: the column computes them from σ at the flux points.
//
// Which point each holds at is declared in boundary.hpp (the boundary conditions) and residual.cpp
// (the interior). Each function's *Slots struct names where its inputs sit in the derivative vector of the Dual
// that differentiates it (Tangent seeds the inputs there and reads the tangent back from there).
#include <array>

#include "stripes/model/physics.hpp"

namespace stripes::model {

using rheology::Tensor;
using rheology::Vector;

// rheology::stress(G, s): G_cd = ∂u_c/∂x_d, then s.
struct StressSlots {
  static constexpr int grad(int c, int d) { return 3 * c + d; }
  static constexpr int s = 9;
  static constexpr int count = 10;
};

// momentum_residual(u, G, ∂t u, φ, ∇·σ).
struct MomentumSlots {
  static constexpr int u(int c) { return c; }
  static constexpr int grad(int c, int d) { return 3 + 3 * c + d; }
  static constexpr int u_t(int c) { return 12 + c; }
  static constexpr int phi = 15;
  static constexpr int div_sigma(int a) { return 16 + a; }
  static constexpr int count = 19;
};

// mass_residual(u, G, φ, ∇φ, ∂t φ).
struct MassSlots {
  static constexpr int u(int c) { return c; }
  static constexpr int grad(int c, int d) { return 3 + 3 * c + d; }
  static constexpr int phi = 12;
  static constexpr int grad_phi(int d) { return 13 + d; }
  static constexpr int phi_t = 16;
  static constexpr int count = 17;
};

// surface_traction_residual(σ, ∂z σ, η, (∂x η, ∂y η)), all at z = h.
struct TractionSlots {
  static constexpr int sigma(int a, int b) { return 3 * a + b; }
  static constexpr int dz_sigma(int a, int b) { return 9 + 3 * a + b; }
  static constexpr int eta = 18;
  static constexpr int grad_eta(int d) { return 19 + d; }  // d = x, y
  static constexpr int count = 21;
};

// top_closure_residual(φ at the top flux point, φ predicted there from the points below).
struct ClosureSlots {
  static constexpr int phi = 0;
  static constexpr int predicted = 1;
  static constexpr int count = 2;
};

// no_slip_residual(u).
struct NoSlipSlots {
  static constexpr int u(int c) { return c; }
  static constexpr int count = 3;
};

// kinematic_residual(u at the surface, ∂t η, (∂x η, ∂y η)).
struct KinematicSlots {
  static constexpr int u(int c) { return c; }
  static constexpr int eta_t = 3;
  static constexpr int grad_eta(int d) { return 4 + d; }  // d = x, y
  static constexpr int count = 6;
};

template <class T>
Vector<T> momentum_residual(const Physics& ph, const Vector<T>& u, const Tensor<T>& G, const Vector<T>& ut, const T& phi,
                          const Vector<T>& div_sigma) {
  const auto g = ph.gravity();
  Vector<T> r{};
  for (int i = 0; i < 3; ++i) {
    T adv = G[i][0] * u[0] + G[i][1] * u[1] + G[i][2] * u[2];
    r[i] = phi * (ut[i] + adv) - div_sigma[i] - phi * g[i];
  }
  return r;
}

template <class T>
T mass_residual(const Physics& ph, const Vector<T>& u, const Tensor<T>& G, const T& phi, const Vector<T>& grad_phi,
                const T& phi_t) {
  const T div = G[0][0] + G[1][1] + G[2][2];
  if (ph.kind != Kind::compressible) return div;
  return phi_t + u[0] * grad_phi[0] + u[1] * grad_phi[1] + u[2] * grad_phi[2] + phi * div;
}

// Model C's φ has no mass equation at the flux point nearest the surface: it continues the field
// below. Its mass row there carried a grid mode of the surface (σ > 0, shrinking like n^-1.9, at
// every k ≳ 1) that the continuum has not: the compaction rate λ ∝ √P vanishes at z = h, so φ at
// the surface drives nothing and is driven by the flow alone (docs/model.md §7, "The top closure").
template <class T>
T top_closure_residual(const T& phi, const T& predicted) {
  return phi - predicted;
}

// Zero traction on the deflected surface z = h + η, transferred to z = h: σ(h + η) ≈ σ + η ∂z σ
// (first order in η is all the tangent needs; a flat surface, η = 0, leaves σ·e_z). The normal is
// not normalised: the condition is homogeneous in it.
template <class T>
Vector<T> surface_traction_residual(const Tensor<T>& sigma, const Tensor<T>& dz_sigma, const T& eta,
                                    const std::array<T, 2>& grad_eta) {
  const Vector<T> n{-grad_eta[0], -grad_eta[1], T(1.0)};
  Vector<T> r{};
  for (int i = 0; i < 3; ++i) {
    r[i] = T(0.0);
    for (int j = 0; j < 3; ++j) r[i] = r[i] + (sigma[i][j] + eta * dz_sigma[i][j]) * n[j];
  }
  return r;
}

// The grains at the rough base are at rest: u is absolute (a frame's velocity included).
template <class T>
Vector<T> no_slip_residual(const Vector<T>& u) {
  return u;
}

// The surface moves with the grains: ∂t η + u ∂x η + v ∂y η = w, with u the velocity of the surface
// node. Transferring u to z = h + η would add η ∂z w, which vanishes about any steady x–y-independent
// state (mass and no slip make its w zero at every height).
template <class T>
T kinematic_residual(const Vector<T>& u, const T& eta_t, const std::array<T, 2>& grad_eta) {
  return eta_t + u[0] * grad_eta[0] + u[1] * grad_eta[1] - u[2];
}

}  // namespace stripes::model
