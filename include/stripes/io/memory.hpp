#pragma once
// How much memory this process can still take: the smaller of the kernel's estimate of what can be
// allocated without swapping (MemAvailable) and what the control group, if any, still allows.
#include <cstdint>

namespace stripes::io {

// Bytes; 0 when it cannot be found out (then nothing is refused for lack of memory).
std::uint64_t available_memory();

}  // namespace stripes::io
