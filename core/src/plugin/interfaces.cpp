// Out-of-line destructors: they anchor each interface's vtable and typeinfo in
// libvgrasp_core, so dynamic_cast works across plugin boundaries.
#include "vgrasp/calib/camera_calibrator.h"
#include "vgrasp/calib/head_eye_calibrator.h"
#include "vgrasp/camera/camera_model.h"
#include "vgrasp/control/stage_controller.h"
#include "vgrasp/perception/feature_detector.h"
#include "vgrasp/perception/pose_estimator.h"
#include "vgrasp/plugin/component.h"
#include "vgrasp/robot/robot_backend.h"

namespace vgrasp {

Component::~Component() = default;
CameraModel::~CameraModel() = default;
CameraCalibrator::~CameraCalibrator() = default;
HeadEyeCalibrator::~HeadEyeCalibrator() = default;
FeatureDetector::~FeatureDetector() = default;
PoseEstimator::~PoseEstimator() = default;
StageController::~StageController() = default;
RobotBackend::~RobotBackend() = default;

const std::vector<std::string>& AllComponentKinds() {
  static const std::vector<std::string> kinds = {
      kind::kCameraModel,     kind::kCameraCalibrator, kind::kHeadEyeCalibrator,
      kind::kFeatureDetector, kind::kPoseEstimator,    kind::kStageController,
      kind::kRobotBackend};
  return kinds;
}

}  // namespace vgrasp
