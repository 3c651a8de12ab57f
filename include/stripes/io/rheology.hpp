#pragma once
// The rheology block of a case (-rheology_*, YAML `rheology:`), read and written here only: the
// solver reads it from the options database, `stripes fit` writes it for the solver to read, and a
// block written by write_rheology reads back as the same rheology (tests/io/test_rheology.cpp).
#include <petscsys.h>

#include <ostream>

#include "stripes/rheology/rheology.hpp"

namespace stripes::io {

// -rheology_*, with `kind` deciding which laws are required and which keys are read: the model N
// reads only the viscosity unless need_friction. The laws come from the rheology factories; their
// parameter errors become InputError.
rheology::Rheology read_rheology(MPI_Comm comm, rheology::Kind kind, bool need_friction);

// The YAML block `rheology:` that read_rheology reads back as `r`, each number with `digits`
// significant digits (17: every double exactly). Written: the viscosity alone when there is no
// friction law (model N); else the friction law, P_0 when not 0, the dilatancy law (`phi_law:
// none` without one) and mu_b when not 0, so that a block holds only keys its model reads.
void write_rheology(std::ostream& out, const rheology::Rheology& r, int digits = 17);

}  // namespace stripes::io
