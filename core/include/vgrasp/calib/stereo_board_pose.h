// The pose of a planar calibration board in the LEFT camera (= the rig frame)
// of a stereo rig, measured from its corners in BOTH images with the given
// (believed) rig: optimal triangulation of every matched corner, a rigid fit of
// the board to the 3-D corners (Umeyama) as the start, then Levenberg–Marquardt
// on the pose minimising the reprojection error in both images — the maximum-
// likelihood board pose under isotropic pixel noise. The covariance comes from
// the fit's Jacobian with σ̂² from the residuals. Units: mm, rad, px.
//
//   StereoBoardPose p = MeasureStereoBoardPose(rig, board.Points(), left.grid.corners,
//                                              right.grid.corners);
//   if (p.ok) sample.T_cam_pattern = p.T_cam_pattern, sample.cov_cam_pattern = p.cov;
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "vgrasp/camera/stereo_rig.h"
#include "vgrasp/math/rigid_transform.h"

namespace vgrasp {

struct StereoBoardPose {
  bool ok = false;
  std::string message;  // why not ok (a corner not triangulated, board behind a camera)
  Transform T_cam_pattern = Transform::Identity();  // pattern in the LEFT camera
  double rms_px = 0;  // reprojection, per image point over both images
  // Covariance of T_cam_pattern in HeadEyeSample's coordinates [δθ; δt] (rad, mm):
  // R_true = R·Exp(δθ) (pattern axes), t_true = t + δt (camera axes).
  Matrix6d cov = Matrix6d::Identity();
};

// `points_pattern[i]` is seen at `px_left[i]` and `px_right[i]` (real pixels);
// the three have the same length (at least 3 points, not collinear).
StereoBoardPose MeasureStereoBoardPose(const StereoRig& rig, const std::vector<Eigen::Vector3d>& points_pattern,
                                       const std::vector<Eigen::Vector2d>& px_left,
                                       const std::vector<Eigen::Vector2d>& px_right);

}  // namespace vgrasp
