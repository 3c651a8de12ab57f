#pragma once
// The scene: steady flow of depth h down a rough plane inclined at θ (x downslope, y cross-slope,
// z normal to the plane; gravity (sin θ, 0, −cos θ)), and the constitutive model it obeys.
#include <array>
#include <cmath>
#include <string>

#include "stripes/rheology/stress.hpp"

namespace stripes::model {

using rheology::Kind;

// The scene and the constitutive model it obeys: the kind and its rheology (the one struct of the
// rheology's parameters, rheology::Rheology) are the Constitutive that the stress laws evaluate.
struct Physics : rheology::Constitutive {
  double theta = 0;        // inclination [rad]
  double depth = 1;        // h [d]
  double phi_const = 1.0;  // volume fraction of the incompressible models (N, I)

  const rheology::Constitutive& constitutive() const { return *this; }
  std::array<double, 3> gravity() const { return {std::sin(theta), 0.0, -std::cos(theta)}; }
};

std::string kind_name(Kind k);  // "N", "I", "C"
Kind parse_kind(const std::string& s);

}  // namespace stripes::model
