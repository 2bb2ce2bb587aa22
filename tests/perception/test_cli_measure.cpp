// `vgrasp measure rectangle|marks` end to end on synthetic images written to a
// temp folder (test fixtures rendered with the chapter rig's lens, which the
// embedded rig chapter2007 describes), including every documented exit.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <fstream>
#include <sstream>

#include "perception_fixtures.h"
#include "test_util.h"
#include "vgrasp/io/yaml.h"
#include "vgrasp/math/rotation.h"

namespace vgrasp {
namespace {

using namespace vgrasp::testing;

class MeasureCli : public ::testing::Test {
 protected:
  void SetUp() override {
    left_ = ChapterLeft();
    right_ = ChapterRight();
    T_rl_ = ChapterTRightLeft();
    truth_ = MarkPose(900, RadFromDeg(25), RadFromDeg(30), RadFromDeg(5), {20, -10});
    WritePair("L.png", "R.png", {truth_});
  }
  void WritePair(const std::string& l, const std::string& r, const std::vector<Transform>& marks,
                 std::optional<int> occlude_corner = std::nullopt) {
    SceneSpec sl, sr;
    for (const Transform& T : marks) {
      MarkSpec m;
      m.T_cam_rect = T;
      sl.marks.push_back(m);
      m.T_cam_rect = T_rl_ * T;
      sr.marks.push_back(m);
    }
    sr.seed = 9;
    if (occlude_corner && !marks.empty()) {
      const auto c = TrueCorners(*left_, marks[0], 100, 100);
      sl.occluder_at = cv::Point2d(c[*occlude_corner].x(), c[*occlude_corner].y());
    }
    cv::imwrite(dir_ / l, RenderMarkScene(*left_, sl));
    cv::imwrite(dir_ / r, RenderMarkScene(*right_, sr));
  }
  std::string Q(const std::string& name) { return "'" + (dir_ / name) + "'"; }
  Transform ParsePose(const std::string& json_line) {
    return ReadTransform(ParseJson(json_line).At("T_left_rect"), 1e-6);
  }

