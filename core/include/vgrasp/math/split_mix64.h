// vgrasp::SplitMix64 — Steele, Lea and Flood's 64-bit mixing function
// (SplitMix64's output step): decorrelates seeds, e.g. a scenario seed and a
// frame index, before they seed a generator or pick a noise offset. A pure
// function of its argument, the same on every platform.
//
//   std::mt19937_64 rng(vgrasp::SplitMix64(seed));
#pragma once

#include <cstdint>

namespace vgrasp {

inline uint64_t SplitMix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace vgrasp
