// Head-eye inputs that are finite but absurd, or whose names overflow, are named
// errors (issue 14): 1e306 m passes a finite check in metres but is infinite in
// mm; a 10-digit file index does not fit an int.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "test_util.h"
#include "vgrasp/calib/head_eye_dataset.h"
#include "vgrasp/io/yaml.h"

namespace vgrasp {
namespace {

using ::testing::HasSubstr;

std::string Dataset(const std::string& units, const std::string& tx) {
  const std::string I = "[[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]";
  const std::string T = "[[1, 0, 0, " + tx + "], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]";
  return "units: " + units + "\nsamples:\n  - T_base_head: " + I + "\n    T_cam_pattern: " + I +
         "\n  - T_base_head: " + T + "\n    T_cam_pattern: " + I + "\n";
}

std::string ErrorOf(const std::string& text) {
  try {
    HeadEyeDatasetFromValue(ParseYaml(text, "ds.yaml"), "ds.yaml");
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kBadInput);
    return e.what();
  }
  return "";
}

TEST(HeadEyeDatasetLimits, TranslationsArePlausibleAfterConversionToMillimetres) {
  EXPECT_THAT(ErrorOf(Dataset("m", "1e306")), HasSubstr("T_base_head: translation of inf mm"));
  EXPECT_THAT(ErrorOf(Dataset("m", "1e297")), HasSubstr("not plausible"));
  EXPECT_THAT(ErrorOf(Dataset("m", "1e297")), HasSubstr("samples[1]"));
  EXPECT_THAT(ErrorOf(Dataset("mm", "2e7")), HasSubstr("not plausible"));
  EXPECT_EQ(ErrorOf(Dataset("m", "1.5")), "");  // 1.5 m: fine
}

TEST(HeadEyeDatasetLimits, AFileIndexBeyondAnIntIsNamed) {
  testing::TempDir dir;
  std::ofstream(dir / "cPo_1.yaml") << "x";
  EXPECT_EQ(FindVispPoseFiles(dir.path().string(), false).size(), 1u);
  std::ofstream(dir / "cPo_99999999999.yaml") << "x";
  try {
    FindVispPoseFiles(dir.path().string(), false);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kBadInput);
    EXPECT_THAT(e.what(), HasSubstr("cPo_99999999999.yaml"));
    EXPECT_THAT(e.what(), HasSubstr("out of range"));
  }
}

}  // namespace
}  // namespace vgrasp
