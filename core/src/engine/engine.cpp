#include "vgrasp/engine/engine.h"

#include <chrono>
#include <cmath>
#include <thread>

#include "vgrasp/io/yaml.h"
#include "vgrasp/plugin/registry.h"
#include "vgrasp/robot/scenario_backend.h"

namespace vgrasp {

const char* EngineStateName(EngineState s) {
  switch (s) {
    case EngineState::kIdle: return "idle";
    case EngineState::kRunning: return "running";
    case EngineState::kPaused: return "paused";
    case EngineState::kSucceeded: return "succeeded";
    case EngineState::kFailed: return "failed";
    case EngineState::kAborted: return "aborted";
  }
  return "?";
}

namespace {

std::string ComponentLabel(const Component& c, const std::string& fallback) {
  std::string n = c.component_name().empty() ? fallback : c.component_name();
  if (!c.plugin_file().empty()) n += " (" + c.plugin_file() + ")";
  return n;
}

// Calls a plugin: any exception, of any type, comes out as a PluginFault naming it.
template <class F>
auto CallPlugin(const std::string& who, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const PluginFault&) {
    throw;
  } catch (const std::exception& e) {
    throw PluginFault(who, e.what());
  } catch (...) {
    throw PluginFault(who, "a non-standard exception (not derived from std::exception)");
  }
}

std::string FaultMessage(const PluginFault& e) {
  return "plugin " + e.component() + " threw: " + std::string(e.what()).substr(e.component().size() + 2);
}

}  // namespace

Eigen::VectorXd ResolveHandTwist(const DhChain& chain, const Eigen::VectorXd& q, const Twist& twist,
                                 double rotation_weight_mm, double damping_mm) {
  Eigen::MatrixXd J = chain.Jacobian(q);
  Twist xi = twist;
  J.bottomRows(3) *= rotation_weight_mm;
  xi.tail<3>() *= rotation_weight_mm;
  // A joint at (or within 0.03 rad of) a limit and asked to go further is taken
  // out and the rest re-solved, so the others make up for it instead of the
  // safety layer freezing it into a stall.
  const double kNearLimit = 0.03;
  std::vector<bool> active(q.size(), true);
  Eigen::VectorXd q_dot = Eigen::VectorXd::Zero(q.size());
  for (int iter = 0; iter <= q.size(); ++iter) {
    Eigen::MatrixXd Ja = J;
    for (int j = 0; j < q.size(); ++j)
      if (!active[j]) Ja.col(j).setZero();
    const Matrix6d A = Ja * Ja.transpose() + damping_mm * damping_mm * Matrix6d::Identity();
    q_dot = Ja.transpose() * A.ldlt().solve(xi);
    bool changed = false;
    for (int j = 0; j < q.size(); ++j) {
      const DhLink& l = chain.links()[j];
      if (active[j] && ((q[j] >= l.q_max - kNearLimit && q_dot[j] > 0) || (q[j] <= l.q_min + kNearLimit && q_dot[j] < 0))) {
        active[j] = false;
        changed = true;
      }
    }
    if (!changed) break;
  }
  for (int j = 0; j < q.size(); ++j)
    if (!active[j]) q_dot[j] = 0;
  return q_dot;
}

