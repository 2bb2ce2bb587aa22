// Sensor noise: the Gaussian table and each frame's slice of it (see sensor_noise.h).
#include "render/sensor_noise.h"

#include <cmath>
#include <random>
#include <vector>

#include "split_mix64.h"

namespace vgrasp::sim::render {
namespace {

const std::vector<float>& GaussianTable() {
  static const std::vector<float> table = [] {
    constexpr size_t N = 1u << 21;  // > one 768x576x3 frame
    std::vector<float> t(N);
    std::mt19937_64 rng(0x5EED5EEDull);
    auto uniform = [&] { return ((rng() >> 11) + 0.5) * (1.0 / 9007199254740992.0); };
    for (size_t i = 0; i < N; i += 2) {
      const double r = std::sqrt(-2 * std::log(uniform())), a = 2 * M_PI * uniform();
      t[i] = static_cast<float>(r * std::cos(a));
      t[i + 1] = static_cast<float>(r * std::sin(a));
    }
    return t;
  }();
  return table;
}

}  // namespace

const float* SensorNoise(uint64_t seed, uint64_t frame_index, size_t samples) {
  const std::vector<float>& gauss = GaussianTable();
  const size_t span = gauss.size() > samples ? gauss.size() - samples : 1;
  return gauss.data() + SplitMix64(seed * 0x9E3779B97F4A7C15ull ^ SplitMix64(frame_index)) % span;
}

}  // namespace vgrasp::sim::render
