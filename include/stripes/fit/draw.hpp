#pragma once
// A uniform integer from the raw output of a 64-bit engine, by an explicit algorithm: the bootstrap's
// block draws (and so every bootstrap error) are then the same with every standard library, which
// std::uniform_int_distribution does not promise (its algorithm is unspecified).
#include <cstdint>
#include <random>

namespace stripes::fit {

// Uniform in [0, n), n >= 1, without bias: Lemire's multiply-and-reject (D. Lemire, "Fast random
// integer generation in an interval", ACM TOMACS 29, 2019). The high word of x n, x the engine's
// 64 bits, is the draw; x is redrawn while the low word is below 2^64 mod n, which leaves exactly
// floor(2^64 / n) values of x for each result.
inline std::uint64_t uniform_below(std::mt19937_64& rng, std::uint64_t n) {
  unsigned __int128 m = static_cast<unsigned __int128>(rng()) * n;
  auto low = static_cast<std::uint64_t>(m);
  if (low < n) {
    const std::uint64_t threshold = (0 - n) % n;  // 2^64 mod n
    while (low < threshold) {
      m = static_cast<unsigned __int128>(rng()) * n;
      low = static_cast<std::uint64_t>(m);
    }
  }
  return static_cast<std::uint64_t>(m >> 64);
}

}  // namespace stripes::fit
