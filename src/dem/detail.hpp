#pragma once
// Small pieces shared by the DEM's translation units (not part of the public interface).
#include <cstddef>
#include <vector>

#include "stripes/dem/system.hpp"

namespace stripes::dem::detail {

inline V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V3 operator*(double s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
inline double dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

// Parallel loops are only worth their start-up for more than a few hundred grains.
constexpr std::size_t kParallelMin = 512;

// Largest change of the rebuild test's mean-flow table between adjacent cell layers (x, y).
double max_jump(const std::vector<V3>& u);

}  // namespace stripes::dem::detail
