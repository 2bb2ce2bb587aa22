// vgrasp::Engine — runs the approach-to-grasp task: each control cycle it observes
// the robot backend, rebuilds the believed frame tree, runs the current stage
// controller (chosen by the scheduler), resolves the stage's intent into joint
// velocities through the believed kinematics (DhChain::ResolveTwist), passes the
// command through the SafetyLayer and applies it. Everything that happens goes out
// on the EventBus. Time is the backend's clock.
//
// One run loop (docs/architecture.md "Run loop and threads"): Run() or Serve()
// on one thread — the engine's — runs cycles as the commands say. Start, Pause,
// Step, Abort, Reset and Interrupt may be called from any thread: they only set
// requests under the loop's mutex and wake it; the loop carries them out and
// publishes every event itself, so subscribers see all events on one thread.
// Abort takes effect at the next cycle: that cycle's command is all-zero with the
// grippers stopped, and it stays so. Any exception from a plugin, a non-finite
// observation or a non-finite command ends the run the same way, named.
//
//   Engine engine(Engine::Setup::FromScenario(LoadDocument("valve", "scenarios")));
//   engine.bus().Subscribe(recorder);
//   RunSummary s = engine.Run();      // blocking, until success/failure/abort
#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "vgrasp/clock.h"
#include "vgrasp/control/stage_controller.h"
#include "vgrasp/engine/engine_state.h"
#include "vgrasp/engine/event_bus.h"
#include "vgrasp/engine/robot_model.h"
#include "vgrasp/engine/safety_layer.h"
#include "vgrasp/engine/scheduler.h"
#include "vgrasp/engine/stage_context.h"
#include "vgrasp/robot/robot_backend.h"

namespace vgrasp {

// Joint velocities for a hand twist [v (mm/s); ω (rad/s)] in the chain's root
// (base), by damped least squares on the believed Jacobian with the rotation rows
// weighted by `rotation_weight_mm` (so a radian counts like that many mm and
// rotations are not damped away next to translations) and damping `damping_mm`.
Eigen::VectorXd ResolveHandTwist(const DhChain& chain, const Eigen::VectorXd& q, const Twist& twist,
                                 double rotation_weight_mm = 400, double damping_mm = 8);


struct RunSummary {
  bool success = false;
  EngineState state = EngineState::kIdle;
  std::string message;       // why it ended
  std::string failed_stage;  // stage that failed / was aborted in ("" on success)
  std::vector<StageRecord> stages;
  double sim_time_s = 0;
  double wall_s = 0;
  int64_t cycles = 0;
};

class Engine {
 public:
  using ControllerMaker = std::function<std::unique_ptr<StageController>(const StageSpec&)>;

  struct Setup {
    std::unique_ptr<RobotBackend> backend;
    RobotModel model;
    std::vector<StageSpec> stages;
    Value task = Value::Map();         // the scenario's task map (StageContext::task())
    SafetyLimits limits;
    double control_period_s = 0.01;
    double max_time_s = 600;   // whole-task watchdog (simulated s)
    std::vector<int> arms = {0, 1};
    uint64_t seed = 1;
    ControllerMaker make_controller;   // default: registry
    ComponentMaker make_component;     // default: registry
    // Tracking windows and on-demand frames (scenario `perception.camera_windows`,
    // default on): each cycle the stages' camera requests (StageContext::
    // RequestCamera, made by stages::Look) go to RobotBackend::SetCameraHints, so
    // a simulator renders only the cameras looked at, only around the last
    // detection. Off: every camera the stage requires, whole, at its own rate
    // (the console turns it off to show full images).
    bool camera_windows = true;
    // Pacing: the run loop advances this clock by one control period after each
    // running cycle (a PacedClock over a SimulatedClock shows a simulated run at
    // a chosen speed, as the console does); none = as fast as the backend goes.
    std::shared_ptr<PacedClock> pacing;

    // Everything from a scenario: backend `backend.name` with the scenario as
    // parameters, the believed model, `task:` (stages, safety, control_period_s,
    // arms, max_time_s). Throws Error(kConfig/kPlugin).
    static Setup FromScenario(const Value& scenario, uint64_t seed = 1);
  };

  explicit Engine(Setup setup);
  ~Engine();

