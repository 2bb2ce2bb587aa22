#include "vgrasp/engine/safety_layer.h"
#include "vgrasp/engine/telemetry.h"

#include <algorithm>
#include <cmath>

#include "vgrasp/error.h"

namespace vgrasp {
namespace {

Eigen::VectorXd ReadVector(const Value& v, const char* key, int n, ProblemList& problems) {
  const Value* f = v.Find(key);
  if (!f) return {};
  try {
    std::vector<double> d = f->AsDoubleList();
    if (static_cast<int>(d.size()) != n) {
      problems.Add(std::string("expected ") + std::to_string(n) + " numbers", f->where());
      return {};
    }
    return Eigen::Map<Eigen::VectorXd>(d.data(), n);
  } catch (const Error& e) {
    problems.Add(e.what(), f->where());
    return {};
  }
}

// Scales v uniformly so that |v_i| <= max_i for all i (keeps the direction).
bool ScaleInto(Eigen::Ref<Eigen::VectorXd> v, const Eigen::VectorXd& max) {
  double scale = 1.0;
  for (int i = 0; i < v.size(); ++i)
    if (std::abs(v[i]) > max[i]) scale = std::min(scale, max[i] / std::abs(v[i]));
  if (scale < 1.0) {
    v *= scale;
    return true;
  }
  return false;
}

bool Finite(const Eigen::VectorXd& v) { return v.allFinite(); }

// Distance from p to the box (0 inside).
double BoxDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const Eigen::Vector3d d = (lo - p).cwiseMax(p - hi).cwiseMax(Eigen::Vector3d::Zero());
  return d.norm();
}

}  // namespace

SafetyLimits SafetyLimits::FromValue(const Value& v) {
  SafetyLimits s;
  if (v.IsNull()) return s;
  if (!v.IsMap()) v.Fail("safety: expected a map");
  ProblemList problems;
  static const char* kKeys[] = {"base_velocity_max", "base_acceleration_max", "neck_velocity_max",
                                "neck_acceleration_max", "arm_velocity_max", "arm_acceleration_max",
                                "hand_workspace_min", "hand_workspace_max", "joint_limit_margin"};
  for (const auto& [key, child] : v.entries()) {
    if (std::find_if(std::begin(kKeys), std::end(kKeys), [&](const char* k) { return key == k; }) ==
        std::end(kKeys)) {
      std::string valid;
      for (const char* k : kKeys) valid += std::string(valid.empty() ? "" : ", ") + k;
      problems.Add("unknown safety key '" + key + "' (valid: " + valid + ")", child.where());
    }
  }
  auto vec3 = [&](const char* key, Eigen::Vector3d& out) {
    Eigen::VectorXd x = ReadVector(v, key, 3, problems);
    if (x.size() == 3) out = x;
  };
  vec3("base_velocity_max", s.base_velocity_max);
  vec3("base_acceleration_max", s.base_acceleration_max);
  vec3("hand_workspace_min", s.hand_workspace_min);
  vec3("hand_workspace_max", s.hand_workspace_max);
  Eigen::VectorXd nv = ReadVector(v, "neck_velocity_max", 2, problems);
  if (nv.size() == 2) s.neck_velocity_max = nv;
  auto num = [&](const char* key, double& out) {
    if (const Value* f = v.Find(key)) {
      try {
        out = f->AsDouble();
      } catch (const Error& e) {
        problems.Add(e.what(), f->where());
      }
    }
  };
  num("neck_acceleration_max", s.neck_acceleration_max);
  num("arm_velocity_max", s.arm_velocity_max);
  num("arm_acceleration_max", s.arm_acceleration_max);
  num("joint_limit_margin", s.joint_limit_margin);
  std::string err;
  if (problems.empty() && !s.IsValid(&err)) problems.Add(err, v.where());
  problems.ThrowIfAny(ExitCode::kConfig);
  return s;
}

bool SafetyLimits::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = "safety: " + m;
    return false;
  };
  if ((base_velocity_max.array() < 0).any() || (neck_velocity_max.array() < 0).any() || arm_velocity_max < 0)
    return fail("velocity limits must be >= 0");
  if ((base_acceleration_max.array() <= 0).any() || neck_acceleration_max <= 0 || arm_acceleration_max <= 0)
    return fail("acceleration limits must be > 0");
  if ((hand_workspace_min.array() >= hand_workspace_max.array()).any())
    return fail("hand_workspace_min must be below hand_workspace_max on every axis");
  if (joint_limit_margin < 0) return fail("joint_limit_margin must be >= 0");
  return true;
}

SafetyLayer::SafetyLayer(SafetyLimits limits, const RobotModel* model) : limits_(std::move(limits)), model_(model) {}

void SafetyLayer::Reset() {
  aborted_ = false;
  have_previous_ = false;
}

