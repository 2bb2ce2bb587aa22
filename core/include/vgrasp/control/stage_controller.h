// vgrasp::StageController — the `stage_controller` component kind: one stage of
// the approach-to-grasp task (chapter §5). Each cycle it gets the observation
// and the frame tree (believed values), and returns an intent plus its status.
// Lifecycle: the constructor parses the stage's options (task.stages[i].params,
// an XxxOptions struct of vgrasp/plugin/options.h); the engine then calls
// Prepare() once at set-up, before the robot moves, where the stage creates its
// perception components and checks what it needs from the task (target, f*); so
// every configuration error is an Error(kConfig) before the first command.
// Enter() runs when the stage becomes current (also again after a fallback),
// then Step() once per control cycle until the status leaves kRunning.
// kLost means "the target went out of sight": the scheduler applies the stage's
// fallback. A controller never talks to the robot: it returns an intent, which
// the engine resolves through the believed kinematics and the safety layer clamps.
#pragma once

#include <Eigen/Core>

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "vgrasp/math/rigid_transform.h"
#include "vgrasp/plugin/component.h"
#include "vgrasp/robot/observation.h"

namespace vgrasp {

class StageContext;  // engine/stage_context.h: frame tree, perception, parameters

enum class StageState { kRunning, kDone, kFailed, kLost };
const char* StageStateName(StageState s);  // running|done|failed|lost

struct StageStatus {
  StageState state = StageState::kRunning;
  double error_norm = 0;
  std::string reason;  // why it finished / failed
};

// What a stage wants; the engine resolves hand twists through the believed
// kinematics into joint velocities, then the safety layer clamps.
struct ControlIntent {
  Eigen::Vector3d base_velocity = Eigen::Vector3d::Zero();  // vx, vy (mm/s), wz (rad/s)
  Eigen::Vector2d neck_q_dot = Eigen::Vector2d::Zero();
  std::array<std::optional<Twist>, 2> hand_twist_in_base;   // [v; ω] of hand in base
  std::array<GripperCommand, 2> gripper = {GripperCommand::kHold, GripperCommand::kHold};
};

struct StageOutput {
  ControlIntent intent;
  StageStatus status;
};

class StageController : public Component {
 public:
  static constexpr const char* kKind = kind::kStageController;
  ~StageController() override;
  // Once, at engine set-up (the context has the model, task and arms). Throws
  // Error(kConfig/kPlugin) for what the stage cannot run with. Default: nothing.
  virtual void Prepare(StageContext& /*context*/) {}
  virtual void Enter(StageContext& context) = 0;
  virtual StageOutput Step(StageContext& context, const Observation& obs) = 0;
  // Cameras this stage reads ("head_left", "wrist_right", ...; empty = all). The
  // engine passes them to RobotBackend::SetActiveCameras when the stage starts.
  virtual std::vector<std::string> RequiredCameras() const { return {}; }
  // Called when the stage is left (done, fallback, abort). Default: nothing.
  virtual void Leave(StageContext& /*context*/) {}
};

}  // namespace vgrasp
