// The engine's CLI commands on fast variants of the default scenario (cameras not
// rendered, so the search cannot succeed and its watchdog ends the run in seconds):
// exit codes, the --json summary, recording + replay, trials' summary, and every
// user-facing error message of these commands.
#include <gtest/gtest.h>

#include <fstream>

#include "test_util.h"
#include "vgrasp/io/resources.h"
#include "vgrasp/io/yaml.h"

namespace vgrasp {
namespace {

using testing::RunCli;
using testing::TempDir;

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

// The default scenario without rendering and with a 3 s search watchdog.
std::string BlindScenario(const TempDir& dir) {
  std::string text = *EmbeddedResource("scenarios/valve.yaml");
  text = Replace(text, "cameras: [head_left, head_right, wrist_left, wrist_right]", "cameras: []");
  text = Replace(text, "      timeout_s: 120\n      params: {detector_params: {color: red}}",
                 "      timeout_s: 3\n      params: {detector_params: {color: red}}");
  const std::string path = dir / "blind.yaml";
  std::ofstream(path) << text;
  return path;
}

Value LastJsonLine(const std::string& out) {
  const size_t end = out.find_last_not_of('\n');
  const size_t start = out.rfind('\n', end);
  return ParseJson(out.substr(start == std::string::npos ? 0 : start + 1, end - (start == std::string::npos ? 0 : start + 1) + 1));
}

TEST(CliRun, WatchdogFailureGivesTaskFailedAndTheJsonSummary) {
  TempDir dir;
  const auto r = RunCli("run " + BlindScenario(dir) + " --json --record " + (dir / "rec"));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const Value j = LastJsonLine(r.out);
  EXPECT_FALSE(j.At("success").AsBool());
  ASSERT_EQ(j.At("stages").size(), 1u);
  EXPECT_EQ(j.At("stages")[0].At("name").AsString(), "search");
  EXPECT_EQ(j.At("stages")[0].At("outcome").AsString(), "timeout");
  EXPECT_NEAR(j.At("stages")[0].At("duration_s").AsDouble(), 3.0, 0.011);  // one 10 ms cycle
  EXPECT_TRUE(j.At("alignment_error_mm").At("left").IsNull());
  EXPECT_TRUE(j.Has("wall_s") && j.Has("realtime_factor") && j.Has("valve_angle_deg"));
  EXPECT_NE(r.err.find("stage search (task start)"), std::string::npos) << r.err;

  const auto rp = RunCli("replay " + (dir / "rec"));
  EXPECT_EQ(rp.exit_code, 0) << rp.err;
  EXPECT_NE(rp.out.find("stage_entered search"), std::string::npos) << rp.out;
  EXPECT_NE(rp.out.find("finished search: failed"), std::string::npos) << rp.out;
  // Recording again into the same folder needs --force.
  const auto again = RunCli("run " + (dir / "blind.yaml") + " --record " + (dir / "rec"));
  EXPECT_EQ(again.exit_code, 9);
  EXPECT_NE(again.err.find("recording exists"), std::string::npos) << again.err;
}

TEST(CliRun, ScenarioWithoutTaskIsAConfigError) {
  TempDir dir;
  std::ofstream(dir / "no_task.yaml") << "units: mm\nbackend: {name: sim}\n";
  const auto r = RunCli("run " + (dir / "no_task.yaml"));
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("the scenario has no `task:` section"), std::string::npos) << r.err;
}

TEST(CliRun, UnknownStageParameterIsAConfigError) {
  TempDir dir;
  std::string text = *EmbeddedResource("scenarios/valve.yaml");
  text = Replace(text, "params: {detector_params: {color: red}, stop_distance_mm: 2000}",
                 "params: {detector_params: {color: red}, stop_distance: 2000}");
  std::ofstream(dir / "bad.yaml") << text;
  const auto r = RunCli("run " + (dir / "bad.yaml"));
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("stop_distance"), std::string::npos) << r.err;
}

// A head carrier (the calibration fixture of scenario `headeye_carrier`) in a
// task scenario: the stages would plan head motions with the neck alone, so
// the engine refuses it instead of running with a wrong head pose.
TEST(CliRun, HeadCarrierIsRefusedNamingTheKey) {
  TempDir dir;
  const std::string carrier_doc = *EmbeddedResource("scenarios/headeye_carrier.yaml");
  const size_t from = carrier_doc.find("  head_carrier:\n");
  const size_t to = carrier_doc.find('\n', carrier_doc.find("  head_carrier_q0_deg:"));
  ASSERT_NE(from, std::string::npos);
  ASSERT_NE(to, std::string::npos);
  std::string text = *EmbeddedResource("scenarios/valve.yaml");
  const size_t neck = text.find('\n', text.find("  neck_q0_deg:"));
  ASSERT_NE(neck, std::string::npos);
  text.insert(neck + 1, carrier_doc.substr(from, to + 1 - from));
  std::ofstream(dir / "carried.yaml") << text;
  const auto r = RunCli("run " + (dir / "carried.yaml"));
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("robot.head_carrier: the task engine does not drive a head carrier"), std::string::npos)
      << r.err;
}

TEST(CliReplay, NotARecording) {
  TempDir dir;
  const auto r = RunCli("replay " + dir.path().string());
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_NE(r.err.find("not a recording folder"), std::string::npos) << r.err;
}

TEST(CliTrials, SummaryCountsFailuresByStage) {
  TempDir dir;
  const auto r = RunCli("trials --scenario " + BlindScenario(dir) + " --n 2 --jobs 2 --json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const Value j = LastJsonLine(r.out);
  EXPECT_EQ(j.At("n").AsInt(), 2);
  EXPECT_EQ(j.At("successes").AsInt(), 0);
  EXPECT_EQ(j.At("success_rate").AsDouble(), 0.0);
  EXPECT_EQ(j.At("failures_by_stage").At("search").AsInt(), 2);
}

TEST(CliTrials, AbsurdJobCountIsAUsageError) {
  // issue 14: --jobs 2000 under a memory limit ended in std::terminate.
  const auto r = RunCli("trials --n 2 --jobs 2000");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--jobs"), std::string::npos) << r.err;
}

TEST(CliTeach, RefusesToOverwrite) {
  TempDir dir;
  std::ofstream(dir / "f.yaml") << "x: 1\n";
  const auto r = RunCli("teach --out " + (dir / "f.yaml"));
  EXPECT_EQ(r.exit_code, 9);
  EXPECT_NE(r.err.find("output exists"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace vgrasp
