// Plugin loader: every error case names what is at fault.
#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <filesystem>
#include <fstream>

#include "test_util.h"
#include "vgrasp/io/yaml.h"
#include "vgrasp/perception/feature_detector.h"
#include "vgrasp/plugin/registry.h"

namespace vgrasp {
namespace {

using ::testing::HasSubstr;

std::string Fixture(const std::string& c) { return std::string(VGRASP_FIXTURE_DIR) + "/" + c; }

std::string LoadError(const std::vector<std::string>& dirs) {
  Registry reg;
  for (const auto& d : dirs) reg.AddSearchPath(d);
  try {
    reg.Load();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kPlugin);
    return e.what();
  }
  return "";
}

TEST(Registry, LoadsAndCreatesWithValidatedParameters) {
  Registry reg;
  reg.AddSearchPath(Fixture("good"));
  reg.Load();
  ASSERT_EQ(reg.plugins().size(), 1u);
  EXPECT_EQ(reg.plugins()[0].name, "fixture_good");
  EXPECT_EQ(reg.plugins()[0].version, "1.2.3");
  EXPECT_EQ(reg.plugins()[0].abi_version, VGRASP_PLUGIN_ABI_VERSION);
  auto det = reg.Create<FeatureDetector>("fixture_detector", ParseYaml("u: 7\n"));
  ASSERT_TRUE(det);
  const Features f = det->Detect(Image(4, 4, 1), nullptr);
  ASSERT_EQ(f.blobs.size(), 1u);
  EXPECT_EQ(f.blobs[0].centroid, Eigen::Vector2d(7, 2.5));  // v from the schema default
  EXPECT_EQ(det->component_name(), "feature_detector/fixture_detector");
  EXPECT_THAT(det->plugin_file(), HasSubstr("fixture_good.so"));
}

TEST(Registry, UnknownComponentListsAvailableOnes) {
  Registry reg;
  reg.AddSearchPath(Fixture("good"));
  reg.Load();
  try {
    reg.Create<FeatureDetector>("color_blobs");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kPlugin);
    EXPECT_THAT(e.what(), HasSubstr("unknown feature_detector 'color_blobs'"));
    EXPECT_THAT(e.what(), HasSubstr("available: fixture_detector, fixture_throws"));
  }
}

