// A second image source for the perception tests and benchmarks (issue 15),
// sharing no code with plugins/sim/renderer.cpp. Where the simulator casts a ray
// per pixel (Unproject) and anti-aliases with a box filter of 16 sub-samples,
// this one goes the other way: each planar polygon of the scene (the mark, its
// board, an occluding strip, a second red object) is projected FORWARD through
// the camera model's Project, its distorted outline subdivided until the chord
// is within 1e-4 px of the curve, and every pixel receives the EXACT area of the
// outline inside it (signed-area accumulation along scanlines; no sampling).
// Then flat Lambertian shading per polygon, a lighting scale and colour cast,
// optional motion blur, Gaussian sensor noise, 8-bit BGR.
//
// Frames: T_left_rect is the mark's pose in the left camera (rect frame of
// vgrasp/perception/rectangle_pose.h: z away from the camera), mm. Pixel (u, v)
// covers [u − ½, u + ½] × [v − ½, v + ½] (its centre is the integer position).
//
//   IndependentStereoSource src(LoadStereoRig("chapter2007"));
//   IndependentScene s;  s.T_left_rect = T;  s.noise_sigma = 4;
//   IndependentStereoPair p = src.Render(s);   // p.left.image, p.left.corners_px, p.right...
#pragma once

#include <Eigen/Core>

#include <array>
#include <vector>

#include "perception/image_conditions.h"
#include "vgrasp/camera/camera_model.h"
#include "vgrasp/camera/stereo_rig.h"
#include "vgrasp/image.h"
#include "vgrasp/math/rigid_transform.h"

namespace vgrasp::testing {

// What the scene looks like; every default is the plain benchmark scene.
struct IndependentScene {
  Transform T_left_rect = Transform::Identity();
  double width_mm = 100, height_mm = 100;
  ImageConditions conditions;       // noise, lighting, cast, blur (along +u), occlusion, second red object
  unsigned seed = 1;                // noise pattern (the right image uses seed + 1)
};

struct IndependentView {
  Image image;                                  // 8-bit BGR
  Transform T_cam_rect = Transform::Identity(); // ground truth in THIS camera
  std::array<Eigen::Vector2d, 4> corners_px;    // true corners (real pixels), canonical order
};

struct IndependentStereoPair {
  IndependentView left, right;
};

// Exact area coverage of a closed polygon (pixel coordinates, any orientation,
// simple) on a width × height grid: coverage[v * width + u] in [0, 1].
// Exposed for the renderer's own tests.
std::vector<float> PolygonCoverage(const std::vector<Eigen::Vector2d>& polygon, int width, int height);

// The outline of a 3-D polygon (camera frame, mm, in front of the camera) in
// real pixels: every edge projected with camera.Project and subdivided until the
// chord's midpoint is within `tolerance_px` of the projected midpoint.
std::vector<Eigen::Vector2d> ProjectedOutline(const CameraModel& camera, const std::vector<Eigen::Vector3d>& polygon,
                                              double tolerance_px = 1e-4);

class IndependentStereoSource {
 public:
  explicit IndependentStereoSource(const StereoRig& rig);
  const StereoRig& rig() const { return rig_; }
  IndependentStereoPair Render(const IndependentScene& scene) const;
  // One camera: T_cam_left maps left-camera points into it (identity for the left).
  IndependentView RenderView(const CameraModel& camera, const Transform& T_cam_left, const IndependentScene& scene,
                             unsigned seed) const;

 private:
  StereoRig rig_;
};

}  // namespace vgrasp::testing
