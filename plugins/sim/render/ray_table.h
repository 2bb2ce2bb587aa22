// vgrasp::sim::RayTable — the camera rays of every pixel, computed once per
// camera model: for each output pixel the ray is the model's own Unproject of
// that (real, distorted) pixel, so every model's distortion is reproduced
// exactly (for radial2 the closed-form eq. 5 ideal pixel). It holds the pixel
// centres, N anti-aliasing sub-samples per pixel (bilinear in the tile's exact
// centre rays, error <= 1.5e-3 px even for the tests' strong lenses, see
// ComputeSamples) and the bounds of 16x16-pixel tiles in normalised coordinates.
// Rays are (x/z, y/z) in the camera frame.
//
//   RayTable table = RayTable::Build(camera);          // or BuildLazy: per tile on first use
#pragma once

#include <algorithm>
#include <cstddef>
#include <memory>
#include <vector>

#include "render/no_init_allocator.h"
#include "vgrasp/camera/camera_model.h"
#include "vgrasp/image.h"

namespace vgrasp::sim {

class RayTable {
 public:
  static constexpr int kTile = 16;
  // samples: anti-aliasing sub-samples per edge pixel, 4 (rotated grid), 8 or 16 (n-rooks).
  static RayTable Build(const CameraModel& camera, int samples = 4);
  // The same rays, computed per 16x16 tile the first time a frame needs them
  // (centre rays of the tiles a frame covers; sub-sample rays only of tiles with
  // anti-aliased edge pixels): a tracking window costs only its own tiles, and a
  // whole frame only the sub-samples of its edge tiles. Thread-safe (the render
  // calls Prepare*). Keeps a clone of the camera. Images are bit-identical to
  // Build()'s (tile bounds are widened by a ray spacing, which only adds
  // primitives that hit no ray of the tile to its candidate list).
  static std::shared_ptr<const RayTable> BuildLazy(const CameraModel& camera, int samples = 4);
  // Make the centre rays and bounds of every tile meeting R (pixels) valid.
  void PrepareCentres(int tx0, int ty0, int tx1, int ty1) const;
  // Make the sub-sample rays of tile `tile` valid.
  void PrepareSamples(int tile) const;
  bool lazy() const { return lazy_ != nullptr; }

  int width = 0, height = 0, samples = 0;
  int tiles_x = 0, tiles_y = 0;
  // Pixel-centre rays (x/z, y/z), structure of arrays, row-major.
  RayVector cx, cy;
  // Sub-sample rays, tile-major (a tile's samples are one contiguous block, so
  // a lazy table touches one page per edge tile, not one per tile row): pixel
  // (u, v), sample k at index SampleIndex(u, v) + k.
  RayVector sx, sy;
  size_t SampleIndex(int u, int v) const {
    const size_t tile = static_cast<size_t>(v / kTile) * tiles_x + u / kTile;
    return ((tile * kTile + v % kTile) * kTile + u % kTile) * samples;
  }
  std::vector<float> sub_offsets;  // 2 * samples pixel offsets (du, dv)
  // Per tile: normalised-coordinate bounds [xmin, xmax, ymin, ymax].
  std::vector<float> tile_bounds;
  bool empty() const { return width == 0; }
  // The pixels of tile (tx, ty) inside R.
  ImageRect TileRect(int tx, int ty, const ImageRect& R) const {
    const int u0 = std::max(R.x, tx * kTile), v0 = std::max(R.y, ty * kTile);
    const int u1 = std::min({width, tx * kTile + kTile, R.x2()});
    const int v1 = std::min({height, ty * kTile + kTile, R.y2()});
    return {u0, v0, u1 - u0, v1 - v0};
  }

 private:
  struct Lazy;
  static RayTable Layout(const CameraModel& camera, int samples);
  void ComputeCentres(const CameraModel& camera, int tile, bool exact_bounds) const;
  void ComputeSamples(const CameraModel& camera, int tile) const;
  std::shared_ptr<Lazy> lazy_;
};

}  // namespace vgrasp::sim