TEST(Registry, UnknownParameterNamesValidOnes) {
  Registry reg;
  reg.AddSearchPath(Fixture("good"));
  reg.Load();
  try {
    reg.Create<FeatureDetector>("fixture_detector", ParseYaml("w: 1\n", "params.yaml"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kConfig);
    EXPECT_THAT(e.what(), HasSubstr("params.yaml:1"));
    EXPECT_THAT(e.what(), HasSubstr("unknown parameter 'w'; valid parameters: u, v"));
  }
}

TEST(Registry, AbiMismatchGivesBothVersions) {
  const std::string msg = LoadError({Fixture("abi")});
  EXPECT_THAT(msg, HasSubstr("fixture_abi.so"));
  EXPECT_THAT(msg, HasSubstr("plugin ABI version " + std::to_string(VGRASP_PLUGIN_ABI_VERSION + 41)));
  EXPECT_THAT(msg, HasSubstr("this vgrasp's ABI version " + std::to_string(VGRASP_PLUGIN_ABI_VERSION)));
}

TEST(Registry, DuplicateNamesGiveBothFiles) {
  const std::string msg = LoadError({Fixture("good"), Fixture("duplicate")});
  EXPECT_THAT(msg, HasSubstr("duplicate component feature_detector/fixture_detector"));
  EXPECT_THAT(msg, HasSubstr("fixture_good.so"));
  EXPECT_THAT(msg, HasSubstr("fixture_duplicate.so"));
}

TEST(Registry, SameFileThroughTwoPathsIsNotADuplicate) {
  Registry reg;
  reg.AddSearchPath(Fixture("good"));
  reg.AddSearchPath(Fixture("good") + "/.");
  EXPECT_NO_THROW(reg.Load());
  EXPECT_EQ(reg.plugins().size(), 1u);
}

TEST(Registry, LibraryThatFailsToLoadGivesDlerror) {
  const std::string msg = LoadError({Fixture("missing_symbol")});
  EXPECT_THAT(msg, HasSubstr("fixture_missing_symbol.so"));
  EXPECT_THAT(msg, HasSubstr("cannot load plugin library"));
  EXPECT_THAT(msg, HasSubstr("undefined symbol: vgrasp_fixture_symbol_that_does_not_exist"));
}

// A stray file that is not a plugin must not stop every command (issue 14): it is
// skipped with a warning, and never dlopen'ed (its constructors never run).
std::vector<std::string> LoadWarnings(const std::string& dir) {
  Registry reg;
  reg.AddSearchPath(dir);
  EXPECT_NO_THROW(reg.Load());
  EXPECT_TRUE(reg.plugins().empty());
  return reg.warnings();
}

TEST(Registry, CorruptFileIsSkippedWithAWarning) {
  testing::TempDir dir;
  std::ofstream(dir / "garbage.so") << std::string(4096, 'x');
  const auto w = LoadWarnings(dir.path().string());
  ASSERT_EQ(w.size(), 1u);
  EXPECT_THAT(w[0], HasSubstr("garbage.so"));
  EXPECT_THAT(w[0], HasSubstr("not a vgrasp plugin (not an ELF file)"));
}

TEST(Registry, TruncatedElfIsSkippedWithoutReadingPastItsEnd) {
  testing::TempDir dir;
  std::ifstream in(Fixture("good") + "/fixture_good.so", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  for (size_t cut : {size_t{20}, size_t{64}, size_t{200}, bytes.size() / 2}) {
    std::ofstream(dir / ("cut" + std::to_string(cut) + ".so"), std::ios::binary) << bytes.substr(0, cut);
  }
  const auto w = LoadWarnings(dir.path().string());
  EXPECT_EQ(w.size(), 4u);
}

TEST(Registry, LibraryWithoutEntryPointIsSkippedWithAWarning) {
  const auto w = LoadWarnings(Fixture("no_entry"));
  ASSERT_EQ(w.size(), 1u);
  EXPECT_THAT(w[0], HasSubstr("fixture_no_entry.so"));
  EXPECT_THAT(w[0], HasSubstr("not a vgrasp plugin (no 'vgrasp_plugin_entry' symbol)"));
}

TEST(Registry, LibFilesAreNotPlugins) {
  testing::TempDir dir;
  std::filesystem::copy_file(Fixture("good") + "/fixture_good.so", dir / "libfixture_good.so");
  const auto w = LoadWarnings(dir.path().string());
  ASSERT_EQ(w.size(), 1u);
  EXPECT_THAT(w[0], HasSubstr("not named like a vgrasp plugin"));
  EXPECT_TRUE(IsPluginFileName("stages.so"));
  EXPECT_FALSE(IsPluginFileName("libstages.so"));
  EXPECT_FALSE(IsPluginFileName(".so"));
  EXPECT_FALSE(IsPluginFileName("stages.so.1"));
}

TEST(Registry, WorldWritablePluginsAndFoldersAreRefused) {
  testing::TempDir dir;
  const auto plugin = dir / "fixture_good.so";
  std::filesystem::copy_file(Fixture("good") + "/fixture_good.so", plugin);
  std::filesystem::permissions(plugin, std::filesystem::perms::others_write,
                               std::filesystem::perm_options::add);
  std::string msg = LoadError({dir.path().string()});
  EXPECT_THAT(msg, HasSubstr("fixture_good.so"));
  EXPECT_THAT(msg, HasSubstr("writable by every user"));
  std::filesystem::permissions(plugin, std::filesystem::perms::others_write,
                               std::filesystem::perm_options::remove);
  std::filesystem::permissions(dir.path(), std::filesystem::perms::others_write,
                               std::filesystem::perm_options::add);
  msg = LoadError({dir.path().string()});
  EXPECT_THAT(msg, HasSubstr("plugin folder is writable by every user"));
}

TEST(Registry, RelativeFoldersInTheEnvironmentAreIgnored) {
  ::setenv("VGRASP_PLUGIN_PATH", (".:" + Fixture("good")).c_str(), 1);
  Registry reg;
  reg.AddDefaultSearchPaths();
  ::unsetenv("VGRASP_PLUGIN_PATH");
  const auto& paths = reg.search_paths();
  EXPECT_EQ(std::count(paths.begin(), paths.end(), "."), 0);
  EXPECT_EQ(std::count(paths.begin(), paths.end(), Fixture("good")), 1);
  ASSERT_FALSE(reg.warnings().empty());
  EXPECT_THAT(reg.warnings()[0], HasSubstr("ignoring the relative folder '.'"));
}

TEST(Registry, ProblemsFromSeveralFilesAreReportedTogether) {
  Registry reg;
  reg.AddSearchPath(Fixture("abi"));
  reg.AddSearchPath(Fixture("missing_symbol"));
  try {
    reg.Load();
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.problems().size(), 2u);
  }
}

TEST(Registry, FactoryThatThrowsNamesKindNameAndMessage) {
  Registry reg;
  reg.AddSearchPath(Fixture("good"));
  reg.Load();
  try {
    reg.Create<FeatureDetector>("fixture_throws");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kPlugin);
    EXPECT_THAT(e.what(), HasSubstr("feature_detector/fixture_throws"));
    EXPECT_THAT(e.what(), HasSubstr("failed to create: lens cap is on"));
  }
}

TEST(Registry, MissingFolderIsNotAnError) {
  Registry reg;
  reg.AddSearchPath("/nonexistent/vgrasp/plugins");
  EXPECT_NO_THROW(reg.Load());
  EXPECT_TRUE(reg.plugins().empty());
}

TEST(Registry, EnvironmentPathIsSearched) {
  setenv("VGRASP_PLUGIN_PATH", (Fixture("abi") + ":" + Fixture("good")).c_str(), 1);
  Registry reg;
  reg.AddDefaultSearchPaths();
  unsetenv("VGRASP_PLUGIN_PATH");
  ASSERT_GE(reg.search_paths().size(), 3u);
  EXPECT_EQ(reg.search_paths()[0], Fixture("abi"));
  EXPECT_EQ(reg.search_paths()[1], Fixture("good"));
}

}  // namespace
}  // namespace vgrasp
