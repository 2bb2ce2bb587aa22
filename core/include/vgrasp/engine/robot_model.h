// vgrasp::RobotModel — what the engine BELIEVES about the robot: the neck and arm
// D-H chains, the head-eye calibration T_head_cam, the stereo rig's T_right_left,
// the wrist cameras' mounting and all camera models. Read from the scenario's
// `believed` values (falling back to the nominal robot description), so that
// calibration and kinematic errors can be injected in the simulator's truth only.
// Units mm, rad. Arms: index 0 = left, 1 = right.
#pragma once

#include <array>
#include <map>
#include <memory>
#include <string>

#include "vgrasp/camera/camera_model.h"
#include "vgrasp/io/value.h"
#include "vgrasp/math/rigid_transform.h"
#include "vgrasp/robot/dh_chain.h"

namespace vgrasp {

inline constexpr std::array<const char*, 2> kArmNames = {"left", "right"};

class RobotModel {
 public:
  // Copies share the (immutable) camera models.
  // Reads the believed robot from a scenario (see docs/formats.md, "Scenario:
  // what the engine reads"). Camera models are created through the registry.
  // Throws Error(kConfig) listing every missing or bad key.
  static RobotModel FromScenario(const Value& scenario);

  DhChain neck;                          // root base (or the carrier's tool), tool head
  // Optional head carrier (root base, tool = the neck's root): a manipulator
  // holding the head for calibration, as in the chapter's experiment. dof 0: none.
  DhChain head_carrier;
  std::array<DhChain, 2> arms;           // root base, tool hand
  Transform T_head_cam = Transform::Identity();     // head-eye calibration (left camera)
  Transform T_right_left = Transform::Identity();   // stereo rig extrinsics
  std::array<Transform, 2> T_hand_wrist = {Transform::Identity(), Transform::Identity()};
  // "head_left", "head_right", "wrist_left", "wrist_right".
  std::map<std::string, std::shared_ptr<CameraModel>> cameras;

  const CameraModel* camera(const std::string& name) const;
  // T_base_head = head_carrier.Forward(carrier_q) · neck.Forward(neck_q)
  // (the carrier factor only when there is one).
  Transform T_base_head(const Eigen::Vector2d& neck_q, const Eigen::VectorXd& carrier_q = {}) const;
  // Covariance of T_base_head from independent joint-angle noise σ_q (rad) on
  // every neck and carrier joint, in HeadEyeSample's coordinates [δθ (head
  // axes); δt (base axes)]: Σ_j σ_q² g_j g_jᵀ with g_j the pose's derivative
  // with respect to joint j (numerical). Rank ≤ the number of joints.
  Matrix6d HeadPoseCovariance(const Eigen::Vector2d& neck_q, const Eigen::VectorXd& carrier_q,
                              double sigma_q_rad) const;
};

}  // namespace vgrasp
