// vgrasp::Component — base of everything a plugin provides, and the list of
// component kinds (registry keys). Each kind has its interface header:
//   camera_model        vgrasp/camera/camera_model.h
//   camera_calibrator   vgrasp/calib/camera_calibrator.h
//   head_eye_calibrator vgrasp/calib/head_eye_calibrator.h
//   feature_detector    vgrasp/perception/feature_detector.h
//   pose_estimator      vgrasp/perception/pose_estimator.h
//   stage_controller    vgrasp/control/stage_controller.h
//   robot_backend       vgrasp/robot/robot_backend.h
#pragma once

#include <string>
#include <vector>

namespace vgrasp {

namespace kind {
inline constexpr const char* kCameraModel = "camera_model";
inline constexpr const char* kCameraCalibrator = "camera_calibrator";
inline constexpr const char* kHeadEyeCalibrator = "head_eye_calibrator";
inline constexpr const char* kFeatureDetector = "feature_detector";
inline constexpr const char* kPoseEstimator = "pose_estimator";
inline constexpr const char* kStageController = "stage_controller";
inline constexpr const char* kRobotBackend = "robot_backend";
}  // namespace kind

// All kinds the registry knows, in display order.
const std::vector<std::string>& AllComponentKinds();

class Component {
 public:
  virtual ~Component();
  // Set by the registry after creation: "<kind>/<name>" and the plugin's file.
  const std::string& component_name() const { return component_name_; }
  const std::string& plugin_file() const { return plugin_file_; }

 private:
  friend class Registry;
  std::string component_name_;
  std::string plugin_file_;
};

}  // namespace vgrasp
