// Stage 4, precise alignment (eq. 45–46): image-based servoing on the wrist
// camera. Features of the green handle mark f = (u, v, s, θ): centroid (px), area
// (px), principal-axis angle (rad). Desired f* from teach-by-showing
// (`vgrasp teach`, stored in task.f_star or params.f_star). Error
// e = (u* − u, v* − v, s/s* − 1, θ* − θ); decoupled P-law on the camera's
// (Δx, Δy, Δz, Δθz). The camera is mounted roughly aligned with the hand, so the
// camera-frame motion is mapped to the hand through the believed T_hand_wrist.
//
// Extension (ours, `tilt_control`, on by default): the chapter's 4-DOF law leaves
// the two rotations about the camera's x and y axes to coarse alignment, i.e. to
// the head-eye calibration. We close them on the wrist image too: the green
// mark's plane normal n in the wrist camera (its four vertices from the
// `quad_detector`, the plane from a monocular pose `estimator`) is servoed to the
// normal n* recorded at the taught pose: ω = λ_t · (n* × n), rotating about the
// mark centre so the image features of eq. 45 stay put (v = p × ω). With
// `tilt_control: false` the stage is exactly the chapter's eq. 45–46.
#include <Eigen/Geometry>
#include <cmath>

#include "stages.h"
#include "vgrasp/perception/pose_estimator.h"