Command SafetyLayer::Clamp(const Command& wanted, const Observation& obs, double dt_s, uint32_t* flags_out) {
  uint32_t flags = 0;
  Command c = wanted;
  for (int i = 0; i < 2; ++i) {
    const int dof = model_ ? model_->arms[i].dof() : static_cast<int>(c.arm_q_dot[i].size());
    if (c.arm_q_dot[i].size() != dof) c.arm_q_dot[i] = Eigen::VectorXd::Zero(dof);
  }
  if (aborted_) {
    for (int i = 0; i < 2; ++i) c.arm_q_dot[i].setZero();
    c.base_velocity.setZero();
    c.neck_q_dot.setZero();
    c.gripper = {GripperCommand::kHold, GripperCommand::kHold};
    previous_ = c;
    have_previous_ = true;
    if (flags_out) *flags_out = kSafetyAbort;
    return c;
  }
  // Non-finite → zero (a broken plugin must not reach the motors).
  if (!Finite(c.base_velocity)) c.base_velocity.setZero(), flags |= kNonFiniteCommand;
  if (!Finite(c.neck_q_dot)) c.neck_q_dot.setZero(), flags |= kNonFiniteCommand;
  for (auto& q : c.arm_q_dot)
    if (!Finite(q)) q.setZero(), flags |= kNonFiniteCommand;

  // Velocity limits (uniform scaling keeps the commanded direction).
  if (ScaleInto(c.base_velocity, limits_.base_velocity_max)) flags |= kClampVelocity;
  if (ScaleInto(c.neck_q_dot, limits_.neck_velocity_max)) flags |= kClampVelocity;
  for (int i = 0; i < 2; ++i) {
    const int dof = c.arm_q_dot[i].size();
    Eigen::VectorXd max = Eigen::VectorXd::Constant(dof, limits_.arm_velocity_max);
    if (model_)
      for (int j = 0; j < dof; ++j) max[j] = std::min(max[j], model_->arms[i].links()[j].q_dot_max);
    if (ScaleInto(c.arm_q_dot[i], max)) flags |= kClampVelocity;
  }

  // Acceleration limits: change per cycle, from the last command or, on the
  // first cycle, from the measured velocities.
  if (!have_previous_) {
    previous_ = Command::Zero(0);
    previous_.base_velocity = obs.base_velocity.allFinite() ? obs.base_velocity : Eigen::Vector3d::Zero();
    previous_.neck_q_dot = obs.neck_q_dot.allFinite() ? obs.neck_q_dot : Eigen::Vector2d::Zero();
    for (int i = 0; i < 2; ++i)
      previous_.arm_q_dot[i] = obs.arms[i].q_dot.size() == c.arm_q_dot[i].size() && obs.arms[i].q_dot.allFinite()
                                   ? obs.arms[i].q_dot
                                   : Eigen::VectorXd::Zero(c.arm_q_dot[i].size());
    have_previous_ = true;
  }
  if (dt_s > 0) {
    Eigen::VectorXd d = c.base_velocity - previous_.base_velocity;
    if (ScaleInto(d, limits_.base_acceleration_max * dt_s)) {
      c.base_velocity = previous_.base_velocity + d;
      flags |= kClampAcceleration;
    }
    d = c.neck_q_dot - previous_.neck_q_dot;
    if (ScaleInto(d, Eigen::VectorXd::Constant(2, limits_.neck_acceleration_max * dt_s))) {
      c.neck_q_dot = previous_.neck_q_dot + d;
      flags |= kClampAcceleration;
    }
    for (int i = 0; i < 2; ++i) {
      const int dof = c.arm_q_dot[i].size();
      Eigen::VectorXd prev = previous_.arm_q_dot[i].size() == dof ? previous_.arm_q_dot[i]
                                                                  : Eigen::VectorXd::Zero(dof);
      d = c.arm_q_dot[i] - prev;
      if (ScaleInto(d, Eigen::VectorXd::Constant(dof, limits_.arm_acceleration_max * dt_s))) {
        c.arm_q_dot[i] = prev + d;
        flags |= kClampAcceleration;
      }
    }
  }

  // Joint position limits: never command a joint past (limit − margin).
  auto limit_joint = [&](double q, double& q_dot, double lo, double hi) {
    lo += limits_.joint_limit_margin;
    hi -= limits_.joint_limit_margin;
    if (dt_s <= 0) return;
    const double next = q + q_dot * dt_s;
    if (next > hi && q_dot > 0) {
      q_dot = std::max(0.0, (hi - q) / dt_s);
      flags |= kClampJointLimit;
    } else if (next < lo && q_dot < 0) {
      q_dot = std::min(0.0, (lo - q) / dt_s);
      flags |= kClampJointLimit;
    }
  };
  if (model_ && model_->neck.dof() == 2)
    for (int j = 0; j < 2; ++j)
      limit_joint(obs.neck_q[j], c.neck_q_dot[j], model_->neck.links()[j].q_min, model_->neck.links()[j].q_max);
  for (int i = 0; i < 2 && model_; ++i) {
    const DhChain& arm = model_->arms[i];
    if (obs.arms[i].q.size() != arm.dof()) continue;
    for (int j = 0; j < arm.dof(); ++j)
      limit_joint(obs.arms[i].q[j], c.arm_q_dot[i][j], arm.links()[j].q_min, arm.links()[j].q_max);
    // Workspace: stop an arm whose hand would move further out of the box.
    if (dt_s > 0 && !c.arm_q_dot[i].isZero(0)) {
      const Eigen::Vector3d p_now = arm.Forward(obs.arms[i].q).translation();
      const Eigen::Vector3d p_next = arm.Forward(obs.arms[i].q + c.arm_q_dot[i] * dt_s).translation();
      const double d_next = BoxDistance(p_next, limits_.hand_workspace_min, limits_.hand_workspace_max);
      if (d_next > 0 && d_next >= BoxDistance(p_now, limits_.hand_workspace_min, limits_.hand_workspace_max)) {
        c.arm_q_dot[i].setZero();
        flags |= kClampWorkspace;
      }
    }
  }
  previous_ = c;
  have_previous_ = true;
  if (flags_out) *flags_out = flags;
  return c;
}

}  // namespace vgrasp
