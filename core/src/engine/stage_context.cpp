#include "vgrasp/engine/stage_context.h"

#include "vgrasp/io/yaml.h"
#include "vgrasp/plugin/registry.h"

namespace vgrasp {
namespace {

std::string NameOf(const Component& c, const std::string& fallback) {
  std::string n = c.component_name().empty() ? fallback : c.component_name();
  if (!c.plugin_file().empty()) n += " (" + c.plugin_file() + ")";
  return n;
}

// Wrappers: forward to the real component, turning any exception into a
// PluginFault that names it.
class GuardedDetector final : public FeatureDetector {
 public:
  GuardedDetector(std::unique_ptr<FeatureDetector> inner, std::string name)
      : inner_(std::move(inner)), name_(std::move(name)) {}
  Features Detect(const Image& image, const CameraModel* camera) const override {
    try {
      return inner_->Detect(image, camera);
    } catch (const std::exception& e) {
      throw PluginFault(name_, e.what());
    }
  }

 private:
  std::unique_ptr<FeatureDetector> inner_;
  std::string name_;
};

class GuardedEstimator final : public PoseEstimator {
 public:
  GuardedEstimator(std::unique_ptr<PoseEstimator> inner, std::string name)
      : inner_(std::move(inner)), name_(std::move(name)) {}
  PoseEstimate Estimate(const RectangleObservation& obs) const override {
    try {
      return inner_->Estimate(obs);
    } catch (const std::exception& e) {
      throw PluginFault(name_, e.what());
    }
  }

 private:
  std::unique_ptr<PoseEstimator> inner_;
  std::string name_;
};

}  // namespace

ComponentMaker RegistryComponentMaker() {
  return [](const std::string& kind, const std::string& name, const Value& params) {
    return Registry::Default().CreateComponent(kind, name, params);
  };
}

StageContext::StageContext(const RobotModel* model, ComponentMaker maker)
    : model_(model), maker_(maker ? std::move(maker) : RegistryComponentMaker()) {}

Component& StageContext::Make(const std::string& kind, const std::string& name, const Value& params) {
  const std::string key = kind + "/" + name + "/" + ToJson(params);
  auto it = components_.find(key);
  if (it != components_.end()) return *it->second;
  std::unique_ptr<Component> c = maker_(kind, name, params);
  if (!c) throw Error(ExitCode::kPlugin, "component maker returned nothing for " + kind + "/" + name);
  const std::string label = NameOf(*c, kind + "/" + name);
  if (kind == kind::kFeatureDetector) {
    auto* d = dynamic_cast<FeatureDetector*>(c.get());
    if (!d) throw Error(ExitCode::kPlugin, label + " is not a feature_detector");
    c.release();
    c = std::make_unique<GuardedDetector>(std::unique_ptr<FeatureDetector>(d), label);
  } else if (kind == kind::kPoseEstimator) {
    auto* e = dynamic_cast<PoseEstimator*>(c.get());
    if (!e) throw Error(ExitCode::kPlugin, label + " is not a pose_estimator");
    c.release();
    c = std::make_unique<GuardedEstimator>(std::unique_ptr<PoseEstimator>(e), label);
  }
  return *components_.emplace(key, std::move(c)).first->second;
}

FeatureDetector& StageContext::Detector(const std::string& name, const Value& params) {
  return static_cast<FeatureDetector&>(Make(kind::kFeatureDetector, name, params));
}

PoseEstimator& StageContext::Estimator(const std::string& name, const Value& params) {
  return static_cast<PoseEstimator&>(Make(kind::kPoseEstimator, name, params));
}

void StageContext::PublishFrame(const std::string& name, const Transform& T_base_frame) {
  frames_.Set(name, T_base_frame);
}

void StageContext::BeginCycle(const FrameTree& frames, double time_s, double dt_s) {
  frames_ = frames;
  time_s_ = time_s;
  dt_s_ = dt_s;
  features_.clear();
  errors_ = Value::Map();
  camera_requests_.clear();
}

void StageContext::SetTask(Value task) {
  target_ = TaskTarget::FromValue(task.Find("target"));
  task_ = std::move(task);
}

void StageContext::RequestCamera(const std::string& camera, const std::optional<ImageRect>& window,
                                 bool target_seen) {
  auto it = camera_requests_.find(camera);
  if (it == camera_requests_.end()) {
    camera_requests_[camera] = CameraRequest{window, target_seen};
    return;
  }
  CameraRequest& r = it->second;
  if (!r.window || !window) r.window.reset();
  else r.window = r.window->Union(*window);
  r.target_seen = r.target_seen || target_seen;
}

void StageContext::EnterStage(const std::string& name, double time_s) {
  stage_name_ = name;
  stage_start_s_ = time_s;
  time_s_ = time_s;
}

void StageContext::ResetRun() {
  blackboard_ = StageBlackboard();
  features_.clear();
  errors_ = Value::Map();
  camera_requests_.clear();
  stage_name_.clear();
}

}  // namespace vgrasp
