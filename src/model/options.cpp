#include "stripes/model/options.hpp"

#include <numbers>

#include "stripes/io/options.hpp"
#include "stripes/io/rheology.hpp"

namespace stripes::model {
Kind read_kind(MPI_Comm comm) {
  io::Options o(comm, "flow_", "Flow: constitutive model");
  const std::string kind = o.choice("-model", "constitutive model: N (Newtonian), I (incompressible mu(I)), C (compressible mu(I)+Phi(I))",
                                    {"N", "I", "C"}, "C");
  o.end();
  return parse_kind(kind);
}

Physics read_physics(MPI_Comm comm) {
  Physics ph;
  ph.kind = read_kind(comm);
  {
    io::Options o(comm, "flow_", "Flow: inclined layer");
    ph.theta = o.real("-theta", "inclination angle [deg]", 25.0, io::in_open(0.0, 90.0)) * std::numbers::pi / 180.0;
    // deeper than 1e10 d the base state's Newton no longer converges to round-off (1e16: not at all)
    ph.depth = o.real("-depth", "flow depth h [d]", 10.0,
                      {[](double h) { return h > 0 && h <= 1e10; }, "a positive value up to 1e10"});
    o.end();
  }
  static_cast<rheology::Rheology&>(ph) = io::read_rheology(comm, ph.kind, false);
  // The density is a parameter of the Newtonian film and of model I without a dilatancy law; with
  // one, model I takes Φ(I_θ) (set from the base state) and model C the field itself.
  const bool newtonian = ph.kind == Kind::newtonian;
  if (newtonian || (ph.kind == Kind::incompressible && !ph.dilatancy)) {
    io::Options o(comm, "flow_", "Flow: constant density");
    ph.phi_const = newtonian ? o.real("-phi", "volume fraction phi of the layer (models N, and I without Phi(I)) [-]", 1.0,
                                      io::in_open(0.0, 1.0 + 1e-12))
                             : o.real("-phi", "volume fraction phi of the layer (models N, and I without Phi(I)) [-]", 0.6,
                                      io::in_open(0.0, 1.0));
    o.end();
  }
  return ph;
}

namespace {

// The sqrt map resolves the μ(I) surface, where γ̇ ~ (h − z)^{1/2}. With P₀ > 0 the fields are smooth
// in z there, and the sqrt map instead shows a spurious positive eigenvalue at short waves that decays
// with the degree (docs/model.md §2.1): the linear map is the default then.
const char* surface_map_default(const Physics& ph) {
  return ph.kind == Kind::newtonian || ph.p_min > 0 ? "linear" : "sqrt";
}

}  // namespace

column::Column read_column(MPI_Comm comm, const Physics& ph) {
  io::Options o(comm, "column_", "Column: depth discretization");
  const std::string method = o.choice("-method", "depth discretization: chebyshev (collocation), fd2 or fd4 "
                                      "(finite differences of order 2 or 4 on the staggered grid of the map)",
                                      {"chebyshev", "fd2", "fd4"}, "chebyshev");
  const PetscInt n = o.integer("-degree", "polynomial degree n, or number of cells for fd2/fd4 (n+1 nodes, n flux points)",
                               24, io::int_in(4, 2000));
  const std::string map = o.choice("-map", "depth map: linear (z = h xi), sqrt (h - z = h (1 - xi)^2) or layer "
                                   "(h - z = h S^2, S = beta t + (1 - beta) t^5, t = 1 - xi: the sqrt map stretched "
                                   "towards the surface, set by -column_layer)",
                                   {"linear", "sqrt", "layer"}, surface_map_default(ph));
  const double layer = o.real("-layer", "layer thickness delta of -column_map layer: the upper half of the reference "
                              "interval (xi > 1/2) lies in h - z < delta; h/1024 < delta <= h/4 (h/4 is the sqrt map); "
                              "0: unset (required with the layer map, refused with the others) [d]",
                              0.0, io::non_negative());
  o.end();
  if (map == "layer" && layer == 0.0)
    throw io::InputError("option -column_layer: the layer map needs its layer thickness delta [d] (h/1024 < delta <= h/4; "
                         "column::layer_for(k, h) is the measured rule, docs/numerics.md)");
  if (map != "layer" && layer != 0.0)
    throw io::InputError("option -column_layer: only the layer map takes a layer thickness (-column_map " + map + ")");
  return io::built("column", [&] {
    return column::Column(static_cast<int>(n), ph.depth, {column::parse_map(map), layer}, column::parse_method(method));
  });
}

}  // namespace stripes::model