Engine::Setup Engine::Setup::FromScenario(const Value& scenario, uint64_t seed) {
  Setup s;
  s.seed = seed;
  const Value& task = scenario.At("task");
  s.task = task;
  s.stages = ParseStageSpecs(task.At("stages"));
  if (const Value* safety = task.Find("safety")) s.limits = SafetyLimits::FromValue(*safety);
  s.control_period_s = task.GetDouble("control_period_s", s.control_period_s);
  if (!(s.control_period_s > 0) || s.control_period_s > 1)
    task.At("control_period_s").Fail("control_period_s must be in (0, 1] s");
  s.max_time_s = task.GetDouble("max_time_s", s.max_time_s);
  if (const Value* perception = scenario.Find("perception")) {
    if (!perception->IsMap()) perception->Fail("perception: expected a map (keys: camera_windows)");
    for (const auto& [key, child] : perception->entries())
      if (key != "camera_windows") child.Fail("unknown perception key '" + key + "' (valid: camera_windows)");
    s.camera_windows = perception->GetBool("camera_windows", s.camera_windows);
  }
  if (const Value* arms = task.Find("arms")) {
    s.arms.clear();
    for (const auto& name : arms->AsStringList()) {
      if (name == "left") s.arms.push_back(0);
      else if (name == "right") s.arms.push_back(1);
      else arms->Fail("arms: expected a list of 'left' and/or 'right', got '" + name + "'");
    }
    if (s.arms.empty()) arms->Fail("arms: at least one arm");
  }
  s.model = RobotModel::FromScenario(scenario);
  if (s.model.head_carrier.dof() > 0) {
    // A calibration fixture (`vgrasp simulate head-eye`): the stages plan
    // head motions with the neck alone.
    const Value* c = scenario.Find("robot");
    ErrorContext where = c && c->Find("head_carrier") ? c->At("head_carrier").where() : scenario.where();
    throw Error(ExitCode::kConfig,
                "robot.head_carrier: the task engine does not drive a head carrier (it is for head-eye calibration, "
                "`vgrasp simulate head-eye`); remove it to run a task",
                where);
  }
  s.backend = CreateScenarioBackend(scenario);
  return s;
}

Engine::Engine(Setup setup)
    : backend_(std::move(setup.backend)),
      model_(std::move(setup.model)),
      safety_(setup.limits, &model_),
      specs_(setup.stages),
      context_(&model_, setup.make_component),
      period_s_(setup.control_period_s),
      max_time_s_(setup.max_time_s),
      seed_(setup.seed),
      arms_(setup.arms),
      camera_windows_(setup.camera_windows),
      pacing_(std::move(setup.pacing)) {
  VGRASP_CHECK(backend_ != nullptr);
  std::string err;
  if (!setup.limits.IsValid(&err)) throw Error(ExitCode::kConfig, err);
  scheduler_ = std::make_unique<Scheduler>(specs_);
  ControllerMaker make = setup.make_controller;
  if (!make) {
    make = [](const StageSpec& spec) {
      return Registry::Default().Create<StageController>(spec.controller, spec.params);
    };
  }
  // Create every controller up front: configuration errors surface before the robot moves.
  for (const auto& spec : specs_) {
    auto c = make(spec);
    if (!c) throw Error(ExitCode::kPlugin, "no stage controller for stage '" + spec.name + "'");
    controllers_.push_back(std::move(c));
  }
  context_.SetArms(arms_);
  context_.SetTask(setup.task);
  context_.SetCameraWindows(camera_windows_);
  for (auto& c : controllers_) c->Prepare(context_);
  backend_->Reset(seed_);
  // Frames on demand: the very first observation already serves the first stage only.
  if (camera_windows_ && !controllers_.empty()) backend_->SetActiveCameras(controllers_.front()->RequiredCameras());
  last_command_ = Command::Zero(model_.arms[0].dof());
}

Engine::~Engine() = default;

std::string Engine::BackendLabel() const { return ComponentLabel(*backend_, "robot_backend"); }

// ---------------------------------------------------------------- commands (any thread)

void Engine::SetState(EngineState s) { state_.store(s); }

void Engine::PublishStateIfChanged() {
  const EngineState s = state_.load();
  if (s == published_state_) return;
  published_state_ = s;
  Event e;
  e.type = EventType::kStateChanged;
  e.time_s = last_obs_.time_s;
  e.message = EngineStateName(s);
  bus_.Publish(e);
}

void Engine::Start() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const EngineState s = state_.load();
    if (s == EngineState::kIdle || s == EngineState::kPaused) {
      SetState(EngineState::kRunning);
      steps_requested_ = 0;
    }
  }
  wake_.notify_all();
}

void Engine::Pause() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (state_.load() == EngineState::kRunning) SetState(EngineState::kPaused);
  }
  wake_.notify_all();
}

void Engine::Step() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const EngineState s = state_.load();
    if (IsOver(s)) return;
    if (s == EngineState::kRunning || s == EngineState::kIdle) SetState(EngineState::kPaused);
    ++steps_requested_;
  }
  wake_.notify_all();
}

