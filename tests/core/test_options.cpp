// Typed options: the schema is generated from the struct (so defaults agree by
// construction), and parsing rejects every bad value naming the key, before a
// component ever runs.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "vgrasp/io/yaml.h"
#include "vgrasp/plugin/options.h"

namespace vgrasp {
namespace {

using ::testing::HasSubstr;

struct DemoOptions {
  double gain = 0.6;
  std::optional<double> limit;
  int settle_cycles = 5;
  bool tilt = true;
  std::string color = "red";
  std::vector<double> size_mm = {100, 50};
  Eigen::Vector3d offset_mm = Eigen::Vector3d(1, 2, 3);
  ComponentChoice detector{"color_marks"};
  double lo = 0, hi = 1;
  template <class F>
  void Fields(F& f) {
    f.Number("gain", gain, "P gain (1/s)", Range::Positive());
    f.Number("limit", limit, "optional limit");
    f.Integer("settle_cycles", settle_cycles, "cycles", Range::AtLeast(1));
    f.Bool("tilt", tilt, "tilt loop");
    f.String("color", color, "mark colour", {"red", "green"});
    f.NumberList("size_mm", size_mm, "width, height (mm)", Range::Positive(), 2);
    f.Vector("offset_mm", offset_mm, "offset (mm)");
    f.Component("detector", detector, "blob detector");
    f.Number("lo", lo, "low end");
    f.Number("hi", hi, "high end");
  }
  void Check(OptionProblems& p) const {
    if (!(lo < hi)) p.Add("lo", "must be below hi");
  }
};

std::string ErrorOf(const std::string& yaml) {
  try {
    OptionsFromValue<DemoOptions>(ParseYaml(yaml, "s.yaml"), "stage_controller/demo");
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kConfig);
    return e.what();
  }
  return "";
}

TEST(Options, SchemaCarriesTheDeclaredDefaults) {
  const ParamSchema s = SchemaFor<DemoOptions>();
  EXPECT_DOUBLE_EQ(s.Find("gain")->default_value.AsDouble(), 0.6);
  EXPECT_TRUE(s.Find("limit")->default_value.IsNull());
  EXPECT_EQ(s.Find("settle_cycles")->default_value.AsInt(), 5);
  EXPECT_EQ(s.Find("size_mm")->list_size, 2);
  EXPECT_EQ(s.Find("offset_mm")->list_size, 3);
  EXPECT_EQ(s.Find("detector")->default_value.AsString(), "color_marks");
  ASSERT_NE(s.Find("detector_params"), nullptr);
  EXPECT_EQ(s.Find("gain")->range.Describe(), "> 0");
}

TEST(Options, AbsentKeysKeepDefaultsGivenKeysAreRead) {
  const DemoOptions o = OptionsFromValue<DemoOptions>(
      ParseYaml("gain: 2\nlimit: 7\nsettle_cycles: 9\ntilt: false\ncolor: green\n"
                "size_mm: [3, 4]\noffset_mm: [7, 8, 9]\ndetector: other\n"
                "detector_params: {k: 1}\n"),
      "x");
  EXPECT_DOUBLE_EQ(o.gain, 2);
  EXPECT_DOUBLE_EQ(*o.limit, 7);
  EXPECT_EQ(o.settle_cycles, 9);
  EXPECT_FALSE(o.tilt);
  EXPECT_EQ(o.color, "green");
  EXPECT_EQ(o.size_mm, (std::vector<double>{3, 4}));
  EXPECT_EQ(o.offset_mm, Eigen::Vector3d(7, 8, 9));
  EXPECT_EQ(o.detector.name, "other");
  EXPECT_EQ(o.detector.params.At("k").AsInt(), 1);
  const DemoOptions d = OptionsFromValue<DemoOptions>(Value::Map(), "x");
  EXPECT_DOUBLE_EQ(d.gain, 0.6);
  EXPECT_FALSE(d.limit.has_value());
  EXPECT_EQ(d.detector.name, "color_marks");
}

TEST(Options, EveryKindOfBadValueNamesTheKey) {
  EXPECT_THAT(ErrorOf("gain: .nan\n"), HasSubstr("parameter 'gain' must be a finite number"));
  EXPECT_THAT(ErrorOf("gain: .inf\n"), HasSubstr("'gain' must be a finite number"));
  EXPECT_THAT(ErrorOf("gain: -1\n"), HasSubstr("'gain' must be > 0, found -1"));
  EXPECT_THAT(ErrorOf("gain: fast\n"), HasSubstr("'gain' must be a number"));
  EXPECT_THAT(ErrorOf("gian: 1\n"), HasSubstr("unknown parameter 'gian'"));
  EXPECT_THAT(ErrorOf("settle_cycles: 0\n"), HasSubstr("'settle_cycles' must be in [1, 2147483647], found 0"));
  EXPECT_THAT(ErrorOf("settle_cycles: 4294967297\n"), HasSubstr("'settle_cycles' must be in [1, 2147483647], found 4294967297"));
  EXPECT_THAT(ErrorOf("settle_cycles: 1.5\n"), HasSubstr("'settle_cycles' must be an integer"));
  EXPECT_THAT(ErrorOf("color: blue\n"), HasSubstr("choose one of: red, green"));
  EXPECT_THAT(ErrorOf("size_mm: [1]\n"), HasSubstr("'size_mm' must have 2 numbers, found 1"));
  EXPECT_THAT(ErrorOf("size_mm: [1, -2]\n"), HasSubstr("'size_mm' element 1 must be > 0"));
  EXPECT_THAT(ErrorOf("lo: 3\nhi: 2\n"), HasSubstr("parameter 'lo' must be below hi"));
  EXPECT_THAT(ErrorOf("gain: .nan\n"), HasSubstr("s.yaml:1"));
  EXPECT_THAT(ErrorOf("gain: .nan\n"), HasSubstr("stage_controller/demo"));
}

TEST(Options, AllProblemsAreReportedTogether) {
  const std::string e = ErrorOf("gain: -1\nsettle_cycles: 0\ncolor: blue\n");
  EXPECT_THAT(e, HasSubstr("'gain'"));
  EXPECT_THAT(e, HasSubstr("'settle_cycles'"));
  EXPECT_THAT(e, HasSubstr("'color'"));
}

}  // namespace
}  // namespace vgrasp
