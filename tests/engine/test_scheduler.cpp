// Scheduler: the stage sequence comes from the scenario; done → next, lost →
// fallback with bounded retries, watchdog timeout → failure; parse errors.
#include <gtest/gtest.h>

#include "vgrasp/engine/scheduler.h"
#include "vgrasp/io/yaml.h"

namespace vgrasp {
namespace {

std::vector<StageSpec> ThreeStages() {
  return ParseStageSpecs(ParseYaml(R"(
- {name: search, controller: fake}
- {name: approach, controller: fake, fallback: search, max_retries: 2, timeout_s: 10}
- {name: grasp, controller: fake, timeout_s: 0}
)"));
}

StageStatus Status(StageState s, const std::string& why = "") { return {s, 0, why}; }

TEST(Scheduler, DoneAdvancesAndLastDoneSucceeds) {
  Scheduler s(ThreeStages());
  s.Start(0);
  EXPECT_EQ(s.current().name, "search");
  EXPECT_EQ(s.Update(Status(StageState::kRunning), 1).decision, Scheduler::Decision::kStay);
  EXPECT_EQ(s.Update(Status(StageState::kDone, "found"), 2).decision, Scheduler::Decision::kNext);
  EXPECT_EQ(s.current().name, "approach");
  EXPECT_EQ(s.Update(Status(StageState::kDone), 5).decision, Scheduler::Decision::kNext);
  EXPECT_EQ(s.Update(Status(StageState::kDone), 9).decision, Scheduler::Decision::kSucceeded);
  EXPECT_TRUE(s.finished());
  ASSERT_EQ(s.history().size(), 3u);
  EXPECT_EQ(s.history()[0].reason, "found");
  EXPECT_DOUBLE_EQ(s.history()[1].start_s, 2);
  EXPECT_DOUBLE_EQ(s.history()[1].end_s, 5);
}

TEST(Scheduler, LostFallsBackWithBoundedRetries) {
  Scheduler s(ThreeStages());
  s.Start(0);
  s.Update(Status(StageState::kDone), 1);  // → approach
  for (int retry = 1; retry <= 2; ++retry) {
    const auto t = s.Update(Status(StageState::kLost, "target lost"), 2.0 * retry);
    EXPECT_EQ(t.decision, Scheduler::Decision::kFallback);
    EXPECT_NE(t.reason.find("fallback to 'search'"), std::string::npos) << t.reason;
    EXPECT_EQ(s.current().name, "search");
    s.Update(Status(StageState::kDone), 2.0 * retry + 1);  // → approach again
    EXPECT_EQ(s.retries(1), retry);
  }
  const auto t = s.Update(Status(StageState::kLost, "target lost"), 10);
  EXPECT_EQ(t.decision, Scheduler::Decision::kFailed);
  EXPECT_NE(t.reason.find("no retries left"), std::string::npos) << t.reason;
  EXPECT_TRUE(s.finished());
}

TEST(Scheduler, FailureWithoutFallbackFailsTheTask) {
  Scheduler s(ThreeStages());
  s.Start(0);
  EXPECT_EQ(s.Update(Status(StageState::kFailed, "no"), 1).decision, Scheduler::Decision::kFailed);
}

TEST(Scheduler, WatchdogTimesOut) {
  Scheduler s(ThreeStages());
  s.Start(0);
  s.Update(Status(StageState::kDone), 1);  // approach, timeout 10 s
  EXPECT_EQ(s.Update(Status(StageState::kRunning), 10.9).decision, Scheduler::Decision::kStay);
  const auto t = s.Update(Status(StageState::kRunning), 11.1);
  EXPECT_EQ(t.decision, Scheduler::Decision::kFailed);
  EXPECT_EQ(t.outcome, "timeout");
  EXPECT_NE(t.reason.find("watchdog"), std::string::npos);
  EXPECT_EQ(s.history().back().outcome, "timeout");
}

TEST(Scheduler, ZeroTimeoutMeansNoWatchdog) {
  Scheduler s(ThreeStages());
  s.Start(0);
  s.Update(Status(StageState::kDone), 0);
  s.Update(Status(StageState::kDone), 0);  // grasp, timeout 0
  EXPECT_EQ(s.Update(Status(StageState::kRunning), 1e6).decision, Scheduler::Decision::kStay);
}

TEST(ParseStageSpecs, ReportsEveryProblem) {
  try {
    ParseStageSpecs(ParseYaml(R"(
- {name: a, fallback: nowhere}
- {name: a, colour: red}
- {controller: x}
)", "task.yaml"));
    FAIL() << "expected an error";
  } catch (const Error& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("fallback 'nowhere' is not a stage of this task"), std::string::npos) << w;
    EXPECT_NE(w.find("duplicate stage name 'a'"), std::string::npos) << w;
    EXPECT_NE(w.find("unknown stage key 'colour'"), std::string::npos) << w;
    EXPECT_NE(w.find("name"), std::string::npos) << w;  // missing name
    EXPECT_EQ(e.code(), ExitCode::kConfig);
  }
  try {
    ParseStageSpecs(ParseYaml("[]"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("non-empty list"), std::string::npos);
  }
}

TEST(ParseStageSpecs, ControllerDefaultsToName) {
  const auto specs = ParseStageSpecs(ParseYaml("[{name: search, params: {gain: 2}}]"));
  EXPECT_EQ(specs[0].controller, "search");
  EXPECT_EQ(specs[0].params.At("gain").AsDouble(), 2);
}

}  // namespace
}  // namespace vgrasp
