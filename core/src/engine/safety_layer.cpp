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
  const bool finite = base_velocity_max.allFinite() && base_acceleration_max.allFinite() &&
                      neck_velocity_max.allFinite() && std::isfinite(neck_acceleration_max) &&
                      std::isfinite(arm_velocity_max) && std::isfinite(arm_acceleration_max) &&
                      hand_workspace_min.allFinite() && hand_workspace_max.allFinite() &&
                      std::isfinite(joint_limit_margin);
  if (!finite) return fail("every limit must be a finite number (a NaN would limit nothing)");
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

namespace {

std::string NonFiniteIn(const Eigen::VectorXd& v, const std::string& name) {
  for (int i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) return name + "[" + std::to_string(i) + "] = " + std::to_string(v[i]);
  return "";
}

// The joint velocities `prev` as a start for the acceleration limit: the
// measured ones when they fit, else zero.
Eigen::VectorXd MeasuredOrZero(const Eigen::VectorXd& measured, Eigen::Index dof) {
  return measured.size() == dof && measured.allFinite() ? measured : Eigen::VectorXd::Zero(dof);
}

}  // namespace

std::string FirstNonFinite(const Observation& o) {
  std::vector<std::pair<std::string, Eigen::VectorXd>> fields = {
      {"time_s", Eigen::VectorXd::Constant(1, o.time_s)}, {"base_pose", o.base_pose},
      {"base_velocity", o.base_velocity},                 {"neck_q", o.neck_q},
      {"neck_q_dot", o.neck_q_dot},                       {"carrier_q", o.carrier_q},
      {"carrier_q_dot", o.carrier_q_dot}};
  for (int i = 0; i < 2; ++i) {
    const std::string arm = "arms[" + std::to_string(i) + "].";
    fields.push_back({arm + "q", o.arms[i].q});
    fields.push_back({arm + "q_dot", o.arms[i].q_dot});
    fields.push_back({arm + "wrench", o.arms[i].wrench});
    fields.push_back({arm + "gripper_opening_mm", Eigen::VectorXd::Constant(1, o.arms[i].gripper_opening_mm)});
  }
  for (const auto& [name, v] : fields) {
    std::string bad = NonFiniteIn(v, name);
    if (!bad.empty()) return bad;
  }
  return "";
}

std::string FirstNonFinite(const Command& c) {
  std::string bad = NonFiniteIn(c.base_velocity, "base_velocity");
  if (bad.empty()) bad = NonFiniteIn(c.neck_q_dot, "neck_q_dot");
  if (bad.empty()) bad = NonFiniteIn(c.carrier_q_dot, "carrier_q_dot");
  for (int i = 0; i < 2 && bad.empty(); ++i) bad = NonFiniteIn(c.arm_q_dot[i], "arm_q_dot[" + std::to_string(i) + "]");
  return bad;
}

uint32_t SafetyLayer::LimitChain(Eigen::Ref<Eigen::VectorXd> q_dot, const Eigen::VectorXd& prev,
                                 const Eigen::VectorXd& q, const DhChain* chain, const Eigen::VectorXd& v_global,
                                 double a_max, double dt_s) const {
  uint32_t flags = 0;
  const Eigen::Index dof = q_dot.size();
  // Non-finite → zero (a broken plugin must not reach the motors).
  if (!Finite(q_dot)) q_dot.setZero(), flags |= kNonFiniteCommand;
  // Velocity: the tighter of the global and the link's own limit (uniform
  // scaling keeps the commanded direction).
  Eigen::VectorXd v_max = v_global;
  if (chain && chain->dof() == dof)
    for (int j = 0; j < dof; ++j) v_max[j] = std::min(v_max[j], chain->links()[j].q_dot_max);
  if (ScaleInto(q_dot, v_max)) flags |= kClampVelocity;
  // Acceleration: change per cycle from the last command.
  if (dt_s > 0) {
    const Eigen::VectorXd from = prev.size() == dof ? prev : Eigen::VectorXd::Zero(dof);
    Eigen::VectorXd d = q_dot - from;
    if (ScaleInto(d, Eigen::VectorXd::Constant(dof, a_max * dt_s))) {
      q_dot = from + d;
      flags |= kClampAcceleration;
    }
  }
  if (!chain || chain->dof() != dof || q.size() != dof) return flags;
  // A joint reading that is not finite makes every check below pass (NaN
  // compares false): hold the chain still instead.
  if (!q.allFinite()) {
    q_dot.setZero();
    return flags | kNonFiniteObservation;
  }
  // Position limits: never command a joint past (limit − margin).
  if (dt_s <= 0) return flags;
  for (int j = 0; j < dof; ++j) {
    const double lo = chain->links()[j].q_min + limits_.joint_limit_margin;
    const double hi = chain->links()[j].q_max - limits_.joint_limit_margin;
    const double next = q[j] + q_dot[j] * dt_s;
    if (next > hi && q_dot[j] > 0) {
      q_dot[j] = std::max(0.0, (hi - q[j]) / dt_s);
      flags |= kClampJointLimit;
    } else if (next < lo && q_dot[j] < 0) {
      q_dot[j] = std::min(0.0, (lo - q[j]) / dt_s);
      flags |= kClampJointLimit;
    }
  }
  return flags;
}

