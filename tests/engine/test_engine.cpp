// Engine on a fake backend with fake stage controllers: stage sequencing,
// fallbacks, abort at random cycles in every stage (all velocities zero at the
// next cycle, robot holding still), limits never exceeded, plugin exceptions
// abort safely naming the plugin, thread-safe commands, the recorder.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <random>
#include <set>
#include <thread>

#include "fake_robot.h"
#include "test_util.h"
#include "vgrasp/engine/engine.h"
#include "vgrasp/engine/recorder.h"
#include "vgrasp/io/yaml.h"

namespace vgrasp {
namespace {

using testing::FakeBackend;
using testing::FakeModel;

// A stage that drives forward (and swings the arms with a twist) for
// `duration_s`, then reports done. Optional misbehaviour by parameters.
class FakeStage : public StageController {
 public:
  explicit FakeStage(const Value& p) : p_(p) {}
  void Enter(StageContext&) override { ++enters; }
  void Leave(StageContext&) override {
    if (p_.GetBool("throw_in_leave", false)) throw std::runtime_error("leave failed");
    if (p_.GetBool("throw_int_in_leave", false)) throw 7;
  }
  std::vector<std::string> RequiredCameras() const override { return {p_.GetString("camera", "head_left")}; }
  StageOutput Step(StageContext& ctx, const Observation&) override {
    StageOutput out;
    if (p_.GetBool("throw", false)) throw std::runtime_error("boom");
    if (p_.GetBool("throw_int", false)) throw 42;  // not a std::exception
    if (p_.GetBool("use_bad_detector", false)) ctx.Detector("bad").Detect(Image(), nullptr);
    const double wild = p_.GetDouble("wild", 0);
    out.intent.base_velocity = {p_.GetDouble("v", 100), 0, 0.05};
    out.intent.neck_q_dot = {0.3, -0.2};
    if (p_.GetBool("close_grippers", false)) out.intent.gripper = {GripperCommand::kClose, GripperCommand::kClose};
    if (ctx.time_in_stage_s() >= p_.GetDouble("nan_after_s", 1e9)) out.intent.base_velocity.x() = std::nan("");
    Twist tw;
    tw << 20, 10, -15, 0.05, 0.0, 0.1;
    if (wild > 0) {
      std::normal_distribution<double> n(0, wild);
      out.intent.base_velocity = {n(rng_) * 1000, n(rng_) * 1000, n(rng_)};
      out.intent.neck_q_dot = {n(rng_), n(rng_)};
      for (int k = 0; k < 6; ++k) tw[k] = n(rng_) * (k < 3 ? 500 : 2);
    }
    for (int arm : ctx.arms()) out.intent.hand_twist_in_base[arm] = tw;
    const int lose_times = static_cast<int>(p_.GetInt("lose_times", 0));
    if (ctx.time_in_stage_s() >= p_.GetDouble("duration_s", 0.5)) {
      if (lost_ < lose_times) {
        ++lost_;
        out.status = {StageState::kLost, 1, "fake target lost"};
      } else {
        out.status = {StageState::kDone, 0, "fake done"};
      }
    }
    return out;
  }
  int enters = 0;

