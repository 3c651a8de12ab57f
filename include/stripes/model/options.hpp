#pragma once
// Reading the scene, the rheology and the column from the options database (docs/cli.md lists the
// keys). Laws are built by the rheology factories; their parameter errors become InputError.
#include <petscsys.h>

#include <memory>

#include "stripes/column/column.hpp"
#include "stripes/model/physics.hpp"

namespace stripes::model {

struct Rheology {
  std::shared_ptr<const rheology::FrictionLaw> friction;    // null for a Newtonian-only case
  std::shared_ptr<const rheology::DilatancyLaw> dilatancy;  // null when no Φ(I) is given
  double eta = 1.0;
  double mu_b = 0.0;
  double p_min = 0.0;  // minimum confining pressure P₀ [ρ_s g d] (models I, C)
};

// -rheology_* (with which_model deciding which laws are required).
Rheology read_rheology(MPI_Comm comm, Kind which_model, bool need_friction);
// -flow_model: the one declaration of the model choice.
Kind read_kind(MPI_Comm comm);
// -flow_* and -rheology_*: the whole Physics except phi_const of model I (set from the base state).
Physics read_physics(MPI_Comm comm);
// -column_*: degree and map (default: sqrt for the μ(I) models, linear for the Newtonian film).
column::Column read_column(MPI_Comm comm, const Physics& ph);

}  // namespace stripes::model
