// Every subcommand that creates the scenario's robot backend does it the same
// way (CreateScenarioBackend): backend.params reach the backend, and a bad one
// is an exit-3 error naming the key — `simulate render` used to drop them.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <regex>

#include "test_util.h"

namespace vgrasp {
namespace {

using testing::CliResult;
using testing::RunCli;
using testing::TempDir;

std::string PluginArg() { return std::string(" --plugin-path ") + VGRASP_PLUGIN_DIR; }

std::string Bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

// The embedded scenario `name` with its `backend: {name: sim}` line replaced.
std::string ScenarioWithBackend(const TempDir& dir, const std::string& name, const std::string& backend) {
  const std::string text = Bytes(std::string(VGRASP_SOURCE_DIR) + "/resources/scenarios/" + name + ".yaml");
  const std::regex line(R"(\nbackend: \{name: sim\}\n)");
  EXPECT_TRUE(std::regex_search(text, line)) << name;
  const std::string path = dir / (name + "_backend.yaml");
  std::ofstream(path) << std::regex_replace(text, line, "\nbackend: " + backend + "\n");
  return path;
}

TEST(ScenarioBackend, SimulateRenderPassesBackendParams) {
  TempDir dir;
  const std::string paced = ScenarioWithBackend(dir, "valve", "{name: sim, params: {pace: 0}}");
  ASSERT_EQ(RunCli("simulate render" + PluginArg() + " --camera head_left --seed 3 --out " + dir / "a.png").exit_code, 0);
  CliResult r = RunCli("simulate render" + PluginArg() + " --scenario " + paced + " --camera head_left --seed 3 --out " +
                       dir / "b.png");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Bytes(dir / "a.png"), Bytes(dir / "b.png"));  // pace 0 is the default: same image

  const std::string bad = ScenarioWithBackend(dir, "valve", "{name: sim, params: {pase: 1}}");
  r = RunCli("simulate render" + PluginArg() + " --scenario " + bad + " --camera head_left --out " + dir / "c.png");
  EXPECT_EQ(r.exit_code, 3) << r.err;  // kConfig, as `vgrasp run` says for the same file
  EXPECT_NE(r.err.find("pase"), std::string::npos) << r.err;
  const CliResult run = RunCli("run " + bad + PluginArg());
  EXPECT_EQ(run.exit_code, 3) << run.err;
  EXPECT_NE(run.err.find("pase"), std::string::npos) << run.err;
}

TEST(ScenarioBackend, SimulateHeadEyeChecksBackendParams) {
  TempDir dir;
  const std::string bad = ScenarioWithBackend(dir, "headeye", "{name: sim, params: {pase: 1}}");
  const CliResult r =
      RunCli("simulate head-eye" + PluginArg() + " --motions 2 --scenario " + bad + " --out " + dir / "x");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("pase"), std::string::npos) << r.err;
}

TEST(ScenarioBackend, RenderWithoutABackendSectionUsesTheSimulator) {
  TempDir dir;
  std::string text = Bytes(std::string(VGRASP_SOURCE_DIR) + "/resources/scenarios/valve.yaml");
  text = std::regex_replace(text, std::regex(R"(\nbackend: \{name: sim\}\n)"), "\n");
  const std::string path = dir / "no_backend.yaml";
  std::ofstream(path) << text;
  ASSERT_EQ(RunCli("simulate render" + PluginArg() + " --camera head_left --seed 3 --out " + dir / "a.png").exit_code, 0);
  const CliResult r =
      RunCli("simulate render" + PluginArg() + " --scenario " + path + " --camera head_left --seed 3 --out " + dir / "b.png");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Bytes(dir / "a.png"), Bytes(dir / "b.png"));
}

}  // namespace
}  // namespace vgrasp
