#include "vgrasp/robot/observation.h"

namespace vgrasp {

Command Command::Zero(int arm_dof) {
  Command c;
  for (auto& q_dot : c.arm_q_dot) q_dot = Eigen::VectorXd::Zero(arm_dof);
  return c;
}

Command Command::Stop(int arm_dof) {
  Command c = Zero(arm_dof);
  c.gripper = {GripperCommand::kStop, GripperCommand::kStop};
  return c;
}

bool Command::IsZero() const {
  if (!base_velocity.isZero(0) || !neck_q_dot.isZero(0)) return false;
  if (carrier_q_dot.size() && !carrier_q_dot.isZero(0)) return false;
  for (const auto& q_dot : arm_q_dot)
    if (q_dot.size() && !q_dot.isZero(0)) return false;
  return true;
}

}  // namespace vgrasp
