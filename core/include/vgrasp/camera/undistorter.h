// vgrasp::Undistorter — removes lens distortion from whole images with a remap
// table computed once per camera (the "cached remap tables"): for each pixel of
// the output (ideal, pinhole) image it stores the real pixel to sample, then
// every Apply() is a bilinear lookup. Pixel centres are integers (OpenCV's
// convention); samples falling outside the source image give 0.
//
//   const Undistorter& und = vgrasp::CachedUndistorter(rig.left());  // built once
//   Image ideal = und.Apply(frame);      // same size, K of the camera, no distortion
#pragma once

#include <Eigen/Core>

#include <vector>

#include "vgrasp/camera/camera_model.h"
#include "vgrasp/image.h"

namespace vgrasp {

class Undistorter {
 public:
  // Output: the camera's size and pinhole K.
  explicit Undistorter(const CameraModel& camera);
  // Output: a pinhole camera with K_out and the given size.
  Undistorter(const CameraModel& camera, const Eigen::Matrix3d& K_out, int out_width, int out_height);

  // Undistorts an image of the camera's size (1 or 3 channels).
  // Throws Error(kBadInput) when the size does not match the camera.
  Image Apply(const Image& distorted) const;

  int width() const { return out_width_; }
  int height() const { return out_height_; }
  int source_width() const { return src_width_; }
  int source_height() const { return src_height_; }
  // Real (source) pixel sampled for output pixel (u, v); NaN where none exists.
  Eigen::Vector2f SourcePixel(int u, int v) const {
    const size_t i = static_cast<size_t>(v) * out_width_ + u;
    return {map_u_[i], map_v_[i]};
  }
  const std::vector<float>& map_u() const { return map_u_; }
  const std::vector<float>& map_v() const { return map_v_; }

 private:
  int out_width_ = 0, out_height_ = 0, src_width_ = 0, src_height_ = 0;
  std::vector<float> map_u_, map_v_;
};

// Process-wide cache keyed by model name, parameters and image size; thread-safe.
// Entries live as long as the process, so the reference stays valid.
const Undistorter& CachedUndistorter(const CameraModel& camera);

}  // namespace vgrasp