void Engine::Abort(const std::string& reason) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    abort_reason_ = reason;
    abort_requested_ = true;
  }
  wake_.notify_all();
}

void Engine::Interrupt() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    interrupt_ = true;
  }
  wake_.notify_all();
}

void Engine::Reset(uint64_t seed) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (serving_) {  // the loop's thread does it (and publishes it)
      reset_requested_ = seed;
      wake_.notify_all();
      return;
    }
  }
  DoReset(seed);
}

// ---------------------------------------------------------------- the run loop (engine thread)

Engine::Turn Engine::WaitForTurn(bool return_when_over, uint64_t* reset_seed) {
  std::unique_lock<std::mutex> lock(mutex_);
  // Every condition below is set under mutex_, so no wake-up is lost between
  // the check and the wait.
  while (true) {
    if (interrupt_) {
      interrupt_ = false;
      return Turn::kQuit;
    }
    if (reset_requested_) {
      *reset_seed = *reset_requested_;
      reset_requested_.reset();
      return Turn::kReset;
    }
    const EngineState s = state_.load();
    if (s != published_state_) return Turn::kPublish;
    if (IsOver(s)) {
      if (return_when_over) return Turn::kOver;
    } else if (abort_requested_) {
      return Turn::kCycle;  // carried out by the cycle, paused or not
    } else if (s == EngineState::kRunning) {
      return Turn::kRunCycle;
    } else if (steps_requested_ > 0) {
      --steps_requested_;
      return Turn::kCycle;
    }
    wake_.wait(lock);
  }
}

RunSummary Engine::Loop(bool return_when_over) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    VGRASP_CHECK(!serving_);  // one run loop per engine
    serving_ = true;
  }
  bool paced = false;  // the previous turn was a paced running cycle
  while (true) {
    uint64_t seed = 0;
    const Turn turn = WaitForTurn(return_when_over, &seed);
    if (turn == Turn::kQuit || turn == Turn::kOver) break;
    if (turn == Turn::kPublish) {
      PublishStateIfChanged();
    } else if (turn == Turn::kReset) {
      DoReset(seed);
    } else {
      Cycle();
      if (turn == Turn::kRunCycle && pacing_) {
        if (!paced) pacing_->Reanchor();  // after a pause or a step: no rush to catch up
        pacing_->Advance(period_s_);
      }
    }
    paced = turn == Turn::kRunCycle && pacing_;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    serving_ = false;
  }
  return Summary();
}

RunSummary Engine::Run() {
  Start();
  return Loop(/*return_when_over=*/true);
}

void Engine::Serve() { Loop(/*return_when_over=*/false); }

bool Engine::serving() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return serving_;
}

void Engine::DoReset(uint64_t seed) {
  std::lock_guard<std::mutex> lock(cycle_mutex_);
  seed_ = seed;
  backend_->Reset(seed);
  safety_.Reset();
  scheduler_ = std::make_unique<Scheduler>(specs_);
  context_.ResetRun();
  started_ = false;
  cycles_ = 0;
  wall_s_ = 0;
  end_message_.clear();
  failed_stage_.clear();
  last_command_ = Command::Zero(model_.arms[0].dof());
  if (camera_windows_ && !hints_sent_.empty()) backend_->SetCameraHints({});
  hints_sent_.clear();
  if (camera_windows_ && !controllers_.empty()) backend_->SetActiveCameras(controllers_.front()->RequiredCameras());
  {
    std::lock_guard<std::mutex> l(mutex_);
    abort_requested_ = false;
    abort_reason_.clear();
    steps_requested_ = 0;
    SetState(EngineState::kIdle);
  }
  PublishStateIfChanged();
}

// ---------------------------------------------------------------- one cycle

