// vgrasp::SerialChain — kinematics of one serial chain of a RobotDescription, from a
// root link down to a tip link: forward kinematics, the geometric Jacobian, arm IK
// (damped least squares within the joint limits, redundancy resolved towards the
// middle of the joint ranges) and the resolution of a hand twist into joint
// velocities the engine uses. Fixed joints fold into constant transforms; a mimic
// joint moves with its master, which becomes one of the chain's variables even when
// the master itself is off the chain. Units mm, rad; twists and Jacobian rows are
// [v (mm); ω (rad)] in the root frame, about the tool's origin.
//
//   SerialChain arm = SerialChain::FromDescription(g1, "torso_link", "left_wrist_yaw_link");
//   Transform T_torso_wrist = arm.Forward(q);            // q: arm.dof() values
//   IkResult r = arm.SolveIk(T_torso_goal, q);            // r.reachable, r.q
#pragma once

#include <Eigen/Core>

#include <map>
#include <string>
#include <vector>

#include "vgrasp/math/rigid_transform.h"
#include "vgrasp/robot/dh_chain.h"
#include "vgrasp/robot/robot_description.h"

namespace vgrasp {

// What the IK must reach: the whole pose, or only the tool's position (arms of
// fewer than 6 joints reach most positions but few orientations).
enum class IkTarget { kPose, kPosition };

// Options of the twist resolution (the engine's hand servoing).
struct TwistResolutionOptions {
  double rotation_weight_mm = 400;  // a radian counts like this many mm
  double damping_mm = 8;            // DLS damping
  double near_limit = 0.03;  // rad (mm if prismatic): a joint this close to a limit and pushed on stops
  // Joint-centring velocity (1/s) in the Jacobian's null space; only a redundant
  // chain (more than 6 variables) has one. 0: the minimum-norm motion.
  double centring_gain = 0;
};

class SerialChain {
 public:
  // One joint's motion along the chain.
  struct Step {
    std::string joint;
    JointType type = JointType::kRevolute;   // revolute, continuous or prismatic
    Transform T_prev_joint = Transform::Identity();  // from the previous step's moved frame (or the root)
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit, in the joint frame
    int variable = 0;                        // index into q
    double multiplier = 1, offset = 0;       // coordinate = multiplier · q[variable] + offset
  };

  SerialChain() = default;
  // Throws Error(kBadInput) naming the links when `root` is not an ancestor of
  // `tip`, or naming the joint when a floating or planar joint is on the way.
  static SerialChain FromDescription(const RobotDescription& robot, const std::string& root,
                                     const std::string& tip, Transform T_tip_tool = Transform::Identity());
  // The same chain as DhChain (T_mount, the D-H rows, T_flange_tool): for comparing
  // and for the engine's D-H heads and arms.
  static SerialChain FromDhChain(const DhChain& chain);

  int dof() const { return static_cast<int>(variables_.size()); }
  // Names of the joints whose coordinates q holds, in chain order.
  const std::vector<std::string>& variables() const { return variables_; }
  const std::vector<Step>& steps() const { return steps_; }
  const std::string& root_link() const { return root_; }
  const std::string& tip_link() const { return tip_; }
  // Bounds of q: each variable's limits, tightened by those of the mimic joints that
  // follow it on the chain. ±infinity when unlimited (continuous joints).
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }
  const Eigen::VectorXd& velocity_limits() const { return velocity_; }

  // q from joint positions by name (mimic joints and names off the chain are
  // ignored; a missing variable is 0).
  Eigen::VectorXd Gather(const std::map<std::string, double>& q_by_name) const;

  Transform Forward(const Eigen::VectorXd& q) const;  // T_root_tool
  // Geometric Jacobian of the tool in the root frame, 6 × dof.
  Eigen::MatrixXd Jacobian(const Eigen::VectorXd& q) const;
  Eigen::VectorXd ClampToLimits(const Eigen::VectorXd& q) const;
  bool WithinLimits(const Eigen::VectorXd& q, double tolerance = 1e-9) const;

  // Damped least squares (Levenberg–Marquardt) from q_start, joints kept within
  // their limits (a joint at a limit that the step pushes further is frozen for the
  // step), restarts from pseudo-random configurations when a descent stalls; a
  // redundant chain is pulled towards the middle of its joint ranges in the null
  // space of the task. Same algorithm and result as DhChain::SolveIk on a 6-joint
  // pose task. reachable = false with a message when no solution within the
  // tolerances and limits was found (an expected outcome).
  IkResult SolveIk(const Transform& T_root_tool_goal, const Eigen::VectorXd& q_start,
                   const IkOptions& options = {}, IkTarget target = IkTarget::kPose) const;

  // Joint velocities for a tool twist [v (mm/s); ω (rad/s)] in the root frame, as
  // the engine's ResolveHandTwist does for D-H arms: DLS on the Jacobian with the
  // rotation rows weighted, joints at a limit and pushed further taken out.
  Eigen::VectorXd ResolveTwist(const Eigen::VectorXd& q, const Twist& twist,
                               const TwistResolutionOptions& options = {}) const;

 private:
  std::vector<Transform> JointFrames(const Eigen::VectorXd& q) const;  // T_root_joint of each step
  std::string root_, tip_;
  std::vector<Step> steps_;
  Transform T_last_tool_ = Transform::Identity();  // after the last step's motion
  std::vector<std::string> variables_;
  Eigen::VectorXd lower_, upper_, velocity_;
};

}  // namespace vgrasp