Command SafetyLayer::Clamp(const Command& wanted, const Observation& obs, double dt_s, uint32_t* flags_out) {
  uint32_t flags = 0;
  Command c = wanted;
  for (int i = 0; i < 2; ++i) {
    const int dof = model_ ? model_->arms[i].dof() : static_cast<int>(c.arm_q_dot[i].size());
    if (c.arm_q_dot[i].size() != dof) c.arm_q_dot[i] = Eigen::VectorXd::Zero(dof);
  }
  // The head carrier: only the model's joints (none → the field stays empty = zero).
  const DhChain* carrier = model_ && model_->head_carrier.dof() > 0 ? &model_->head_carrier : nullptr;
  if (model_) {
    const int dof = carrier ? carrier->dof() : 0;
    if (c.carrier_q_dot.size() != dof) c.carrier_q_dot = Eigen::VectorXd::Zero(dof);
  }
  if (aborted_) {
    Command stop = Command::Stop(0);
    for (int i = 0; i < 2; ++i) stop.arm_q_dot[i] = Eigen::VectorXd::Zero(c.arm_q_dot[i].size());
    stop.carrier_q_dot = Eigen::VectorXd::Zero(c.carrier_q_dot.size());
    c = stop;
    previous_ = c;
    have_previous_ = true;
    if (flags_out) *flags_out = kSafetyAbort;
    return c;
  }
  // The base: non-finite → zero, then velocity and acceleration limits.
  if (!Finite(c.base_velocity)) c.base_velocity.setZero(), flags |= kNonFiniteCommand;
  if (ScaleInto(c.base_velocity, limits_.base_velocity_max)) flags |= kClampVelocity;

  // On the first cycle the acceleration limits start from the measured velocities.
  if (!have_previous_) {
    previous_ = Command::Zero(0);
    previous_.base_velocity = obs.base_velocity.allFinite() ? obs.base_velocity : Eigen::Vector3d::Zero();
    previous_.neck_q_dot = obs.neck_q_dot.allFinite() ? obs.neck_q_dot : Eigen::Vector2d::Zero();
    previous_.carrier_q_dot = MeasuredOrZero(obs.carrier_q_dot, c.carrier_q_dot.size());
    for (int i = 0; i < 2; ++i) previous_.arm_q_dot[i] = MeasuredOrZero(obs.arms[i].q_dot, c.arm_q_dot[i].size());
    have_previous_ = true;
  }
  if (dt_s > 0) {
    Eigen::VectorXd d = c.base_velocity - previous_.base_velocity;
    if (ScaleInto(d, limits_.base_acceleration_max * dt_s)) {
      c.base_velocity = previous_.base_velocity + d;
      flags |= kClampAcceleration;
    }
  }
  const DhChain* neck = model_ && model_->neck.dof() == 2 ? &model_->neck : nullptr;
  flags |= LimitChain(c.neck_q_dot, previous_.neck_q_dot, obs.neck_q, neck, limits_.neck_velocity_max,
                      limits_.neck_acceleration_max, dt_s);
  const auto arm_v = [&](Eigen::Index dof) { return Eigen::VectorXd::Constant(dof, limits_.arm_velocity_max); };
  flags |= LimitChain(c.carrier_q_dot, previous_.carrier_q_dot, obs.carrier_q, carrier,
                      arm_v(c.carrier_q_dot.size()), limits_.arm_acceleration_max, dt_s);
  for (int i = 0; i < 2; ++i) {
    const DhChain* arm = model_ ? &model_->arms[i] : nullptr;
    flags |= LimitChain(c.arm_q_dot[i], previous_.arm_q_dot[i], obs.arms[i].q, arm, arm_v(c.arm_q_dot[i].size()),
                        limits_.arm_acceleration_max, dt_s);
    // Workspace: stop an arm whose hand would move further out of the box.
    if (!arm || obs.arms[i].q.size() != arm->dof() || dt_s <= 0 || c.arm_q_dot[i].isZero(0)) continue;
    const Eigen::Vector3d p_now = arm->Forward(obs.arms[i].q).translation();
    const Eigen::Vector3d p_next = arm->Forward(obs.arms[i].q + c.arm_q_dot[i] * dt_s).translation();
    const double d_next = BoxDistance(p_next, limits_.hand_workspace_min, limits_.hand_workspace_max);
    if (!p_next.allFinite() || (d_next > 0 && d_next >= BoxDistance(p_now, limits_.hand_workspace_min,
                                                                       limits_.hand_workspace_max))) {
      c.arm_q_dot[i].setZero();
      flags |= kClampWorkspace;
    }
  }
  previous_ = c;
  have_previous_ = true;
  if (flags_out) *flags_out = flags;
  return c;
}

}  // namespace vgrasp