void Engine::SendCameraHints(const Observation& obs, const StageSpec& spec, bool clear) {
  if (!camera_windows_) return;
  std::map<std::string, CameraHint> hints;
  if (!clear) {
    const auto& requests = context_.camera_requests();
    for (const auto& [name, frame] : obs.cameras) {
      CameraHint h;
      auto it = requests.find(name);
      if (it == requests.end()) {
        h.wanted = false;  // no stage looked at it: frames on demand only
      } else {
        h.window = it->second.window;
        auto r = spec.unseen_camera_rate_hz.find(name);
        if (!it->second.target_seen && r != spec.unseen_camera_rate_hz.end()) h.min_period_s = 1.0 / r->second;
      }
      hints[name] = h;
    }
  }
  if (hints != hints_sent_) {
    CallPlugin(BackendLabel(), [&] { backend_->SetCameraHints(hints); });
    hints_sent_ = std::move(hints);
  }
}

void Engine::EnterCurrentStage(const std::string& why) {
  const StageSpec& spec = scheduler_->current();
  context_.EnterStage(spec.name, last_obs_.time_s);
  Event e;
  e.type = EventType::kStageEntered;
  e.time_s = last_obs_.time_s;
  e.stage = spec.name;
  e.message = why;
  bus_.Publish(e);
  StageController& c = *controllers_[scheduler_->current_index()];
  const std::string label = ComponentLabel(c, "stage_controller/" + spec.controller);
  const std::vector<std::string> cameras = CallPlugin(label, [&] { return c.RequiredCameras(); });
  CallPlugin(BackendLabel(), [&] { backend_->SetActiveCameras(cameras); });
  // A new stage starts from whole frames of every camera it requires.
  SendCameraHints(last_obs_, spec, /*clear=*/true);
  CallPlugin(label, [&] { c.Enter(context_); });
}

void Engine::Finish(EngineState state, const std::string& message) {
  safety_.Abort();  // every end holds the robot still
  end_message_ = message;
  // (Set before only when the scheduler has moved past the failed stage.)
  if (failed_stage_.empty() && state != EngineState::kSucceeded && !scheduler_->history().empty())
    failed_stage_ = scheduler_->history().back().name;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    SetState(state);
  }
  PublishStateIfChanged();
  Event e;
  e.type = EventType::kFinished;
  e.time_s = last_obs_.time_s;
  e.outcome = state == EngineState::kSucceeded ? "success" : state == EngineState::kAborted ? "aborted" : "failed";
  e.message = message;
  e.stage = failed_stage_;
  bus_.Publish(e);
}

void Engine::StopOnFault(const std::string& fault, double t, bool stage_left) {
  safety_.Abort();
  scheduler_->Stop("error", fault, t);
  if (stage_left) {
    Event left;
    left.type = EventType::kStageLeft;
    left.time_s = t;
    left.stage = context_.stage_name();
    left.outcome = "error";
    left.message = fault;
    bus_.Publish(left);
  }
  Finish(EngineState::kAborted, fault);
}

void Engine::AbortNow(double t) {
  std::string reason;
  {
    std::lock_guard<std::mutex> l(mutex_);
    reason = abort_reason_;
  }
  safety_.Abort();
  std::string leave_fault;
  if (started_) {
    const StageSpec& spec = scheduler_->current();
    StageController& c = *controllers_[scheduler_->current_index()];
    try {
      CallPlugin(ComponentLabel(c, "stage_controller/" + spec.controller), [&] { c.Leave(context_); });
    } catch (const PluginFault& e) {
      leave_fault = FaultMessage(e);
    }
    Event e;
    e.type = EventType::kStageLeft;
    e.time_s = t;
    e.stage = spec.name;
    e.outcome = "aborted";
    e.message = reason;
    bus_.Publish(e);
  }
  scheduler_->Stop("aborted", reason, t);
  Finish(EngineState::kAborted, "aborted: " + reason + (leave_fault.empty() ? "" : "; then " + leave_fault));
}

