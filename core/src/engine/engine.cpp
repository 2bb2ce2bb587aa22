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

bool IsOver(EngineState s) {
  return s == EngineState::kSucceeded || s == EngineState::kFailed || s == EngineState::kAborted;
}

std::string ComponentLabel(const Component& c, const std::string& fallback) {
  std::string n = c.component_name().empty() ? fallback : c.component_name();
  if (!c.plugin_file().empty()) n += " (" + c.plugin_file() + ")";
  return n;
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
      camera_windows_(setup.camera_windows) {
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
  backend_->Reset(seed_);
  // Frames on demand: the very first observation already serves the first stage only.
  if (camera_windows_ && !controllers_.empty()) backend_->SetActiveCameras(controllers_.front()->RequiredCameras());
  last_command_ = Command::Zero(model_.arms[0].dof());
}

Engine::~Engine() = default;

void Engine::PublishState() {
  Event e;
  e.type = EventType::kStateChanged;
  e.time_s = last_obs_.time_s;
  e.message = EngineStateName(state_.load());
  bus_.Publish(e);
}

void Engine::Start() {
  EngineState s = state_.load();
  if (s == EngineState::kIdle || s == EngineState::kPaused) {
    state_ = EngineState::kRunning;
    PublishState();
  }
  wake_.notify_all();
}

void Engine::Pause() {
  EngineState expected = EngineState::kRunning;
  if (state_.compare_exchange_strong(expected, EngineState::kPaused)) PublishState();
}

void Engine::Step() {
  ++steps_requested_;
  wake_.notify_all();
}

void Engine::Abort(const std::string& reason) {
  {
    std::lock_guard<std::mutex> lock(wait_mutex_);
    abort_reason_ = reason;
  }
  abort_requested_ = true;
  wake_.notify_all();
}

void Engine::Reset(uint64_t seed) {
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
  abort_requested_ = false;
  steps_requested_ = 0;
  last_command_ = Command::Zero(model_.arms[0].dof());
  if (camera_windows_ && !hints_sent_.empty()) backend_->SetCameraHints({});
  hints_sent_.clear();
  if (camera_windows_ && !controllers_.empty()) backend_->SetActiveCameras(controllers_.front()->RequiredCameras());
  state_ = EngineState::kIdle;
  PublishState();
}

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
    backend_->SetCameraHints(hints);
    hints_sent_ = std::move(hints);
  }
}

void Engine::EnterCurrentStage(const std::string& why) {
  const StageSpec& spec = scheduler_->current();
  context_.EnterStage(spec.name, spec.params, last_obs_.time_s);
  Event e;
  e.type = EventType::kStageEntered;
  e.time_s = last_obs_.time_s;
  e.stage = spec.name;
  e.message = why;
  bus_.Publish(e);
  StageController& c = *controllers_[scheduler_->current_index()];
  backend_->SetActiveCameras(c.RequiredCameras());
  // A new stage starts from whole frames of every camera it requires.
  SendCameraHints(last_obs_, spec, /*clear=*/true);
  c.Enter(context_);
}