 private:
  Value p_;
  int lost_ = 0;
  std::mt19937 rng_{7};
};

class BadDetector : public FeatureDetector {
 public:
  Features Detect(const Image&, const CameraModel*) const override { throw std::runtime_error("detector exploded"); }
};

struct Rig {
  FakeBackend* backend = nullptr;
  std::unique_ptr<Engine> engine;
};

Rig MakeEngine(const std::string& stages_yaml, double max_time_s = 600,
               std::shared_ptr<PacedClock> pacing = nullptr) {
  Engine::Setup s;
  auto backend = std::make_unique<FakeBackend>();
  Rig rig;
  rig.backend = backend.get();
  s.backend = std::move(backend);
  s.model = FakeModel();
  s.stages = ParseStageSpecs(ParseYaml(stages_yaml));
  s.max_time_s = max_time_s;
  s.pacing = std::move(pacing);
  s.make_controller = [](const StageSpec& spec) { return std::make_unique<FakeStage>(spec.params); };
  s.make_component = [](const std::string& kind, const std::string& name, const Value&) -> std::unique_ptr<Component> {
    if (kind == kind::kFeatureDetector && name == "bad") return std::make_unique<BadDetector>();
    throw Error(ExitCode::kPlugin, "unknown " + kind + " " + name);
  };
  rig.engine = std::make_unique<Engine>(std::move(s));
  return rig;
}

const char* kFiveStages = R"(
- {name: search, controller: fake, params: {duration_s: 0.3}}
- {name: approach, controller: fake, fallback: search, params: {duration_s: 0.4}}
- {name: coarse_align, controller: fake, params: {duration_s: 0.2}}
- {name: precise_align, controller: fake, fallback: coarse_align, params: {duration_s: 0.3}}
- {name: grasp, controller: fake, params: {duration_s: 0.2}}
)";

struct Collector : EventSubscriber {
  void OnEvent(const Event& e) override {
    if (e.type == EventType::kStageEntered) entered.push_back(e.stage);
    if (e.type == EventType::kStageLeft) left.push_back(e.stage + ":" + e.outcome);
    if (e.type == EventType::kFinished) finished = e.outcome + ": " + e.message;
    if (e.type == EventType::kTelemetry) ++telemetry;
  }
  std::vector<std::string> entered, left;
  std::string finished;
  int telemetry = 0;
};

TEST(Engine, RunsAllStagesInScenarioOrder) {
  Rig rig = MakeEngine(kFiveStages);
  auto events = std::make_shared<Collector>();
  rig.engine->bus().Subscribe(events);
  const RunSummary s = rig.engine->Run();
  EXPECT_TRUE(s.success) << s.message;
  EXPECT_EQ(s.state, EngineState::kSucceeded);
  ASSERT_EQ(s.stages.size(), 5u);
  const double expected[] = {0.3, 0.4, 0.2, 0.3, 0.2};
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(s.stages[i].outcome, "done");
    // The stage ends on the first cycle at or past its duration: within one cycle (0.01 s).
    EXPECT_NEAR(s.stages[i].end_s - s.stages[i].start_s, expected[i], 0.0101) << s.stages[i].name;
  }
  EXPECT_EQ(events->entered, (std::vector<std::string>{"search", "approach", "coarse_align", "precise_align", "grasp"}));
  EXPECT_EQ(events->finished.rfind("success", 0), 0u);
  EXPECT_EQ(events->telemetry, s.cycles);
  // The arms actually moved (the twist was resolved into joint velocities).
  EXPECT_GT((rig.backend->state().arms[0].q - testing::FakeArmStart()).norm(), 1e-3);
  // Ends holding still.
  EXPECT_TRUE(rig.engine->last_command().IsZero());
}

TEST(Engine, AbortAtRandomCyclesInEveryStageStopsAtTheNextCycle) {
  std::mt19937 rng(123);
  for (int stage = 0; stage < 5; ++stage) {
    for (int trial = 0; trial < 4; ++trial) {
      Rig rig = MakeEngine(kFiveStages);
      rig.engine->Start();
      // Run into the chosen stage, then a random number of cycles more.
      while (rig.engine->scheduler().stages().size() &&
             (rig.engine->scheduler().history().empty() ||
              rig.engine->scheduler().current_index() < stage))
        ASSERT_TRUE(rig.engine->Cycle());
      const int extra = std::uniform_int_distribution<int>(0, 15)(rng);
      for (int i = 0; i < extra; ++i) ASSERT_TRUE(rig.engine->Cycle());
      ASSERT_EQ(rig.engine->scheduler().current_index(), stage);
      ASSERT_FALSE(rig.backend->applied.back().IsZero());  // it was moving
      rig.engine->Abort("test abort");
      EXPECT_FALSE(rig.engine->Cycle());
      EXPECT_TRUE(rig.backend->applied.back().IsZero()) << "stage " << stage << " extra " << extra;
      EXPECT_EQ(rig.engine->state(), EngineState::kAborted);
      // Holding still afterwards: more cycles keep zero and nothing moves.
      const Observation before = rig.backend->state();
      for (int i = 0; i < 5; ++i) rig.engine->Cycle();
      EXPECT_TRUE(rig.backend->applied.back().IsZero());
      EXPECT_EQ(rig.backend->state().base_pose, before.base_pose);
      EXPECT_EQ(rig.backend->state().arms[1].q, before.arms[1].q);
      const RunSummary s = rig.engine->Summary();
      EXPECT_EQ(s.failed_stage, rig.engine->scheduler().stages()[stage].name);
      EXPECT_EQ(s.stages.back().outcome, "aborted");
    }
  }
}

