// vgrasp::HeadEyeCalibrator — the `head_eye_calibrator` component kind: solves
// AX = XB for X = T_head_cam from samples (T_base_head_i from the robot,
// T_cam_pattern_i from vision). Units mm, rad. See docs/algorithms.md.
//
// Eye-to-hand setups (camera fixed, pattern on the moving part) are expressed
// in the same form by the dataset reader (see head_eye_dataset.h).
#pragma once

#include <string>
#include <vector>

#include "vgrasp/math/rigid_transform.h"
#include "vgrasp/plugin/component.h"

namespace vgrasp {

struct HeadEyeSample {
  Transform T_base_head;    // robot: head (or gripper) pose in base
  Transform T_cam_pattern;  // vision: pattern pose in camera
};

enum class MotionPairing { kConsecutive, kAll };

struct HeadEyeOptions {
  MotionPairing pairing = MotionPairing::kConsecutive;
};

enum class CalibrationStatus { kOk, kDegenerate, kFailed };

struct HeadEyeResult {
  CalibrationStatus status = CalibrationStatus::kFailed;
  std::string message;           // what happened (always set)
  std::string method;
  Transform T_head_cam = Transform::Identity();
  Transform T_base_pattern = Transform::Identity();
};

class HeadEyeCalibrator : public Component {
 public:
  static constexpr const char* kKind = kind::kHeadEyeCalibrator;
  ~HeadEyeCalibrator() override;
  virtual HeadEyeResult Calibrate(const std::vector<HeadEyeSample>& samples,
                                  const HeadEyeOptions& options) const = 0;
};

}  // namespace vgrasp
