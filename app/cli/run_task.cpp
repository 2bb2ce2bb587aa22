#include "run_task.h"

#include "vgrasp/clock.h"

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <thread>

#include <opencv2/core/utility.hpp>

#include "vgrasp/engine/recorder.h"
#include "vgrasp/io/resources.h"
#include "vgrasp/io/yaml.h"

namespace vgrasp::cli {
namespace {

// One line per stage change.
class ProgressPrinter : public EventSubscriber {
 public:
  ProgressPrinter(std::ostream& out, int n_stages) : out_(out), n_(n_stages) {}
  void OnEvent(const Event& e) override {
    char t[32];
    std::snprintf(t, sizeof t, "[%8.2f s] ", e.time_s);
    if (e.type == EventType::kStageEntered) {
      out_ << t << "stage " << e.stage << " (" << e.message << ")" << std::endl;
    } else if (e.type == EventType::kStageLeft) {
      out_ << t << "  " << e.stage << ": " << e.outcome << (e.message.empty() ? "" : " — " + e.message) << std::endl;
    } else if (e.type == EventType::kFinished) {
      out_ << t << "task " << e.outcome << ": " << e.message << std::endl;
    }
  }

 private:
  std::ostream& out_;
  int n_;
};

// Ctrl-C: the handler only sets a flag; a subscriber turns it into Engine::Abort
// on the engine's thread (the next cycle then commands zero).
std::atomic<bool> g_interrupted{false};
extern "C" void OnInterrupt(int) { g_interrupted = true; }

class InterruptAbort : public EventSubscriber {
 public:
  explicit InterruptAbort(Engine* engine) : engine_(engine) {}
  void OnEvent(const Event& e) override {
    if (e.type == EventType::kTelemetry && g_interrupted.exchange(false)) engine_->Abort("interrupted (SIGINT)");
  }

 private:
  Engine* engine_;
};

Value OptionalNumber(const std::optional<double>& v) { return v ? Value(*v) : Value(); }

}  // namespace

Value LoadScenario(const std::string& spec) {
  Value scenario = LoadDocument(spec, "scenarios");
  if (!scenario.IsMap() || !scenario.Has("task")) {
    ErrorContext where = scenario.where();
    where.key = "task";
    throw Error(ExitCode::kConfig,
                "the scenario has no `task:` section (stages, gains, thresholds): nothing to run "
                "(see docs/formats.md, \"Scenario: the task section\")",
                where);
  }
  return scenario;
}

int ExitCodeFor(const RunSummary& s) {
  if (s.success) return 0;
  return static_cast<int>(s.state == EngineState::kAborted ? ExitCode::kAborted : ExitCode::kTaskFailed);
}

TaskRunResult RunTask(const Value& scenario, const TaskRunOptions& options) {
  // The perception plugin's OpenCV calls work on small masks and windows: its
  // worker threads (TBB) only spin (≈ 6 % of a headless run's CPU); trials bring
  // their own parallelism (--jobs).
  static const bool single_threaded_opencv = [] {
    cv::setNumThreads(1);
    return true;
  }();
  (void)single_threaded_opencv;
  const auto wall0 = std::chrono::steady_clock::now();
  Engine::Setup setup = Engine::Setup::FromScenario(scenario, options.seed);
  // --realtime: the engine's own pacing clock (the console's), one period a cycle.
  if (options.realtime) setup.pacing = std::make_shared<PacedClock>(std::make_unique<SimulatedClock>(), 1.0);
  Engine engine(std::move(setup));
  auto scorer = std::make_shared<TaskScorer>(&engine.backend(), engine.scheduler().stages());
  engine.bus().Subscribe(scorer);
  if (options.progress)
    engine.bus().Subscribe(std::make_shared<ProgressPrinter>(options.progress_stdout ? std::cout : std::cerr,
                                                             static_cast<int>(engine.scheduler().stages().size())));
  std::shared_ptr<Recorder> recorder;
  if (!options.record_dir.empty()) {
    Value header = Value::Map();
    header.Set("scenario", scenario.where().file);
    header.Set("seed", static_cast<int64_t>(options.seed));
    Value stages = Value::List();
    for (const auto& s : engine.scheduler().stages()) stages.Append(Value(s.name));
    header.Set("stages", stages);
    recorder = std::make_shared<Recorder>(options.record_dir, RecorderOptions{}, options.force, header);
    engine.bus().Subscribe(recorder);
  }
  if (options.abort_on_interrupt) {
    std::signal(SIGINT, OnInterrupt);
    engine.bus().Subscribe(std::make_shared<InterruptAbort>(&engine));
  }

  TaskRunResult r;
  r.summary = engine.Run();
  if (recorder) recorder->Flush();
  r.score = scorer->score();
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  Value j = Value::Map();
  j.Set("success", r.summary.success);
  j.Set("outcome", EngineStateName(r.summary.state));
  j.Set("message", r.summary.message);
  if (!r.summary.failed_stage.empty()) j.Set("failed_stage", r.summary.failed_stage);
  Value stages = Value::List();
  for (const auto& s : r.summary.stages) {
    Value sv = Value::Map();
    sv.Set("name", s.name);
    sv.Set("outcome", s.outcome);
    sv.Set("duration_s", s.end_s - s.start_s);
    if (!s.reason.empty()) sv.Set("reason", s.reason);
    stages.Append(sv);
  }
  j.Set("stages", stages);
  Value mm = Value::Map(), deg = Value::Map();
  for (int i = 0; i < 2; ++i) {
    mm.Set(kArmNames[i], OptionalNumber(r.score.alignment_error_mm[i]));
    deg.Set(kArmNames[i], OptionalNumber(r.score.alignment_error_deg[i]));
  }
  j.Set("alignment_error_mm", mm);
  j.Set("alignment_error_deg", deg);
  j.Set("valve_angle_deg", OptionalNumber(r.score.valve_angle_deg));
  j.Set("sim_time_s", r.summary.sim_time_s);
  j.Set("wall_s", wall_s);
  j.Set("engine_wall_s", r.summary.wall_s);
  j.Set("realtime_factor", wall_s > 0 ? r.summary.sim_time_s / wall_s : 0.0);
  j.Set("cycles", static_cast<int64_t>(r.summary.cycles));
  j.Set("seed", static_cast<int64_t>(options.seed));
  r.json = j;
  return r;
}

}  // namespace vgrasp::cli