TEST(Engine, CommandsNeverExceedLimitsThroughTheEngine) {
  Rig rig = MakeEngine(R"(
- {name: wild, controller: fake, params: {duration_s: 3, wild: 3}}
)");
  rig.engine->Run();
  const SafetyLimits lim;
  const RobotModel model = FakeModel();
  ASSERT_GT(rig.backend->applied.size(), 250u);
  for (const Command& c : rig.backend->applied) {
    for (int k = 0; k < 3; ++k) ASSERT_LE(std::abs(c.base_velocity[k]), lim.base_velocity_max[k] + 1e-9);
    for (int k = 0; k < 2; ++k) ASSERT_LE(std::abs(c.neck_q_dot[k]), lim.neck_velocity_max[k] + 1e-9);
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 6; ++j)
        ASSERT_LE(std::abs(c.arm_q_dot[i][j]),
                  std::min(lim.arm_velocity_max, model.arms[i].links()[j].q_dot_max) + 1e-9);
  }
  // And the joints stayed inside their limits.
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 6; ++j) {
      EXPECT_LE(rig.backend->state().arms[i].q[j], model.arms[i].links()[j].q_max);
      EXPECT_GE(rig.backend->state().arms[i].q[j], model.arms[i].links()[j].q_min);
    }
}

TEST(Engine, FallbackGoesBackAndRetriesAreBounded) {
  Rig rig = MakeEngine(R"(
- {name: search, controller: fake, params: {duration_s: 0.1}}
- {name: approach, controller: fake, fallback: search, max_retries: 2, params: {duration_s: 0.1, lose_times: 1}}
)");
  auto events = std::make_shared<Collector>();
  rig.engine->bus().Subscribe(events);
  RunSummary s = rig.engine->Run();
  EXPECT_TRUE(s.success) << s.message;
  EXPECT_EQ(events->entered, (std::vector<std::string>{"search", "approach", "search", "approach"}));
  EXPECT_EQ(events->left[1], "approach:lost");

  Rig rig2 = MakeEngine(R"(
- {name: search, controller: fake, params: {duration_s: 0.1}}
- {name: approach, controller: fake, fallback: search, max_retries: 2, params: {duration_s: 0.1, lose_times: 100}}
)");
  s = rig2.engine->Run();
  EXPECT_FALSE(s.success);
  EXPECT_EQ(s.state, EngineState::kFailed);
  EXPECT_EQ(s.stages.size(), 6u);  // search, approach ×3 (2 retries), search ×2
  EXPECT_NE(s.message.find("no retries left"), std::string::npos) << s.message;
  EXPECT_TRUE(rig2.backend->applied.back().IsZero());
}

TEST(Engine, ControllerExceptionAbortsSafelyNamingThePlugin) {
  Rig rig = MakeEngine(R"(
- {name: search, controller: fake, params: {duration_s: 0.1}}
- {name: approach, controller: fake_thrower, params: {throw: true}}
)");
  const RunSummary s = rig.engine->Run();
  EXPECT_EQ(s.state, EngineState::kAborted);
  EXPECT_NE(s.message.find("plugin stage_controller/fake_thrower threw: boom"), std::string::npos) << s.message;
  EXPECT_EQ(s.failed_stage, "approach");
  EXPECT_EQ(s.stages.back().outcome, "error");
  EXPECT_TRUE(rig.backend->applied.back().IsZero());
}

TEST(Engine, DetectorExceptionNamesTheDetector) {
  Rig rig = MakeEngine("[{name: search, controller: fake, params: {use_bad_detector: true}}]");
  const RunSummary s = rig.engine->Run();
  EXPECT_EQ(s.state, EngineState::kAborted);
  EXPECT_NE(s.message.find("plugin feature_detector/bad threw: detector exploded"), std::string::npos) << s.message;
  EXPECT_TRUE(rig.backend->applied.back().IsZero());
}

