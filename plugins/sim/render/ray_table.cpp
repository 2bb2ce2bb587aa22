// RayTable: the per-camera rays (see ray_table.h); eager or per tile on first use.
#include "render/ray_table.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <limits>
#include <mutex>
#include <string>

#include "vgrasp/error.h"

namespace vgrasp::sim {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// A camera ray through pixel (u, v) as (x/z, y/z); a pixel the model cannot
// unproject looks at nothing (background).
inline void PixelRay(const CameraModel& camera, double u, double v, float* x, float* y) {
  const Eigen::Vector3d r = camera.Unproject({u, v});
  const bool ok = std::isfinite(r.x()) && std::isfinite(r.y()) && std::fabs(r.z() - 1) < 1e-6;
  *x = ok ? static_cast<float>(r.x()) : 1e6f;
  *y = ok ? static_cast<float>(r.y()) : 1e6f;
}

}  // namespace

struct RayTable::Lazy {
  std::unique_ptr<CameraModel> camera;
  std::mutex mutex;
  std::unique_ptr<std::atomic<uint8_t>[]> centres_ready, samples_ready;
};

RayTable RayTable::Layout(const CameraModel& camera, int samples) {
  if (samples != 1 && samples != 4 && samples != 8 && samples != 16)
    throw Error(ExitCode::kConfig, "antialias samples must be 1, 4, 8 or 16 (got " +
                                       std::to_string(samples) + ")");
  RayTable t;
  t.width = camera.width();
  t.height = camera.height();
  t.samples = samples;
  const size_t n = static_cast<size_t>(t.width) * t.height;
  t.cx.resize(n);
  t.cy.resize(n);
  // Sub-sample offsets: every sample in its own row and column (n-rooks), so a
  // near-vertical or near-horizontal edge is resolved to 1/samples of a pixel.
  std::vector<int> perm;
  if (samples == 4) perm = {1, 3, 0, 2};  // rotated grid
  else if (samples == 8) perm = {0, 4, 7, 5, 2, 6, 1, 3};
  else if (samples == 16) for (int k = 0; k < 16; ++k) perm.push_back((k * 5) % 16);
  else perm = {0};
  for (int k = 0; k < samples; ++k) {
    t.sub_offsets.push_back(static_cast<float>((k + 0.5) / samples - 0.5));
    t.sub_offsets.push_back(static_cast<float>((perm[k] + 0.5) / samples - 0.5));
  }
  t.tiles_x = (t.width + kTile - 1) / kTile;
  t.tiles_y = (t.height + kTile - 1) / kTile;
  const size_t n_tile_px = static_cast<size_t>(t.tiles_x) * t.tiles_y * kTile * kTile;
  t.sx.resize(n_tile_px * samples);  // tile-major, see SampleIndex
  t.sy.resize(n_tile_px * samples);
  t.tile_bounds.assign(static_cast<size_t>(t.tiles_x) * t.tiles_y * 4, 0.f);
  return t;
}

