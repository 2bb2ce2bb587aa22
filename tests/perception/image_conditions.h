// Imaging conditions that the perception benchmarks and tests vary, understood by
// both image sources: the simulator (sim_stereo.h) and the independent renderer
// (independent_renderer.h). Defaults = the plain benchmark scene.
#pragma once

#include <Eigen/Core>

namespace vgrasp::testing {

struct ImageConditions {
  double noise_sigma = 0;                    // Gaussian sensor noise, 8-bit levels
  double lighting = 1.0;                     // multiplies all radiance (×0.3 … ×2)
  Eigen::Vector3d cast_rgb{1.0, 1.0, 1.0};   // illuminant colour: per-channel gain (R, G, B)
  double motion_blur_px = 0;                 // length (px) of a linear motion blur centred on the pose
  double occluded_side_fraction = 0;         // of side 0 (corner 0 → 1), hidden mid-side by a grey strip
  bool second_red_object = false;            // a red disc below the mark, in its plane
};

}  // namespace vgrasp::testing
