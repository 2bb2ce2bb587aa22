// See head_eye_capture.h.
#include "head_eye_capture.h"

#include <utility>

#include "chessboard_corners.h"
#include "vgrasp/calib/stereo_board_pose.h"
#include "vgrasp/error.h"
#include "vgrasp/math/rotation.h"

namespace vgrasp::cli {
namespace {

constexpr const char* kLeft = "head_left";
constexpr const char* kRight = "head_right";

}  // namespace

HeadEyeCapturer::HeadEyeCapturer(RobotBackend& backend, const RobotModel& model, const StereoRig& rig,
                                 CalibrationBoard board, HeadDriveOptions drive, double joint_noise_rad)
    : backend_(backend),
      model_(model),
      rig_(rig),
      board_(std::move(board)),
      points_(board_.Points()),
      detector_(CreateChessboardDetector({board_.cols, board_.rows, 5, 100, 1e-4, "dark_first_square"})),
      drive_(drive),
      joint_noise_rad_(joint_noise_rad) {}

std::string HeadEyeCapturer::Where(int k, const Observation& o) const {
  std::string where = "pose " + std::to_string(k) + " (";
  if (model_.head_carrier.dof() > 0) {
    where += "carrier q [";
    for (int j = 0; j < o.carrier_q.size(); ++j) where += (j ? " " : "") + FixedText(DegFromRad(o.carrier_q[j]), 2);
    return where + "]°)";
  }
  return where + "yaw " + FixedText(DegFromRad(o.neck_q.x()), 2) + "°, pitch " + FixedText(DegFromRad(o.neck_q.y()), 2) +
         "°)";
}

void HeadEyeCapturer::RecordTruth(HeadEyeCaptures* out) const {
  const auto truth = backend_.Truth();
  if (!truth) return;
  const auto& Tw = truth->T_world;
  if (!Tw.count("head") || !Tw.count(kLeft) || !Tw.count("base") || !Tw.count(board_.name)) return;
  out->T_head_cam_true = Tw.at("head").inverse() * Tw.at(kLeft);
  out->T_base_pattern_true = Tw.at("base").inverse() * Tw.at(board_.name);
  out->T_cam_pattern_true.push_back(Tw.at(kLeft).inverse() * Tw.at(board_.name));
}

Observation HeadEyeCapturer::Capture(int k, HeadEyeCaptures* out, Progress* progress) const {
  const Observation o = WaitForFreshFrames(backend_, kLeft, kRight, drive_);
  const Features fl = detector_->Detect(o.cameras.at(kLeft).image, nullptr);
  const Features fr = detector_->Detect(o.cameras.at(kRight).image, nullptr);
  const std::vector<Eigen::Vector2d>&cl = fl.grid.corners, &cr = fr.grid.corners;
  const std::string where = Where(k, o);
  if (cl.empty() || cr.empty())
    throw Error(ExitCode::kNotFound, "chessboard " + std::to_string(board_.cols) + "x" + std::to_string(board_.rows) +
                                         " not found in the " + (cl.empty() ? kLeft : kRight) + " image at " + where);
  const StereoBoardPose pose = MeasureStereoBoardPose(rig_, points_, cl, cr);
  if (!pose.ok) throw Error(ExitCode::kNotFound, "board pose not measured at " + where + ": " + pose.message);
  HeadEyeSample s;
  s.T_base_head = model_.T_base_head(o.neck_q, o.carrier_q);  // BELIEVED kinematics, observed angles
  s.T_cam_pattern = pose.T_cam_pattern;
  s.cov_cam_pattern = pose.cov;
  if (joint_noise_rad_ > 0) s.cov_base_head = model_.HeadPoseCovariance(o.neck_q, o.carrier_q, joint_noise_rad_);
  out->dataset.samples.push_back(s);
  out->reprojection_px.push_back(pose.rms_px);
  RecordTruth(out);
  progress->Step(where + ": reprojection " + FixedText(pose.rms_px, 3) + " px");
  return o;
}

HeadEyeCaptures CaptureAlongPlan(RobotBackend& backend, const RobotModel& model, const HeadEyeMotionPlan& plan,
                                 const HeadEyeCapturer& capturer, const HeadDriveOptions& drive, int poses,
                                 const Eigen::Vector2d& neck_q_start, Progress* progress) {
  HeadEyeCaptures c;
  if (plan.carried()) {
    const Observation o0 = capturer.Capture(0, &c, progress);
    const std::vector<Eigen::VectorXd> targets =
        plan.CarrierPoses(poses - 1, o0.neck_q, o0.carrier_q, c.dataset.samples[0].T_cam_pattern);
    for (int k = 1; k < poses; ++k) {
      DriveCarrierTo(backend, model.head_carrier, targets[k - 1], drive);
      capturer.Capture(k, &c, progress);
    }
  } else {
    const std::vector<Eigen::Vector2d> targets = plan.NeckPoses(poses, neck_q_start);
    for (int k = 0; k < poses; ++k) {
      DriveNeckTo(backend, targets[k], drive);
      capturer.Capture(k, &c, progress);
    }
  }
  return c;
}

}  // namespace vgrasp::cli
