// The value-noise texture (see value_noise.h).
#include "render/value_noise.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace vgrasp::sim::render {

const std::vector<uint8_t>& NoiseTexture() {
  static const std::vector<uint8_t> tex = [] {
    constexpr int G = kNoiseN / kNoisePerCell;  // lattice cells per side
    std::mt19937_64 rng(20070101);
    std::vector<float> lattice(G * G);
    for (auto& v : lattice) v = static_cast<float>((rng() >> 11) * (1.0 / 9007199254740992.0)) * 2 - 1;
    auto octave = [&](int x, int y, int per_cell) {
      const float fx = x / float(per_cell), fy = y / float(per_cell);
      const int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy);
      const float ax = fx - x0, ay = fy - y0;
      const float sx = ax * ax * (3 - 2 * ax), sy = ay * ay * (3 - 2 * ay);
      auto L = [&](int i, int j) { return lattice[(j % G) * G + (i % G)]; };
      return (1 - sy) * ((1 - sx) * L(x0, y0) + sx * L(x0 + 1, y0)) +
             sy * ((1 - sx) * L(x0, y0 + 1) + sx * L(x0 + 1, y0 + 1));
    };
    std::vector<uint8_t> t(kNoiseN * kNoiseN);
    for (int y = 0; y < kNoiseN; ++y)
      for (int x = 0; x < kNoiseN; ++x) {
        const float v = 0.7f * octave(x, y, kNoisePerCell) +
                        0.3f * octave((x * 5) % kNoiseN, (y * 5) % kNoiseN, kNoisePerCell);
        t[y * kNoiseN + x] = static_cast<uint8_t>(std::lround(std::clamp(v, -1.f, 1.f) * 127.5f + 127.5f));
      }
    return t;
  }();
  return tex;
}

}  // namespace vgrasp::sim::render
