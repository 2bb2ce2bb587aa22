#include "vgrasp/camera/undistorter.h"

#include <cmath>
#include <cstdio>
#include <deque>
#include <limits>
#include <memory>
#include <mutex>
#include <string>

#include "vgrasp/error.h"

namespace vgrasp {

Undistorter::Undistorter(const CameraModel& camera)
    : Undistorter(camera, camera.K(), camera.width(), camera.height()) {}

Undistorter::Undistorter(const CameraModel& camera, const Eigen::Matrix3d& K, int w, int h)
    : out_width_(w), out_height_(h), src_width_(camera.width()), src_height_(camera.height()) {
  map_u_.resize(static_cast<size_t>(w) * h);
  map_v_.resize(map_u_.size());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const Eigen::Vector2d n((u - K(0, 2)) / K(0, 0), (v - K(1, 2)) / K(1, 1));
      const Eigen::Vector2d real = camera.Distort(n);
      const size_t i = static_cast<size_t>(v) * w + u;
      map_u_[i] = real.allFinite() ? static_cast<float>(real.x()) : nan;
      map_v_[i] = real.allFinite() ? static_cast<float>(real.y()) : nan;
    }
}

Image Undistorter::Apply(const Image& src) const {
  if (src.width != src_width_ || src.height != src_height_ || src.empty())
    throw Error(ExitCode::kBadInput, "image is " + std::to_string(src.width) + "x" +
                                         std::to_string(src.height) + " but the camera model is " +
                                         std::to_string(src_width_) + "x" + std::to_string(src_height_));
  const int c = src.channels;
  Image out(out_width_, out_height_, c);
  const uint8_t* s = src.data();
  uint8_t* d = out.data();
  const size_t stride = src.stride();
  for (size_t i = 0; i < map_u_.size(); ++i) {
    const float x = map_u_[i], y = map_v_[i];
    if (!(x > -1 && y > -1 && x < src_width_ && y < src_height_)) continue;  // NaN too
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const float ax = x - x0, ay = y - y0;
    const float w[4] = {(1 - ax) * (1 - ay), ax * (1 - ay), (1 - ax) * ay, ax * ay};
    const int xs[4] = {x0, x0 + 1, x0, x0 + 1}, ys[4] = {y0, y0, y0 + 1, y0 + 1};
    for (int ch = 0; ch < c; ++ch) {
      float acc = 0;
      for (int k = 0; k < 4; ++k)
        if (xs[k] >= 0 && ys[k] >= 0 && xs[k] < src_width_ && ys[k] < src_height_)
          acc += w[k] * s[ys[k] * stride + static_cast<size_t>(xs[k]) * c + ch];
      d[i * c + ch] = static_cast<uint8_t>(std::min(255.f, std::max(0.f, std::round(acc))));
    }
  }
  return out;
}

const Undistorter& CachedUndistorter(const CameraModel& camera) {
  static std::mutex mutex;
  static std::deque<std::pair<std::string, std::shared_ptr<Undistorter>>> cache;
  std::string key = camera.model_name() + "/" + std::to_string(camera.width()) + "x" +
                    std::to_string(camera.height());
  const Eigen::VectorXd p = camera.params();
  for (int i = 0; i < p.size(); ++i) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "/%.17g", p[i]);
    key += buf;
  }
  std::lock_guard<std::mutex> lock(mutex);
  for (const auto& [k, u] : cache)
    if (k == key) return *u;
  auto made = std::make_shared<Undistorter>(camera);
  // Never evicted: references handed out stay valid, and a process meets only
  // a handful of distinct cameras (each table is 8 bytes per pixel).
  cache.emplace_back(key, made);
  return *made;
}

}  // namespace vgrasp
