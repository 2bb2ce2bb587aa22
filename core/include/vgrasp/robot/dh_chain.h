// vgrasp::DhChain — serial kinematic chains in standard Denavit–Hartenberg form
// (the chapter's eq. 2 for the neck; the arms' tables come from the scenario).
// Link i: T_{i-1}_i = Rot(z, θi + offset) · Trans(z, d) · Trans(x, a) · Rot(x, α).
// Units mm, rad. The simulator uses the TRUE tables; the engine the BELIEVED ones.
//
//   DhChain neck({{.alpha = M_PI / 2, .d = d1}, {.a = a2}});
//   Transform T_neck_head = neck.Forward(q);
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <cstdint>

#include <string>
#include <vector>

#include "vgrasp/io/value.h"
#include "vgrasp/math/rigid_transform.h"

namespace vgrasp {

struct DhLink {
  double a = 0;        // mm
  double alpha = 0;    // rad
  double d = 0;        // mm
  double offset = 0;   // rad, added to the joint angle
  double q_min = -M_PI, q_max = M_PI;   // rad
  double q_dot_max = 1.0;               // rad/s
};

struct IkOptions {
  int max_iterations = 200;
  double damping = 1e-2;                 // DLS λ (mm-scaled)
  double position_tolerance_mm = 0.01;
  double rotation_tolerance_rad = 1e-4;
  // Extra attempts from deterministic pseudo-random starts inside the limits
  // when the first descent from q_start stalls (local minimum, limit trap).
  int restarts = 8;
  uint64_t seed = 1;
  // Length that converts rotation error (rad) to mm when weighing the two.
  double rotation_weight_mm = 200;
};

struct IkResult {
  bool reachable = false;
  Eigen::VectorXd q;
  double position_error_mm = 0;
  double rotation_error_rad = 0;
  int iterations = 0;
  std::string message;
};

class DhChain {
 public:
  DhChain() = default;
  explicit DhChain(std::vector<DhLink> links, Transform T_mount = Transform::Identity(),
                   Transform T_flange_tool = Transform::Identity());
  // From a scenario map {mount: 4x4, tool: 4x4, links: [{a, alpha, d, offset, q_min, q_max, q_dot_max}]}.
  static DhChain FromValue(const Value& v);
  Value ToValue() const;

  int dof() const { return static_cast<int>(links_.size()); }
  const std::vector<DhLink>& links() const { return links_; }

  // Pose of the tool in the chain's root frame (T_root_tool), and each link frame.
  Transform Forward(const Eigen::VectorXd& q) const;
  // T_root_i, i = 0..n: frame 0 is the mount, frame n the flange (before the tool).
  std::vector<Transform> LinkFrames(const Eigen::VectorXd& q) const;
  // One link's D-H transform T_{i-1}_i at joint angle q (offset added).
  static Transform LinkTransform(const DhLink& link, double q);
  const Transform& T_mount() const { return T_mount_; }
  const Transform& T_flange_tool() const { return T_flange_tool_; }
  bool WithinLimits(const Eigen::VectorXd& q, double tolerance = 1e-9) const;
  // Geometric Jacobian of the tool in the root frame, rows [v (mm); ω (rad)].
  Eigen::MatrixXd Jacobian(const Eigen::VectorXd& q) const;
  // Damped least-squares IK with joint-limit clamping, from q_start.
  // reachable = false (with a message giving the residual) when no solution
  // within the tolerances and the joint limits was found: an expected outcome,
  // not an exception.
  IkResult SolveIk(const Transform& T_root_tool_goal, const Eigen::VectorXd& q_start,
                   const IkOptions& options = {}) const;
  // Joint velocities for a tool twist [v; ω] in the root frame (DLS).
  Eigen::VectorXd ResolveTwist(const Eigen::VectorXd& q, const Twist& twist,
                               double damping = 1e-2) const;

  Eigen::VectorXd ClampToLimits(const Eigen::VectorXd& q) const;

 private:
  std::vector<DhLink> links_;
  Transform T_mount_ = Transform::Identity();
  Transform T_flange_tool_ = Transform::Identity();
};

}  // namespace vgrasp
