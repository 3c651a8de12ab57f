#pragma once
// The rheology of a case: its laws and scalar parameters, one struct. io reads it from a case's
// rheology block and writes that block (stripes/io/rheology.hpp: `stripes fit` writes what the
// solver reads); model::Physics holds it, the stress laws evaluate it (stress.hpp). Pure C++.
#include <memory>

#include "stripes/rheology/dilatancy.hpp"
#include "stripes/rheology/friction.hpp"

namespace stripes::rheology {

// The constitutive model (-flow_model N, I, C): which of the parameters below apply.
enum class Kind { newtonian, incompressible, compressible };

struct Rheology {
  std::shared_ptr<const FrictionLaw> friction;    // mu(I) of models I and C; null: Newtonian only
  std::shared_ptr<const DilatancyLaw> dilatancy;  // Phi(I): model C, optional in I; null when none
  double eta = 1.0;                               // Newtonian dynamic viscosity [ρ_s d sqrt(g d)] (model N)
  double mu_b = 0.0;                              // bulk friction (model C)
  double p_min = 0.0;                             // P₀ [ρ_s g d]: I sees p + P₀ (models I, C)
};

}  // namespace stripes::rheology