TEST(Engine, BackendExceptionAbortsNamingTheBackend) {
  Rig rig = MakeEngine("[{name: search, controller: fake, params: {duration_s: 5}}]");
  rig.engine->Start();
  for (int i = 0; i < 10; ++i) rig.engine->Cycle();
  rig.backend->throw_on_observe = true;
  EXPECT_FALSE(rig.engine->Cycle());
  EXPECT_EQ(rig.engine->state(), EngineState::kAborted);
  EXPECT_NE(rig.engine->Summary().message.find("robot_backend threw: fake backend failure"), std::string::npos)
      << rig.engine->Summary().message;
  EXPECT_TRUE(rig.backend->applied.back().IsZero());
}

TEST(Engine, StageWatchdogFailsSafely) {
  Rig rig = MakeEngine("[{name: search, controller: fake, timeout_s: 0.5, params: {duration_s: 100}}]");
  const RunSummary s = rig.engine->Run();
  EXPECT_EQ(s.state, EngineState::kFailed);
  EXPECT_EQ(s.stages.back().outcome, "timeout");
  EXPECT_NEAR(s.sim_time_s, 0.5, 0.0101);
  EXPECT_TRUE(rig.backend->applied.back().IsZero());
}

TEST(Engine, TaskWatchdogFailsSafely) {
  Rig rig = MakeEngine("[{name: search, controller: fake, timeout_s: 0, params: {duration_s: 100}}]", 1.0);
  const RunSummary s = rig.engine->Run();
  EXPECT_EQ(s.state, EngineState::kFailed);
  EXPECT_NE(s.message.find("max_time_s"), std::string::npos);
}

TEST(Engine, ThreadSafeCommandsPauseStepAbort) {
  Rig rig = MakeEngine("[{name: search, controller: fake, timeout_s: 0, params: {duration_s: 1000}}]", 0);
  Engine& engine = *rig.engine;
  engine.Start();
  engine.Pause();
  std::thread worker([&] { engine.Run(); });
  // Run() starts the engine again; pause it from this thread and step it.
  while (rig.backend->observe_calls < 20) std::this_thread::yield();
  engine.Pause();
  // Let an in-flight cycle finish, then count.
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const int paused_at = rig.backend->observe_calls;
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(rig.backend->observe_calls.load(), paused_at);
  engine.Step();
  engine.Step();
  while (rig.backend->observe_calls < paused_at + 2) std::this_thread::yield();
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(rig.backend->observe_calls.load(), paused_at + 2);
  engine.Start();
  while (rig.backend->observe_calls < paused_at + 30) std::this_thread::yield();
  engine.Abort("operator");
  worker.join();
  EXPECT_EQ(engine.state(), EngineState::kAborted);
  EXPECT_TRUE(rig.backend->applied.back().IsZero());
  // Reset brings it back to idle at the initial state, runnable again.
  engine.Reset(2);
  EXPECT_EQ(engine.state(), EngineState::kIdle);
  EXPECT_EQ(rig.backend->state().base_pose, Eigen::Vector3d::Zero());
}

// ---------------------------------------------------------------- faults (issue 14)

TEST(Engine, NonStandardExceptionFromAStageStopsSafelyNamingIt) {
  Rig rig = MakeEngine(R"(
- {name: search, controller: fake, params: {duration_s: 0.1}}
- {name: approach, controller: fake_thrower, params: {throw_int: true}}
)");
  const RunSummary s = rig.engine->Run();  // before: std::terminate
  EXPECT_EQ(s.state, EngineState::kAborted);
  EXPECT_NE(s.message.find("plugin stage_controller/fake_thrower threw: a non-standard exception"), std::string::npos)
      << s.message;
  EXPECT_EQ(s.failed_stage, "approach");
  EXPECT_TRUE(rig.backend->applied.back().IsZero());
}

TEST(Engine, ExceptionFromLeaveStopsSafelyWithASummary) {
  Rig rig = MakeEngine(R"(
- {name: search, controller: fake, params: {duration_s: 0.1, throw_in_leave: true}}
- {name: approach, controller: fake, params: {duration_s: 0.1}}
)");
  const RunSummary s = rig.engine->Run();  // before: the exception left Run()
  EXPECT_EQ(s.state, EngineState::kAborted);
  EXPECT_NE(s.message.find("plugin stage_controller/fake threw: leave failed"), std::string::npos) << s.message;
  EXPECT_EQ(s.failed_stage, "search");
  EXPECT_TRUE(rig.backend->applied.back().IsZero());
}

