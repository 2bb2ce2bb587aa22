// Stage 2, approaching (eq. 42): the red mark's centroid is triangulated from
// both head cameras, p_base = T_base_head · T_head_cam · p_cam; the error
// e = p* − p_base keeps x and y (the base moves on the floor) with p* = (d, 0)
// (d = stop distance) and a proportional law drives the base: v = −K·e. The body
// also turns to face the target, and the head keeps the mark centred. Between
// fresh stereo pairs the last fix is carried in the world frame (odometry).
#include <cmath>

#include "stages.h"

namespace vgrasp::stages {

ParamSchema ApproachStage::Schema() {
  ParamSchema s;
  AddComponentParams(s, "detector", "color_marks", "detector of the red mark (blobs)");
  s.Number("min_area_px", 20, "smallest blob area accepted (px)")
      .Number("stop_distance_mm", 2000, "distance to the mark where the approach ends (mm)")
      .Number("tolerance_mm", 100, "end when |e_xy| is below this (mm)")
      .Number("yaw_tolerance_rad", 0.05, "and the target bearing is below this (rad)")
      .Number("gain", 0.6, "K of eq. 42 (1/s)")
      .Number("yaw_gain", 1.0, "body turn gain on the target bearing (1/s)")
      .Number("max_speed_mm_s", 350, "base speed limit of this stage (mm/s)")
      .Number("neck_gain", 2.0, "head tracking gain (1/s)")
      .Number("neck_max_rate_rad_s", 0.8, "head tracking speed limit (rad/s)")
      .Number("filter", 0.5, "weight of a new fix in the position filter (0..1]")
      .Number("lost_timeout_s", 1.5, "report the target lost after this long without a stereo fix (s)")
      .Integer("settle_cycles", 5, "cycles within tolerance before the stage ends");
  return s;
}

void ApproachStage::Enter(StageContext&) {
  left_ = right_ = Sighting();
  p_world_target_.reset();
  last_fix_s_ = -1;
  settled_ = 0;
}

StageOutput ApproachStage::Step(StageContext& ctx, const Observation& obs) {
  StageOutput out;
  const double t = ctx.time_s();
  if (last_fix_s_ < 0) last_fix_s_ = t;  // the lost timer starts at entry
  FeatureDetector& det =
      ctx.Detector(p_.At("detector").AsString(), ComponentParams(p_, "detector", Value::Map()));
  const double min_area = p_.At("min_area_px").AsDouble();
  Look(ctx, obs, "head_left", det, min_area, &left_);
  Look(ctx, obs, "head_right", det, min_area, &right_);
  const FrameTree& frames = ctx.frames();

  if ((left_.updated || right_.updated) && left_.blob && right_.blob && std::abs(left_.stamp_s - right_.stamp_s) < 1e-3) {
    double mark_area = 0;
    if (const Value* t = ctx.task().Find("target"))
      if (const Value* sz = t->Find("mark_size_mm")) mark_area = sz->AsDoubleList().at(0) * sz->AsDoubleList().at(1);
    std::optional<Eigen::Vector3d> near;
    if (p_world_target_) near = frames.Get("head_left", "world") * *p_world_target_;
    const auto mark = MatchStereoBlobs(ctx, left_, right_, mark_area, 40, 0.25, 2.0, near, 800);
    if (mark) {
      const Eigen::Vector3d p_world = frames.Get("world", "head_left") * mark->p_left;
      const double a = p_.At("filter").AsDouble();
      p_world_target_ = p_world_target_ ? Eigen::Vector3d(a * p_world + (1 - a) * *p_world_target_) : p_world;
      last_fix_s_ = t;
    }
  }
  if (t - last_fix_s_ > p_.At("lost_timeout_s").AsDouble()) {
    out.status = {StageState::kLost, 1, "red mark lost: no stereo fix for " +
                                            std::to_string(t - last_fix_s_).substr(0, 4) + " s"};
    return out;
  }
  if (!p_world_target_) return out;  // wait for the first fix, holding still

  const Eigen::Vector3d p_base = frames.T_base("world") * *p_world_target_;
  ctx.PublishFrame("target", MakeTransform(Eigen::Matrix3d::Identity(), p_base));
  ctx.memory().Set("target_in_world", Vec3ToValue(*p_world_target_));
  // eq. 42: e = p* − p, x and y only.
  const Eigen::Vector2d p_star(p_.At("stop_distance_mm").AsDouble(), 0.0);
  const Eigen::Vector2d e = p_star - p_base.head<2>();
  const double bearing = std::atan2(p_base.y(), p_base.x());
  const Eigen::Vector2d v = SaturateNorm(Eigen::Vector2d(-p_.At("gain").AsDouble() * e),
                                         p_.At("max_speed_mm_s").AsDouble());
  out.intent.base_velocity = Eigen::Vector3d(v.x(), v.y(), p_.At("yaw_gain").AsDouble() * bearing);
  out.intent.neck_q_dot = NeckTrack(ctx.model(), obs.neck_q, p_base, p_.At("neck_gain").AsDouble(),
                                    p_.At("neck_max_rate_rad_s").AsDouble());
  ctx.errors().Set("e_x_mm", e.x());
  ctx.errors().Set("e_y_mm", e.y());
  ctx.errors().Set("bearing_rad", bearing);
  ctx.errors().Set("distance_mm", p_base.head<2>().norm());
  out.status.error_norm = e.norm();
  if (e.norm() < p_.At("tolerance_mm").AsDouble() && std::abs(bearing) < p_.At("yaw_tolerance_rad").AsDouble()) {
    if (++settled_ >= p_.At("settle_cycles").AsInt())
      out.status = {StageState::kDone, e.norm(),
                    "at " + std::to_string(static_cast<int>(p_base.head<2>().norm())) + " mm from the mark"};
  } else {
    settled_ = 0;
  }
  return out;
}

}  // namespace vgrasp::stages
