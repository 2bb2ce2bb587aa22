// Sensor noise: one fixed table of standard normal samples (Box–Muller on
// mt19937_64, whose output is specified), of which each frame reads a
// contiguous slice chosen by seed and frame index: sample k of a frame (pixel
// p, channel c of C: k = p * C + c) is slice[k], windowed or not, so a window's
// pixels equal the whole frame's. Deterministic across runs and libraries.
#pragma once

#include <cstddef>
#include <cstdint>

namespace vgrasp::sim::render {

// The frame's slice of at least `samples` values (samples <= 2^21: a 768x576x3 frame fits).
const float* SensorNoise(uint64_t seed, uint64_t frame_index, size_t samples);

}  // namespace vgrasp::sim::render