TEST(Engine, NonStandardExceptionFromLeaveDuringAbortStillAborts) {
  Rig rig = MakeEngine("[{name: search, controller: fake, params: {duration_s: 5, throw_int_in_leave: true}}]");
  rig.engine->Start();
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(rig.engine->Cycle());
  rig.engine->Abort("test abort");
  EXPECT_FALSE(rig.engine->Cycle());
  const RunSummary s = rig.engine->Summary();
  EXPECT_EQ(s.state, EngineState::kAborted);
  EXPECT_NE(s.message.find("aborted: test abort"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("non-standard exception"), std::string::npos) << s.message;
  EXPECT_TRUE(rig.backend->applied.back().IsZero());
}

TEST(Engine, NonFiniteJointReadingIsANamedProtectiveStop) {
  Rig rig = MakeEngine("[{name: search, controller: fake, params: {duration_s: 5}}]");
  rig.engine->Start();
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(rig.engine->Cycle());
  ASSERT_FALSE(rig.backend->applied.back().IsZero());
  rig.backend->state().arms[0].q[2] = std::nan("");
  EXPECT_FALSE(rig.engine->Cycle());
  const RunSummary s = rig.engine->Summary();
  EXPECT_EQ(s.state, EngineState::kAborted);
  EXPECT_NE(s.message.find("protective stop: non-finite observation arms[0].q[2] = nan"), std::string::npos)
      << s.message;
  EXPECT_EQ(s.failed_stage, "search");
  EXPECT_TRUE(rig.backend->applied.back().IsZero());
}

TEST(Engine, NonFiniteCommandIsANamedProtectiveStop) {
  Rig rig = MakeEngine("[{name: search, controller: fake, params: {duration_s: 5, nan_after_s: 0.2}}]");
  const RunSummary s = rig.engine->Run();  // before: zeroed silently, the run went on
  EXPECT_EQ(s.state, EngineState::kAborted);
  EXPECT_NE(s.message.find("protective stop: stage 'search' commanded a non-finite base_velocity[0] = nan"),
            std::string::npos)
      << s.message;
  EXPECT_NEAR(s.sim_time_s, 0.2, 0.0101);
  EXPECT_TRUE(rig.backend->applied.back().IsZero());
}

TEST(Engine, FailedApplyIsFollowedByTheStopCommand) {
  Rig rig = MakeEngine("[{name: search, controller: fake, params: {duration_s: 5}}]");
  rig.engine->Start();
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(rig.engine->Cycle());
  const size_t applied = rig.backend->applied.size();
  ASSERT_FALSE(rig.backend->applied.back().IsZero());
  rig.backend->apply_failures = 2;  // the command and the first retry fail
  EXPECT_FALSE(rig.engine->Cycle());
  EXPECT_EQ(rig.engine->state(), EngineState::kAborted);
  EXPECT_NE(rig.engine->Summary().message.find("robot_backend threw: fake actuator bus error"), std::string::npos)
      << rig.engine->Summary().message;
  // The stop went out after all (third try).
  ASSERT_EQ(rig.backend->applied.size(), applied + 1);
  EXPECT_TRUE(rig.backend->applied.back().IsZero());
  EXPECT_EQ(rig.backend->applied.back().gripper[0], GripperCommand::kStop);
}

TEST(Engine, AbortStopsClosingGrippersWhereTheyAre) {
  Rig rig = MakeEngine("[{name: grasp, controller: fake, params: {duration_s: 5, close_grippers: true}}]");
  rig.engine->Start();
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(rig.engine->Cycle());
  ASSERT_EQ(rig.backend->applied.back().gripper[0], GripperCommand::kClose);
  rig.engine->Abort("test abort");
  EXPECT_FALSE(rig.engine->Cycle());
  // kHold would let a closing gripper go on closing.
  for (int i = 0; i < 2; ++i) EXPECT_EQ(rig.backend->applied.back().gripper[i], GripperCommand::kStop) << i;
}

TEST(Engine, NeckLimitedByItsLinksOwnSpeed) {
  // The global neck limit (1.5 rad/s) is far above this neck's 5°/s links.
  Engine::Setup s;
  auto backend = std::make_unique<FakeBackend>();
  FakeBackend* fake = backend.get();
  s.backend = std::move(backend);
  s.model = FakeModel();
  std::vector<DhLink> neck = s.model.neck.links();
  for (auto& l : neck) l.q_dot_max = 5 * M_PI / 180;
  s.model.neck = DhChain(neck, s.model.neck.T_mount());
  s.stages = ParseStageSpecs(ParseYaml("[{name: wild, controller: fake, params: {duration_s: 1, wild: 3}}]"));
  s.make_controller = [](const StageSpec& spec) { return std::make_unique<FakeStage>(spec.params); };
  Engine engine(std::move(s));
  engine.Run();
  ASSERT_GT(fake->applied.size(), 90u);
  for (const Command& c : fake->applied)
    for (int k = 0; k < 2; ++k) ASSERT_LE(std::abs(c.neck_q_dot[k]), 5 * M_PI / 180 + 1e-12);
}

// ---------------------------------------------------------------- one run loop (issue 13)

// Records the thread every event arrives on.
struct ThreadRecorder : EventSubscriber {
  void OnEvent(const Event&) override {
    std::lock_guard<std::mutex> lock(mutex);
    threads.insert(std::this_thread::get_id());
    ++events;
  }
  std::mutex mutex;
  std::set<std::thread::id> threads;
  int events = 0;
};

// Waits (bounded: a hang is a failure, not a stuck test) until pred() holds.
template <class P>
bool Eventually(P pred, double seconds = 20) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!pred()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return true;
}