  EventBus& bus() { return bus_; }
  RobotBackend& backend() { return *backend_; }
  const RobotModel& model() const { return model_; }
  // The scenario's task.target, parsed and validated once at set-up.
  const TaskTarget& target() const { return context_.target(); }
  const Scheduler& scheduler() const { return *scheduler_; }
  EngineState state() const { return state_.load(); }
  double control_period_s() const { return period_s_; }
  bool camera_windows() const { return camera_windows_; }
  // The hints last sent to the backend (empty: none / full frames).
  const std::map<std::string, CameraHint>& camera_hints() const { return hints_sent_; }

  // Thread-safe commands (requests the run loop carries out).
  void Start();   // idle/paused → running
  void Pause();   // running → paused (the loop waits)
  void Step();    // pause (if running or idle) and run exactly one more cycle
  void Abort(const std::string& reason = "operator abort");
  // Back to idle at the scenario's initial state. While a loop serves (Run or
  // Serve on some thread) the loop does it at its next turn; otherwise now.
  void Reset(uint64_t seed);
  // Makes Run()/Serve() return at its next turn (the task stays where it is).
  void Interrupt();

  // Calls Start(), then serves until the task ends (success, failure or abort;
  // the ending cycle has already applied the zero command) or Interrupt().
  RunSummary Run();
  // The loop itself, for a thread that lives as long as the engine (the
  // console): waits while idle, paused or over, runs cycles while running, one
  // per Step(), carries out Reset(); returns only on Interrupt().
  void Serve();
  bool serving() const;  // a Run()/Serve() loop is running (on some thread)
  // Exactly one control cycle (for tests and stepping). Returns false once the
  // task is over (then the cycle only applied a zero command).
  bool Cycle();

  RunSummary Summary() const;
  const Command& last_command() const { return last_command_; }
  const Observation& last_observation() const { return last_obs_; }

 private:
  enum class Turn { kCycle, kRunCycle, kPublish, kReset, kOver, kQuit };
  Turn WaitForTurn(bool return_when_over, uint64_t* reset_seed);
  RunSummary Loop(bool return_when_over);
  void DoReset(uint64_t seed);
  void SetState(EngineState s);  // under mutex_
  void PublishStateIfChanged();   // on the engine's thread
  void EnterCurrentStage(const std::string& why);
  void Finish(EngineState state, const std::string& message);
  void StopOnFault(const std::string& fault, double t, bool stage_left);
  void AbortNow(double t);
  bool StepStage(const Observation& obs, Telemetry* tel, Command* wanted);
  Command Resolve(const ControlIntent& intent, const Observation& obs) const;
  void ApplyAndAdvance(const Command& command, double t);
  void PublishTelemetry(Telemetry* tel, const Observation& obs);
  void SendCameraHints(const Observation& obs, const StageSpec& spec, bool clear);
  std::string BackendLabel() const;

  std::unique_ptr<RobotBackend> backend_;
  RobotModel model_;
  SafetyLayer safety_;
  std::unique_ptr<Scheduler> scheduler_;
  std::vector<StageSpec> specs_;
  std::vector<std::unique_ptr<StageController>> controllers_;  // one per stage spec
  StageContext context_;
  EventBus bus_;
  double period_s_;
  double max_time_s_;
  uint64_t seed_;
  std::vector<int> arms_;
  bool camera_windows_ = true;
  std::shared_ptr<PacedClock> pacing_;
  std::map<std::string, CameraHint> hints_sent_;

  mutable std::mutex cycle_mutex_;  // one cycle / reset at a time
  // The loop's requests: every flag the loop waits on is set under mutex_.
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::atomic<EngineState> state_{EngineState::kIdle};  // written under mutex_
  bool abort_requested_ = false;
  std::string abort_reason_;
  int steps_requested_ = 0;
  bool interrupt_ = false;
  bool serving_ = false;
  std::optional<uint64_t> reset_requested_;
  EngineState published_state_ = EngineState::kIdle;  // engine thread only

  bool started_ = false;
  int64_t cycles_ = 0;
  double wall_s_ = 0;
  std::string end_message_, failed_stage_;
  Command last_command_;
  Observation last_obs_;
};

}  // namespace vgrasp
