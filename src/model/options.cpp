#include "stripes/model/options.hpp"

#include <numbers>

#include "stripes/io/options.hpp"

namespace stripes::model {
namespace {

template <class F>
auto build(const std::string& what, F&& f) {
  try {
    return f();
  } catch (const std::invalid_argument& e) {
    throw io::InputError(what + ": " + e.what());
  }
}

}  // namespace

Rheology read_rheology(MPI_Comm comm, Kind kind, bool need_friction) {
  Rheology r;
  io::Options o(comm, "rheology_", "Rheology: friction law mu(I), dilatancy law Phi(I), Newtonian viscosity");
  if (kind == Kind::newtonian && !need_friction) {
    r.eta = o.real("-viscosity", "Newtonian dynamic viscosity [rho_s d sqrt(g d)]", 1.0, io::positive());
    o.end();
    return r;
  }
  const std::string law = o.choice("-mu_law", "friction law mu(I)", {"jop", "barker_gray", "poly", "table"}, "jop");
  if (law == "jop" || law == "barker_gray") {
    const double mu_s = o.real("-mu_s", "static friction mu_s [-]", std::tan(20.9 * std::numbers::pi / 180), io::positive());
    const double mu_2 = o.real("-mu_2", "limiting friction mu_2 [-]", std::tan(32.76 * std::numbers::pi / 180), io::positive());
    const double I_0 = o.real("-I_0", "inertial-number scale I_0 [-]", 0.279, io::positive());
    if (law == "jop") {
      r.friction = build("rheology jop", [&] { return rheology::make_jop(mu_s, mu_2, I_0); });
    } else {
      const double mu_inf = o.real("-mu_inf", "Barker-Gray quadratic coefficient mu_inf [-]", 0.0, io::non_negative());
      const double alpha = o.real("-alpha", "Barker-Gray low-I exponent alpha [-]", 1.9, io::in_open(0, 2));
      r.friction = build("rheology barker_gray", [&] { return rheology::make_barker_gray(mu_s, mu_2, I_0, mu_inf, alpha); });
    }
  } else if (law == "poly") {
    const auto c = o.reals("-mu_poly", "polynomial mu(I) coefficients c0,c1,c2,... [-]", {}, io::any_real());
    const auto range = o.reals("-mu_range", "valid I-range lo,hi of the polynomial [-]", {0.0, 1.0}, io::non_negative(), 2);
    if (c.empty()) throw io::InputError("option -rheology_mu_poly: missing; expected comma-separated coefficients");
    if (range.size() != 2 || !(range[0] < range[1]))
      throw io::InputError("option -rheology_mu_range: expected two ordered values lo,hi with lo < hi");
    r.friction = build("rheology poly", [&] { return rheology::make_polynomial(c, {range[0], range[1]}); });
  } else {
    const auto I = o.reals("-mu_table_I", "tabulated I values (increasing) [-]", {}, io::non_negative(), 4096);
    const auto mu = o.reals("-mu_table_mu", "tabulated mu values [-]", {}, io::positive(), 4096);
    r.friction = build("rheology table", [&] { return rheology::make_tabulated_friction(I, mu); });
  }

  // Read with the friction law: it is part of I, hence of μ(I), in models I and C alike.
  r.p_min = o.real("-p_min",
                   "minimum confining pressure P_0 in I = gamma_dot d / sqrt((p + P_0)/rho_s), stress still mu(I) p "
                   "[rho_s g d] (0: off)",
                   0.0, io::non_negative());
  const std::string dil = o.choice("-phi_law", "dilatancy law Phi(I)", {"linear", "quadratic", "table", "none"},
                                   kind == Kind::compressible ? "linear" : "none");
  if (dil == "linear") {
    const double pm = o.real("-phi_max", "random close packing phi_max [-]", 0.6, io::in_closed(0.0, 1.0));
    const double sl = o.real("-phi_slope", "slope b of Phi = phi_max - b I [-]", 0.2, io::positive());
    r.dilatancy = build("rheology linear dilatancy", [&] { return rheology::make_linear_dilatancy(pm, sl); });
  } else if (dil == "quadratic") {
    const auto c = o.reals("-phi_quad", "Phi(I) = c0 + c1 I + c2 I^2 coefficients [-]", {}, io::any_real(), 3);
    const auto range = o.reals("-phi_range", "valid I-range lo,hi [-]", {0.0, 1.0}, io::non_negative(), 2);
    if (c.size() != 3) throw io::InputError("option -rheology_phi_quad: expected three coefficients c0,c1,c2");
    if (range.size() != 2 || !(range[0] < range[1]))
      throw io::InputError("option -rheology_phi_range: expected two ordered values lo,hi with lo < hi");
    r.dilatancy = build("rheology quadratic dilatancy",
                        [&] { return rheology::make_quadratic_dilatancy(c[0], c[1], c[2], {range[0], range[1]}); });
  } else if (dil == "table") {
    const auto I = o.reals("-phi_table_I", "tabulated I values (increasing) [-]", {}, io::non_negative(), 4096);
    const auto phi = o.reals("-phi_table_phi", "tabulated phi values [-]", {}, io::in_closed(0.0, 1.0), 4096);
    r.dilatancy = build("rheology table dilatancy", [&] { return rheology::make_tabulated_dilatancy(I, phi); });
  }
  if (kind == Kind::compressible) {
    if (!r.dilatancy) throw io::InputError("option -rheology_phi_law: value 'none' not allowed for model C; expected linear, quadratic or table");
    r.mu_b = o.real("-mu_b", "bulk friction mu_b of Heyman et al. 2017 [-] (0: off)", 0.0, io::non_negative());
  }
  o.end();
  return r;
}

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
  const Rheology r = read_rheology(comm, ph.kind, false);
  ph.friction = r.friction;
  ph.dilatancy = r.dilatancy;
  ph.eta = r.eta;
  ph.mu_b = r.mu_b;
  ph.p_min = r.p_min;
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
  return build("column", [&] {
    return column::Column(static_cast<int>(n), ph.depth, {column::parse_map(map), layer}, column::parse_method(method));
  });
}

}  // namespace stripes::model