TEST(Engine, EventsArePublishedOnTheEngineThreadOnly) {
  Rig rig = MakeEngine("[{name: search, controller: fake, timeout_s: 0, params: {duration_s: 1000}}]", 0);
  auto rec = std::make_shared<ThreadRecorder>();
  rig.engine->bus().Subscribe(rec);
  std::thread::id engine_thread;
  std::thread worker([&] {
    engine_thread = std::this_thread::get_id();
    rig.engine->Run();
  });
  ASSERT_TRUE(Eventually([&] { return rig.backend->observe_calls > 5; }));
  for (int i = 0; i < 50; ++i) {  // before: Start/Pause published on this thread
    rig.engine->Pause();
    rig.engine->Start();
    rig.engine->Step();
    rig.engine->Start();
  }
  rig.engine->Abort("done");
  worker.join();
  EXPECT_EQ(rig.engine->state(), EngineState::kAborted);
  std::lock_guard<std::mutex> lock(rec->mutex);
  EXPECT_GT(rec->events, 5);
  EXPECT_EQ(rec->threads, std::set<std::thread::id>{engine_thread});
}

TEST(Engine, PauseIsTheEngineStateAndStepRunsOneCycle) {
  Rig rig = MakeEngine("[{name: search, controller: fake, timeout_s: 0, params: {duration_s: 1000}}]", 0);
  Engine& engine = *rig.engine;
  std::thread worker([&] { engine.Serve(); });
  ASSERT_TRUE(Eventually([&] { return engine.serving(); }));
  EXPECT_EQ(engine.state(), EngineState::kIdle);
  EXPECT_EQ(rig.backend->observe_calls.load(), 0);  // Serve waits for a command
  engine.Step();                             // from idle: paused, one cycle
  ASSERT_TRUE(Eventually([&] { return rig.backend->observe_calls == 1; }));
  EXPECT_EQ(engine.state(), EngineState::kPaused);
  engine.Start();
  ASSERT_TRUE(Eventually([&] { return rig.backend->observe_calls > 20; }));
  engine.Pause();
  EXPECT_EQ(engine.state(), EngineState::kPaused);
  engine.Step();  // queued behind a cycle that may still be in flight
  // Reset goes through the loop too: back to idle, the fake robot at its start.
  engine.Reset(3);
  ASSERT_TRUE(Eventually([&] { return engine.state() == EngineState::kIdle && engine.Summary().cycles == 0; }));
  EXPECT_EQ(rig.backend->state().base_pose, Eigen::Vector3d::Zero());
  engine.Interrupt();
  worker.join();
  EXPECT_FALSE(engine.serving());
}

