#include "stripes/stability/onset_tail.hpp"

#include <algorithm>
#include <exception>

namespace stripes::stability {

Tail short_wave_tail(const model::Physics& physics, const Onset& r, double theta_min, Family family) {
  Tail t;
  const double d = M_PI / 180.0;
  if (physics.kind != model::Kind::compressible || physics.p_min > 0) {
    t.why = "not model C with P0 = 0: the surface layer has no k^-1/2 limit";
    return t;
  }
  if (family == Family::oscillatory) {
    t.why = "the limit's mode is real: it says nothing of the oscillatory family";
    return t;
  }
  t.applies = true;
  try {
    auto ph = physics;
    ph.theta = r.lo * d;
    t.at_lo = surface_limit(surface_layer_coefficients(ph));
    ph.theta = r.hi * d;
    t.at_hi = surface_limit(surface_layer_coefficients(ph));
    // θ_∞ from the search's lowest angle to its highest (the capped end): the limit solver loses s₀
    // within ~0.01° above θ_∞ (docs/model.md §15), so the bracket's own ends may show none.
    double top = theta_min;
    for (const auto& m : r.history) top = std::max(top, m.theta);
    ph.theta = top * d;
    if (surface_limit(surface_layer_coefficients(ph)).sign > 0) {
      // 4e-4 deg: the step the extrapolation to s₀ = 0 was validated with (tests/stability/test_surface_limit.cpp).
      const auto o = surface_limit_onset(physics, theta_min * d, top * d, 4e-4 * d);
      t.theta_inf = o.theta / d, t.lo = o.lo / d, t.hi = o.hi / d;
    } else {
      t.why = "no growing limit mode at " + std::to_string(top) + " deg, the search's highest angle";
    }
  } catch (const std::exception& e) {
    t.why = e.what();
  }
  return t;
}

}  // namespace stripes::stability
