#pragma once
// The stress laws, written once as templates on the scalar type (double, or Dual<N> for the exact
// tangent). Conventions (docs/conventions.md): G_ij = ∂u_i/∂x_j, D = (G + Gᵀ)/2, D′ its deviator,
// γ̇ = sqrt(2 D′:D′), I = γ̇ d / sqrt((p + P₀)/ρ_s) with d = ρ_s = 1 and P₀ >= 0 the minimum
// confining pressure (0: the plain laws; docs/model.md §2.1).
//
//   newtonian      σ = −p 𝟙 + 2 η D                         (s = p)
//   incompressible σ = −p 𝟙 + 2 (μ(I) p/γ̇) D′                (s = p)
//   compressible   σ = −p 𝟙 + 2 (μ(I) p/γ̇) D′ + μ_b (p/γ̇)(tr D) 𝟙,
//                  I = Φ⁻¹(φ), p = (γ̇ / I)² − P₀             (s = φ)
#include <array>
#include <stdexcept>

#include "stripes/rheology/dual.hpp"
#include "stripes/rheology/rheology.hpp"

namespace stripes::rheology {

template <class T>
using Tensor = std::array<std::array<T, 3>, 3>;
template <class T>
using Vector = std::array<T, 3>;

// What the stress laws evaluate: a constitutive model and its rheology (model::Physics is one).
struct Constitutive : Rheology {
  Kind kind = Kind::newtonian;
};

// The effective confinement p + P₀ that sets I. P₀ = 0 returns p itself (not p + 0), so that the
// default is the unregularised law to the bit.
template <class T>
T confinement(const Constitutive& c, const T& p) {
  return c.p_min > 0 ? p + c.p_min : p;
}

template <class T>
T friction_of(const FrictionLaw& law, const T& I) {
  return apply([&](double x) { return law.mu(x); }, [&](double x) { return law.dmu(x); }, I);
}
template <class T>
T inertial_number_of(const DilatancyLaw& law, const T& phi) {
  return apply([&](double x) { return law.inverse(x); },
               [&](double x) { return 1.0 / law.dphi(law.inverse(x)); }, phi);
}

// Shear rate γ̇ = sqrt(2 D′:D′) and the deviator D′ of the strain rate.
template <class T>
T shear_rate(const Tensor<T>& G, Tensor<T>& Dd, T& trD) {
  trD = G[0][0] + G[1][1] + G[2][2];
  T s2 = T(0.0);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      Dd[i][j] = 0.5 * (G[i][j] + G[j][i]);
      if (i == j) Dd[i][j] = Dd[i][j] - trD / 3.0;
      s2 = s2 + Dd[i][j] * Dd[i][j];
    }
  return sqrt(2.0 * s2);
}

// Pressure of the compressible law given I = Φ⁻¹(φ): the inverse of the confinement, p = (γ̇ / I)² − P₀.
template <class T>
T pressure_at(const Constitutive& c, const T& gamma_dot, const T& I) {
  const T conf = (gamma_dot / I) * (gamma_dot / I);
  return c.p_min > 0 ? conf - c.p_min : conf;
}
template <class T>
T compressible_pressure(const Constitutive& c, const T& gamma_dot, const T& phi) {
  return pressure_at(c, gamma_dot, inertial_number_of(*c.dilatancy, phi));
}
// I of the incompressible law: γ̇ / sqrt(p + P₀).
template <class T>
T inertial_number_at(const Constitutive& c, const T& gamma_dot, const T& p) {
  return gamma_dot / sqrt(confinement(c, p));
}

// σ(∇u, s). Throws std::domain_error where the μ(I) laws are undefined (γ̇ <= 0, or a confinement
// p + P₀ <= 0 in the incompressible law; in the compressible one p + P₀ = (γ̇/I)² > 0 always).
template <class T>
Tensor<T> stress(const Constitutive& c, const Tensor<T>& G, const T& s) {
  Tensor<T> sigma{};
  if (c.kind == Kind::newtonian) {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) sigma[i][j] = c.eta * (G[i][j] + G[j][i]) - (i == j ? s : T(0.0));
    return sigma;
  }
  Tensor<T> Dd{};
  T trD;
  const T gd = shear_rate(G, Dd, trD);
  if (!(value(gd) > 0)) throw std::domain_error("shear rate not positive: mu(I) stress undefined");
  T p, I;
  if (c.kind == Kind::incompressible) {
    p = s;
    if (!(value(confinement(c, p)) > 0)) throw std::domain_error("pressure not positive: mu(I) stress undefined");
    I = inertial_number_at(c, gd, p);
  } else {
    if (!(value(s) > 0)) throw std::domain_error("volume fraction not positive");
    I = inertial_number_of(*c.dilatancy, s);
    p = pressure_at(c, gd, I);
  }
  const T eta = friction_of(*c.friction, I) * p / gd;
  const T bulk = c.kind == Kind::compressible ? c.mu_b * (p / gd) * trD : T(0.0);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) sigma[i][j] = 2.0 * eta * Dd[i][j] + (i == j ? bulk - p : T(0.0));
  return sigma;
}

}  // namespace stripes::rheology
