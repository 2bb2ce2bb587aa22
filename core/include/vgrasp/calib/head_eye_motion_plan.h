// vgrasp::HeadEyeMotionPlan — where to move the head for a head-eye data set
// (`vgrasp simulate head-eye`): poses whose motion rotation axes are far from
// parallel and at which the board stays inside both head images. Two ways:
//   NeckPoses     the neck alone (yaw/pitch) on a ring around the start pose;
//   CarrierPoses  a manipulator holding the neck (robot.head_carrier), aiming
//                 the left camera at the board from positions and rolls all
//                 around, so the axes point in every direction.
// Everything is planned with the BELIEVED model and rig. Deterministic for a
// seed. Units: mm, rad.
//
//   HeadEyeMotionPlan plan(model, rig, board, seed);
//   for (const Eigen::Vector2d& q : plan.NeckPoses(9, obs.neck_q)) { drive the neck to q; capture; }
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "vgrasp/calib/calibration_board.h"
#include "vgrasp/camera/stereo_rig.h"
#include "vgrasp/engine/robot_model.h"
#include "vgrasp/math/rigid_transform.h"

namespace vgrasp {

class HeadEyeMotionPlan {
 public:
  // `model` and `rig` must outlive the plan.
  HeadEyeMotionPlan(const RobotModel& model, const StereoRig& rig, CalibrationBoard board, uint64_t seed);

  // True when the model has a head carrier (then plan with CarrierPoses).
  bool carried() const { return model_.head_carrier.dof() > 0; }

  // `count` distinct neck poses around neck_q0, visited in steps of the golden
  // angle (137.5°): each motion is a large swing whose direction in the (yaw,
  // pitch) plane turns by 137.5° from the previous one, so the motion rotation
  // axes (mixes of the yaw and pitch axes) are never parallel. Amplitudes ±7°
  // yaw, ±6° pitch keep the headeye scenario's board (~1.1 m) in both images.
  std::vector<Eigen::Vector2d> NeckPoses(int count, const Eigen::Vector2d& neck_q0) const;

  // `count` carrier joint vectors after the start pose (neck fixed at neck_q).
  // Each aims the left camera at the board's centre — located from the
  // measurement T_cam_pattern_start at the start through the believed T_head_cam
  // — from up to ±100 mm off the start camera position in each base axis, rolled
  // about the line of sight by up to ±30° and aimed up to ±4° off the centre. A
  // candidate is kept when the carrier's IK reaches it, the predicted board lies
  // inside both images with a 40 px margin, facing the camera within 50°, and
  // the motion from the previous pose rotates at least 8° (small rotations carry
  // little axis information). Throws Error(kTaskFailed) when 500 candidates fail.
  std::vector<Eigen::VectorXd> CarrierPoses(int count, const Eigen::Vector2d& neck_q,
                                            const Eigen::VectorXd& carrier_q_start,
                                            const Transform& T_cam_pattern_start) const;

 private:
  bool BoardVisible(const Transform& T_cam_pattern) const;

  const RobotModel& model_;
  const StereoRig& rig_;
  CalibrationBoard board_;
  std::vector<Eigen::Vector3d> points_;  // board corners, pattern frame
  uint64_t seed_;
};

}  // namespace vgrasp
