// vgrasp::sim::Renderer — CPU ray casting through a camera model.
//
// For each output pixel the ray is the camera model's own Unproject of that
// (real, distorted) pixel, so every model's distortion is reproduced exactly:
// for radial2 that is the closed-form eq. 5 ideal pixel. Rays are computed once
// per camera into a RayTable (pixel centres plus N anti-aliasing sub-samples
// per pixel, and the bounds of 16x16-pixel tiles in normalised coordinates).
// A frame is then: per tile, the primitives whose projected footprint (convex
// hull of a conservative solid, clipped at the near plane) can meet its rays;
// a visibility pass (nearest hit per pixel centre); Lambertian shading; pixels
// whose hit region (primitive, checker cell) differs from a neighbour's are
// re-rendered with the N sub-samples (box-filter anti-aliasing); then exposure
// and sensor noise (deterministic for a seed and frame index).
//
//   RayTable table = RayTable::Build(camera);             // once per camera model
//   Image img = Render(scene, table, T_world_cam, options);
#pragma once

#include <cstdint>
#include <vector>

#include "scene.h"
#include "vgrasp/camera/camera_model.h"
#include "vgrasp/image.h"

namespace vgrasp::sim {

class RayTable {
 public:
  static constexpr int kTile = 16;
  // samples: anti-aliasing sub-samples per edge pixel, 4 (rotated grid), 8 or 16 (n-rooks).
  static RayTable Build(const CameraModel& camera, int samples = 4);

  int width = 0, height = 0, samples = 0;
  int tiles_x = 0, tiles_y = 0;
  // Pixel-centre rays (x/z, y/z), structure of arrays, row-major.
  std::vector<float> cx, cy;
  // Sub-sample rays: pixel p, sample k at index p * samples + k.
  std::vector<float> sx, sy;
  std::vector<float> sub_offsets;  // 2 * samples pixel offsets (du, dv)
  // Per tile: normalised-coordinate bounds [xmin, xmax, ymin, ymax].
  std::vector<float> tile_bounds;
  bool empty() const { return width == 0; }
};

struct RenderOptions {
  double exposure = 1.0;         // multiplies all light
  double noise_sigma = 0;        // Gaussian sensor noise, 8-bit levels
  uint64_t seed = 1;
  uint64_t frame_index = 0;      // with seed, selects the noise pattern
  bool antialias = true;
  bool grayscale = false;        // 1-channel output
  // Motion blur: average of `blur_steps` renders from T_world_cam to T_world_cam_end.
  int blur_steps = 1;
};

// T_world_cam_end: the camera pose at the end of the exposure (motion blur only).
Image Render(const Scene& scene, const RayTable& table, const Transform& T_world_cam,
             const RenderOptions& options, const Transform* T_world_cam_end = nullptr);

}  // namespace vgrasp::sim
