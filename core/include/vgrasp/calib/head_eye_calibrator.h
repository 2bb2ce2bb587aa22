// vgrasp::HeadEyeCalibrator — the `head_eye_calibrator` component kind: solves
// AX = XB for X = T_head_cam from samples (T_base_head_i from the robot,
// T_cam_pattern_i from vision). Units mm, rad. See docs/algorithms.md.
//
// Every method returns the same HeadEyeResult: T_head_cam, the derived
// T_base_pattern (eq. 8: T_p = T_h · T_m · T_c, constant over the samples) and
// per-sample residuals of T_base_pattern (rotation deg, translation mm). Data
// quality (axis spread, conditioning, outliers) is in head_eye_diagnostics.h.
//
//   auto calib = Registry::Default().Create<HeadEyeCalibrator>("refined");
//   HeadEyeResult r = calib->Calibrate(samples, {});
//   if (r.status != CalibrationStatus::kFailed) use(r.T_head_cam);
//
// A method implements the private DoCalibrate (Drake's non-virtual interface):
// the public Calibrate checks the samples first (CheckHeadEyeSolvable) and
// finishes every result the same way (FinishHeadEyeResult), so no method can
// forget either.
//
// Eye-to-hand setups (camera fixed, pattern on the moving part) are expressed
// in the same form by the dataset reader (see head_eye_dataset.h).
#pragma once

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

#include "vgrasp/math/rigid_transform.h"
#include "vgrasp/plugin/component.h"

namespace vgrasp {

struct HeadEyeSample {
  Transform T_base_head;    // robot: head (or gripper) pose in base
  Transform T_cam_pattern;  // vision: pattern pose in camera
  // Optional covariance of the T_cam_pattern measurement (rad², rad·mm, mm²) in
  // the coordinates [δθ; δt]: R_true = R_meas·Exp(δθ) (δθ in pattern axes),
  // t_true = t_meas + δt (camera axes). From the pose fit's Jacobian, e.g. by
  // `vgrasp simulate head-eye`; `refined` weighs the samples by it when every
  // sample has one (docs/algorithms.md).
  std::optional<Eigen::Matrix<double, 6, 6>> cov_cam_pattern;
  // Optional covariance of the robot pose T_base_head, likewise [δθ; δt]:
  // R_true = R_meas·Exp(δθ) (head axes), t_true = t_meas + δt (base axes) —
  // e.g. joint-angle noise through the kinematics. Used with cov_cam_pattern.
  std::optional<Eigen::Matrix<double, 6, 6>> cov_base_head;
};

// How motion pairs (eq. 11) are formed from the samples: (i-1, i) as in the
// chapter, or every (i, j) with i < j.
enum class MotionPairing { kConsecutive, kAll };

struct HeadEyeOptions {
  MotionPairing pairing = MotionPairing::kConsecutive;
};

enum class CalibrationStatus { kOk, kDegenerate, kFailed };
std::string CalibrationStatusName(CalibrationStatus s);  // "ok", "degenerate", "failed"

// Disagreement of sample i's T_base_pattern_i = T_base_head_i · T_head_cam ·
// T_cam_pattern_i with the common T_base_pattern.
struct HeadEyeSampleResidual {
  int sample = -1;
  double rotation_deg = 0;
  double translation_mm = 0;
  Eigen::Vector3d translation_error_mm = Eigen::Vector3d::Zero();  // in base (x, y, z)
  Eigen::Vector3d rotation_error_deg = Eigen::Vector3d::Zero();    // rotation vector, base axes
};

struct HeadEyeResult {
  CalibrationStatus status = CalibrationStatus::kFailed;
  std::string message;           // what happened (always set)
  std::string method;
  Transform T_head_cam = Transform::Identity();
  Transform T_base_pattern = Transform::Identity();
  // Filled by Calibrate through FinishHeadEyeResult (head_eye_diagnostics.h).
  std::vector<HeadEyeSampleResidual> residuals;
  double rms_rotation_deg = 0;
  double rms_translation_mm = 0;
  // The chapter's validation: max − min of T_base_pattern_i's translation, x y z.
  Eigen::Vector3d spread_mm = Eigen::Vector3d::Zero();
  std::vector<std::string> warnings;
};

// What a method computes; Calibrate derives the rest of HeadEyeResult from it.
struct HeadEyeEstimate {
  CalibrationStatus status = CalibrationStatus::kFailed;
  std::string message;  // what happened (always set)
  std::string method;
  Transform T_head_cam = Transform::Identity();
  // Set by methods that estimate it (refined); otherwise the chordal mean of
  // the samples' T_base_pattern_i (MeanBasePattern).
  std::optional<Transform> T_base_pattern;
  std::vector<std::string> warnings;
};

class HeadEyeCalibrator : public Component {
 public:
  static constexpr const char* kKind = kind::kHeadEyeCalibrator;
  ~HeadEyeCalibrator() override;
  // Samples that cannot be solved (CheckHeadEyeSolvable) give status kFailed
  // with the reason, and DoCalibrate is not called. Otherwise the method's
  // estimate, finished: T_base_pattern, residuals, rms and spread (unless the
  // method failed).
  HeadEyeResult Calibrate(const std::vector<HeadEyeSample>& samples,
                          const HeadEyeOptions& options) const;

 private:
  // Called with solvable samples only.
  virtual HeadEyeEstimate DoCalibrate(const std::vector<HeadEyeSample>& samples,
                                      const HeadEyeOptions& options) const = 0;
};

}  // namespace vgrasp
