// The noise texture of TextureKind::kNoise materials: tileable value noise,
// 512 x 512 texels of one byte (value = byte / 127.5 - 1, in [-1, 1]), 32
// texels per lattice cell, two octaves; fixed, independent of the seed.
// A surface point (u, v) in mm on a material of scale cell_mm reads texel
// TexelIndex(u, v, kNoisePerCell / cell_mm) (nearest texel, wrapped).
#pragma once

#include <cstdint>
#include <vector>

namespace vgrasp::sim::render {

constexpr int kNoiseN = 512, kNoisePerCell = 32;
static_assert(kNoiseN == 1 << 9, "the vector texel lookup shifts rows by 9");

// 256 KB, cache-resident; built on first use.
const std::vector<uint8_t>& NoiseTexture();

// floor() without a libm call (x86-64 baseline has no SSE4.1 round instruction).
inline int FastFloor(float x) {
  const int i = static_cast<int>(x);
  return i - (x < static_cast<float>(i));
}

// scale: texels per mm (kNoisePerCell / cell_mm).
inline int TexelIndex(float u_mm, float v_mm, float scale) {
  const int i = FastFloor(u_mm * scale) & (kNoiseN - 1);
  const int j = FastFloor(v_mm * scale) & (kNoiseN - 1);
  return j * kNoiseN + i;
}

inline float TexelValue(uint8_t texel) { return texel * (1.f / 127.5f) - 1.f; }

}  // namespace vgrasp::sim::render
