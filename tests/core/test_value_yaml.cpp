#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <fstream>

#include "test_util.h"
#include "vgrasp/io/resources.h"
#include "vgrasp/io/yaml.h"
#include "vgrasp/math/rotation.h"

namespace vgrasp {
namespace {

using ::testing::HasSubstr;

TEST(Yaml, ScalarsKeepTheirTypes) {
  const Value v = ParseYaml("a: 1\nb: 2.5\nc: true\nd: hello\ne: '12'\nf: ~\ng: 1e-7\n");
  EXPECT_TRUE(v.At("a").IsInt());
  EXPECT_EQ(v.At("a").AsInt(), 1);
  EXPECT_DOUBLE_EQ(v.At("b").AsDouble(), 2.5);
  EXPECT_TRUE(v.At("c").AsBool());
  EXPECT_EQ(v.At("d").AsString(), "hello");
  EXPECT_TRUE(v.At("e").IsString()) << "quoted numbers stay strings";
  EXPECT_TRUE(v.At("f").IsNull());
  EXPECT_DOUBLE_EQ(v.At("g").AsDouble(), 1e-7);
}

TEST(Yaml, ErrorsNameFileLineAndKey) {
  const Value v = ParseYaml("left:\n  kx: abc\n", "rig.yaml");
  try {
    v.At("left").At("kx").AsDouble();
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kConfig);
    EXPECT_THAT(e.what(), HasSubstr("rig.yaml:2"));
    EXPECT_THAT(e.what(), HasSubstr("left.kx"));
    EXPECT_THAT(e.what(), HasSubstr("expected a number"));
  }
  try {
    v.At("left").At("ky");
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("left.ky: missing required key"));
  }
}

TEST(Yaml, SyntaxErrorHasLine) {
  try {
    ParseYaml("a: [1, 2\nb: 3\n", "broken.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kConfig);
    EXPECT_THAT(e.what(), HasSubstr("broken.yaml:"));
    EXPECT_THAT(e.what(), HasSubstr("YAML syntax error"));
  }
}

TEST(Yaml, DuplicateKeyIsAnError) {
  EXPECT_THROW(ParseYaml("a: 1\na: 2\n"), Error);
}

TEST(Yaml, RoundTripPreservesValuesExactly) {
  Value v = Value::Map();
  v.Set("pi", Value(M_PI));
  v.Set("tiny", Value(4.2180e-7));
  v.Set("int", Value(42));
  v.Set("numeric_string", Value("123"));
  v.Set("flag", Value(false));
  v.Set("matrix", MatrixToValue(Eigen::Matrix4d::Identity()));
  const Value back = ParseYaml(ToYaml(v));
  EXPECT_EQ(back, v) << ToYaml(v);
  EXPECT_TRUE(back.At("numeric_string").IsString());
  EXPECT_DOUBLE_EQ(back.At("pi").AsDouble(), M_PI);
}

TEST(Yaml, JsonRoundTrip) {
  const Value v = ParseYaml("a: [1, 2.5, x]\nb: {c: true}\n");
  EXPECT_EQ(ParseJson(ToJson(v)), v);
  EXPECT_EQ(ToJson(v), R"({"a":[1,2.5,"x"],"b":{"c":true}})");
}

TEST(Yaml, NonFiniteNumbersAreRejectedWhereNumbersAreExpected) {
  const Value v = ParseYaml("x: .nan\ny: .inf\n", "d.yaml");
  EXPECT_THROW(v.At("x").AsDouble(), Error);
  EXPECT_THROW(v.At("y").AsDouble(), Error);
  EXPECT_TRUE(std::isnan(v.At("x").AsDoubleAllowNonFinite()));
}

TEST(TransformIo, ReadsFourByFourAndThreeByFour) {
  const Value v = ParseYaml(
      "a: [[1, 0, 0, 10], [0, 1, 0, 20], [0, 0, 1, 30], [0, 0, 0, 1]]\n"
      "b: [[0, -1, 0, 1], [1, 0, 0, 2], [0, 0, 1, 3]]\n");
  EXPECT_EQ(ReadTransform(v.At("a")).translation(), Eigen::Vector3d(10, 20, 30));
  const Transform b = ReadTransform(v.At("b"));
  EXPECT_LT((b.linear() - RotZ(M_PI / 2)).norm(), 1e-15);
}

TEST(TransformIo, RoundedRotationIsOrthonormalised) {
  // The chapter's T_right_left is printed with 4 digits.
  const Value v = ParseYaml(
      "T: [[0.9998, -0.0198, -0.0063, -93.4482], [0.0195, 0.9990, -0.0403, 1.4111],"
      " [0.0071, 0.0402, 0.9991, 125.7946], [0, 0, 0, 1]]\n");
  const Transform T = ReadTransform(v.At("T"));
  EXPECT_LT(OrthonormalityError(T.linear()), 1e-14);
  EXPECT_NEAR(T.translation().x(), -93.4482, 1e-12);
}

TEST(TransformIo, BadMatricesNameKeyLineAndProblem) {
  const Value v = ParseYaml(
      "not_rot: [[1, 0.1, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]\n"
      "bad_bottom: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 1]]\n"
      "short_row: [[1, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]\n"
      "nan: [[1, 0, 0, .nan], [0, 1, 0, 0], [0, 0, 1, 0]]\n",
      "m.yaml");
  auto message = [&](const char* key) {
    try {
      ReadTransform(v.At(key));
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message("not_rot"), HasSubstr("m.yaml:1: not_rot: rotation part is not orthonormal"));
  EXPECT_THAT(message("bad_bottom"), HasSubstr("bottom row"));
  EXPECT_THAT(message("short_row"), HasSubstr("m.yaml:3"));
  EXPECT_THAT(message("nan"), HasSubstr("finite"));
}

TEST(SaveTextFile, RefusesToOverwriteWithoutForce) {
  testing::TempDir dir;
  const std::string path = dir / "out.yaml";
  SaveTextFile(path, "a: 1\n", false);
  try {
    SaveTextFile(path, "a: 2\n", false);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kOutputExists);
    EXPECT_THAT(e.what(), HasSubstr("--force"));
  }
  EXPECT_EQ(LoadYamlFile(path).At("a").AsInt(), 1);
  SaveTextFile(path, "a: 3\n", true);
  EXPECT_EQ(LoadYamlFile(path).At("a").AsInt(), 3);
}

TEST(Resources, DefaultRigIsEmbedded) {
  const Value rig = LoadDocument("chapter2007", "rigs");
  EXPECT_DOUBLE_EQ(rig.At("left").At("kx").AsDouble(), 1082.3);
  EXPECT_THAT(rig.where().file, HasSubstr("<embedded>/rigs/chapter2007.yaml"));
  try {
    LoadDocument("no_such_rig", "rigs");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kBadInput);
    EXPECT_THAT(e.what(), HasSubstr("rigs/chapter2007.yaml"));  // lists what exists
  }
}

TEST(Resources, MissingFileIsBadInput) {
  try {
    LoadYamlFile("/nonexistent/x.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kBadInput);
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/x.yaml"));
  }
}

}  // namespace
}  // namespace vgrasp
