// `vgrasp plugins` end to end: the real plugins, --plugin-path, --json, errors.
#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <map>
#include <set>

#include "test_util.h"
#include "vgrasp/plugin/component.h"
#include "vgrasp/io/yaml.h"

namespace vgrasp {
namespace {

using ::testing::HasSubstr;
using testing::RunCli;

std::string Fixture(const std::string& c) { return std::string(VGRASP_FIXTURE_DIR) + "/" + c; }

TEST(CliPlugins, JsonListsComponentsWithParameterDocs) {
  const auto r = RunCli("plugins --json --plugin-path " + Fixture("good"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Value v = ParseJson(r.out);
  bool found = false;
  for (const Value& c : v.At("components").items()) {
    if (c.At("name").AsString() != "fixture_detector") continue;
    found = true;
    EXPECT_EQ(c.At("kind").AsString(), "feature_detector");
    EXPECT_EQ(c.At("version").AsString(), "1.2.3");
    const Value& params = c.At("parameters");
    ASSERT_EQ(params.size(), 2u);
    EXPECT_EQ(params[0].At("name").AsString(), "u");
    EXPECT_EQ(params[0].At("doc").AsString(), "blob u (px)");
    EXPECT_DOUBLE_EQ(params[0].At("default").AsDouble(), 1.5);
  }
  EXPECT_TRUE(found) << r.out;
}

TEST(CliPlugins, EveryKindHasItsRealComponents) {
  // The in-tree plugins (found next to the executable) provide real components
  // of every kind; these are the ones the chapter's method needs.
  const auto r = RunCli("plugins --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Value v = ParseJson(r.out);
  std::map<std::string, std::set<std::string>> by_kind;
  for (const Value& c : v.At("components").items())
    by_kind[c.At("kind").AsString()].insert(c.At("name").AsString());
  const std::map<std::string, std::vector<std::string>> expected = {
      {"camera_model", {"radial2", "opencv", "pinhole"}},
      {"camera_calibrator", {"ceres_ba"}},
      {"head_eye_calibrator", {"shen2007", "refined", "tsai_lenz", "park_martin", "horaud", "andreff", "daniilidis"}},
      {"feature_detector", {"color_marks", "rect_vertices"}},
      {"pose_estimator", {"shape_constraint", "shape_constraint_stereo", "stereo_triangulation", "ippe"}},
      {"stage_controller", {"search", "approach", "coarse_align", "precise_align", "grasp"}},
      {"robot_backend", {"sim"}},
  };
  for (const auto& [kind, names] : expected)
    for (const auto& name : names) EXPECT_TRUE(by_kind[kind].count(name)) << kind << "/" << name << " missing";
  EXPECT_EQ(by_kind.size(), AllComponentKinds().size());
}

TEST(CliPlugins, LoadErrorExitsWithPluginCode) {
  const auto r = RunCli("plugins --plugin-path " + Fixture("abi"));
  EXPECT_EQ(r.exit_code, static_cast<int>(ExitCode::kPlugin));
  EXPECT_THAT(r.err, HasSubstr("plugin ABI version"));
}

TEST(CliPlugins, HelpAndUsageErrors) {
  const auto help = RunCli("plugins --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_THAT(help.out, HasSubstr("--json"));
  const auto bad = RunCli("plugins --no-such-flag");
  EXPECT_EQ(bad.exit_code, static_cast<int>(ExitCode::kUsage));
  const auto none = RunCli("");
  EXPECT_EQ(none.exit_code, static_cast<int>(ExitCode::kUsage));
}

}  // namespace
}  // namespace vgrasp
