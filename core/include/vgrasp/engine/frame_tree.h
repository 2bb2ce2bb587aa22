// vgrasp::FrameTree — every frame the pipeline believes in, rebuilt each control
// cycle from the BELIEVED kinematics and calibration (never from simulator truth).
// All frames are stored as their pose in `base` (T_base_x, mm); `world` is the
// floor frame from odometry. Frame names: base, world, neck, head, head_left
// (= cam, the stereo rig frame), head_right, hand_left, hand_right, wrist_left,
// wrist_right, plus whatever a stage adds (e.g. "target", "rect").
//
//   FrameTree frames = FrameTree::Build(model, obs);
//   Transform T_base_cam = frames.T_base("head_left");
//   Transform T_hand_rect = frames.Get("hand_left", "rect");
#pragma once

#include <map>
#include <string>
#include <vector>

#include "vgrasp/math/rigid_transform.h"
#include "vgrasp/robot/observation.h"

namespace vgrasp {

class RobotModel;

class FrameTree {
 public:
  // From the believed model and one observation (joint angles, odometry).
  static FrameTree Build(const RobotModel& model, const Observation& obs);

  void Set(const std::string& frame, const Transform& T_base_frame);
  bool Has(const std::string& frame) const;
  // Pose of `frame` in base; VGRASP_CHECKs that it exists.
  const Transform& T_base(const std::string& frame) const;
  // Pose of b in a: T_a_b = T_base_a⁻¹ · T_base_b.
  Transform Get(const std::string& a, const std::string& b) const;

  const std::map<std::string, Transform>& frames() const { return T_base_; }

 private:
  std::map<std::string, Transform> T_base_;
};

}  // namespace vgrasp