// Writes through const: a lazy table is shared as const, its rays are filled in
// on first use under Lazy::mutex (the element storage is not a const object).
void RayTable::ComputeCentres(const CameraModel& camera, int tile, bool exact_bounds) const {
  const int tx = tile % tiles_x, ty = tile / tiles_x;
  float* ccx = const_cast<float*>(cx.data());
  float* ccy = const_cast<float*>(cy.data());
  float b[4] = {kInf, -kInf, kInf, -kInf};
  auto grow = [&](float x, float y) {
    b[0] = std::min(b[0], x), b[1] = std::max(b[1], x);
    b[2] = std::min(b[2], y), b[3] = std::max(b[3], y);
  };
  const int u0 = tx * kTile, v0 = ty * kTile;
  const int u1 = std::min(width, u0 + kTile), v1 = std::min(height, v0 + kTile);
  float spacing = 0;  // largest ray step between neighbouring pixel centres
  for (int v = v0; v < v1; ++v)
    for (int u = u0; u < u1; ++u) {
      const size_t p = static_cast<size_t>(v) * width + u;
      PixelRay(camera, u, v, &ccx[p], &ccy[p]);
      grow(ccx[p], ccy[p]);
      if (u > u0) spacing = std::max({spacing, std::fabs(ccx[p] - ccx[p - 1]), std::fabs(ccy[p] - ccy[p - 1])});
      if (v > v0) spacing = std::max({spacing, std::fabs(ccx[p] - ccx[p - width]), std::fabs(ccy[p] - ccy[p - width])});
    }
  if (!exact_bounds) {
    // Sub-samples lie within half a pixel of their centre: widen by a whole
    // spacing (a conservative superset of the exact bounds).
    const float m = spacing + 1e-6f;
    b[0] -= m, b[1] += m, b[2] -= m, b[3] += m;
  }
  float* tb = const_cast<float*>(&tile_bounds[static_cast<size_t>(tile) * 4]);
  if (exact_bounds) {
    ComputeSamples(camera, tile);  // from the centres just computed
    for (int v = v0; v < v1; ++v)
      for (int u = u0; u < u1; ++u) {
        const size_t q = SampleIndex(u, v);
        for (int k = 0; k < samples; ++k) grow(sx[q + k], sy[q + k]);
      }
  }
  std::copy(b, b + 4, tb);
}

// Sub-sample rays from the tile's (exact) centre rays: bilinear in the 2x2
// centres around the sample (extrapolated by < 0.5 px at the tile's border, so
// a tile needs only its own centres). The ray map is smooth on a pixel's scale:
// the error is about |d2ray/dpixel2| / 8 px^2: measured <= 1.5e-3 px for the
// strongest lens of tests/sim (test InterpolatedSubSampleRaysMatchTheModel),
// far below the anti-aliasing's 1/4 px sample spacing; it saves the model's
// (iterative) Unproject for 4-16 rays per pixel. Pixels next to a ray the model cannot unproject, and tiles one
// pixel wide or high, use the exact rays.
void RayTable::ComputeSamples(const CameraModel& camera, int tile) const {
  const int tx = tile % tiles_x, ty = tile / tiles_x;
  float* csx = const_cast<float*>(sx.data());
  float* csy = const_cast<float*>(sy.data());
  const int u0 = tx * kTile, v0 = ty * kTile;
  const int u1 = std::min(width, u0 + kTile), v1 = std::min(height, v0 + kTile);
  bool interpolate = u1 - u0 >= 2 && v1 - v0 >= 2;
  for (int v = v0; v < v1 && interpolate; ++v)
    for (int u = u0; u < u1; ++u) {
      const size_t p = static_cast<size_t>(v) * width + u;
      if (!(std::fabs(cx[p]) < 1e5f && std::fabs(cy[p]) < 1e5f)) interpolate = false;
    }
  if (!interpolate) {
    for (int v = v0; v < v1; ++v)
      for (int u = u0; u < u1; ++u) {
        const size_t q = SampleIndex(u, v);
        for (int k = 0; k < samples; ++k)
          PixelRay(camera, u + sub_offsets[2 * k], v + sub_offsets[2 * k + 1], &csx[q + k], &csy[q + k]);
      }
    return;
  }
  // Per sample k and pixel position class (first, inner, last column or row):
  // the 2x2 cell's offset from the pixel and the weight of its far side.
  struct Axis {
    int off[3];
    double f[3];
  };
  std::vector<Axis> ax(samples), ay(samples);
  for (int k = 0; k < samples; ++k) {
    for (int a = 0; a < 2; ++a) {
      const double d = sub_offsets[2 * k + a];
      Axis& A = a == 0 ? ax[k] : ay[k];
      const int inner = d < 0 ? -1 : 0;
      A.off[1] = inner, A.f[1] = d - inner;
      A.off[0] = 0, A.f[0] = d;       // first column/row: the cell to the right/below
      A.off[2] = -1, A.f[2] = d + 1;  // last: the cell to the left/above
    }
  }
  for (int v = v0; v < v1; ++v) {
    const int cy_class = v == v0 ? 0 : (v == v1 - 1 ? 2 : 1);
    for (int u = u0; u < u1; ++u) {
      const int cx_class = u == u0 ? 0 : (u == u1 - 1 ? 2 : 1);
      const size_t p = static_cast<size_t>(v) * width + u;
      const size_t q = SampleIndex(u, v);
      for (int k = 0; k < samples; ++k) {
        // At the tile's border the cell stays inside the tile (f extrapolates
        // by at most half a pixel).
        const int ox = ax[k].off[cx_class], oy = ay[k].off[cy_class];
        const double fx = ax[k].f[cx_class], fy = ay[k].f[cy_class];
        const size_t c = p + static_cast<std::ptrdiff_t>(oy) * width + ox;
        const double w00 = (1 - fx) * (1 - fy), w10 = fx * (1 - fy), w01 = (1 - fx) * fy, w11 = fx * fy;
        csx[q + k] = static_cast<float>(w00 * cx[c] + w10 * cx[c + 1] + w01 * cx[c + width] + w11 * cx[c + width + 1]);
        csy[q + k] = static_cast<float>(w00 * cy[c] + w10 * cy[c + 1] + w01 * cy[c + width] + w11 * cy[c + width + 1]);
      }
    }
  }
}

