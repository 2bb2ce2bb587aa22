// Stage 2, approaching (eq. 42): the red mark's centroid is triangulated from
// both head cameras, p_base = T_base_head · T_head_cam · p_cam; the error
// e = p* − p_base keeps x and y (the base moves on the floor) with p* = (d, 0)
// (d = stop distance) and a proportional law drives the base: v = −K·e. The body
// also turns to face the target, and the head keeps the mark centred. Between
// fresh stereo pairs the last fix is carried in the world frame (odometry).
#include <cmath>

#include "stages.h"

namespace vgrasp::stages {

void ApproachStage::Prepare(StageContext& ctx) { detector_ = &ctx.Detector(o_.detector); }

void ApproachStage::Enter(StageContext& ctx) {
  detector_ = &ctx.Detector(o_.detector);  // made in Prepare, cached by the context
  left_ = right_ = Sighting();
  p_world_target_.reset();
  last_fix_s_ = -1;
  settled_ = 0;
}

StageOutput ApproachStage::Step(StageContext& ctx, const Observation& obs) {
  StageOutput out;
  const double t = ctx.time_s();
  if (last_fix_s_ < 0) last_fix_s_ = t;  // the lost timer starts at entry
  Look(ctx, obs, "head_left", *detector_, o_.min_area_px, &left_);
  Look(ctx, obs, "head_right", *detector_, o_.min_area_px, &right_);
  const FrameTree& frames = ctx.frames();

  if ((left_.updated || right_.updated) && left_.blob && right_.blob && std::abs(left_.stamp_s - right_.stamp_s) < 1e-3) {
    const double mark_area = ctx.target().mark_area_mm2();
    std::optional<Eigen::Vector3d> near;
    if (p_world_target_) near = frames.Get("head_left", "world") * *p_world_target_;
    const auto mark = MatchStereoBlobs(ctx, left_, right_, mark_area, 40, 0.25, 2.0, near, 800);
    if (mark) {
      const Eigen::Vector3d p_world = frames.Get("world", "head_left") * mark->p_left;
      const double a = o_.filter;
      p_world_target_ = p_world_target_ ? Eigen::Vector3d(a * p_world + (1 - a) * *p_world_target_) : p_world;
      last_fix_s_ = t;
    }
  }
  if (t - last_fix_s_ > o_.lost_timeout_s) {
    out.status = {StageState::kLost, 1, "red mark lost: no stereo fix for " +
                                            std::to_string(t - last_fix_s_).substr(0, 4) + " s"};
    return out;
  }
  if (!p_world_target_) return out;  // wait for the first fix, holding still

  const Eigen::Vector3d p_base = frames.T_base("world") * *p_world_target_;
  ctx.PublishFrame("target", MakeTransform(Eigen::Matrix3d::Identity(), p_base));
  ctx.blackboard().p_world_mark = *p_world_target_;
  // eq. 42: e = p* − p, x and y only.
  const Eigen::Vector2d p_star(o_.stop_distance_mm, 0.0);
  const Eigen::Vector2d e = p_star - p_base.head<2>();
  const double bearing = std::atan2(p_base.y(), p_base.x());
  const Eigen::Vector2d v = SaturateNorm(Eigen::Vector2d(-o_.gain * e),
                                         o_.max_speed_mm_s);
  out.intent.base_velocity = Eigen::Vector3d(v.x(), v.y(), o_.yaw_gain * bearing);
  out.intent.neck_q_dot = NeckTrack(ctx.model(), obs.neck_q, p_base, o_.neck_gain,
                                    o_.neck_max_rate_rad_s);
  ctx.errors().Set("e_x_mm", e.x());
  ctx.errors().Set("e_y_mm", e.y());
  ctx.errors().Set("bearing_rad", bearing);
  ctx.errors().Set("distance_mm", p_base.head<2>().norm());
  out.status.error_norm = e.norm();
  if (e.norm() < o_.tolerance_mm && std::abs(bearing) < o_.yaw_tolerance_rad) {
    if (++settled_ >= o_.settle_cycles)
      out.status = {StageState::kDone, e.norm(),
                    "at " + std::to_string(static_cast<int>(p_base.head<2>().norm())) + " mm from the mark"};
  } else {
    settled_ = 0;
  }
  return out;
}

}  // namespace vgrasp::stages
