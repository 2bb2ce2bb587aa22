// See vgrasp/calib/head_eye_motion_plan.h.
#include "vgrasp/calib/head_eye_motion_plan.h"

#include <cmath>
#include <random>
#include <utility>

#include "vgrasp/error.h"
#include "vgrasp/math/rotation.h"

namespace vgrasp {
namespace {

// Uniform in [0, 1) from the raw 64-bit engine (portable across standard
// libraries, unlike std::uniform_real_distribution): same seed, same poses.
double Uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace

HeadEyeMotionPlan::HeadEyeMotionPlan(const RobotModel& model, const StereoRig& rig, CalibrationBoard board,
                                     uint64_t seed)
    : model_(model), rig_(rig), board_(std::move(board)), points_(board_.Points()), seed_(seed) {}

std::vector<Eigen::Vector2d> HeadEyeMotionPlan::NeckPoses(int count, const Eigen::Vector2d& q0) const {
  constexpr double kGoldenAngle = 2.399963229728653;  // rad
  const double yaw_amp = RadFromDeg(7.0), pitch_amp = RadFromDeg(6.0);
  std::mt19937_64 rng(seed_ ^ 0x68656164657965ULL);  // "headeye"
  const double phase = 2 * M_PI * Uniform01(rng);
  std::vector<Eigen::Vector2d> poses;
  for (int k = 0; k < count; ++k) {
    const double frac = std::fmod(k * 0.6180339887498949, 1.0);
    const double r = 0.65 + 0.35 * frac;  // distinct radii as well as angles
    const double phi = phase + k * kGoldenAngle;
    const Eigen::Vector2d jitter(RadFromDeg(0.3) * (2 * Uniform01(rng) - 1), RadFromDeg(0.3) * (2 * Uniform01(rng) - 1));
    poses.push_back(q0 + Eigen::Vector2d(yaw_amp * r * std::cos(phi), pitch_amp * r * std::sin(phi)) + jitter);
  }
  return poses;
}

bool HeadEyeMotionPlan::BoardVisible(const Transform& T_cam_pattern) const {
  const Eigen::Vector3d normal = T_cam_pattern.linear().col(2);
  const Eigen::Vector3d sight = (T_cam_pattern * Eigen::Vector3d::Zero()).normalized();
  if (std::abs(normal.dot(sight)) < std::cos(RadFromDeg(50))) return false;
  const double margin = 40;
  for (const auto& p : points_) {
    const Eigen::Vector3d p_l = T_cam_pattern * p;
    const auto ul = rig_.left().Project(p_l), ur = rig_.right().Project(rig_.T_right_left() * p_l);
    if (!ul || !ur) return false;
    for (const auto& [u, cam] : {std::pair{*ul, &rig_.left()}, std::pair{*ur, &rig_.right()}})
      if (u.x() < margin || u.y() < margin || u.x() > cam->width() - margin || u.y() > cam->height() - margin)
        return false;
  }
  return true;
}

std::vector<Eigen::VectorXd> HeadEyeMotionPlan::CarrierPoses(int count, const Eigen::Vector2d& neck_q,
                                                             const Eigen::VectorXd& q_start,
                                                             const Transform& T_cam_pattern_start) const {
  const RobotModel& model = model_;
  const Transform T_base_cam0 = model.T_base_head(neck_q, q_start) * model.T_head_cam;
  const Transform T_base_pattern = T_base_cam0 * T_cam_pattern_start;  // believed
  const Eigen::Vector3d centre = T_base_pattern * board_.Centre();
  const Transform T_neck = model.neck.Forward(neck_q);
  std::mt19937_64 rng(seed_ ^ 0x63617272696572ULL);  // "carrier"
  auto uniform = [&](double half_width) { return half_width * (2 * Uniform01(rng) - 1); };
  std::vector<Eigen::VectorXd> poses;
  Eigen::VectorXd q_prev = q_start;
  Transform T_base_head_prev = model.T_base_head(neck_q, q_start);
  IkOptions ik;
  ik.seed = seed_;
  for (int k = 0; k < count; ++k) {
    bool found = false;
    for (int attempt = 0; attempt < 500 && !found; ++attempt) {
      const Eigen::Vector3d p_cam = T_base_cam0.translation() + Eigen::Vector3d(uniform(100), uniform(100), uniform(100));
      const Eigen::Vector3d z = (centre - p_cam).normalized();
      // x: the start camera's x made orthogonal to the line of sight, then rolled.
      Eigen::Vector3d x = T_base_cam0.linear().col(0);
      x = (x - x.dot(z) * z).normalized();
      const Eigen::Matrix3d R_aim = RotationFromAxisAngle(z * RadFromDeg(uniform(30)));
      Eigen::Matrix3d R;
      R.col(0) = R_aim * x;
      R.col(2) = z;
      R.col(1) = z.cross(R.col(0));
      const Eigen::Matrix3d R_off = RotationFromAxisAngle(R * Eigen::Vector3d(RadFromDeg(uniform(4)), RadFromDeg(uniform(4)), 0));
      const Transform T_base_cam = MakeTransform(R_off * R, p_cam);
      const Transform T_base_root = T_base_cam * model.T_head_cam.inverse() * T_neck.inverse();
      const IkResult sol = model.head_carrier.SolveIk(T_base_root, q_prev, ik);
      if (!sol.reachable) continue;
      const Transform T_base_head = model.T_base_head(neck_q, sol.q);
      const Transform T_cam_pattern = (T_base_head * model.T_head_cam).inverse() * T_base_pattern;
      if (!BoardVisible(T_cam_pattern)) continue;
      if (RotationDistance(T_base_head_prev.linear(), T_base_head.linear()) < RadFromDeg(8)) continue;
      poses.push_back(sol.q);
      q_prev = sol.q;
      T_base_head_prev = T_base_head;
      found = true;
    }
    if (!found)
      throw Error(ExitCode::kTaskFailed, "head carrier: no reachable pose keeps the board in both images (pose " +
                                             std::to_string(k + 1) + " of " + std::to_string(count) + ")");
  }
  return poses;
}

}  // namespace vgrasp
