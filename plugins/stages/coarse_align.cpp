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

void CoarseAlignStage::Bind(StageContext& ctx) {
  quad_detector_ = &ctx.Detector(o_.quad_detector);
  estimator_ = &ctx.Estimator(o_.estimator);
  wrist_detector_ = &ctx.Detector(o_.wrist_detector);
}

void CoarseAlignStage::Prepare(StageContext& ctx) {
  Bind(ctx);
  const TaskTarget& target = ctx.target();
  ProblemList problems;
  auto need = [&](const std::string& key, const std::string& what) {
    ErrorContext where = ctx.task().where();
    where.key = key;
    problems.Add("stage_controller/coarse_align: " + key + " is needed (" + what + ")", where);
  };
  if (!target.mark_size_mm) need("task.target.mark_size_mm", "the red mark's width and height, mm");
  for (int arm : ctx.arms())
    if (!target.T_valve_pregrasp[arm])
      need(std::string("task.target.pregrasp.") + ArmName(arm), "the hand's pre-grasp pose in the valve frame");
  problems.ThrowIfAny(ExitCode::kConfig);
}

namespace {

Transform Blend(const Transform& old_T, const Transform& new_T, double a) {
  const Eigen::Quaterniond q = Eigen::Quaterniond(old_T.linear()).slerp(a, Eigen::Quaterniond(new_T.linear()));
  return MakeTransform(q.toRotationMatrix(), (1 - a) * old_T.translation() + a * new_T.translation());
}

}  // namespace

void CoarseAlignStage::Enter(StageContext& ctx) {
  Bind(ctx);  // made in Prepare, cached by the context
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
  const TaskTarget& target = ctx.target();

  // Perception: the rectangle's pose from both head cameras (only while it matters).
  if (mode_ != Mode::kArms) {
    Look(ctx, obs, "head_left", *quad_detector_, 0, &left_);
    Look(ctx, obs, "head_right", *quad_detector_, 0, &right_);
    if ((left_.updated || right_.updated) && left_.quad && right_.quad &&
        std::abs(left_.stamp_s - right_.stamp_s) < 1e-3) {
      RectangleObservation ro;
      ro.width_mm = target.mark_size_mm->x();
      ro.height_mm = target.mark_size_mm->y();
      ro.left = ctx.model().camera("head_left");
      ro.right = ctx.model().camera("head_right");
      ro.left_quad = left_.quad;
      ro.right_quad = right_.quad;
      ro.T_right_left = ctx.model().T_right_left;
      const PoseEstimate pe = estimator_->Estimate(ro);
      if (pe.ok) {
        const Transform T_base_valve = ValveFrameFromRect(frames.T_base("head_left") * pe.T_cam_rect);
        last_fix_s_ = t;
        if (mode_ == Mode::kSettle) {
          settle_.push_back(T_base_valve);
        } else {
          const Transform T_world_valve = frames.T_base("world").inverse() * T_base_valve;
          T_world_valve_ = T_world_valve_ ? Blend(*T_world_valve_, T_world_valve, o_.filter)
                                          : T_world_valve;
        }
      } else {
        ctx.errors().Set("pose_message", pe.message);
      }
    }
    if (t - last_fix_s_ > o_.lost_timeout_s) {
      out.status = {StageState::kLost, 1, "red rectangle lost in the head cameras"};
      return out;
    }
  }
  if (!T_world_valve_ && mode_ == Mode::kBody) return out;

  StageBlackboard& board = ctx.blackboard();
  Transform T_base_valve = mode_ == Mode::kArms && board.T_base_valve ? *board.T_base_valve
                                                                     : frames.T_base("world") * *T_world_valve_;
  ctx.PublishFrame("valve", T_base_valve);
  out.intent.neck_q_dot = NeckTrack(ctx.model(), obs.neck_q, T_base_valve.translation(),
                                    o_.neck_gain, 0.8);

  if (mode_ == Mode::kBody) {
    // eq. 43: desired body pose from the valve frame; only x, y, θ_z are controllable.
    Eigen::Vector3d n = T_base_valve.linear().col(2);
    n.z() = 0;
    n.normalize();
    const Eigen::Vector3d left_dir(-n.y(), n.x(), 0);
    const Eigen::Vector3d p_star = T_base_valve.translation() - o_.standoff_mm * n +
                                   o_.lateral_offset_mm * left_dir;
    const double theta = std::atan2(n.y(), n.x());
    const Eigen::Vector2d e(p_star.x(), p_star.y());
    const Eigen::Vector2d v = SaturateNorm(Eigen::Vector2d(o_.body_gain * e),
                                           o_.body_max_speed_mm_s);
    out.intent.base_velocity = Eigen::Vector3d(v.x(), v.y(), o_.body_yaw_gain * theta);
    ctx.errors().Set("e_x_mm", e.x());
    ctx.errors().Set("e_y_mm", e.y());
    ctx.errors().Set("theta_z_rad", theta);
    out.status.error_norm = e.norm();
    if (e.norm() < o_.body_tolerance_mm && std::abs(theta) < o_.body_tolerance_rad) {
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
    if (static_cast<int64_t>(settle_.size()) >= o_.settle_samples) {
      board.T_base_valve = MeanTransform({settle_.begin(), settle_.end()});
      board.T_world_valve = frames.T_base("world").inverse() * *board.T_base_valve;
      mode_ = Mode::kArms;
      mode_start_s_ = t;
    }
    return out;
  }

  // eq. 44 for each arm.
  double worst = 0;
  bool all_done = true;
  for (int arm : ctx.arms()) {
    const std::string name = ArmName(arm);
    const Transform T_base_goal = T_base_valve * *target.T_valve_pregrasp[arm];
    ctx.PublishFrame("pregrasp_" + name, T_base_goal);
    const Transform& T_base_hand = frames.T_base("hand_" + name);
    const PoseDifference d = ComparePoses(T_base_hand, T_base_goal);
    worst = std::max(worst, d.translation_mm);
    ctx.errors().Set("arm_" + name + "_mm", d.translation_mm);
    ctx.errors().Set("arm_" + name + "_rad", d.rotation_rad);
    Look(ctx, obs, "wrist_" + name, *wrist_detector_, 0, &wrist_[arm]);
    const double area = wrist_[arm].blob ? wrist_[arm].blob->area_px : 0;
    const bool sees = area >= o_.green_area_px && d.translation_mm < o_.green_near_mm &&
                      d.rotation_rad < o_.green_near_rad;
    const bool reached =
        d.translation_mm < o_.goal_tolerance_mm && d.rotation_rad < o_.goal_tolerance_rad;
    if (sees || reached) arm_done_[arm] = true;
    if (!arm_done_[arm]) {
      all_done = false;
      out.intent.hand_twist_in_base[arm] =
          PoseServo(T_base_hand, T_base_goal, o_.arm_gain, o_.arm_rot_gain,
                    o_.arm_max_speed_mm_s, o_.arm_max_rot_rad_s);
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
