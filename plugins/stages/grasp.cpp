// Stage 5, grasping (Table 4: force, no vision). Advance each hand along its
// approach axis until the force sensor reports contact, close the gripper, then
// turn the valve about its axis by the commanded angle with a hybrid
// force/position law: position control of the turning direction only (the
// tangent of the circle about the axis), admittance in the constrained
// directions (radial and axial force, torque off the axis: the hand moves along
// them, driving them to zero), and a tangential yield above `turn_force_n` so
// the hands never fight the valve or each other.
//
// The valve axis: by default re-anchored on the hands at the end of precise
// alignment (`axis_from_hands`): each hand is then at its TAUGHT pose relative to
// its handle, so T_base_valve = T_base_hand · (T_valve_hand*)⁻¹ — the wrist
// camera's accuracy instead of the head cameras' (whose valve pose carries every
// head-eye and kinematic error: 30 mm off the true axis with 2° / 10 mm of
// head-eye error, enough to load the grasped handles with 60 N within 10°).
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "stages.h"
#include "vgrasp/math/rotation.h"

namespace vgrasp::stages {

ParamSchema GraspStage::Schema() {
  ParamSchema s;
  s.NumberList("approach_axis_in_hand", {0, 0, 1}, "direction the hand advances, in the hand frame")
      .Number("advance_speed_mm_s", 15, "advance speed (mm/s)")
      .Number("contact_force_n", 2.0, "force magnitude that counts as contact (N)")
      .Number("max_advance_mm", 60, "fail when no contact after this travel (mm)")
      .Number("close_timeout_s", 3.0, "fail when the gripper has not closed after this (s)")
      .Number("turn_angle_deg", 90, "commanded valve rotation (deg) about the valve axis pointing out of its face "
                                     "(towards the robot): positive = counter-clockwise as the robot sees it")
      .Number("turn_rate_rad_s", 0.25, "valve turning speed (rad/s)")
      .Number("force_gain_mm_s_per_n", 1.5, "admittance: hand velocity per newton of constraint force (mm/s/N)")
      .Number("torque_gain_rad_s_per_nmm", 2e-4,
              "admittance: hand angular velocity per N·mm of torque off the valve axis (rad/s per N·mm)")
      .Number("turn_force_n", 15, "tangential force the turn may use; above it the hand yields along the tangent (N)")
      .Bool("compliant", true, "admittance law (false: the first cut — compliance off the tangent only, no yield)")
      .Bool("axis_from_hands", true,
               "valve axis re-anchored on the hands' poses at the end of precise alignment via the taught "
               "task.target.pregrasp (false: the head cameras' valve pose from coarse alignment)")
      .Number("max_force_n", 60, "fail (safely) above this force magnitude (N): the safety abort");
  return s;
}

namespace {
Eigen::Vector3d Vec3Param(const Value& v) {
  const auto d = v.AsDoubleList();
  if (d.size() != 3) v.Fail("expected 3 numbers");
  return Eigen::Vector3d(d[0], d[1], d[2]);
}
}  // namespace

void GraspStage::Enter(StageContext& ctx) {
  mode_ = Mode::kAdvance;
  mode_start_s_ = ctx.time_s();
  contact_ = {false, false};
  turned_rad_ = 0;
  for (int arm : ctx.arms()) start_p_[arm] = ctx.frames().T_base(std::string("hand_") + ArmName(arm)).translation();
  // The valve pose believed at the end of coarse alignment, carried through the
  // base's odometry (the base has not moved since).
  if (ctx.poses().count("T_world_valve"))
    T_base_valve_ = ctx.frames().T_base("world") * ctx.poses().at("T_world_valve");
  else
    throw Error(ExitCode::kConfig, "grasp: no valve pose (the grasp stage must follow coarse_align)");
  axis_source_ = "head cameras (coarse_align)";
  if (p_.At("axis_from_hands").AsBool()) {
    const Value* pregrasp = ctx.task().Find("target") ? ctx.task().At("target").Find("pregrasp") : nullptr;
    std::vector<Transform> anchored;
    for (int arm : ctx.arms()) {
      if (!pregrasp || !pregrasp->Find(ArmName(arm))) continue;
      const Transform T_valve_hand = TransformParam(pregrasp->At(ArmName(arm)));
      anchored.push_back(ctx.frames().T_base(std::string("hand_") + ArmName(arm)) * T_valve_hand.inverse());
    }
    if (!anchored.empty()) {
      T_base_valve_ = MeanTransform(anchored);
      axis_source_ = "hands (taught pre-grasp poses)";
    }
  }
  ctx.memory().Set("grasp_axis_source", axis_source_);
}

GraspStage::TurnGains GraspStage::TurnGains::FromParams(const Value& p) {
  TurnGains g;
  g.force_gain = p.At("force_gain_mm_s_per_n").AsDouble();
  g.torque_gain = p.At("torque_gain_rad_s_per_nmm").AsDouble();
  g.turn_force_n = p.At("turn_force_n").AsDouble();
  g.compliant = p.At("compliant").AsBool();
  return g;
}

Twist GraspStage::TurnTwist(const Eigen::Vector3d& p_hand, const Eigen::Vector3d& F, const Eigen::Vector3d& tau,
                            const Eigen::Vector3d& c, const Eigen::Vector3d& a, double w, const TurnGains& g) {
  const Eigen::Vector3d r = p_hand - c;
  Eigen::Vector3d tangent = a.cross(r);
  const Eigen::Vector3d v_pos = w * tangent;  // position part: along the circle at the turning rate
  if (tangent.norm() > 1e-9) tangent.normalize();
  const double F_t = F.dot(tangent);
  Twist tw;
  if (!g.compliant) {
    // The first cut: comply with the force off the tangent, rotate rigidly.
    tw << v_pos + g.force_gain * (F - F_t * tangent), w * a;
    return tw;
  }
  // Admittance in the constrained directions: move along the measured force
  // (radial and axial; F is the force ON the hand, so moving along it unloads it).
  Eigen::Vector3d v = v_pos + g.force_gain * (F - F_t * tangent);
  // Tangential yield: beyond the force the turn needs, give way along the tangent.
  const double excess = F_t - std::clamp(F_t, -g.turn_force_n, g.turn_force_n);
  v += g.force_gain * excess * tangent;
  // Rotational admittance: turn along the torque off the valve axis.
  const Eigen::Vector3d tau_off = tau - tau.dot(a) * a;
  tw << v, w * a + g.torque_gain * tau_off;
  return tw;
}

StageOutput GraspStage::Step(StageContext& ctx, const Observation& obs) {
  StageOutput out;
  const double t = ctx.time_s();
  const FrameTree& frames = ctx.frames();
  const Eigen::Vector3d axis_hand = Vec3Param(p_.At("approach_axis_in_hand")).normalized();
  double max_force = 0;
  for (int arm : ctx.arms()) {
    const double f = obs.arms[arm].wrench.head<3>().norm();
    max_force = std::max(max_force, f);
    ctx.errors().Set(std::string("force_") + ArmName(arm) + "_n", f);
  }
  if (max_force > p_.At("max_force_n").AsDouble()) {
    out.status = {StageState::kFailed, max_force, "force " + std::to_string(max_force) + " N above max_force_n"};
    return out;
  }
  switch (mode_) {
    case Mode::kAdvance: {
      bool all = true;
      for (int arm : ctx.arms()) {
        const std::string name = ArmName(arm);
        const Transform& T_base_hand = frames.T_base("hand_" + name);
        if (obs.arms[arm].wrench.head<3>().norm() >= p_.At("contact_force_n").AsDouble()) contact_[arm] = true;
        const double travel = (T_base_hand.translation() - start_p_[arm]).norm();
        ctx.errors().Set("advance_" + name + "_mm", travel);
        if (contact_[arm]) {
          out.intent.hand_twist_in_base[arm] = Twist::Zero();
          continue;
        }
        all = false;
        if (travel > p_.At("max_advance_mm").AsDouble()) {
          out.status = {StageState::kFailed, travel, "no contact on the " + name + " hand after " +
                                                         std::to_string(static_cast<int>(travel)) + " mm"};
          return out;
        }
        Twist tw = Twist::Zero();
        tw.head<3>() = p_.At("advance_speed_mm_s").AsDouble() * (T_base_hand.linear() * axis_hand);
        out.intent.hand_twist_in_base[arm] = tw;
      }
      if (all) {
        mode_ = Mode::kClose;
        mode_start_s_ = t;
      }
      break;
    }
    case Mode::kClose: {
      bool all = true;
      for (int arm : ctx.arms()) {
        out.intent.gripper[arm] = GripperCommand::kClose;
        out.intent.hand_twist_in_base[arm] = Twist::Zero();
        all = all && obs.arms[arm].gripper_closed;
      }
      if (all) {
        mode_ = Mode::kTurn;
        mode_start_s_ = t;
        for (int arm : ctx.arms()) turn_start_p_[arm] = frames.T_base(std::string("hand_") + ArmName(arm)).translation();
      } else if (t - mode_start_s_ > p_.At("close_timeout_s").AsDouble()) {
        out.status = {StageState::kFailed, 1, "gripper did not close"};
        return out;
      }
      break;
    }
    case Mode::kTurn: {
      const double goal = RadFromDeg(p_.At("turn_angle_deg").AsDouble());
      const double dir = goal >= 0 ? 1.0 : -1.0;
      // The valve axis = the mark normal, pointing out of the face (towards the robot).
      const Eigen::Vector3d a = -T_base_valve_.linear().col(2);
      const Eigen::Vector3d c = T_base_valve_.translation();
      const Value* centre = ctx.task().At("target").Find("axis_point_in_valve_mm");
      const Eigen::Vector3d c_base = centre ? Eigen::Vector3d(T_base_valve_ * Vec3Param(*centre)) : c;
      // Turned angle from the hands' believed positions about the axis.
      double angle_sum = 0;
      int n = 0;
      for (int arm : ctx.arms()) {
        const Eigen::Vector3d r0 = turn_start_p_[arm] - c_base, r = frames.T_base(std::string("hand_") + ArmName(arm)).translation() - c_base;
        const Eigen::Vector3d r0p = r0 - r0.dot(a) * a, rp = r - r.dot(a) * a;
        angle_sum += std::atan2(r0p.cross(rp).dot(a), r0p.dot(rp));
        ++n;
      }
      turned_rad_ = n ? angle_sum / n : 0;
      ctx.errors().Set("turned_deg", DegFromRad(turned_rad_));
      ctx.memory().Set("valve_turned_deg", DegFromRad(turned_rad_));
      if (dir * turned_rad_ >= std::abs(goal)) {
        for (int arm : ctx.arms()) out.intent.gripper[arm] = GripperCommand::kHold;
        out.status = {StageState::kDone, 0, "valve turned " + std::to_string(DegFromRad(turned_rad_)).substr(0, 5) + " deg"};
        return out;
      }
      const double w = dir * p_.At("turn_rate_rad_s").AsDouble();
      for (int arm : ctx.arms()) {
        const Transform& T_base_hand = frames.T_base(std::string("hand_") + ArmName(arm));
        const Eigen::Vector3d F = T_base_hand.linear() * obs.arms[arm].wrench.head<3>();  // on the hand, base
        const Eigen::Vector3d tau = T_base_hand.linear() * obs.arms[arm].wrench.tail<3>();
        out.intent.hand_twist_in_base[arm] =
            TurnTwist(T_base_hand.translation(), F, tau, c_base, a, w, TurnGains::FromParams(p_));
        out.intent.gripper[arm] = GripperCommand::kClose;
      }
      out.status.error_norm = std::abs(goal) - dir * turned_rad_;
      break;
    }
  }
  return out;
}

}  // namespace vgrasp::stages
