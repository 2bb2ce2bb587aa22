// vgrasp::StageContext — what a stage controller sees each cycle besides the
// observation: the believed frame tree, the believed robot model (cameras, chains),
// the task's typed target (TaskTarget, validated at set-up), perception components
// created by name, the blackboard the stages hand data on with (e.g. the valve
// pose found in coarse alignment), and a place to report features and errors for
// telemetry. A stage's own parameters are its options struct, parsed in its
// constructor (vgrasp/plugin/options.h).
//
//   void MyStage::Prepare(StageContext& ctx) { det_ = &ctx.Detector(options_.detector); }
//   StageOutput MyStage::Step(StageContext& ctx, const Observation& obs) {
//     Features f = det_->Detect(obs.cameras.at("head_left").image, ctx.model().camera("head_left"));
//     ctx.errors().Set("e_u_px", ...);
//   }
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "vgrasp/control/stage_blackboard.h"
#include "vgrasp/control/task_target.h"
#include "vgrasp/engine/frame_tree.h"
#include "vgrasp/engine/robot_model.h"
#include "vgrasp/engine/stage_features.h"
#include "vgrasp/image.h"
#include "vgrasp/io/value.h"
#include "vgrasp/perception/feature_detector.h"
#include "vgrasp/perception/pose_estimator.h"
#include "vgrasp/plugin/component.h"
#include "vgrasp/plugin/options.h"

namespace vgrasp {

// Creates a component by kind, name and parameters (the registry by default;
// tests inject fakes).
using ComponentMaker =
    std::function<std::unique_ptr<Component>(const std::string& kind, const std::string& name,
                                             const Value& params)>;
ComponentMaker RegistryComponentMaker();

// Thrown (by the wrappers StageContext hands out) when a perception component
// throws, so the engine can abort naming the guilty plugin component.
class PluginFault : public std::runtime_error {
 public:
  PluginFault(std::string component, const std::string& what)
      : std::runtime_error(component + ": " + what), component_(std::move(component)) {}
  const std::string& component() const { return component_; }

 private:
  std::string component_;
};

class StageContext {
 public:
  StageContext(const RobotModel* model, ComponentMaker maker);

  // Refreshed by the engine before each Step().
  const RobotModel& model() const { return *model_; }
  const FrameTree& frames() const { return frames_; }
  // The scenario's whole `task:` map (e.g. `task.f_star`), and its target, the
  // believed model of the valve that several stages share (parsed by SetTask).
  const Value& task() const { return task_; }
  const TaskTarget& target() const { return target_; }
  double dt_s() const { return dt_s_; }
  double time_s() const { return time_s_; }
  double time_in_stage_s() const { return time_s_ - stage_start_s_; }
  const std::string& stage_name() const { return stage_name_; }
  // Arms the task uses (0 = left, 1 = right): both by default, one by scenario option.
  const std::vector<int>& arms() const { return arms_; }

  // Perception components, created once per (name, params) and kept for the run.
  // Throws Error(kPlugin/kConfig) from the registry when the name is unknown.
  FeatureDetector& Detector(const std::string& name, const Value& params = Value::Map());
  PoseEstimator& Estimator(const std::string& name, const Value& params = Value::Map());
  FeatureDetector& Detector(const ComponentChoice& c) { return Detector(c.name, c.params); }
  PoseEstimator& Estimator(const ComponentChoice& c) { return Estimator(c.name, c.params); }

  // Shared between stages for the whole run (cleared by ResetRun).
  StageBlackboard& blackboard() { return blackboard_; }
  const StageBlackboard& blackboard() const { return blackboard_; }
  // Frames a stage wants to show (added to the telemetry frame tree): T_base_x.
  void PublishFrame(const std::string& name, const Transform& T_base_frame);

  // This cycle's report (cleared before each Step()).
  FeatureReport& features() { return features_; }
  const FeatureReport& features() const { return features_; }
  Value& errors() { return errors_; }

  // Tracking windows (perception.camera_windows): a stage that reads a camera
  // says so each cycle, with the window its next frame needs (nullopt = the
  // whole image, e.g. nothing found yet / target lost) and whether its target is
  // currently seen there. Several requests for one camera in a cycle merge (union;
  // any whole-image request wins). stages::Look() does this for every detection.
  // The engine turns the requests into RobotBackend::SetCameraHints; with windows
  // off it ignores them (camera_windows() is then false).
  struct CameraRequest {
    std::optional<ImageRect> window;
    bool target_seen = true;
  };
  void RequestCamera(const std::string& camera, const std::optional<ImageRect>& window, bool target_seen = true);
  const std::map<std::string, CameraRequest>& camera_requests() const { return camera_requests_; }
  bool camera_windows() const { return camera_windows_; }

  // --- engine side ---
  void BeginCycle(const FrameTree& frames, double time_s, double dt_s);
  void EnterStage(const std::string& name, double time_s);
  void SetArms(std::vector<int> arms) { arms_ = std::move(arms); }
  // Also parses task.target: throws Error(kConfig) naming the key.
  void SetTask(Value task);
  void SetCameraWindows(bool on) { camera_windows_ = on; }
  void ResetRun();
  FrameTree& mutable_frames() { return frames_; }

 private:
  Component& Make(const std::string& kind, const std::string& name, const Value& params);
  const RobotModel* model_;
  ComponentMaker maker_;
  FrameTree frames_;
  Value task_ = Value::Map();
  TaskTarget target_;
  double dt_s_ = 0.01, time_s_ = 0, stage_start_s_ = 0;
  std::string stage_name_;
  std::vector<int> arms_ = {0, 1};
  std::map<std::string, std::unique_ptr<Component>> components_;
  StageBlackboard blackboard_;
  FeatureReport features_;
  Value errors_ = Value::Map();
  std::map<std::string, CameraRequest> camera_requests_;
  bool camera_windows_ = false;
};

}  // namespace vgrasp
