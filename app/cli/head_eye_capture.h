// One step of `vgrasp simulate head-eye`: with the head still, take a stereo
// pair, find the board in both images (feature_detector `chessboard`, board
// frame order), measure its pose in the left camera (MeasureStereoBoardPose)
// and record a HeadEyeSample with the BELIEVED kinematics at the observed joint
// angles (and their covariance when the scenario declares joint noise), plus
// the simulator's truth for truth.yaml and the summary; and the loop that
// drives the head through a HeadEyeMotionPlan capturing at every pose. Units: mm, rad.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "subcommand.h"
#include "vgrasp/calib/calibration_board.h"
#include "vgrasp/calib/head_eye_dataset.h"
#include "vgrasp/calib/head_eye_motion_plan.h"
#include "vgrasp/calib/head_motion_drive.h"
#include "vgrasp/camera/stereo_rig.h"
#include "vgrasp/engine/robot_model.h"
#include "vgrasp/perception/feature_detector.h"
#include "vgrasp/robot/robot_backend.h"

namespace vgrasp::cli {

// What the captures measured, and what the simulator says was true.
struct HeadEyeCaptures {
  HeadEyeDataset dataset;
  std::vector<double> reprojection_px;         // per sample, both images
  std::vector<Transform> T_cam_pattern_true;   // per sample, when the backend has the truth
  Transform T_head_cam_true = Transform::Identity(), T_base_pattern_true = Transform::Identity();
  bool HaveTruth() const { return T_cam_pattern_true.size() == dataset.samples.size(); }
};

class HeadEyeCapturer {
 public:
  // `backend`, `model`, `rig` must outlive the capturer.
  HeadEyeCapturer(RobotBackend& backend, const RobotModel& model, const StereoRig& rig, CalibrationBoard board,
                  HeadDriveOptions drive, double joint_noise_rad);

  // Captures sample k at the current pose and reports it to `progress`;
  // throws Error(kNotFound) naming the pose when the board or its pose is not
  // found. Returns the observation the sample was taken at.
  Observation Capture(int k, HeadEyeCaptures* out, Progress* progress) const;

 private:
  std::string Where(int k, const Observation& o) const;
  void RecordTruth(HeadEyeCaptures* out) const;

  RobotBackend& backend_;
  const RobotModel& model_;
  const StereoRig& rig_;
  CalibrationBoard board_;
  std::vector<Eigen::Vector3d> points_;
  std::unique_ptr<FeatureDetector> detector_;
  HeadDriveOptions drive_;
  double joint_noise_rad_;
};

// Drives the head through `plan` (from neck_q_start, the neck's angles at the
// start) and captures a sample at every one of `poses` poses: the neck's poses
// are all planned up front, the carrier's from the measurement at the start
// pose (pose 0). Errors as HeadEyeMotionPlan, head_motion_drive.h and Capture.
HeadEyeCaptures CaptureAlongPlan(RobotBackend& backend, const RobotModel& model, const HeadEyeMotionPlan& plan,
                                 const HeadEyeCapturer& capturer, const HeadDriveOptions& drive, int poses,
                                 const Eigen::Vector2d& neck_q_start, Progress* progress);

}  // namespace vgrasp::cli