Command Engine::Resolve(const ControlIntent& intent, const Observation& obs) const {
  Command c = Command::Zero(model_.arms[0].dof());
  c.base_velocity = intent.base_velocity;
  c.neck_q_dot = intent.neck_q_dot;
  for (int i = 0; i < 2; ++i) {
    c.arm_q_dot[i] = Eigen::VectorXd::Zero(model_.arms[i].dof());
    c.gripper[i] = intent.gripper[i];
    if (!intent.hand_twist_in_base[i] || model_.arms[i].dof() == 0) continue;
    if (obs.arms[i].q.size() != model_.arms[i].dof()) continue;
    c.arm_q_dot[i] = ResolveHandTwist(model_.arms[i], obs.arms[i].q, *intent.hand_twist_in_base[i]);
  }
  return c;
}

void Engine::ApplyAndAdvance(const Command& command, double t) {
  last_command_ = command;
  std::string fault;
  try {
    CallPlugin(BackendLabel(), [&] {
      backend_->Apply(command);
      backend_->Advance(period_s_);
    });
    return;
  } catch (const PluginFault& e) {
    fault = FaultMessage(e);
  }
  if (!IsOver(state_.load())) StopOnFault(fault, t, /*stage_left=*/false);
  // The command may not have reached the robot: send the stop again (a few
  // tries; the backend's command timeout is the last line behind this).
  last_command_ = Command::Stop(model_.arms[0].dof());
  for (int attempt = 0; attempt < 3; ++attempt) {
    try {
      backend_->Apply(last_command_);
      return;
    } catch (...) {
    }
  }
}

// The current stage's cycle: Step, watchdog, transitions. Returns false once the
// task is over. Any exception ends the task here, named.
bool Engine::StepStage(const Observation& obs, Telemetry* tel, Command* wanted) {
  const double t = obs.time_s;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (state_.load() == EngineState::kIdle) SetState(EngineState::kRunning);  // Cycle() without Start()
  }
  PublishStateIfChanged();
  std::string fault;
  try {
    if (!started_) {
      started_ = true;
      scheduler_->Start(t);
      EnterCurrentStage("task start");
    }
    const int index = scheduler_->current_index();
    StageController& controller = *controllers_[index];
    const StageSpec& spec = scheduler_->current();
    const std::string label = ComponentLabel(controller, "stage_controller/" + spec.controller);
    tel->stage = spec.name;
    tel->time_in_stage_s = t - scheduler_->stage_start_s();
    StageOutput out = CallPlugin(label, [&] { return controller.Step(context_, obs); });
    tel->error_norm = out.status.error_norm;
    if (max_time_s_ > 0 && t - scheduler_->history().front().start_s > max_time_s_ &&
        out.status.state == StageState::kRunning) {
      out.status.state = StageState::kFailed;
      out.status.reason = "task watchdog: exceeded max_time_s = " + std::to_string(max_time_s_) + " s";
      // No fallback for the task watchdog.
      scheduler_->Stop("timeout", out.status.reason, t);
      Finish(EngineState::kFailed, out.status.reason);
      return false;
    }
    const Scheduler::Transition tr = scheduler_->Update(out.status, t);
    if (tr.decision == Scheduler::Decision::kStay) {
      const Command resolved = Resolve(out.intent, obs);
      const std::string bad = FirstNonFinite(resolved);
      if (!bad.empty()) {
        StopOnFault("protective stop: stage '" + spec.name + "' commanded a non-finite " + bad, t, true);
        return false;
      }
      *wanted = resolved;
      SendCameraHints(obs, spec, /*clear=*/false);
      return true;
    }
    try {
      CallPlugin(label, [&] { controller.Leave(context_); });
    } catch (const PluginFault& e) {
      // The scheduler has moved on already: name the stage that was left.
      failed_stage_ = spec.name;
      StopOnFault(FaultMessage(e) + " (leaving stage '" + spec.name + "')", t, /*stage_left=*/true);
      return false;
    }
    Event left;
    left.type = EventType::kStageLeft;
    left.time_s = t;
    left.stage = spec.name;
    left.outcome = tr.outcome;
    left.message = tr.reason;
    bus_.Publish(left);
    if (tr.decision == Scheduler::Decision::kNext || tr.decision == Scheduler::Decision::kFallback) {
      EnterCurrentStage(tr.decision == Scheduler::Decision::kNext ? "after '" + spec.name + "' " + tr.outcome
                                                                  : "fallback from '" + spec.name + "'");
      return true;
    }
    if (tr.decision == Scheduler::Decision::kSucceeded) {
      Finish(EngineState::kSucceeded, "all stages done");
    } else {
      Finish(EngineState::kFailed, "stage '" + spec.name + "' " + tr.outcome + ": " + tr.reason);
    }
    return false;
  } catch (const PluginFault& e) {
    fault = FaultMessage(e);
  } catch (const Error& e) {
    fault = std::string("configuration error in stage '") + context_.stage_name() + "': " + e.what();
  } catch (const std::exception& e) {
    fault = std::string("unexpected exception in stage '") + context_.stage_name() + "': " + e.what();
  } catch (...) {
    fault = std::string("unexpected non-standard exception in stage '") + context_.stage_name() + "'";
  }
  *wanted = Command::Zero(model_.arms[0].dof());
  if (!IsOver(state_.load())) StopOnFault(fault, t, /*stage_left=*/true);
  return false;
}

