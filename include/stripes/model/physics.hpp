#pragma once
// The scene: steady flow of depth h down a rough plane inclined at θ (x downslope, y cross-slope,
// z normal to the plane; gravity (sin θ, 0, −cos θ)), and the constitutive model it obeys.
#include <array>
#include <cmath>
#include <memory>
#include <string>

#include "stripes/rheology/stress.hpp"

namespace stripes::model {

using rheology::Kind;

struct Physics {
  Kind kind = Kind::newtonian;
  double theta = 0;  // inclination [rad]
  double depth = 1;  // h [d]
  std::shared_ptr<const rheology::FrictionLaw> friction;
  std::shared_ptr<const rheology::DilatancyLaw> dilatancy;
  double eta = 1.0;        // newtonian viscosity [ρ_s d sqrt(g d)]
  double mu_b = 0.0;       // bulk friction (compressible)
  double p_min = 0.0;      // minimum confining pressure P₀ in I (models I, C) [ρ_s g d]
  double phi_const = 1.0;  // volume fraction of the incompressible models (N, I)

  rheology::Constitutive constitutive() const {
    return {kind, friction.get(), dilatancy.get(), eta, mu_b, p_min};
  }
  std::array<double, 3> gravity() const { return {std::sin(theta), 0.0, -std::cos(theta)}; }
};

std::string kind_name(Kind k);  // "N", "I", "C"
Kind parse_kind(const std::string& s);

}  // namespace stripes::model
