// vgrasp::CameraCalibrator — the `camera_calibrator` component kind: pattern
// views → camera intrinsics (and, for stereo, T_right_left). Pattern points in
// mm in the pattern frame; image points are real (distorted) pixels.
//
//   auto calib = Registry::Default().Create<CameraCalibrator>("ceres_ba");
//   CameraCalibrationResult r = calib->Calibrate(problem);
//   if (r.ok) use(*r.left);
//
// A method implements the private DoCalibrate (Drake's non-virtual interface):
// the public Calibrate checks the problem first and reports every fit the same
// way (plain reprojection RMS per view and overall, outlier views, summary).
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
  std::string message;                      // what happened (always set)
  std::unique_ptr<CameraModel> left, right;
  Transform T_right_left = Transform::Identity();
  double rms_px = 0;                        // over all views and cameras
  std::vector<double> per_view_rms_px;      // left views then right views
  std::vector<int> outlier_views;
  // Pose of the pattern in the LEFT camera for each (left) view, after the fit.
  std::vector<Transform> T_cam_pattern;
  int iterations = 0;                       // solver iterations, all stages
};

// Views whose RMS exceeds `factor` times the median (the upper middle value)
// and `min_px`: indices into per_view_rms_px.
std::vector<int> FindOutlierViews(const std::vector<double>& per_view_rms_px, double factor, double min_px);

class CameraCalibrator : public Component {
 public:
  static constexpr const char* kKind = kind::kCameraCalibrator;
  ~CameraCalibrator() override;
  // A problem that cannot be posed (unknown camera model, image size unset,
  // unpaired stereo views, a view whose point counts differ) is refused with a
  // message, and DoCalibrate is not called. After a successful fit:
  // per_view_rms_px and rms_px (plain, non-robust residuals), outlier_views
  // (DoFindOutlierViews) and the summary message.
  CameraCalibrationResult Calibrate(const CameraCalibrationProblem& problem) const;

 private:
  // Called with a well-posed problem. Sets ok, left (and right, T_right_left
  // for stereo), T_cam_pattern (one per left view) and iterations; a message
  // when it fails.
  virtual CameraCalibrationResult DoCalibrate(const CameraCalibrationProblem& problem) const = 0;
  // Indices into per_view_rms_px of the views to report as outliers. Default:
  // over 3x the median and over 0.5 px.
  virtual std::vector<int> DoFindOutlierViews(const std::vector<double>& per_view_rms_px) const;
};

}  // namespace vgrasp
