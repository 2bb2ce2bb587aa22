// SplitMix64, the simulator's one 64-bit mixer: seeds of the backend's random
// generator, of each camera's noise and of each frame's noise slice (a fixed,
// specified function, so runs repeat across standard libraries).
#pragma once

#include <cstdint>

namespace vgrasp::sim {

inline uint64_t SplitMix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace vgrasp::sim
