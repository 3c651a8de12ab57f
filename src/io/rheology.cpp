#include "stripes/io/rheology.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include "stripes/io/options.hpp"

namespace stripes::io {

rheology::Rheology read_rheology(MPI_Comm comm, rheology::Kind kind, bool need_friction) {
  using rheology::Kind;
  rheology::Rheology r;
  Options o(comm, "rheology_", "Rheology: friction law mu(I), dilatancy law Phi(I), Newtonian viscosity");
  if (kind == Kind::newtonian && !need_friction) {
    r.eta = o.real("-viscosity", "Newtonian dynamic viscosity [rho_s d sqrt(g d)]", 1.0, positive());
    o.end();
    return r;
  }
  const std::string law = o.choice("-mu_law", "friction law mu(I)", {"jop", "barker_gray", "poly", "table"}, "jop");
  if (law == "jop" || law == "barker_gray") {
    const double mu_s = o.real("-mu_s", "static friction mu_s [-]", std::tan(20.9 * std::numbers::pi / 180), positive());
    const double mu_2 = o.real("-mu_2", "limiting friction mu_2 [-]", std::tan(32.76 * std::numbers::pi / 180), positive());
    const double I_0 = o.real("-I_0", "inertial-number scale I_0 [-]", 0.279, positive());
    if (law == "jop") {
      r.friction = built("rheology jop", [&] { return rheology::make_jop(mu_s, mu_2, I_0); });
    } else {
      const double mu_inf = o.real("-mu_inf", "Barker-Gray quadratic coefficient mu_inf [-]", 0.0, non_negative());
      const double alpha = o.real("-alpha", "Barker-Gray low-I exponent alpha [-]", 1.9, in_open(0, 2));
      r.friction = built("rheology barker_gray", [&] { return rheology::make_barker_gray(mu_s, mu_2, I_0, mu_inf, alpha); });
    }
  } else if (law == "poly") {
    const auto c = o.reals("-mu_poly", "polynomial mu(I) coefficients c0,c1,c2,... [-]", {}, any_real());
    const auto range = o.reals("-mu_range", "valid I-range lo,hi of the polynomial [-]", {0.0, 1.0}, non_negative(), 2);
    if (c.empty()) throw InputError("option -rheology_mu_poly: missing; expected comma-separated coefficients");
    if (range.size() != 2 || !(range[0] < range[1]))
      throw InputError("option -rheology_mu_range: expected two ordered values lo,hi with lo < hi");
    r.friction = built("rheology poly", [&] { return rheology::make_polynomial(c, {range[0], range[1]}); });
  } else {
    const auto I = o.reals("-mu_table_I", "tabulated I values (increasing) [-]", {}, non_negative(), 4096);
    const auto mu = o.reals("-mu_table_mu", "tabulated mu values [-]", {}, positive(), 4096);
    r.friction = built("rheology table", [&] { return rheology::make_tabulated_friction(I, mu); });
  }

  // Read with the friction law: it is part of I, hence of μ(I), in models I and C alike.
  r.p_min = o.real("-p_min",
                   "minimum confining pressure P_0 in I = gamma_dot d / sqrt((p + P_0)/rho_s), stress still mu(I) p "
                   "[rho_s g d] (0: off)",
                   0.0, non_negative());
  const std::string dil = o.choice("-phi_law", "dilatancy law Phi(I)", {"linear", "quadratic", "table", "none"},
                                   kind == Kind::compressible ? "linear" : "none");
  if (dil == "linear") {
    const double pm = o.real("-phi_max", "random close packing phi_max [-]", 0.6, in_closed(0.0, 1.0));
    const double sl = o.real("-phi_slope", "slope b of Phi = phi_max - b I [-]", 0.2, positive());
    r.dilatancy = built("rheology linear dilatancy", [&] { return rheology::make_linear_dilatancy(pm, sl); });
  } else if (dil == "quadratic") {
    const auto c = o.reals("-phi_quad", "Phi(I) = c0 + c1 I + c2 I^2 coefficients [-]", {}, any_real(), 3);
    const auto range = o.reals("-phi_range", "valid I-range lo,hi [-]", {0.0, 1.0}, non_negative(), 2);
    if (c.size() != 3) throw InputError("option -rheology_phi_quad: expected three coefficients c0,c1,c2");
    if (range.size() != 2 || !(range[0] < range[1]))
      throw InputError("option -rheology_phi_range: expected two ordered values lo,hi with lo < hi");
    r.dilatancy = built("rheology quadratic dilatancy",
                        [&] { return rheology::make_quadratic_dilatancy(c[0], c[1], c[2], {range[0], range[1]}); });
  } else if (dil == "table") {
    const auto I = o.reals("-phi_table_I", "tabulated I values (increasing) [-]", {}, non_negative(), 4096);
    const auto phi = o.reals("-phi_table_phi", "tabulated phi values [-]", {}, in_closed(0.0, 1.0), 4096);
    r.dilatancy = built("rheology table dilatancy", [&] { return rheology::make_tabulated_dilatancy(I, phi); });
  }
  if (kind == Kind::compressible) {
    if (!r.dilatancy) throw InputError("option -rheology_phi_law: value 'none' not allowed for model C; expected linear, quadratic or table");
    r.mu_b = o.real("-mu_b", "bulk friction mu_b of Heyman et al. 2017 [-] (0: off)", 0.0, non_negative());
  }
  o.end();
  return r;
}

namespace {

// "  key: v0,v1,...": a list of reals as read_rheology reads it (one value: a scalar).
void write_key(std::ostream& out, const std::string& key, const std::vector<double>& values, int digits) {
  std::ostringstream v;
  v.precision(digits);
  for (std::size_t i = 0; i < values.size(); ++i) v << (i ? "," : "") << values[i];
  out << "  " << key << ": " << v.str() << "\n";
}

void write_law(std::ostream& out, const std::string& law_key, const rheology::LawParameters& p, int digits) {
  out << "  " << law_key << ": " << p.law << "\n";
  for (const auto& [key, values] : p.values) write_key(out, key, values, digits);
}

}  // namespace

void write_rheology(std::ostream& out, const rheology::Rheology& r, int digits) {
  out << "rheology:\n";
  if (!r.friction) {
    write_key(out, "viscosity", {r.eta}, digits);
    return;
  }
  write_law(out, "mu_law", r.friction->parameters(), digits);
  if (r.p_min != 0) write_key(out, "p_min", {r.p_min}, digits);
  if (r.dilatancy)
    write_law(out, "phi_law", r.dilatancy->parameters(), digits);
  else
    out << "  phi_law: none\n";
  if (r.mu_b != 0) write_key(out, "mu_b", {r.mu_b}, digits);
}

}  // namespace stripes::io