  TempDir dir_;
  std::unique_ptr<CameraModel> left_, right_;
  Transform T_rl_, truth_;
};

TEST_F(MeasureCli, StereoPairJson) {
  const CliResult r = RunCli("measure rectangle --left " + Q("L.png") + " --right " + Q("R.png") + " --size 100x100 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Value v = ParseJson(r.out);
  EXPECT_EQ(v.At("estimator").AsString(), "shape_ml_stereo");
  EXPECT_EQ(v.At("T_left_rect").size(), 4u);
  const PoseDifference d = CompareRectanglePoses(truth_, ParsePose(r.out), 100, 100);
  // Stereo, detector corners ~0.1 px: the CRB at 0.1 px is ~0.1° / 0.4 mm here;
  // 0.5° / 2 mm is a 5x margin and still catches any convention slip.
  EXPECT_LT(d.rotation_rad, RadFromDeg(0.5));
  EXPECT_LT(d.translation_mm, 2.0);
  EXPECT_EQ(v.At("corners").At("right").size(), 4u);
  EXPECT_EQ(v.At("residuals_px").size(), 8u);
}

TEST_F(MeasureCli, MonocularTextAndCornersMode) {
  CliResult r = RunCli("measure rectangle --left " + Q("L.png") + " --size 100x100");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("T_left_rect (mm), estimator shape_ml:"), std::string::npos) << r.out;
  // Exact corners skip detection and give the exact pose.
  const auto c = TrueCorners(*left_, truth_, 140, 100);
  std::ostringstream cs;
  cs.precision(17);
  for (int i = 0; i < 4; ++i) cs << (i ? ";" : "") << c[i].x() << "," << c[i].y();
  r = RunCli("measure rectangle --corners '" + cs.str() + "' --size 140x100 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const PoseDifference d = ComparePoses(truth_, ParsePose(r.out));
  EXPECT_LT(d.rotation_rad, 1e-6);  // the rig's radial2 vs the test fixture's: same equations
  EXPECT_LT(d.translation_mm, 1e-4);
}

TEST_F(MeasureCli, NoMarkExitsNotFoundNamingTheFile) {
  WritePair("L0.png", "R0.png", {});
  const CliResult r = RunCli("measure rectangle --left " + Q("L0.png") + " --right " + Q("R0.png"));
  EXPECT_EQ(r.exit_code, 5);
  EXPECT_NE(r.err.find("L0.png"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no red rectangle mark found"), std::string::npos) << r.err;
}

TEST_F(MeasureCli, TwoMarksExitNotFoundUnlessPickLargest) {
  WritePair("L2.png", "R2.png", {MarkPose(900, 0.2, 0, 0, {-120, 0}), MarkPose(1300, 0.2, 0, 0, {200, 40})});
  CliResult r = RunCli("measure rectangle --left " + Q("L2.png") + " --right " + Q("R2.png"));
  EXPECT_EQ(r.exit_code, 5);
  EXPECT_NE(r.err.find("2 red rectangle marks found"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("L2.png"), std::string::npos) << r.err;
  r = RunCli("measure rectangle --left " + Q("L2.png") + " --right " + Q("R2.png") + " --pick largest --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_LT(CompareRectanglePoses(MarkPose(900, 0.2, 0, 0, {-120, 0}), ParsePose(r.out), 100, 100).translation_mm, 3);
}

TEST_F(MeasureCli, OccludedCornerIsMeasuredAndFlagged) {
  WritePair("Lo.png", "Ro.png", {truth_}, 1);
  const CliResult r = RunCli("measure rectangle --left " + Q("Lo.png") + " --right " + Q("Ro.png") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Value v = ParseJson(r.out);
  bool flagged = false;
  for (const auto& f : v.At("flags").items()) flagged = flagged || f.AsString() == "occluded_corner";
  EXPECT_TRUE(flagged) << r.out;
  EXPECT_LT(CompareRectanglePoses(truth_, ParsePose(r.out), 100, 100).rotation_rad, RadFromDeg(0.5));
}

TEST_F(MeasureCli, BadInputsExitBadInputNamingTheFile) {
  // Wrong size for the rig.
  cv::imwrite(dir_ / "small.png", cv::Mat(240, 320, CV_8UC3, cv::Scalar(100, 100, 100)));
  CliResult r = RunCli("measure rectangle --left " + Q("small.png") + " --right " + Q("R.png"));
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_NE(r.err.find("small.png"), std::string::npos);
  EXPECT_NE(r.err.find("320x240 but the rig's left camera is 768x576"), std::string::npos) << r.err;
  // Missing.
  r = RunCli("measure rectangle --left " + Q("L.png") + " --right " + Q("nope.png"));
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_NE(r.err.find("nope.png"), std::string::npos);
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
  // Unreadable.
  std::ofstream(dir_ / "text.png") << "not an image";
  r = RunCli("measure rectangle --left " + Q("text.png"));
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_NE(r.err.find("cannot be read"), std::string::npos) << r.err;
  // Identical left and right.
  r = RunCli("measure rectangle --left " + Q("L.png") + " --right " + Q("L.png"));
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_NE(r.err.find("identical"), std::string::npos) << r.err;
  // Pairs list that cannot be read.
  r = RunCli("measure rectangle --pairs " + Q("missing.txt"));
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_NE(r.err.find("missing.txt"), std::string::npos) << r.err;
}

TEST_F(MeasureCli, MalformedOptionsAreUsageErrors) {
  CliResult r = RunCli("measure rectangle --left " + Q("L.png") + " --size 100");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--size must be WIDTHxHEIGHT"), std::string::npos) << r.err;
  r = RunCli("measure rectangle --corners '1,2;3,4;5,6'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--corners must be four corners"), std::string::npos) << r.err;
  r = RunCli("measure rectangle --size 100x100");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("give --left"), std::string::npos) << r.err;
  r = RunCli("measure rectangle --corners '1,2;3,4;5,6;7,8' --left " + Q("L.png"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--corners replaces detection"), std::string::npos) << r.err;
  r = RunCli("measure rectangle --right-corners '1,2;3,4;5,6;7,8' --left " + Q("L.png"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--right-corners needs --corners"), std::string::npos) << r.err;
}

TEST_F(MeasureCli, DegenerateCornersExitDegenerate) {
  const CliResult r = RunCli("measure rectangle --corners '100,100;200,100;300,100;400,100'");
  EXPECT_EQ(r.exit_code, 8) << r.err;
  EXPECT_NE(r.err.find("gave no pose"), std::string::npos) << r.err;
}

TEST_F(MeasureCli, BatchPairsOneJsonLineEachPlusSummary) {
  WritePair("L0.png", "R0.png", {});
  std::ofstream(dir_ / "pairs.txt") << "# left right\nL.png R.png\n\nL0.png R0.png\n" << (dir_ / "L.png") << " R.png\n";
  const CliResult r = RunCli("measure rectangle --pairs " + Q("pairs.txt"));
  EXPECT_EQ(r.exit_code, 5) << r.err;  // the first failure's code
  std::istringstream lines(r.out);
  std::vector<Value> v;
  std::string line;
  while (std::getline(lines, line)) v.push_back(ParseJson(line));
  ASSERT_EQ(v.size(), 4u) << r.out;
  EXPECT_TRUE(v[0].Has("T_left_rect"));
  EXPECT_TRUE(v[0].Has("detect_us"));
  EXPECT_TRUE(v[0].Has("estimate_us"));
  EXPECT_DOUBLE_EQ(v[0].At("compute_us").AsDouble(), v[0].At("detect_us").AsDouble() + v[0].At("estimate_us").AsDouble());
  EXPECT_TRUE(v[1].Has("error"));
  EXPECT_EQ(v[1].At("exit_code").AsInt(), 5);
  EXPECT_TRUE(v[2].Has("T_left_rect"));
  const Value& s = v[3].At("summary");
  EXPECT_EQ(s.At("pairs").AsInt(), 3);
  EXPECT_EQ(s.At("found").AsInt(), 2);
  EXPECT_EQ(s.At("failed").AsInt(), 1);
  std::ofstream(dir_ / "empty.txt") << "# nothing\n\n";
  const CliResult e = RunCli("measure rectangle --pairs " + Q("empty.txt"));
  EXPECT_EQ(e.exit_code, 4);
  EXPECT_NE(e.err.find("has no pairs"), std::string::npos) << e.err;
  std::ofstream(dir_ / "bad.txt") << "onlyone.png\n";
  const CliResult b = RunCli("measure rectangle --pairs " + Q("bad.txt"));
  EXPECT_EQ(b.exit_code, 4);
  EXPECT_NE(b.err.find("bad.txt:1"), std::string::npos) << b.err;
}

TEST_F(MeasureCli, BenchTimesEveryPairAfterDecodingThem) {
  std::ofstream(dir_ / "pairs.txt") << "L.png R.png\nL.png R.png\n";
  CliResult r = RunCli("measure rectangle --pairs " + Q("pairs.txt") + " --bench --repeat 3 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Value b = ParseJson(r.out).At("bench");
  EXPECT_EQ(b.At("pairs").AsInt(), 2);
  EXPECT_EQ(b.At("failed").AsInt(), 0);
  EXPECT_EQ(b.At("estimator").AsString(), "shape_ml_stereo");
  const double detect = b.At("detect").At("mean_us").AsDouble(), estimate = b.At("estimate").At("mean_us").AsDouble();
  EXPECT_GT(detect, 0);
  EXPECT_GT(estimate, 0);
  EXPECT_NEAR(b.At("compute").At("mean_us").AsDouble(), detect + estimate, 1e-6 * (detect + estimate));
  EXPECT_NEAR(b.At("pairs_per_s").AsDouble(), 1e6 / (detect + estimate), 1e-6 * b.At("pairs_per_s").AsDouble());
  r = RunCli("measure rectangle --pairs " + Q("pairs.txt") + " --bench");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("| compute (detect + estimate) |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("pairs/s"), std::string::npos) << r.out;
  r = RunCli("measure rectangle --left " + Q("L.png") + " --bench");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--bench needs --pairs"), std::string::npos) << r.err;
}

TEST_F(MeasureCli, MarksPrintsBlobFeatures) {
  cv::Mat img(480, 640, CV_8UC3, cv::Scalar(150, 150, 140));
  cv::ellipse(img, cv::Point(320, 240), cv::Size(50, 20), 20, 0, 360, cv::Scalar(40, 170, 40), cv::FILLED);
  cv::imwrite(dir_ / "g.png", img);
  CliResult r = RunCli("measure marks --image " + Q("g.png") + " --color green --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Value v = ParseJson(r.out);
  ASSERT_EQ(v.At("blobs").size(), 1u);
  EXPECT_NEAR(v.At("blobs")[0].At("u").AsDouble(), 320, 0.1);
  EXPECT_NEAR(v.At("blobs")[0].At("angle_rad").AsDouble(), RadFromDeg(20), RadFromDeg(1));
  r = RunCli("measure marks --image " + Q("g.png") + " --color blue");
  EXPECT_EQ(r.exit_code, 5);
  EXPECT_NE(r.err.find("g.png"), std::string::npos);
  EXPECT_NE(r.err.find("no blue region"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace vgrasp
