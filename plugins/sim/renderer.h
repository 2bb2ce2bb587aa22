// vgrasp::sim::Renderer — CPU ray casting through a camera model.
//
// Rays come from a RayTable (render/ray_table.h), computed once per camera
// model. A frame is, per 16x16-pixel tile: the candidate primitives whose
// conservative footprint can meet its rays (render/camera_scene.h,
// render/tile_culling.h); the nearest hit per pixel centre
// (render/hit_kernels.h); Lambertian shading (render/shading.h); then pixels
// whose hit region (primitive, checker cell) differs from a neighbour's are
// re-rendered from the table's N sub-samples (box-filter anti-aliasing,
// render/anti_aliasing.h); then exposure and sensor noise, deterministic for a
// seed and frame index (render/sensor_noise.h, render/frame_output.h).
//
//   RayTable table = RayTable::Build(camera);             // once per camera model
//   Image img = Render(scene, table, T_world_cam, options);
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "render/ray_table.h"
#include "scene.h"
#include "vgrasp/image.h"

namespace vgrasp::sim {

// What a render did, summed over its passes (motion blur steps); filled only
// when RenderOptions::stats points here. Times are thread CPU time (the build
// machines are shared: wall time says little).
struct RenderStats {
  int passes = 0;
  double tiles_ms = 0;         // scene preparation and the tile passes
  double visibility_ms = 0;    // of which nearest hits
  double shading_ms = 0;       // of which shading
  double antialias_ms = 0;
  size_t primitives = 0;       // visible primitives after back-face culling (last pass)
  size_t tiles = 0;            // tiles of the image (last pass)
  size_t candidates = 0;       // candidates summed over the tiles (last pass)
  size_t edge_pixels = 0;      // anti-aliased pixels (summed)
  // Primitives that are candidates in more than a quarter of the tiles (last pass).
  std::vector<std::pair<std::string, int>> wide_primitives;

  std::string Summary() const;  // a few lines for a terminal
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
  // Tracking window: render only these pixels (empty = the whole image). The
  // result marks it as Image::valid and is 0 outside; inside, every pixel equals
  // the whole frame's (same rays, anti-aliasing and noise).
  ImageRect window;
  RenderStats* stats = nullptr;  // non-null: filled (costs a few clock reads per tile)
};

// T_world_cam_end: the camera pose at the end of the exposure (motion blur only).
Image Render(const Scene& scene, const RayTable& table, const Transform& T_world_cam,
             const RenderOptions& options, const Transform* T_world_cam_end = nullptr);
// The same into `image`, reusing its pixel buffer when it has the frame's size
// and channels and no other owner (no allocation; only what the previous frame
// wrote outside the new window is cleared). A buffer handed out and still held
// elsewhere is never written: a new one is allocated.
void RenderInto(const Scene& scene, const RayTable& table, const Transform& T_world_cam,
                const RenderOptions& options, Image* image, const Transform* T_world_cam_end = nullptr);

}  // namespace vgrasp::sim
