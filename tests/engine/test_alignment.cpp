// End-to-end checks of the alignment accuracy and grasp robustness work (issue 7):
// the whole task with 2° / 10 mm of head-eye error injected into the believed
// model, and Ctrl-C during `vgrasp run` (safe abort, exit code 7, robot still).
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Core>

#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <thread>

#include "test_util.h"
#include "vgrasp/engine/telemetry.h"
#include "vgrasp/io/resources.h"
#include "vgrasp/io/yaml.h"

namespace vgrasp {
namespace {

using testing::RunCli;
using testing::TempDir;

Value LastJsonLine(const std::string& out) {
  const size_t end = out.find_last_not_of('\n');
  const size_t start = out.rfind('\n', end);
  const size_t from = start == std::string::npos ? 0 : start + 1;
  return ParseJson(out.substr(from, end - from + 1));
}

std::string ReadAll(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

TEST(AlignmentEndToEnd, InjectedHeadEyeErrorStillAlignsAndTurns) {
  // Seed 2046 failed in the valve turn (60 N) with the 4-DOF law and the head
  // cameras' valve axis: alignment 1.86 / 1.73 mm, 1.07 / 1.01°. Bounds: the
  // issue's goal (1 mm / 0.5°) with margin for one trial — over 20 trials
  // (seed 2000) we measured median 0.53 mm / 0.08°, max 0.87 mm / 0.29°.
  const auto r = RunCli("trials --n 1 --seed 2046 --head-eye-error-deg 2 --head-eye-error-mm 10 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Value j = LastJsonLine(r.out);
  EXPECT_EQ(j.At("successes").AsInt(), 1) << r.out;
  EXPECT_LT(j.At("alignment_error_mm").At("max").AsDouble(), 1.2);
  EXPECT_LT(j.At("alignment_error_deg").At("max").AsDouble(), 0.5);
}

TEST(CliTeach, RecordsTheMarkNormalAtTheTaughtPose) {
  TempDir dir;
  const auto r = RunCli("teach --frames 2 --out " + (dir / "f.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Value f = ParseYaml(ReadAll(dir / "f.yaml"));
  // Truth: at the taught pose the hand's approach axis is the (reversed) handle
  // axis, i.e. the mark normal away from the camera is hand z; the wrist camera
  // is turned 16° about hand y, so n = R_hand_cam⁻¹·z = (−sin 16°, 0, cos 16°).
  // 0.2° bound: the shape constraint on ≈ 100 × 200 px quads under the render
  // noise (measured 0.04° / 0.07°).
  const Eigen::Vector3d truth(-0.275637, 0, 0.961262);
  for (const char* arm : {"left", "right"}) {
    const auto n = f.At("f_star").At(arm).At("normal_in_cam").AsDoubleList();
    ASSERT_EQ(n.size(), 3u);
    const Eigen::Vector3d nv(n[0], n[1], n[2]);
    EXPECT_NEAR(nv.norm(), 1, 1e-9);
    EXPECT_LT(std::acos(std::min(1.0, nv.dot(truth))) * 180 / M_PI, 0.2) << arm;
  }
}

TEST(CliTeach, NoVerticesOfTheGreenMarkIsNotFound) {
  TempDir dir;
  std::string text = *EmbeddedResource("scenarios/valve.yaml");
  const std::string from = "      params: {detector_params: {color: green}}";
  ASSERT_NE(text.find(from), std::string::npos);
  // Every quad rejected (no side can be 10000 px long): the blob is found, its vertices not.
  text.replace(text.find(from), from.size(),
               "      params: {detector_params: {color: green}, quad_detector_params: {color: green, min_side_px: 10000}}");
  std::ofstream(dir / "s.yaml") << text;
  const auto r = RunCli("teach --frames 1 --scenario " + (dir / "s.yaml") + " --out " + (dir / "f.yaml"));
  EXPECT_EQ(r.exit_code, 5) << r.err;  // ExitCode::kNotFound
  EXPECT_NE(r.err.find("no vertices of the green mark"), std::string::npos) << r.err;
}

TEST(CliRun, SigintAbortsWithExitCode7AndTheRobotStopped) {
  TempDir dir;
  // No rendering (cheap) and paced to wall time, so the run is still going when
  // interrupted; the search would otherwise run for its 120 s watchdog.
  std::string text = *EmbeddedResource("scenarios/valve.yaml");
  const std::string from = "cameras: [head_left, head_right, wrist_left, wrist_right]";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "cameras: []");
  const std::string scenario = dir / "blind.yaml";
  std::ofstream(scenario) << text;
  const std::string rec = dir / "rec", out = dir / "out.json", err = dir / "err.txt";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int fo = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int fe = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fo, 1);
    dup2(fe, 2);
    execl(VGRASP_CLI, VGRASP_CLI, "run", scenario.c_str(), "--json", "--realtime", "--record", rec.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  // Interrupt once the engine is running (telemetry recorded), not before the
  // handler is installed. (A bound on the wait only, nothing is timed.)
  bool running = false;
  for (int i = 0; i < 600 && !running; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    running = ReadAll(rec + "/events.jsonl").find("\"telemetry\"") != std::string::npos;
  }
  ASSERT_TRUE(running) << ReadAll(err);
  kill(pid, SIGINT);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by the signal instead of aborting";
  EXPECT_EQ(WEXITSTATUS(status), 7) << ReadAll(err);  // ExitCode::kAborted
  const Value j = LastJsonLine(ReadAll(out));
  EXPECT_EQ(j.At("outcome").AsString(), "aborted");
  EXPECT_NE(j.At("message").AsString().find("SIGINT"), std::string::npos);
  // The last recorded cycle commands every actuator to zero, with the abort flag.
  std::istringstream lines(ReadAll(rec + "/events.jsonl"));
  std::string line, last;
  while (std::getline(lines, line))
    if (line.find("\"type\":\"telemetry\"") != std::string::npos) last = line;
  ASSERT_FALSE(last.empty());
  const Value t = ParseJson(last).At("telemetry");
  EXPECT_TRUE(t.At("safety_flags").AsInt() & kSafetyAbort);
  const Value& cmd = t.At("command");
  for (double v : cmd.At("base_velocity").AsDoubleList()) EXPECT_EQ(v, 0.0);
  for (double v : cmd.At("neck_q_dot").AsDoubleList()) EXPECT_EQ(v, 0.0);
  for (const auto& arm : cmd.At("arm_q_dot").items())
    for (double v : arm.AsDoubleList()) EXPECT_EQ(v, 0.0);
}

}  // namespace
}  // namespace vgrasp
