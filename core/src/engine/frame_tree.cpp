#include "vgrasp/engine/frame_tree.h"

#include <cmath>

#include "vgrasp/engine/robot_model.h"
#include "vgrasp/error.h"
#include "vgrasp/math/rotation.h"

namespace vgrasp {

FrameTree FrameTree::Build(const RobotModel& model, const Observation& obs) {
  FrameTree t;
  t.Set("base", Transform::Identity());
  // Odometry: base on the floor frame (x, y, yaw).
  const Transform T_world_base =
      MakeTransform(RotZ(obs.base_pose.z()), Eigen::Vector3d(obs.base_pose.x(), obs.base_pose.y(), 0));
  t.Set("world", T_world_base.inverse());
  const bool carrier_known = model.head_carrier.dof() == 0 || obs.carrier_q.size() == model.head_carrier.dof();
  if (model.neck.dof() == 2 && carrier_known) {
    const Transform T_base_head = model.T_base_head(obs.neck_q, obs.carrier_q);
    t.Set("head", T_base_head);
    const Transform T_base_left = T_base_head * model.T_head_cam;
    t.Set("head_left", T_base_left);
    t.Set("head_right", T_base_left * model.T_right_left.inverse());
  }
  for (int i = 0; i < 2; ++i) {
    const DhChain& arm = model.arms[i];
    if (arm.dof() == 0 || obs.arms[i].q.size() != arm.dof()) continue;
    const Transform T_base_hand = arm.Forward(obs.arms[i].q);
    t.Set(std::string("hand_") + kArmNames[i], T_base_hand);
    t.Set(std::string("wrist_") + kArmNames[i], T_base_hand * model.T_hand_wrist[i]);
  }
  return t;
}

void FrameTree::Set(const std::string& frame, const Transform& T_base_frame) { T_base_[frame] = T_base_frame; }

bool FrameTree::Has(const std::string& frame) const { return T_base_.count(frame) > 0; }

const Transform& FrameTree::T_base(const std::string& frame) const {
  auto it = T_base_.find(frame);
  VGRASP_CHECK(it != T_base_.end());
  return it->second;
}

Transform FrameTree::Get(const std::string& a, const std::string& b) const {
  return T_base(a).inverse() * T_base(b);
}

}  // namespace vgrasp