TEST(Engine, NoLostWakeUpUnderManyCommandsFromAnotherThread) {
  Rig rig = MakeEngine("[{name: search, controller: fake, timeout_s: 0, params: {duration_s: 1e6}}]", 0);
  Engine& engine = *rig.engine;
  std::thread worker([&] { engine.Serve(); });
  ASSERT_TRUE(Eventually([&] { return engine.serving(); }));
  std::mt19937 rng(11);
  for (int round = 0; round < 300; ++round) {
    // A burst of random commands ...
    const int n = std::uniform_int_distribution<int>(1, 8)(rng);
    for (int i = 0; i < n; ++i) {
      switch (std::uniform_int_distribution<int>(0, 2)(rng)) {
        case 0: engine.Start(); break;
        case 1: engine.Pause(); break;
        default: engine.Step(); break;
      }
    }
    // ... then paused: every Step must be served, promptly (a lost wake-up
    // would leave the loop asleep with a step pending).
    engine.Pause();
    const int64_t before = engine.Summary().cycles;
    engine.Step();
    ASSERT_TRUE(Eventually([&] { return engine.Summary().cycles >= before + 1; }, 10)) << "round " << round;
    ASSERT_EQ(engine.state(), EngineState::kPaused);
  }
  engine.Abort("done");
  ASSERT_TRUE(Eventually([&] { return engine.state() == EngineState::kAborted; }, 10));
  engine.Interrupt();
  worker.join();
  EXPECT_TRUE(rig.backend->applied.back().IsZero());
}

TEST(Engine, PacingClockAdvancesOnePeriodPerRunningCycle) {
  auto pacing = std::make_shared<PacedClock>(std::make_unique<SimulatedClock>(), 0);  // unpaced: no wall time
  Rig rig = MakeEngine(kFiveStages, 600, pacing);
  const RunSummary s = rig.engine->Run();
  ASSERT_TRUE(s.success) << s.message;
  EXPECT_NEAR(pacing->Now(), s.cycles * rig.engine->control_period_s(), 1e-9);
}

TEST(Engine, TellsTheBackendWhichCamerasEachStageNeeds) {
  Rig rig = MakeEngine(R"(
- {name: a, controller: fake, params: {duration_s: 0.1, camera: head_left}}
- {name: b, controller: fake, params: {duration_s: 0.1, camera: wrist_right}}
)");
  rig.engine->Run();
  // With camera windows (the default) the first stage's cameras are also set
  // once before the very first observation.
  const auto& ac = rig.backend->active_cameras;
  ASSERT_EQ(ac.size(), 3u);
  EXPECT_EQ(ac[0], std::vector<std::string>{"head_left"});
  EXPECT_EQ(ac[1], std::vector<std::string>{"head_left"});
  EXPECT_EQ(ac[2], std::vector<std::string>{"wrist_right"});
}

TEST(ResolveHandTwist, ReproducesTheTwistAwayFromSingularities) {
  const RobotModel model = FakeModel();
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0, 1);
  int checked = 0;
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::VectorXd q = testing::FakeArmStart();
    for (int j = 0; j < 6; ++j) q[j] += 0.3 * n(rng);
    const Eigen::MatrixXd J = model.arms[0].Jacobian(q);
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(J);
    if (svd.singularValues().minCoeff() < 0.2) continue;  // near-singular: damping dominates
    Twist xi;
    xi << 20 * n(rng), 20 * n(rng), 20 * n(rng), 0.1 * n(rng), 0.1 * n(rng), 0.1 * n(rng);
    const Eigen::VectorXd q_dot = ResolveHandTwist(model.arms[0], q, xi);
    const Twist got = J * q_dot;
    // DLS with 8 mm damping: a few percent of the twist at σ_min ≥ 0.2 (rad rows × 400).
    EXPECT_LT((got - xi).head<3>().norm(), 0.05 * xi.head<3>().norm() + 0.5) << trial;
    EXPECT_LT((got - xi).tail<3>().norm(), 0.05 * xi.tail<3>().norm() + 2e-3) << trial;
    ++checked;
  }
  EXPECT_GT(checked, 10);
}

