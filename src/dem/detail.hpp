#pragma once
// Small pieces shared by the DEM's translation units (not part of the public interface).
#include <cstddef>

#include "stripes/dem/system.hpp"

namespace stripes::dem::detail {

inline V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V3 operator*(double s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
inline double dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

// Parallel loops are only worth their start-up for more than a few hundred grains.
constexpr std::size_t kParallelMin = 512;

// The mean-flow velocity of the rebuild test at height z: piecewise linear between the centres of
// the cell layers (z0 + (b + 1/2) cz), constant beyond the first and the last.
struct Stream {
  const V3* u;
  int nz;
  double z0, inv_cz;
  V3 at(double z) const {
    const double f = (z - z0) * inv_cz - 0.5;
    if (nz == 1 || f <= 0) return u[0];
    if (f >= nz - 1) return u[nz - 1];
    const int b = static_cast<int>(f);
    const double w = f - b;
    return {u[b].x + w * (u[b + 1].x - u[b].x), u[b].y + w * (u[b + 1].y - u[b].y), 0.0};
  }
};

}  // namespace stripes::dem::detail
