// What `vgrasp teach` records once the hands are at the taught pre-grasp
// poses: per wrist camera, the green mark's IBVS features f* = (u, v, s, θ)
// (chapter eq. 45) averaged over fresh frames, and the mark's unit plane normal
// in the camera (`normal_in_cam`, for precise_align's tilt control), measured
// with the same detectors and monocular pose estimator as the precise_align
// stage, with its defaults. Units: px, rad.
#pragma once

#include <memory>
#include <string>

#include "vgrasp/engine/robot_model.h"
#include "vgrasp/engine/safety_layer.h"
#include "vgrasp/engine/scheduler.h"
#include "vgrasp/perception/feature_detector.h"
#include "vgrasp/perception/pose_estimator.h"
#include "vgrasp/robot/robot_backend.h"

namespace vgrasp::cli {

struct TeachPerception {
  std::unique_ptr<FeatureDetector> detector;       // the green blob
  std::unique_ptr<FeatureDetector> quad_detector;  // its vertices
  std::unique_ptr<PoseEstimator> estimator;        // its plane normal
  double green_width_mm = 80, green_height_mm = 40;
  // The components of the task's precise_align stage (through the registry).
  static TeachPerception ForStage(const StageSpec& precise);
};

// Holds the robot still (through `safety`) and records `frames` fresh frames of
// wrist camera `cam`; *obs is the last observation. Throws Error(kNotFound)
// when the mark or its vertices are not seen within 10 s.
Value RecordWristFeatures(RobotBackend& backend, SafetyLayer& safety, const RobotModel& model,
                          const TeachPerception& perception, const std::string& cam, int frames, double dt_s,
                          Observation* obs);

}  // namespace vgrasp::cli
