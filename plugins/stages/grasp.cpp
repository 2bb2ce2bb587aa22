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

void GraspStage::Enter(StageContext& ctx) {
  mode_ = Mode::kAdvance;
  mode_start_s_ = ctx.time_s();
  contact_ = {false, false};
  turned_rad_ = 0;
  for (int arm : ctx.arms()) start_p_[arm] = ctx.frames().T_base(std::string("hand_") + ArmName(arm)).translation();
  // The valve pose believed at the end of coarse alignment, carried through the
  // base's odometry (the base has not moved since).
  StageBlackboard& board = ctx.blackboard();
  if (board.T_world_valve)
    T_base_valve_ = ctx.frames().T_base("world") * *board.T_world_valve;
  else
    throw Error(ExitCode::kConfig, "grasp: no valve pose (the grasp stage must follow coarse_align)");
  axis_source_ = "head cameras (coarse_align)";
  if (o_.axis_from_hands) {
    std::vector<Transform> anchored;
    for (int arm : ctx.arms()) {
      const std::optional<Transform>& T_valve_hand = ctx.target().T_valve_pregrasp[arm];
      if (!T_valve_hand) continue;
      anchored.push_back(ctx.frames().T_base(std::string("hand_") + ArmName(arm)) * T_valve_hand->inverse());
    }
    if (!anchored.empty()) {
      T_base_valve_ = MeanTransform(anchored);
      axis_source_ = "hands (taught pre-grasp poses)";
    }
  }
  board.grasp_axis_source = axis_source_;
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
  const Eigen::Vector3d axis_hand = o_.approach_axis_in_hand.normalized();
  double max_force = 0;
  for (int arm : ctx.arms()) {
    const double f = obs.arms[arm].wrench.head<3>().norm();
    max_force = std::max(max_force, f);
    ctx.errors().Set(std::string("force_") + ArmName(arm) + "_n", f);
  }
  if (max_force > o_.max_force_n) {
    out.status = {StageState::kFailed, max_force, "force " + std::to_string(max_force) + " N above max_force_n"};
    return out;
  }
  switch (mode_) {
    case Mode::kAdvance: {
      bool all = true;
      for (int arm : ctx.arms()) {
        const std::string name = ArmName(arm);
        const Transform& T_base_hand = frames.T_base("hand_" + name);
        if (obs.arms[arm].wrench.head<3>().norm() >= o_.contact_force_n) contact_[arm] = true;
        const double travel = (T_base_hand.translation() - start_p_[arm]).norm();
        ctx.errors().Set("advance_" + name + "_mm", travel);
        if (contact_[arm]) {
          out.intent.hand_twist_in_base[arm] = Twist::Zero();
          continue;
        }
        all = false;
        if (travel > o_.max_advance_mm) {
          out.status = {StageState::kFailed, travel, "no contact on the " + name + " hand after " +
                                                         std::to_string(static_cast<int>(travel)) + " mm"};
          return out;
        }
        Twist tw = Twist::Zero();
        tw.head<3>() = o_.advance_speed_mm_s * (T_base_hand.linear() * axis_hand);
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
      } else if (t - mode_start_s_ > o_.close_timeout_s) {
        out.status = {StageState::kFailed, 1, "gripper did not close"};
        return out;
      }
      break;
    }
    case Mode::kTurn: {
      const double goal = RadFromDeg(o_.turn_angle_deg);
      const double dir = goal >= 0 ? 1.0 : -1.0;
      // The valve axis = the mark normal, pointing out of the face (towards the robot).
      const Eigen::Vector3d a = -T_base_valve_.linear().col(2);
      const Eigen::Vector3d c = T_base_valve_.translation();
      const std::optional<Eigen::Vector3d>& p_valve_axis = ctx.target().p_valve_axis;
      const Eigen::Vector3d c_base = p_valve_axis ? Eigen::Vector3d(T_base_valve_ * *p_valve_axis) : c;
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
      ctx.blackboard().valve_turned_deg = DegFromRad(turned_rad_);
      if (dir * turned_rad_ >= std::abs(goal)) {
        for (int arm : ctx.arms()) out.intent.gripper[arm] = GripperCommand::kHold;
        out.status = {StageState::kDone, 0, "valve turned " + std::to_string(DegFromRad(turned_rad_)).substr(0, 5) + " deg"};
        return out;
      }
      const double w = dir * o_.turn_rate_rad_s;
      for (int arm : ctx.arms()) {
        const Transform& T_base_hand = frames.T_base(std::string("hand_") + ArmName(arm));
        const Eigen::Vector3d F = T_base_hand.linear() * obs.arms[arm].wrench.head<3>();  // on the hand, base
        const Eigen::Vector3d tau = T_base_hand.linear() * obs.arms[arm].wrench.tail<3>();
        out.intent.hand_twist_in_base[arm] =
            TurnTwist(T_base_hand.translation(), F, tau, c_base, a, w, o_.turn);
        out.intent.gripper[arm] = GripperCommand::kClose;
      }
      out.status.error_norm = std::abs(goal) - dir * turned_rad_;
      break;
    }
  }
  return out;
}

}  // namespace vgrasp::stages
