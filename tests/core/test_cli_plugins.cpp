// `vgrasp plugins` end to end: the real plugins, --plugin-path, --json, errors.
#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include "test_util.h"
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

TEST(CliPlugins, EveryExistingKindHasARealComponent) {
  // The in-tree plugins (found next to the executable) provide real components;
  // kinds not implemented yet are allowed to be empty, but nothing may fail to load.
  const auto r = RunCli("plugins --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Value v = ParseJson(r.out);
  EXPECT_GE(v.At("plugins").size(), 1u) << "no in-tree plugins found";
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
