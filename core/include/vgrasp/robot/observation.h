// What a robot backend reports each control cycle, and what it is commanded.
// Units: mm, rad, s; forces N, torques N·mm. Frames: `base` is the robot base
// at the chest (x forward, y left, z up); the mobile base's pose is on the floor
// frame `world` (x, y, yaw).
#pragma once

#include <Eigen/Core>

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "vgrasp/image.h"
#include "vgrasp/math/rigid_transform.h"

namespace vgrasp {

// Camera names used throughout: "head_left", "head_right", "wrist_left", "wrist_right".
struct CameraFrame {
  Image image;
  double stamp_s = 0;
  bool fresh = false;  // true on the cycle a new frame arrived
};

struct ArmState {
  Eigen::VectorXd q;       // joint angles (rad)
  Eigen::VectorXd q_dot;   // joint velocities (rad/s)
  Eigen::Matrix<double, 6, 1> wrench = Eigen::Matrix<double, 6, 1>::Zero();  // [F (N); τ (N·mm)] in hand frame
  double gripper_opening_mm = 0;
  bool gripper_closed = false;
};

struct Observation {
  double time_s = 0;
  // Mobile base on the floor: pose (x mm, y mm, yaw rad) of `base` in `world`
  // from odometry, and its velocity in the base frame (vx, vy mm/s, wz rad/s).
  Eigen::Vector3d base_pose = Eigen::Vector3d::Zero();
  Eigen::Vector3d base_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector2d neck_q = Eigen::Vector2d::Zero();      // yaw θ1, pitch θ2 (rad)
  Eigen::Vector2d neck_q_dot = Eigen::Vector2d::Zero();
  // Joints of a head carrier (a manipulator holding the neck, as in the
  // chapter's head-eye experiment); empty on a robot without one.
  Eigen::VectorXd carrier_q, carrier_q_dot;
  std::array<ArmState, 2> arms;                           // 0 = left, 1 = right
  std::map<std::string, CameraFrame> cameras;
};

// kHold keeps the last open/close order going (a closing gripper goes on
// closing); kStop halts the fingers where they are (abort, command timeout).
enum class GripperCommand { kHold, kOpen, kClose, kStop };

// Joint-level command, what a real robot takes. Velocities; the safety layer
// clamps every field before the backend sees it.
struct Command {
  Eigen::Vector3d base_velocity = Eigen::Vector3d::Zero();  // vx, vy (mm/s), wz (rad/s) in base
  Eigen::Vector2d neck_q_dot = Eigen::Vector2d::Zero();
  Eigen::VectorXd carrier_q_dot;                             // head carrier joints; empty = zero
  std::array<Eigen::VectorXd, 2> arm_q_dot;                  // empty = zero
  std::array<GripperCommand, 2> gripper = {GripperCommand::kHold, GripperCommand::kHold};

  static Command Zero(int arm_dof = 6);
  // Every velocity zero and both grippers kStop: the robot holds where it is.
  static Command Stop(int arm_dof = 6);
  bool IsZero() const;
};

}  // namespace vgrasp