bool Engine::Cycle() {
  std::lock_guard<std::mutex> lock(cycle_mutex_);
  const auto wall0 = std::chrono::steady_clock::now();
  PublishStateIfChanged();
  Telemetry tel;
  tel.cycle = cycles_++;
  uint32_t flags = 0;
  Command wanted = Command::Zero(model_.arms[0].dof());
  bool more = true;

  try {
    CallPlugin(BackendLabel(), [&] { last_obs_ = backend_->Observe(); });
  } catch (const PluginFault& e) {
    // The backend itself failed: stop everything we can and report it by name.
    if (!IsOver(state_.load())) StopOnFault(FaultMessage(e), last_obs_.time_s, /*stage_left=*/false);
    ApplyAndAdvance(Command::Stop(model_.arms[0].dof()), last_obs_.time_s);
    return false;
  }
  const Observation& obs = last_obs_;
  const double t = obs.time_s;
  tel.time_s = t;
  context_.BeginCycle(FrameTree::Build(model_, obs), t, period_s_);

  bool abort_requested = false;
  {
    std::lock_guard<std::mutex> l(mutex_);
    abort_requested = abort_requested_;
  }
  const std::string bad_reading = FirstNonFinite(obs);
  if (IsOver(state_.load())) {
    more = false;
  } else if (abort_requested) {
    AbortNow(t);
    more = false;
  } else if (!bad_reading.empty()) {
    // A NaN reading passes every limit check: stop, naming it.
    StopOnFault("protective stop: non-finite observation " + bad_reading, t, /*stage_left=*/started_);
    more = false;
  } else {
    more = StepStage(obs, &tel, &wanted);
  }

  const Command safe = safety_.Clamp(wanted, obs, period_s_, &flags);
  tel.command = safe;
  tel.safety_flags = flags;
  tel.frames = context_.frames();
  // What the stages believe about the target (the blackboard's valve pose) goes
  // into the telemetry frame tree as that frame, beside the simulator's truth.
  const auto T_base_world = tel.frames.Has("world") ? std::optional(tel.frames.T_base("world")) : std::nullopt;
  for (const auto& [name, T] : context_.blackboard().BelievedFrames(T_base_world)) tel.frames.Set(name, T);
  tel.features = context_.features();
  tel.errors = context_.errors();
  ApplyAndAdvance(safe, t);
  if (IsOver(state_.load())) more = false;
  Event te;
  te.type = EventType::kTelemetry;
  te.time_s = t;
  te.stage = tel.stage;
  te.telemetry = &tel;
  te.observation = &obs;
  bus_.Publish(te);
  wall_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return more;
}

RunSummary Engine::Summary() const {
  std::lock_guard<std::mutex> lock(cycle_mutex_);
  RunSummary s;
  s.state = state_.load();
  s.success = s.state == EngineState::kSucceeded;
  s.message = end_message_;
  s.failed_stage = failed_stage_;
  s.stages = scheduler_->history();
  s.sim_time_s = s.stages.empty() ? 0 : s.stages.back().end_s - s.stages.front().start_s;
  s.wall_s = wall_s_;
  s.cycles = cycles_;
  return s;
}

}  // namespace vgrasp