RayTable RayTable::Build(const CameraModel& camera, int samples) {
  RayTable t = Layout(camera, samples);
  const int n_tiles = t.tiles_x * t.tiles_y;
  // Sub-samples are interpolated from the centres; ComputeCentres(exact) does both.
  for (int tile = 0; tile < n_tiles; ++tile) t.ComputeCentres(camera, tile, /*exact_bounds=*/true);
  return t;
}

std::shared_ptr<const RayTable> RayTable::BuildLazy(const CameraModel& camera, int samples) {
  auto t = std::make_shared<RayTable>(Layout(camera, samples));
  const size_t n_tiles = static_cast<size_t>(t->tiles_x) * t->tiles_y;
  t->lazy_ = std::make_shared<Lazy>();
  t->lazy_->camera = camera.Clone();
  t->lazy_->centres_ready.reset(new std::atomic<uint8_t>[n_tiles]);
  t->lazy_->samples_ready.reset(new std::atomic<uint8_t>[n_tiles]);
  for (size_t i = 0; i < n_tiles; ++i) {
    t->lazy_->centres_ready[i].store(0, std::memory_order_relaxed);
    t->lazy_->samples_ready[i].store(0, std::memory_order_relaxed);
  }
  return t;
}

void RayTable::PrepareCentres(int tx0, int ty0, int tx1, int ty1) const {
  if (!lazy_) return;
  for (int ty = ty0; ty <= ty1; ++ty)
    for (int tx = tx0; tx <= tx1; ++tx) {
      const int tile = ty * tiles_x + tx;
      if (lazy_->centres_ready[tile].load(std::memory_order_acquire)) continue;
      std::lock_guard<std::mutex> lock(lazy_->mutex);
      if (lazy_->centres_ready[tile].load(std::memory_order_relaxed)) continue;
      ComputeCentres(*lazy_->camera, tile, /*exact_bounds=*/false);
      lazy_->centres_ready[tile].store(1, std::memory_order_release);
    }
}

void RayTable::PrepareSamples(int tile) const {
  if (!lazy_ || lazy_->samples_ready[tile].load(std::memory_order_acquire)) return;
  std::lock_guard<std::mutex> lock(lazy_->mutex);
  if (lazy_->samples_ready[tile].load(std::memory_order_relaxed)) return;
  if (!lazy_->centres_ready[tile].load(std::memory_order_relaxed)) {  // samples interpolate the centres
    ComputeCentres(*lazy_->camera, tile, /*exact_bounds=*/false);
    lazy_->centres_ready[tile].store(1, std::memory_order_release);
  }
  ComputeSamples(*lazy_->camera, tile);
  lazy_->samples_ready[tile].store(1, std::memory_order_release);
}

}  // namespace vgrasp::sim