namespace vgrasp::stages {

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

Eigen::Vector3d PreciseAlignStage::TiltRate(const Eigen::Vector3d& n_star, const Eigen::Vector3d& n, double gain) {
  // A fixed direction seen from a camera turning at ω (camera frame) moves as
  // ṅ = −ω × n; with ω = λ (n* × n): ṅ = λ (n* − (n·n*) n), so d(n·n*)/dt =
  // λ (1 − (n·n*)²) ≥ 0: n turns onto n* along the great circle.
  return gain * n_star.cross(n);
}

double PreciseAlignStage::TiltError(const Eigen::Vector3d& n_star, const Eigen::Vector3d& n) {
  return std::atan2(n_star.cross(n).norm(), n_star.dot(n));
}

namespace {
Eigen::Vector2d QuadCentre(const Quad& q) { return 0.25 * (q.corners[0] + q.corners[1] + q.corners[2] + q.corners[3]); }

Eigen::Vector4d FStarOf(const Value& v) {
  return Eigen::Vector4d(v.At("u").AsDouble(), v.At("v").AsDouble(), v.At("s").AsDouble(), v.At("theta_rad").AsDouble());
}
}  // namespace

void PreciseAlignStage::Bind(StageContext& ctx) {
  detector_ = &ctx.Detector(o_.detector);
  if (!o_.tilt_control) return;
  ComponentChoice quad = o_.quad_detector;
  if (quad.params.size() == 0) quad.params = o_.detector.params;
  quad_detector_ = &ctx.Detector(quad);
  estimator_ = &ctx.Estimator(o_.estimator);
}

void PreciseAlignStage::ReadFStar(const StageContext& ctx) {
  const Value* fs = o_.f_star.size() > 0 ? &o_.f_star : ctx.task().Find("f_star");
  if (!fs)
    throw Error(ExitCode::kConfig,
                "precise_align: no desired features f*: give task.f_star (from `vgrasp teach`) or params.f_star");
  for (int arm : ctx.arms()) {
    f_star_[arm] = FStarOf(fs->At(ArmName(arm)));
    if (f_star_[arm][2] <= 0) fs->At(ArmName(arm)).At("s").Fail("f*.s must be > 0");
    if (o_.tilt_control) {
      const Value* nv = fs->At(ArmName(arm)).Find("normal_in_cam");
      if (!nv)
        throw Error(ExitCode::kConfig,
                    std::string("precise_align: tilt_control needs f*.") + ArmName(arm) +
                        ".normal_in_cam (the mark's normal at the taught pose): re-teach with `vgrasp teach`, or "
                        "set tilt_control: false for the chapter's 4-DOF law",
                    {fs->At(ArmName(arm)).where().file, fs->At(ArmName(arm)).where().line});
      const std::vector<double> n = nv->AsDoubleList();
      if (n.size() != 3 || Eigen::Vector3d(n[0], n[1], n[2]).norm() < 1e-6)
        nv->Fail("normal_in_cam: expected a non-zero 3-vector");
      n_star_[arm] = Eigen::Vector3d(n[0], n[1], n[2]).normalized();
    }
  }
}

void PreciseAlignStage::Prepare(StageContext& ctx) {
  Bind(ctx);
  ReadFStar(ctx);
}

void PreciseAlignStage::Enter(StageContext& ctx) {
  Bind(ctx);  // made in Prepare, cached by the context
  wrist_ = {};
  last_seen_s_ = {ctx.time_s(), ctx.time_s()};
  ok_cycles_ = {0, 0};
  last_twist_ = {};
  normal_ = {};
  p_mark_ = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  tilt_stamp_s_ = {-1, -1};
  last_T_cam_mark_ = {};
}

StageOutput PreciseAlignStage::Step(StageContext& ctx, const Observation& obs) {
  StageOutput out;
  const double t = ctx.time_s();
  const Eigen::Vector4d& gains = o_.gains;
  const bool tilt = o_.tilt_control;
  bool all_ok = true;
  double worst = 0;
  for (int arm : ctx.arms()) {
    const std::string name = ArmName(arm);
    const std::string cam = "wrist_" + name;
    Look(ctx, obs, cam, *detector_, o_.min_area_px, &wrist_[arm]);
    const Sighting& s = wrist_[arm];
    if (s.updated && s.blob) last_seen_s_[arm] = t;
    if (tilt && s.updated && s.blob) UpdateNormal(ctx, obs, arm);
    if (t - last_seen_s_[arm] > o_.lost_timeout_s) {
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
    const bool have_normal = tilt && normal_[arm] && t - tilt_stamp_s_[arm] <= o_.lost_timeout_s;
    double e_tilt = 0;
    if (have_normal) {
      e_tilt = TiltError(n_star_[arm], *normal_[arm]);
      ev.Set("e_tilt_rad", e_tilt);
    }
    ctx.errors().Set(name, ev);
    worst = std::max(worst, std::max(std::abs(e[0]), std::abs(e[1])));
    const bool ok = std::abs(e[0]) < o_.tolerance_px &&
                    std::abs(e[1]) < o_.tolerance_px &&
                    std::abs(e[2]) < o_.tolerance_s &&
                    std::abs(e[3]) < o_.tolerance_rad &&
                    (!tilt || (have_normal && e_tilt < o_.tolerance_tilt_rad));
    if (s.updated) ok_cycles_[arm] = ok ? ok_cycles_[arm] + 1 : 0;
    if (ok_cycles_[arm] < o_.hold_frames) all_ok = false;
    if (ok && ok_cycles_[arm] >= o_.hold_frames) {
      out.intent.hand_twist_in_base[arm] = Twist::Zero();
      continue;
    }
    // Depth from the area: Z ≈ Z* · sqrt(s*/s).
    const double depth = o_.depth_mm * std::sqrt(f_star_[arm][2] / std::max(1.0, f[2]));
    const Eigen::Vector4d K = ctx.model().camera(cam) ? ctx.model().camera(cam)->intrinsics()
                                                      : Eigen::Vector4d(500, 500, 0, 0);
    Twist cam_twist = CameraTwist(e, gains, depth, K[0], K[1]);
    cam_twist[5] = std::clamp(cam_twist[5], -o_.max_rot_rad_s, o_.max_rot_rad_s);
    if (have_normal) {
      // Tilt law, rotating about the mark centre p (camera frame): a point fixed
      // in the world moves as ṗ = −v − ω × p, so v = p × ω keeps it in place.
      Eigen::Vector3d w_tilt = TiltRate(n_star_[arm], *normal_[arm], o_.tilt_gain);
      w_tilt = SaturateNorm(w_tilt, o_.max_rot_rad_s);
      cam_twist.tail<3>() += w_tilt;
      cam_twist.head<3>() += p_mark_[arm].cross(w_tilt);
    }
    cam_twist.head<3>() = SaturateNorm(Eigen::Vector3d(cam_twist.head<3>()), o_.max_speed_mm_s);
    out.intent.hand_twist_in_base[arm] =
        HandTwistFromCameraTwist(ctx.frames().T_base("hand_" + name), ctx.model().T_hand_wrist[arm], cam_twist);
  }
  out.status.error_norm = worst;
  if (all_ok && tilt) {
    out.status = {StageState::kDone, worst, "wrist features and mark normal within tolerance of f*"};
    return out;
  }
  if (all_ok) out.status = {StageState::kDone, worst, "wrist features within tolerance of f*"};
  return out;
}

void PreciseAlignStage::UpdateNormal(StageContext& ctx, const Observation& obs, int arm) {
  const std::string cam = std::string("wrist_") + ArmName(arm);
  const CameraModel* model = ctx.model().camera(cam);
  auto it = obs.cameras.find(cam);
  if (!model || it == obs.cameras.end()) return;
  const Features f = quad_detector_->Detect(it->second.image, model);
  CameraFeatures& fv = ctx.features()[cam];
  // The quad of the mark the blob law servoes: nearest the blob centroid.
  // (The quad's centre, not its blob's centroid: the handle hides part of the blob.)
  const Eigen::Vector2d c = wrist_[arm].blob->centroid;
  const Quad* best = nullptr;
  for (const Quad& q : f.quads)
    if (!best || (QuadCentre(q) - c).norm() < (QuadCentre(*best) - c).norm()) best = &q;
  if (!best || (QuadCentre(*best) - c).norm() > 0.5 * std::sqrt(wrist_[arm].blob->area_px)) {
    fv.tilt_message = f.message.empty() ? std::string("no quad at the green blob") : f.message;
    return;
  }
  RectangleObservation ro;
  ro.width_mm = o_.green_size_mm.x();
  ro.height_mm = o_.green_size_mm.y();
  ro.left = model;
  ro.left_quad = *best;
  ro.prior_T_cam_rect = last_T_cam_mark_[arm];
  const PoseEstimate pe = estimator_->Estimate(ro);
  if (!pe.ok) {
    fv.tilt_message = pe.message;
    return;
  }
  last_T_cam_mark_[arm] = pe.T_cam_rect;
  const Eigen::Vector3d n = pe.T_cam_rect.linear().col(2);  // z: away from the camera, whatever the symmetry
  const double alpha = normal_[arm] ? std::clamp(o_.tilt_filter, 1e-3, 1.0) : 1.0;
  normal_[arm] = Eigen::Vector3d(((1 - alpha) * (normal_[arm] ? *normal_[arm] : n) + alpha * n).normalized());
  p_mark_[arm] = (1 - alpha) * p_mark_[arm] + alpha * pe.T_cam_rect.translation();
  tilt_stamp_s_[arm] = ctx.time_s();
  fv.normal_in_cam = *normal_[arm];
  fv.p_mark_in_cam_mm = p_mark_[arm];
}

}  // namespace vgrasp::stages
