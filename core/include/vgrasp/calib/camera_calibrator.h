// vgrasp::CameraCalibrator — the `camera_calibrator` component kind: pattern
// views → camera intrinsics (and, for stereo, T_right_left). Pattern points in
// mm in the pattern frame; image points are real (distorted) pixels.
#pragma once

#include <Eigen/Core>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "vgrasp/camera/camera_model.h"
#include "vgrasp/math/rigid_transform.h"
#include "vgrasp/plugin/component.h"

namespace vgrasp {

// One image of the pattern: which pattern points were seen and where.
struct PatternView {
  std::string source;                       // image file, for messages
  std::vector<Eigen::Vector3d> object_points;
  std::vector<Eigen::Vector2d> image_points;
};

struct CameraCalibrationProblem {
  std::string model = "radial2";            // camera_model name to fit
  int width = 0, height = 0;
  std::vector<PatternView> left;
  std::vector<PatternView> right;           // empty: monocular; else paired with left
  // Optional: called with short progress messages while the calibrator works.
  std::function<void(const std::string&)> progress;
};

struct CameraCalibrationResult {
  bool ok = false;
  std::string message;
  std::unique_ptr<CameraModel> left, right;
  Transform T_right_left = Transform::Identity();
  double rms_px = 0;                        // over all views and cameras
  std::vector<double> per_view_rms_px;      // left views then right views
  std::vector<int> outlier_views;
  // Pose of the pattern in the LEFT camera for each (left) view, after the fit.
  std::vector<Transform> T_cam_pattern;
  int iterations = 0;                       // solver iterations, all stages
};

class CameraCalibrator : public Component {
 public:
  static constexpr const char* kKind = kind::kCameraCalibrator;
  ~CameraCalibrator() override;
  virtual CameraCalibrationResult Calibrate(const CameraCalibrationProblem& problem) const = 0;
};

}  // namespace vgrasp
