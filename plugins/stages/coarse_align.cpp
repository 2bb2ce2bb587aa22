// Stage 3, coarse alignment. Body (eq. 43): the mark's pose from the head
// cameras (rect_vertices + a pose estimator) gives the valve frame V in base;
// the desired body pose is `standoff_mm` in front of the mark along its normal,
// facing it: E = T_base_V · T_V_body*, and (e_x, e_y, θ_z) of E are driven to
// zero by a P-law. Hand (eq. 44): with the body still, the valve pose is averaged
// over `settle_samples` fixes, and each hand servos to its pre-grasp pose
// T_base_hand* = T_base_V · T_V_hand* (task.target.pregrasp), E = T_hand_base ·
// T_base_hand*. The stage ends per arm when the wrist camera sees the green mark
// larger than `green_area_px` near the goal, or when the goal is reached.
#include <Eigen/Geometry>
#include <cmath>

#include "stages.h"
#include "vgrasp/math/rotation.h"

namespace vgrasp::stages {

ParamSchema CoarseAlignStage::Schema() {
  ParamSchema s;
  AddComponentParams(s, "quad_detector", "rect_vertices", "detector of the red rectangle's vertices");
  AddComponentParams(s, "estimator", "shape_constraint_stereo", "rectangle pose estimator");
  AddComponentParams(s, "wrist_detector", "color_marks", "detector of the green handle marks (wrist cameras)");
  s.Number("standoff_mm", 700, "desired distance from the mark to the base along the mark normal (mm)")
      .Number("lateral_offset_mm", 0, "desired base offset to the left of the mark (mm)")
      .Number("body_gain", 0.8, "P gain on (e_x, e_y) of eq. 43 (1/s)")
      .Number("body_yaw_gain", 1.0, "P gain on θ_z of eq. 43 (1/s)")
      .Number("body_max_speed_mm_s", 200, "base speed limit (mm/s)")
      .Number("body_tolerance_mm", 15, "body aligned when |e_xy| is below (mm)")
      .Number("body_tolerance_rad", 0.015, "and |θ_z| below (rad)")
      .Number("filter", 0.4, "weight of a new pose fix while the body moves (0..1]")
      .Integer("settle_samples", 8, "pose fixes averaged with the body still before moving the arms")
      .Number("arm_gain", 1.0, "P gain on the hand position error of eq. 44 (1/s)")
      .Number("arm_rot_gain", 1.0, "P gain on the hand rotation error (1/s)")
      .Number("arm_max_speed_mm_s", 120, "hand speed limit (mm/s)")
      .Number("arm_max_rot_rad_s", 0.4, "hand rotation speed limit (rad/s)")
      .Number("goal_tolerance_mm", 2, "goal reached below this position error (mm)")
      .Number("goal_tolerance_rad", 0.01, "and this rotation error (rad)")
      .Number("green_area_px", 2000, "green mark area in the wrist camera that ends the stage (px)")
      .Number("green_near_mm", 25, "…when the pose error is also below this (mm)")
      .Number("green_near_rad", 0.01, "…and the rotation error below this (rad): the wrist IBVS corrects only θz")
      .Number("neck_gain", 2.0, "head tracking gain (1/s)")
      .Number("lost_timeout_s", 2.0, "report the mark lost after this long without a pose (s)");
  return s;
}

namespace {

Transform Blend(const Transform& old_T, const Transform& new_T, double a) {
  const Eigen::Quaterniond q = Eigen::Quaterniond(old_T.linear()).slerp(a, Eigen::Quaterniond(new_T.linear()));
  return MakeTransform(q.toRotationMatrix(), (1 - a) * old_T.translation() + a * new_T.translation());
}

}  // namespace

void CoarseAlignStage::Enter(StageContext& ctx) {
  mode_ = Mode::kBody;
  left_ = right_ = Sighting();
  wrist_ = {};
  T_world_valve_.reset();
  settle_.clear();
  last_fix_s_ = -1;
  mode_start_s_ = ctx.time_s();
  body_ok_ = 0;
  arm_done_ = {false, false};
}

StageOutput CoarseAlignStage::Step(StageContext& ctx, const Observation& obs) {
  StageOutput out;
  const double t = ctx.time_s();
  if (last_fix_s_ < 0) last_fix_s_ = t;
  const FrameTree& frames = ctx.frames();
  const Value& target = ctx.task().At("target");
  const std::vector<double> size = target.At("mark_size_mm").AsDoubleList();

  // Perception: the rectangle's pose from both head cameras (only while it matters).
  if (mode_ != Mode::kArms) {
    FeatureDetector& qdet =
        ctx.Detector(p_.At("quad_detector").AsString(), ComponentParams(p_, "quad_detector", Value::Map()));
    Look(ctx, obs, "head_left", qdet, 0, &left_);
    Look(ctx, obs, "head_right", qdet, 0, &right_);
    if ((left_.updated || right_.updated) && left_.quad && right_.quad &&
        std::abs(left_.stamp_s - right_.stamp_s) < 1e-3) {
      PoseEstimator& est =
          ctx.Estimator(p_.At("estimator").AsString(), ComponentParams(p_, "estimator", Value::Map()));
      RectangleObservation ro;
      ro.width_mm = size.at(0);
      ro.height_mm = size.at(1);
      ro.left = ctx.model().camera("head_left");
      ro.right = ctx.model().camera("head_right");
      ro.left_quad = left_.quad;
      ro.right_quad = right_.quad;
      ro.T_right_left = ctx.model().T_right_left;
      const PoseEstimate pe = est.Estimate(ro);
      if (pe.ok) {
        const Transform T_base_valve = ValveFrameFromRect(frames.T_base("head_left") * pe.T_cam_rect);
        last_fix_s_ = t;
        if (mode_ == Mode::kSettle) {
          settle_.push_back(T_base_valve);
        } else {
          const Transform T_world_valve = frames.T_base("world").inverse() * T_base_valve;
          T_world_valve_ = T_world_valve_ ? Blend(*T_world_valve_, T_world_valve, p_.At("filter").AsDouble())
                                          : T_world_valve;
        }
      } else {
        ctx.errors().Set("pose_message", pe.message);
      }
    }
    if (t - last_fix_s_ > p_.At("lost_timeout_s").AsDouble()) {
      out.status = {StageState::kLost, 1, "red rectangle lost in the head cameras"};
      return out;
    }
  }
  if (!T_world_valve_ && mode_ == Mode::kBody) return out;

  Transform T_base_valve = mode_ == Mode::kArms && ctx.poses().count("T_base_valve")
                               ? ctx.poses().at("T_base_valve")
                               : frames.T_base("world") * *T_world_valve_;
  ctx.PublishFrame("valve", T_base_valve);
  out.intent.neck_q_dot = NeckTrack(ctx.model(), obs.neck_q, T_base_valve.translation(),
                                    p_.At("neck_gain").AsDouble(), 0.8);

  if (mode_ == Mode::kBody) {
    // eq. 43: desired body pose from the valve frame; only x, y, θ_z are controllable.
    Eigen::Vector3d n = T_base_valve.linear().col(2);
    n.z() = 0;
    n.normalize();
    const Eigen::Vector3d left_dir(-n.y(), n.x(), 0);
    const Eigen::Vector3d p_star = T_base_valve.translation() - p_.At("standoff_mm").AsDouble() * n +
                                   p_.At("lateral_offset_mm").AsDouble() * left_dir;
    const double theta = std::atan2(n.y(), n.x());
    const Eigen::Vector2d e(p_star.x(), p_star.y());
    const Eigen::Vector2d v = SaturateNorm(Eigen::Vector2d(p_.At("body_gain").AsDouble() * e),
                                           p_.At("body_max_speed_mm_s").AsDouble());
    out.intent.base_velocity = Eigen::Vector3d(v.x(), v.y(), p_.At("body_yaw_gain").AsDouble() * theta);
    ctx.errors().Set("e_x_mm", e.x());
    ctx.errors().Set("e_y_mm", e.y());
    ctx.errors().Set("theta_z_rad", theta);
    out.status.error_norm = e.norm();
    if (e.norm() < p_.At("body_tolerance_mm").AsDouble() && std::abs(theta) < p_.At("body_tolerance_rad").AsDouble()) {
      if (++body_ok_ >= 5) {
        mode_ = Mode::kSettle;
        mode_start_s_ = t;
        settle_.clear();
      }
    } else {
      body_ok_ = 0;
    }
    return out;
  }
  if (mode_ == Mode::kSettle) {
    ctx.errors().Set("settle_samples", static_cast<int64_t>(settle_.size()));
    if (static_cast<int64_t>(settle_.size()) >= p_.At("settle_samples").AsInt()) {
      ctx.poses()["T_base_valve"] = MeanTransform({settle_.begin(), settle_.end()});
      ctx.poses()["T_world_valve"] = frames.T_base("world").inverse() * ctx.poses()["T_base_valve"];
      mode_ = Mode::kArms;
      mode_start_s_ = t;
    }
    return out;
  }

  // eq. 44 for each arm.
  FeatureDetector& gdet =
      ctx.Detector(p_.At("wrist_detector").AsString(), ComponentParams(p_, "wrist_detector", Value::Map()));
  const Value& pregrasp = target.At("pregrasp");
  double worst = 0;
  bool all_done = true;
  for (int arm : ctx.arms()) {
    const std::string name = ArmName(arm);
    const Transform T_base_goal = T_base_valve * TransformParam(pregrasp.At(name));
    ctx.PublishFrame("pregrasp_" + name, T_base_goal);
    const Transform& T_base_hand = frames.T_base("hand_" + name);
    const PoseDifference d = ComparePoses(T_base_hand, T_base_goal);
    worst = std::max(worst, d.translation_mm);
    ctx.errors().Set("arm_" + name + "_mm", d.translation_mm);
    ctx.errors().Set("arm_" + name + "_rad", d.rotation_rad);
    Look(ctx, obs, "wrist_" + name, gdet, 0, &wrist_[arm]);
    const double area = wrist_[arm].blob ? wrist_[arm].blob->area_px : 0;
    const bool sees = area >= p_.At("green_area_px").AsDouble() && d.translation_mm < p_.At("green_near_mm").AsDouble() &&
                      d.rotation_rad < p_.At("green_near_rad").AsDouble();
    const bool reached =
        d.translation_mm < p_.At("goal_tolerance_mm").AsDouble() && d.rotation_rad < p_.At("goal_tolerance_rad").AsDouble();
    if (sees || reached) arm_done_[arm] = true;
    if (!arm_done_[arm]) {
      all_done = false;
      out.intent.hand_twist_in_base[arm] =
          PoseServo(T_base_hand, T_base_goal, p_.At("arm_gain").AsDouble(), p_.At("arm_rot_gain").AsDouble(),
                    p_.At("arm_max_speed_mm_s").AsDouble(), p_.At("arm_max_rot_rad_s").AsDouble());
    } else {
      out.intent.hand_twist_in_base[arm] = Twist::Zero();
    }
  }
  out.status.error_norm = worst;
  if (all_done)
    out.status = {StageState::kDone, worst, "hands at the pre-grasp poses (green marks in the wrist cameras)"};
  return out;
}

}  // namespace vgrasp::stages
