#include "spectral.hpp"

#include <cmath>


namespace stripes::apps {

void read_spectral(io::Options& o, const std::string& prefix, const Problem& p, Spectral& s) {
  const int n = p.main.model ? p.main.model->column().degree() : 32;
  const int def_check = study::check_degree(n);
  const auto check = static_cast<int>(o.integer(
      "-check_degree", "column degree of the resolution check (default: the first degree >= 3n/4 non-nested with n)",
      def_check, io::int_in(4, 400)));
  // The layer map's surface rows carry 1/β²: before the base state was kept in the frame of its surface
  // (model::Frame) its round-off floor rose fast beyond degree ~70 (k = 100, δ = 0.149: σ off by 8e-6 at
  // 107 and 134, which agreed to 1e-6 with each other). In the frame it is off by 2e-6 at 84 and 107 and
  // 1e-5 at 134 (docs/numerics.md), so its ladder stops at 107 unless asked otherwise: the bulk modes a
  // `stable` must account for need those degrees on this map (29.12°, k = 1.78, δ = 1: −0.721 ± 0.09 at 67).
  const bool layer = p.main.model && p.main.model->column().map().map == column::Map::layer;
  const auto max_degree = static_cast<int>(o.integer(
      "-max_degree",
      "largest column degree the automatic refinement may use (default max(n, 140): QZ on row-equilibrated operators "
      "stays accurate there; max(n, 107) on the layer map, whose round-off rises beyond; docs/numerics.md)",
      std::max(n, layer ? 107 : 140), io::int_in(8, 400)));
  const bool sqrt_map = p.main.model && p.main.model->column().map().map == column::Map::sqrt_surface;
  // Measured on model C's stripe mode (docs/numerics.md): k = 100 converges at degree 52 on it where
  // the sqrt map does not at 134. Not measured for model I's modes.
  const bool comp = p.main.model && p.main.model->physics().kind == model::Kind::compressible;
  s.follow.on = o.flag("-follow",
                       "digits of a certified growing mode that do not converge on the main ladder from a second ladder on the "
                       "layer map with delta = column::layer_for(k, h) = sqrt(h/k)/3 (the verdict stays the main ladder's; "
                       "needs -column_map sqrt; default: on for model C on the sqrt map; docs/numerics.md)",
                       comp && sqrt_map);
  s.follow.max_degree = static_cast<int>(o.integer(
      "-follow_max_degree", "largest degree of the ladders that follow the layer (their round-off rises beyond)", 67,
      io::int_in(8, 400)));
  if (s.follow.on && !sqrt_map)
    throw io::InputError("option -" + prefix + "follow: needs the sqrt map as the main column's map (-column_map sqrt)");
  auto& st = s.settings;
  st.family = stability::parse_family(o.choice(
      "-family",
      "which eigenvalues the verdict is about at k_x = 0: any, stationary (real) or oscillatory (complex pairs); "
      "a family's verdict says whether that family grows (docs/numerics.md)",
      {"any", "stationary", "oscillatory"}, "any"));
  st.auto_refine = o.flag("-auto", "raise the resolution at unresolved points (up to -" + prefix + "max_degree)", true);
  st.classify.agree_tol = o.real("-agree_tol", "relative agreement of two resolutions for a converged eigenvalue [-]",
                                 1e-6, io::in_open(0.0, 1.0));
  st.classify.drift_tol = o.real("-drift_tol", "largest drift / nearest-eigenvalue spacing of a converged eigenvalue [-]",
                                 1e-2, io::in_open(0.0, 1.0));
  st.classify.band_tol = o.real("-band_tol", "distance to the continuous spectrum, relative to its extent, that labels an unconverged eigenvalue continuum [-]",
                                0.1, io::in_open(0.0, 1.0));
  st.sign_factor = o.real("-sign_factor",
                          "safety factor of the sign certificate: the sign of an eigenvalue is certain when |Re sigma| > this x "
                          "its error estimate [-]",
                          10.0, io::positive());
  st.climb_for_digits = o.flag("-digits",
                               "once the sign is certain, climb the ladder on until the growth rate's digits converge "
                               "(agree_tol); false: stop at the certified sign (the growth rate then carries its error)",
                               prefix != "onset_");
  st.window = o.real("-window",
                     "stable needs every non-continuum eigenvalue with Re sigma > -window certified left of 0 "
                     "[sqrt(g/d)]",
                     1.0, io::positive());
  st.classify.margin = o.real("-margin",
                              "continuum members with Re sigma > -margin must be shown members by their movement over three "
                              "resolutions [sqrt(g/d)]",
                              1e-2, io::positive());
  st.classify.rate_scale = o.real("-rate_scale", "absolute floor of the agreement test [sqrt(g/d)]", 1e-3, io::positive());
  if (check == n)
    throw io::InputError("option -" + prefix + "check_degree: value '" + std::to_string(n) +
                         "' equals the column degree; expected a different degree");
  if (!stability::non_nested(check, n))
    throw io::InputError("option -" + prefix + "check_degree: value '" + std::to_string(check) +
                         "' shares grid points with degree " + std::to_string(n) +
                         " (nested grids let a discretised continuous spectrum pass the check); expected a degree "
                         "coprime with it, not both odd, e.g. " + std::to_string(def_check));
  s.degrees = st.auto_refine ? stability::degree_ladder(n, check, max_degree, 1.25) : std::vector<int>{check, n};
}

std::string verdict_words(const stability::Point& pt) {
  std::string w = stability::verdict_name(pt.verdict);
  if (pt.reason != stability::Reason::none) w += " (" + stability::reason_text(pt.reason) + ")";
  return w;
}

}  // namespace stripes::apps