TEST(ResolveHandTwist, LeavesAJointAtItsLimitAlone) {
  const RobotModel model = FakeModel();
  Eigen::VectorXd q = testing::FakeArmStart();
  Twist xi;
  xi << 0, 0, 0, 0, 0, 0.3;
  Eigen::VectorXd free_q_dot = ResolveHandTwist(model.arms[0], q, xi);
  int j = 0;
  free_q_dot.cwiseAbs().maxCoeff(&j);
  // Put that joint at the limit it is driven towards: it must not be asked to go on.
  q[j] = free_q_dot[j] > 0 ? model.arms[0].links()[j].q_max : model.arms[0].links()[j].q_min;
  const Eigen::VectorXd q_dot = ResolveHandTwist(model.arms[0], q, xi);
  EXPECT_EQ(q_dot[j], 0.0);
  EXPECT_GT(q_dot.norm(), 0.0);  // the others take over
}

// The last state the engine published.
struct StateWatcher : EventSubscriber {
  void OnEvent(const Event& e) override {
    if (e.type == EventType::kStateChanged) paused = e.message == "paused";
  }
  std::atomic<bool> paused{false};
};

TEST(Recorder, EveryLineIsOneJsonObjectUnderConcurrentCommands) {
  testing::TempDir dir;
  {
    Rig rig = MakeEngine("[{name: search, controller: fake, timeout_s: 0, params: {duration_s: 1000}}]", 0);
    auto rec = std::make_shared<Recorder>(dir / "rec", RecorderOptions{0, 1}, false);
    rig.engine->bus().Subscribe(rec);
    auto watcher = std::make_shared<StateWatcher>();
    rig.engine->bus().Subscribe(watcher);
    std::thread worker([&] { rig.engine->Run(); });
    ASSERT_TRUE(Eventually([&] { return rig.backend->observe_calls > 5; }));
    for (int i = 0; i < 2000; ++i) {  // before: glued lines from two publishing threads
      rig.engine->Pause();
      if (i % 20 == 0)  // now and then until the loop has seen (and published) it
        ASSERT_TRUE(Eventually([&] { return watcher->paused.load(); }));
      rig.engine->Start();
      if (i % 7 == 0) rig.engine->Step();
    }
    rig.engine->Abort("done");
    worker.join();
    rec->Flush();
  }
  const std::vector<Value> lines = ReadRecording(dir / "rec");  // throws on a bad line
  int states = 0;
  for (const auto& l : lines) states += l.GetString("type", "") == "state";
  EXPECT_GE(states, 3);  // running, paused, ..., aborted
  EXPECT_EQ(lines.back().At("type").AsString(), "telemetry");
}

TEST(Recorder, WritesJsonLinesAndReadsThemBack) {
  testing::TempDir dir;
  {
    Rig rig = MakeEngine(kFiveStages);
    auto rec = std::make_shared<Recorder>(dir / "rec", RecorderOptions{0.5, 10}, false);
    rig.engine->bus().Subscribe(rec);
    rig.engine->Run();
    rec->Flush();
  }
  const std::vector<Value> lines = ReadRecording(dir / "rec");
  ASSERT_GT(lines.size(), 10u);
  EXPECT_EQ(lines[0].At("format").AsString(), "vgrasp-recording");
  int entered = 0, telemetry = 0;
  for (const auto& l : lines) {
    if (l.At("type").AsString() == "stage_entered") ++entered;
    if (l.At("type").AsString() == "telemetry") {
      ++telemetry;
      EXPECT_TRUE(l.At("telemetry").At("T_base").Has("hand_left"));
    }
  }
  EXPECT_EQ(entered, 5);
  EXPECT_GT(telemetry, 10);
  bool finished = false;
  for (const auto& l : lines) finished |= l.At("type").AsString() == "finished";
  EXPECT_TRUE(finished);
  // Refuses to overwrite.
  try {
    Recorder again(dir / "rec");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kOutputExists);
    EXPECT_NE(std::string(e.what()).find("recording exists"), std::string::npos);
  }
  try {
    ReadRecording(dir / "nothing_here");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not a recording folder"), std::string::npos);
  }
}

}  // namespace
}  // namespace vgrasp
