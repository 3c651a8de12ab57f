#pragma once
// The short-wave tail of an onset search (`stripes onset`): where model C's surface mode has a
// k -> infinity limit (surface_limit.hpp, docs/model.md §15), its neutral angle and the limit at the
// ends of the search's bracket.
#include <cmath>
#include <string>

#include "stripes/model/physics.hpp"
#include "stripes/stability/onset.hpp"
#include "stripes/stability/surface_limit.hpp"

namespace stripes::stability {

// The short-wave tail k → ∞ of model C's surface mode (stability/surface_limit.hpp, docs/model.md
// §15): its neutral angle θ_∞, and the limit at the bracket's ends.
struct Tail {
  bool applies = false;
  std::string why;  // when it does not apply or θ_∞ was not found
  double theta_inf = NAN, lo = NAN, hi = NAN;  // [deg]
  SurfaceLimit at_lo, at_hi;
};

// From the search r over [theta_min, ...] of the given family; why says where it does not apply.
Tail short_wave_tail(const model::Physics& physics, const Onset& r, double theta_min, Family family);

}  // namespace stripes::stability