void Engine::Finish(EngineState state, const std::string& message) {
  safety_.Abort();  // every end holds the robot still
  end_message_ = message;
  if (state != EngineState::kSucceeded && !scheduler_->history().empty())
    failed_stage_ = scheduler_->history().back().name;
  state_ = state;
  PublishState();
  Event e;
  e.type = EventType::kFinished;
  e.time_s = last_obs_.time_s;
  e.outcome = state == EngineState::kSucceeded ? "success" : state == EngineState::kAborted ? "aborted" : "failed";
  e.message = message;
  e.stage = failed_stage_;
  bus_.Publish(e);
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

void Engine::ApplyAndAdvance(const Command& command) {
  last_command_ = command;
  backend_->Apply(command);
  backend_->Advance(period_s_);
}

bool Engine::Cycle() {
  std::lock_guard<std::mutex> lock(cycle_mutex_);
  const auto wall0 = std::chrono::steady_clock::now();
  Telemetry tel;
  tel.cycle = cycles_++;
  uint32_t flags = 0;
  Command wanted = Command::Zero(model_.arms[0].dof());
  bool more = true;

  try {
    last_obs_ = backend_->Observe();
  } catch (const std::exception& e) {
    // The backend itself failed: stop everything we can and report it by name.
    safety_.Abort();
    scheduler_->Stop("error", e.what(), last_obs_.time_s);
    Finish(EngineState::kAborted, "plugin " + ComponentLabel(*backend_, "robot_backend") + " threw: " + e.what());
    try {
      ApplyAndAdvance(Command::Zero(model_.arms[0].dof()));
    } catch (...) {
    }
    return false;
  }
  const Observation& obs = last_obs_;
  const double t = obs.time_s;
  tel.time_s = t;
  context_.BeginCycle(FrameTree::Build(model_, obs), t, period_s_);

  if (IsOver(state_.load())) {
    more = false;
  } else if (abort_requested_.load()) {
    std::string reason;
    {
      std::lock_guard<std::mutex> l(wait_mutex_);
      reason = abort_reason_;
    }
    safety_.Abort();
    if (started_) {
      controllers_[scheduler_->current_index()]->Leave(context_);
      Event e;
      e.type = EventType::kStageLeft;
      e.time_s = t;
      e.stage = scheduler_->current().name;
      e.outcome = "aborted";
      e.message = reason;
      bus_.Publish(e);
    }
    scheduler_->Stop("aborted", reason, t);
    Finish(EngineState::kAborted, "aborted: " + reason);
    more = false;
  } else {
    if (state_.load() == EngineState::kIdle) state_ = EngineState::kRunning;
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
      tel.stage = spec.name;
      tel.time_in_stage_s = t - scheduler_->stage_start_s();
      StageOutput out;
      try {
        out = controller.Step(context_, obs);
      } catch (const PluginFault&) {
        throw;
      } catch (const std::exception& e) {
        throw PluginFault(ComponentLabel(controller, "stage_controller/" + spec.controller), e.what());
      }
      tel.error_norm = out.status.error_norm;
      if (max_time_s_ > 0 && t - scheduler_->history().front().start_s > max_time_s_ &&
          out.status.state == StageState::kRunning) {
        out.status.state = StageState::kFailed;
        out.status.reason = "task watchdog: exceeded max_time_s = " + std::to_string(max_time_s_) + " s";
        // No fallback for the task watchdog.
        scheduler_->Stop("timeout", out.status.reason, t);
        Finish(EngineState::kFailed, out.status.reason);
        more = false;
      } else {
        const Scheduler::Transition tr = scheduler_->Update(out.status, t);
        if (tr.decision == Scheduler::Decision::kStay) {
          wanted = Resolve(out.intent, obs);
          SendCameraHints(obs, spec, /*clear=*/false);
        } else {
          controller.Leave(context_);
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
          } else if (tr.decision == Scheduler::Decision::kSucceeded) {
            Finish(EngineState::kSucceeded, "all stages done");
            more = false;
          } else {
            Finish(EngineState::kFailed, "stage '" + spec.name + "' " + tr.outcome + ": " + tr.reason);
            more = false;
          }
        }
      }
    } catch (const PluginFault& e) {
      fault = "plugin " + e.component() + " threw: " + std::string(e.what()).substr(e.component().size() + 2);
    } catch (const Error& e) {
      fault = std::string("configuration error in stage '") + context_.stage_name() + "': " + e.what();
    } catch (const std::exception& e) {
      fault = std::string("unexpected exception in stage '") + context_.stage_name() + "': " + e.what();
    }
    if (!fault.empty()) {
      safety_.Abort();
      wanted = Command::Zero(model_.arms[0].dof());
      scheduler_->Stop("error", fault, t);
      Event left;
      left.type = EventType::kStageLeft;
      left.time_s = t;
      left.stage = context_.stage_name();
      left.outcome = "error";
      left.message = fault;
      bus_.Publish(left);
      Finish(EngineState::kAborted, fault);
      more = false;
    }
  }

  const Command safe = safety_.Clamp(wanted, obs, period_s_, &flags);
  tel.command = safe;
  tel.safety_flags = flags;
  tel.frames = context_.frames();
  // What the stages currently believe about the target (e.g. "T_base_valve" or
  // "T_world_valve" in the run's memory) goes into the telemetry frame tree as
  // that frame ("valve"), so displays can show it beside the simulator's truth.
  for (const auto& [name, T] : context_.poses()) {
    if (name.rfind("T_base_", 0) == 0) {
      tel.frames.Set(name.substr(7), T);
    } else if (name.rfind("T_world_", 0) == 0 && tel.frames.Has("world")) {
      const std::string frame = name.substr(8);
      if (!context_.poses().count("T_base_" + frame)) tel.frames.Set(frame, tel.frames.T_base("world") * T);
    }
  }
  tel.features = context_.features();
  tel.errors = context_.errors();
  try {
    ApplyAndAdvance(safe);
  } catch (const std::exception& e) {
    if (!IsOver(state_.load())) {
      safety_.Abort();
      scheduler_->Stop("error", e.what(), t);
      Finish(EngineState::kAborted, "plugin " + ComponentLabel(*backend_, "robot_backend") + " threw: " + e.what());
    }
    more = false;
  }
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

RunSummary Engine::Run() {
  Start();
  while (true) {
    {
      std::unique_lock<std::mutex> lock(wait_mutex_);
      wake_.wait(lock, [&] {
        return state_.load() != EngineState::kPaused || steps_requested_.load() > 0 || abort_requested_.load();
      });
    }
    const bool stepping = state_.load() == EngineState::kPaused;
    if (stepping && steps_requested_.load() > 0) --steps_requested_;
    if (!Cycle()) break;
  }
  return Summary();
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
