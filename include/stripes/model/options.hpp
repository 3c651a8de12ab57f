#pragma once
// Reading the scene, the rheology and the column from the options database (docs/cli.md lists the
// keys). The rheology block is io's (stripes/io/rheology.hpp: read and written in one place).
#include <petscsys.h>

#include "stripes/column/column.hpp"
#include "stripes/model/physics.hpp"

namespace stripes::model {

// -flow_model: the one declaration of the model choice.
Kind read_kind(MPI_Comm comm);
// -flow_* and -rheology_*: the whole Physics except phi_const of model I (set from the base state).
Physics read_physics(MPI_Comm comm);
// -column_*: degree and map (default: sqrt for the μ(I) models, linear for the Newtonian film).
column::Column read_column(MPI_Comm comm, const Physics& ph);

}  // namespace stripes::model
