#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include "vgrasp/io/yaml.h"
#include "vgrasp/plugin/param_schema.h"

namespace vgrasp {
namespace {

using ::testing::HasSubstr;

ParamSchema Schema() {
  ParamSchema s;
  s.Number("gain", 0.5, "P gain (1/s)")
      .Integer("retries", 3, "bounded retries")
      .String("color", "red", "mark colour", {"red", "green"})
      .NumberList("size_mm", {100, 100}, "width, height (mm)")
      .Required("camera", ParamType::kString, "which camera");
  return s;
}

TEST(ParamSchema, FillsDefaults) {
  const Value p = Schema().Validate(ParseYaml("camera: head_left\n"), "stage_controller/x");
  EXPECT_DOUBLE_EQ(p.At("gain").AsDouble(), 0.5);
  EXPECT_EQ(p.At("retries").AsInt(), 3);
  EXPECT_EQ(p.At("color").AsString(), "red");
  EXPECT_EQ(p.At("size_mm").AsDoubleList(), (std::vector<double>{100, 100}));
}

TEST(ParamSchema, UnknownKeyNamesItAndTheValidOnes) {
  try {
    Schema().Validate(ParseYaml("camera: a\ngian: 2\n", "s.yaml"), "stage_controller/approach");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kConfig);
    EXPECT_THAT(e.what(), HasSubstr("s.yaml:2"));
    EXPECT_THAT(e.what(), HasSubstr("unknown parameter 'gian'"));
    EXPECT_THAT(e.what(), HasSubstr("valid parameters: gain, retries, color, size_mm, camera"));
  }
}

TEST(ParamSchema, ReportsEveryProblemAtOnce) {
  try {
    Schema().Validate(ParseYaml("gain: fast\ncolor: blue\nretries: 1.5\n"), "x");
    FAIL();
  } catch (const Error& e) {
    ASSERT_EQ(e.problems().size(), 4u) << e.what();
    EXPECT_THAT(e.what(), HasSubstr("'gain' must be a number, found string"));
    EXPECT_THAT(e.what(), HasSubstr("choose one of: red, green"));
    EXPECT_THAT(e.what(), HasSubstr("'retries' must be an integer"));
    EXPECT_THAT(e.what(), HasSubstr("missing required parameter 'camera'"));
  }
}

TEST(ParamSchema, IntegersAreNumbers) {
  const Value p = Schema().Validate(ParseYaml("camera: a\ngain: 2\n"), "x");
  EXPECT_DOUBLE_EQ(p.At("gain").AsDouble(), 2.0);
}

}  // namespace
}  // namespace vgrasp
