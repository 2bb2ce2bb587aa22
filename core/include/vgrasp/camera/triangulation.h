// Stereo triangulation of matched real (distorted) pixels into a point in the
// LEFT camera frame (the rig frame), in mm, with the reprojection residuals in
// both images.
//
// - Midpoint: the midpoint of the shortest segment between the two rays.
// - Dlt: linear (algebraic) least squares on the normalised, undistorted rays.
// - Optimal: minimises the sum of squared reprojection errors in both REAL
//   images through the full camera models (Levenberg–Marquardt on the point,
//   started from Dlt). Without distortion this is the classical "optimal"
//   two-view triangulation under Gaussian pixel noise; with distortion it is its
//   generalisation. Use it for measurements; the linear ones are initialisers.
//
//   Triangulation t = vgrasp::Triangulate(rig, px_left, px_right);   // Optimal
//   if (t.ok) use(t.p_left, t.rms_px);
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "vgrasp/camera/stereo_rig.h"

namespace vgrasp {

enum class TriangulationMethod { kMidpoint, kDlt, kOptimal };
const char* TriangulationMethodName(TriangulationMethod m);  // "midpoint", "dlt", "optimal"

struct Triangulation {
  bool ok = false;
  std::string message;  // why not ok (parallel rays, behind a camera, ...)
  Eigen::Vector3d p_left = Eigen::Vector3d::Zero();     // mm, left camera frame
  Eigen::Vector2d residual_left_px = Eigen::Vector2d::Zero();   // projected − measured
  Eigen::Vector2d residual_right_px = Eigen::Vector2d::Zero();
  double rms_px = 0;  // sqrt((|r_left|² + |r_right|²) / 2)
  int iterations = 0; // Optimal only
};

// The midpoint of the shortest segment between two rays (the one midpoint
// triangulation of vgrasp): `ray_left` from the left camera's origin in the left
// frame, `ray_right` from the right camera's origin in the right frame (any
// length). Ranges are along the unit rays (> 0: in front of that camera).
// ok = false only for (near-)parallel rays.
struct RayMidpoint {
  bool ok = false;
  Eigen::Vector3d p_left = Eigen::Vector3d::Zero();  // mm, left camera frame
  double range_left = 0, range_right = 0;            // mm along each unit ray
};
RayMidpoint TriangulateRayMidpoint(const Eigen::Vector3d& ray_left, const Eigen::Vector3d& ray_right,
                                   const Transform& T_right_left);

Triangulation Triangulate(const StereoRig& rig, const Eigen::Vector2d& px_left,
                          const Eigen::Vector2d& px_right,
                          TriangulationMethod method = TriangulationMethod::kOptimal);

std::vector<Triangulation> TriangulateAll(const StereoRig& rig,
                                          const std::vector<Eigen::Vector2d>& px_left,
                                          const std::vector<Eigen::Vector2d>& px_right,
                                          TriangulationMethod method = TriangulationMethod::kOptimal);

}  // namespace vgrasp
