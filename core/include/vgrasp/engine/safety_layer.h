// vgrasp::SafetyLayer — the last thing every command passes before the robot, and
// the one no plugin can bypass (the engine owns it; stages only produce intents).
// Clamps each joint (neck, arms, head carrier) to the tighter of the global
// velocity limit and its link's own q_dot_max, limits the change per cycle to the
// acceleration limit, stops joints that would leave their position limits and
// hands that would leave the workspace box (believed kinematics), replaces
// non-finite commands by zero and holds still a chain whose joint reading is not
// finite (a NaN would pass every comparison). Abort is a latch: once set, every
// velocity is zero and the grippers stop where they are (no acceleration ramp —
// an emergency stop) until Reset().
// Units: mm/s, rad/s, mm/s², rad/s², mm, rad.
#pragma once

#include <Eigen/Core>

#include <array>
#include <string>

#include "vgrasp/engine/robot_model.h"
#include "vgrasp/io/value.h"
#include "vgrasp/robot/observation.h"

namespace vgrasp {

struct SafetyLimits {
  Eigen::Vector3d base_velocity_max{400.0, 400.0, 0.6};      // vx, vy mm/s; wz rad/s
  Eigen::Vector3d base_acceleration_max{800.0, 800.0, 2.0};  // per s
  Eigen::Vector2d neck_velocity_max{1.5, 1.5};               // rad/s
  double neck_acceleration_max = 10.0;                       // rad/s²
  // Arms and the head carrier (a manipulator holding the head), rad/s and
  // rad/s²; every joint (the neck's too) is also capped by its link's q_dot_max.
  double arm_velocity_max = 1.0;
  double arm_acceleration_max = 10.0;
  // Hand workspace: an axis-aligned box in base (mm).
  Eigen::Vector3d hand_workspace_min{-300.0, -1200.0, -1200.0};
  Eigen::Vector3d hand_workspace_max{1200.0, 1200.0, 800.0};
  double joint_limit_margin = 0.01;  // rad kept away from each position limit

  // Reads a `safety:` map; absent keys keep the defaults. Throws Error(kConfig).
  static SafetyLimits FromValue(const Value& v);
  bool IsValid(std::string* error) const;
};

// The first non-finite number in an observation's time, base, neck, carrier and
// arm readings (joints, F/T, gripper), named ("arms[0].q[2] = nan"); "" if none.
std::string FirstNonFinite(const Observation& obs);
// The same for a command's velocities ("neck_q_dot[1] = inf").
std::string FirstNonFinite(const Command& command);

class SafetyLayer {
 public:
  SafetyLayer(SafetyLimits limits, const RobotModel* model);

  // Returns the command to send; `flags` gets SafetyFlag bits for what was limited.
  Command Clamp(const Command& wanted, const Observation& obs, double dt_s, uint32_t* flags);

  void Abort() { aborted_ = true; }
  bool aborted() const { return aborted_; }
  // Clears the abort latch and the acceleration history.
  void Reset();
  const SafetyLimits& limits() const { return limits_; }

 private:
  // One joint chain in place: non-finite → zero, velocity, acceleration from
  // `prev`, and (with a chain and a finite reading `q`) position limits.
  uint32_t LimitChain(Eigen::Ref<Eigen::VectorXd> q_dot, const Eigen::VectorXd& prev, const Eigen::VectorXd& q,
                      const DhChain* chain, const Eigen::VectorXd& v_global, double a_max, double dt_s) const;

  SafetyLimits limits_;
  const RobotModel* model_;
  bool aborted_ = false;
  bool have_previous_ = false;
  Command previous_;
};

}  // namespace vgrasp
