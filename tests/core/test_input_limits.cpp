// Hostile documents: every reader stops at a budget with a named error instead of
// overflowing the stack or memory (issue 14's "billion laughs", 30 000-deep JSON,
// 1e400), and atomic writes never follow a planted link or leave files behind.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "vgrasp/io/yaml.h"

namespace vgrasp {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

Error ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "no error";
  return Error(ExitCode::kSuccess, "none");
}

TEST(InputLimits, DeepJsonIsANamedErrorNotAStackOverflow) {
  const std::string deep = std::string(30000, '[') + std::string(30000, ']');
  const Error e = ErrorOf([&] { ParseJson(deep, "deep.json"); });
  EXPECT_EQ(e.code(), ExitCode::kBadInput);
  EXPECT_THAT(e.what(), HasSubstr("deep.json"));
  EXPECT_THAT(e.what(), HasSubstr("nested too deeply"));
}

TEST(InputLimits, JsonAtTheDepthLimitStillReads) {
  const int d = kMaxDocumentDepth - 1;
  const Value v = ParseJson(std::string(d, '[') + "1" + std::string(d, ']'));
  EXPECT_TRUE(v.IsList());
}

TEST(InputLimits, DeepYamlIsANamedError) {
  std::string deep;
  for (int i = 0; i < 1000; ++i) deep += "[";
  for (int i = 0; i < 1000; ++i) deep += "]";
  const Error e = ErrorOf([&] { ParseYaml(deep, "deep.yaml"); });
  EXPECT_TRUE(e.code() == ExitCode::kBadInput || e.code() == ExitCode::kConfig);
  EXPECT_THAT(e.what(), HasSubstr("deep.yaml"));
}

TEST(InputLimits, NestedAliasesStopAtTheNodeBudget) {
  // Nine levels of nine-fold aliases: 9^9 ≈ 387 M values if expanded.
  std::string yaml = "a0: &a0 [x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 9; ++i) {
    const std::string p = "*a" + std::to_string(i - 1);
    yaml += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [" + p + ", " + p + ", " + p + ", " +
            p + ", " + p + ", " + p + ", " + p + ", " + p + ", " + p + "]\n";
  }
  const Error e = ErrorOf([&] { ParseYaml(yaml, "laughs.yaml"); });
  EXPECT_EQ(e.code(), ExitCode::kBadInput);
  EXPECT_THAT(e.what(), HasSubstr("laughs.yaml"));
  EXPECT_THAT(e.what(), HasSubstr("document too large"));
}

TEST(InputLimits, NumbersBeyondADoubleAreNamed) {
  const Error y = ErrorOf([] { ParseYaml("a:\n  gain: 1e400\n", "s.yaml"); });
  EXPECT_EQ(y.code(), ExitCode::kConfig);
  EXPECT_THAT(y.what(), HasSubstr("s.yaml:2"));
  EXPECT_THAT(y.what(), HasSubstr("a.gain"));
  EXPECT_THAT(y.what(), HasSubstr("out of the range of a double"));
  const Error j = ErrorOf([] { ParseJson("{\"gain\": 1e400}", "r.json"); });
  EXPECT_EQ(j.code(), ExitCode::kBadInput);
  EXPECT_THAT(j.what(), HasSubstr("r.json"));
  // Underflow is an ordinary (tiny) number.
  EXPECT_EQ(ParseYaml("a: 1e-400\n").At("a").AsDouble(), 0.0);
}

class AtomicWrite : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("vgrasp_atomic_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::vector<std::string> Files() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }
  fs::path dir_;
};

TEST_F(AtomicWrite, APlantedTmpSymlinkIsNeverFollowed) {
  const fs::path victim = dir_ / "victim.txt";
  std::ofstream(victim) << "precious";
  fs::create_symlink(victim, dir_ / "out.yaml.tmp");
  SaveTextFile((dir_ / "out.yaml").string(), "a: 1\n", false);
  std::ifstream in(victim);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(text, "precious");
  EXPECT_EQ(Files(), (std::vector<std::string>{"out.yaml", "out.yaml.tmp", "victim.txt"}));
}

TEST_F(AtomicWrite, AFolderAsTargetIsRefusedAndLeavesNothing) {
  fs::create_directories(dir_ / "out");
  const Error e = ErrorOf([&] { SaveTextFile((dir_ / "out").string(), "x", true); });
  EXPECT_EQ(e.code(), ExitCode::kBadInput);
  EXPECT_THAT(e.what(), HasSubstr("is a folder"));
  EXPECT_EQ(Files(), (std::vector<std::string>{"out"}));
}

TEST_F(AtomicWrite, ExistingFileNeedsForceAndIsReplacedWhole) {
  const std::string path = (dir_ / "a.yaml").string();
  SaveTextFile(path, "one\n", false);
  const Error e = ErrorOf([&] { SaveTextFile(path, "two\n", false); });
  EXPECT_EQ(e.code(), ExitCode::kOutputExists);
  SaveTextFile(path, "two\n", true);
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(text, "two\n");
  EXPECT_EQ(Files(), (std::vector<std::string>{"a.yaml"}));  // no temporary left
}

}  // namespace
}  // namespace vgrasp
