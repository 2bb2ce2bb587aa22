// Stage 4, precise alignment (eq. 45–46): image-based servoing on the wrist
// camera. Features of the green handle mark f = (u, v, s, θ): centroid (px), area
// (px), principal-axis angle (rad). Desired f* from teach-by-showing
// (`vgrasp teach`, stored in task.f_star or params.f_star). Error
// e = (u* − u, v* − v, s/s* − 1, θ* − θ); decoupled P-law on the camera's
// (Δx, Δy, Δz, Δθz). The camera is mounted roughly aligned with the hand, so the
// camera-frame motion is mapped to the hand through the believed T_hand_wrist.
#include <cmath>

#include "stages.h"

namespace vgrasp::stages {

ParamSchema PreciseAlignStage::Schema() {
  ParamSchema s;
  AddComponentParams(s, "detector", "color_marks", "detector of the green handle marks");
  s.Map("f_star", "desired features per arm {left: {u, v, s, theta_rad}, right: ...} (default: task.f_star)")
      .NumberList("gains", {1.5, 1.5, 1.2, 1.5}, "λ for (u, v, s, θ) (1/s)")
      .Number("depth_mm", 150, "wrist camera to mark distance at f* (mm), scales pixel errors")
      .Number("max_speed_mm_s", 40, "hand speed limit (mm/s)")
      .Number("max_rot_rad_s", 0.3, "hand rotation speed limit (rad/s)")
      .Number("tolerance_px", 1.0, "|u* − u| and |v* − v| below this (px)")
      .Number("tolerance_s", 0.01, "|s/s* − 1| below this")
      .Number("tolerance_rad", 0.005, "|θ* − θ| below this (rad)")
      .Integer("hold_frames", 3, "consecutive fresh frames within tolerance to end")
      .Number("min_area_px", 50, "smallest green blob accepted (px)")
      .Number("lost_timeout_s", 1.0, "report the mark lost after this long unseen (s)");
  return s;
}

Eigen::Vector4d PreciseAlignStage::FeatureError(const Eigen::Vector4d& f_star, const Eigen::Vector4d& f) {
  // eq. 45; θ is an axis (mod π).
  return Eigen::Vector4d(f_star[0] - f[0], f_star[1] - f[1], f[2] / f_star[2] - 1, WrapHalfTurn(f_star[3] - f[3]));
}

Twist PreciseAlignStage::CameraTwist(const Eigen::Vector4d& e, const Eigen::Vector4d& gains, double depth_mm,
                                     double fx, double fy) {
  // eq. 46, camera x right, y down, z forward (optical axis):
  //  u* − u > 0: the mark must move right in the image → the camera moves −x;
  //  v* − v > 0: likewise → −y;
  //  s/s* − 1 > 0: too close (area ∝ 1/Z², Δs/s ≈ −2ΔZ/Z) → back off, −z;
  //  θ* − θ > 0: the image line must turn +θ → the camera turns −θ about z.
  Twist t = Twist::Zero();
  t[0] = -gains[0] * e[0] * depth_mm / fx;
  t[1] = -gains[1] * e[1] * depth_mm / fy;
  t[2] = -gains[2] * e[2] * depth_mm / 2;
  t[5] = -gains[3] * e[3];
  return t;
}

namespace {
Eigen::Vector4d ReadFStar(const Value& v) {
  return Eigen::Vector4d(v.At("u").AsDouble(), v.At("v").AsDouble(), v.At("s").AsDouble(), v.At("theta_rad").AsDouble());
}
}  // namespace

void PreciseAlignStage::Enter(StageContext& ctx) {
  wrist_ = {};
  last_seen_s_ = {ctx.time_s(), ctx.time_s()};
  ok_cycles_ = {0, 0};
  last_twist_ = {};
  const Value* fs = p_.Find("f_star");
  if (!fs || !fs->IsMap() || fs->size() == 0) fs = ctx.task().Find("f_star");
  if (!fs)
    throw Error(ExitCode::kConfig,
                "precise_align: no desired features f*: give task.f_star (from `vgrasp teach`) or params.f_star");
  for (int arm : ctx.arms()) {
    f_star_[arm] = ReadFStar(fs->At(ArmName(arm)));
    if (f_star_[arm][2] <= 0) fs->At(ArmName(arm)).At("s").Fail("f*.s must be > 0");
  }
}

StageOutput PreciseAlignStage::Step(StageContext& ctx, const Observation& obs) {
  StageOutput out;
  const double t = ctx.time_s();
  FeatureDetector& det =
      ctx.Detector(p_.At("detector").AsString(), ComponentParams(p_, "detector", Value::Map()));
  const std::vector<double> g = p_.At("gains").AsDoubleList();
  if (g.size() != 4) p_.At("gains").Fail("gains: expected 4 numbers (u, v, s, θ)");
  const Eigen::Vector4d gains(g[0], g[1], g[2], g[3]);
  bool all_ok = true;
  double worst = 0;
  for (int arm : ctx.arms()) {
    const std::string name = ArmName(arm);
    const std::string cam = "wrist_" + name;
    Look(ctx, obs, cam, det, p_.At("min_area_px").AsDouble(), &wrist_[arm]);
    const Sighting& s = wrist_[arm];
    if (s.updated && s.blob) last_seen_s_[arm] = t;
    if (t - last_seen_s_[arm] > p_.At("lost_timeout_s").AsDouble()) {
      out.status = {StageState::kLost, 1, "green mark lost in the " + cam + " camera"};
      out.intent = ControlIntent();
      return out;
    }
    if (!s.blob) {
      all_ok = false;
      out.intent.hand_twist_in_base[arm] = Twist::Zero();
      continue;
    }
    const Eigen::Vector4d f(s.blob->centroid.x(), s.blob->centroid.y(), s.blob->area_px, s.blob->angle_rad);
    const Eigen::Vector4d e = FeatureError(f_star_[arm], f);
    Value ev = Value::Map();
    ev.Set("e_u_px", e[0]);
    ev.Set("e_v_px", e[1]);
    ev.Set("e_s", e[2]);
    ev.Set("e_theta_rad", e[3]);
    ctx.errors().Set(name, ev);
    worst = std::max(worst, std::max(std::abs(e[0]), std::abs(e[1])));
    const bool ok = std::abs(e[0]) < p_.At("tolerance_px").AsDouble() &&
                    std::abs(e[1]) < p_.At("tolerance_px").AsDouble() &&
                    std::abs(e[2]) < p_.At("tolerance_s").AsDouble() &&
                    std::abs(e[3]) < p_.At("tolerance_rad").AsDouble();
    if (s.updated) ok_cycles_[arm] = ok ? ok_cycles_[arm] + 1 : 0;
    if (ok_cycles_[arm] < p_.At("hold_frames").AsInt()) all_ok = false;
    if (ok && ok_cycles_[arm] >= p_.At("hold_frames").AsInt()) {
      out.intent.hand_twist_in_base[arm] = Twist::Zero();
      continue;
    }
    // Depth from the area: Z ≈ Z* · sqrt(s*/s).
    const double depth = p_.At("depth_mm").AsDouble() * std::sqrt(f_star_[arm][2] / std::max(1.0, f[2]));
    const Eigen::Vector4d K = ctx.model().camera(cam) ? ctx.model().camera(cam)->intrinsics()
                                                      : Eigen::Vector4d(500, 500, 0, 0);
    Twist cam_twist = CameraTwist(e, gains, depth, K[0], K[1]);
    cam_twist.head<3>() = SaturateNorm(Eigen::Vector3d(cam_twist.head<3>()), p_.At("max_speed_mm_s").AsDouble());
    cam_twist[5] = std::clamp(cam_twist[5], -p_.At("max_rot_rad_s").AsDouble(), p_.At("max_rot_rad_s").AsDouble());
    out.intent.hand_twist_in_base[arm] =
        HandTwistFromCameraTwist(ctx.frames().T_base("hand_" + name), ctx.model().T_hand_wrist[arm], cam_twist);
  }
  out.status.error_norm = worst;
  if (all_ok) out.status = {StageState::kDone, worst, "wrist features within tolerance of f*"};
  return out;
}

}  // namespace vgrasp::stages
