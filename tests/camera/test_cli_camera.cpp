// `vgrasp camera ...` on the default rig, checked against an independent hand
// implementation of the chapter's eq. 5–6 (written here from the formulas, not
// from the plugin's code: the inverse of eq. 5 by fixed-point iteration).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "camera_test_util.h"
#include "test_util.h"
#include "vgrasp/io/yaml.h"

namespace vgrasp {
namespace {

using testing::RunCli;

struct HandCamera {
  double kx, ky, u0, v0, ku, kv;
  // eq. 6 gives the ideal pixel; eq. 5 maps real → ideal, so the real pixel is
  // the fixed point of  u = u0 + (u'' − u0)/(1 + ku r(u, v)²)  (a contraction
  // for the chapter's small ku·r²).
  Eigen::Vector2d Project(const Eigen::Vector3d& p) const {
    const double ui = kx * p.x() / p.z() + u0, vi = ky * p.y() / p.z() + v0;
    double u = ui, v = vi;
    for (int i = 0; i < 200; ++i) {
      const double r2 = (u - u0) * (u - u0) + (v - v0) * (v - v0);
      u = u0 + (ui - u0) / (1 + ku * r2);
      v = v0 + (vi - v0) / (1 + kv * r2);
    }
    return {u, v};
  }
  Eigen::Vector2d Correct(const Eigen::Vector2d& px) const {  // eq. 5
    const double r2 = (px.x() - u0) * (px.x() - u0) + (px.y() - v0) * (px.y() - v0);
    return {u0 + (px.x() - u0) * (1 + ku * r2), v0 + (px.y() - v0) * (1 + kv * r2)};
  }
};

const HandCamera kLeft{1082.3, 1067.8, 324.6, 248.3, 4.2180e-7, 3.6959e-7};
const HandCamera kRight{1252.2, 1242.3, 335.0, 292.0, 3.4849e-7, 3.6927e-7};

std::vector<Eigen::Vector3d> TestPoints() {
  std::vector<Eigen::Vector3d> pts;
  for (double x : {-300.0, -120.0, 0.0, 75.5, 260.0})
    for (double y : {-220.0, 0.0, 40.0, 230.0}) pts.emplace_back(x, y, 900 + 0.3 * x);
  return pts;
}

std::string PointsArg(const std::vector<Eigen::Vector3d>& pts) {
  std::string s;
  for (const auto& p : pts) {
    char buf[100];
    std::snprintf(buf, sizeof buf, "%s%.17g,%.17g,%.17g", s.empty() ? "" : ";", p.x(), p.y(), p.z());
    s += buf;
  }
  return s;
}

// 1e-6 px: the hand fixed point converges to ~1e-13 px after 200 iterations and
// JSON carries doubles at full precision, so any real disagreement shows.
TEST(CameraCli, ProjectMatchesHandWrittenEquations5And6) {
  const auto pts = TestPoints();
  for (const auto& [side, hand] : {std::pair{"left", kLeft}, std::pair{"right", kRight}}) {
    const auto r = RunCli(std::string("camera project --camera ") + side + " --json --points '" +
                          PointsArg(pts) + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const Value out = ParseJson(r.out);
    ASSERT_EQ(out.At("pixels").size(), pts.size());
    for (size_t i = 0; i < pts.size(); ++i) {
      const Eigen::Vector2d expected = hand.Project(pts[i]);
      // Self-check of the hand implementation: eq. 5 takes it back to eq. 6.
      const Eigen::Vector2d ideal = hand.Correct(expected);
      ASSERT_NEAR(ideal.x(), hand.kx * pts[i].x() / pts[i].z() + hand.u0, 1e-9);
      const Value& px = out.At("pixels")[i];
      EXPECT_NEAR(px[0].AsDouble(), expected.x(), 1e-6) << side << " point " << i;
      EXPECT_NEAR(px[1].AsDouble(), expected.y(), 1e-6) << side << " point " << i;
    }
  }
}

TEST(CameraCli, UnprojectIsEquation5ThenInverseOf6) {
  const auto r = RunCli("camera unproject --json --pixels '0,0;767,575;324.6,248.3;100.25,400'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Value out = ParseJson(r.out);
  const std::vector<Eigen::Vector2d> px = {{0, 0}, {767, 575}, {324.6, 248.3}, {100.25, 400}};
  ASSERT_EQ(out.At("rays").size(), px.size());
  for (size_t i = 0; i < px.size(); ++i) {
    const Eigen::Vector2d ideal = kLeft.Correct(px[i]);
    const Value& ray = out.At("rays")[i];
    EXPECT_NEAR(ray[0].AsDouble(), (ideal.x() - kLeft.u0) / kLeft.kx, 1e-12);
    EXPECT_NEAR(ray[1].AsDouble(), (ideal.y() - kLeft.v0) / kLeft.ky, 1e-12);
    EXPECT_EQ(ray[2].AsDouble(), 1.0);
  }
}

TEST(CameraCli, TextOutputAndBehindCamera) {
  const auto r = RunCli("camera project --points '0,0,1000;0,0,-5'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("324.6 248.3"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("behind the camera"), std::string::npos) << r.out;
  const auto j = RunCli("camera project --json --points '0,0,-5'");
  EXPECT_TRUE(ParseJson(j.out).At("pixels")[0].IsNull()) << j.out;
}

TEST(CameraCli, BadPointsAreAUsageError) {
  const auto r = RunCli("camera project --points '1,2,3;4,5'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--points: item 1 '4,5' is not 3 comma-separated finite numbers"), std::string::npos) << r.err;
  const auto q = RunCli("camera unproject --pixels 'a,b'");
  EXPECT_EQ(q.exit_code, 2);
  EXPECT_NE(q.err.find("--pixels: item 0 'a,b' is not 2"), std::string::npos) << q.err;
  const auto e = RunCli("camera project --points ' ; '");
  EXPECT_EQ(e.exit_code, 2);
  EXPECT_NE(e.err.find("--points: no values given"), std::string::npos) << e.err;
  // NaN and Inf parse as numbers but name no point (issue 14: exited 0 before).
  for (const char* bad : {"nan,0,1000", "0,inf,1000"}) {
    const auto n = RunCli(std::string("camera project --points '") + bad + "'");
    EXPECT_EQ(n.exit_code, 2) << bad;
    EXPECT_NE(n.err.find("finite numbers"), std::string::npos) << n.err;
  }
}

TEST(CameraCli, MalformedRigNamesKeyAndLine) {
  testing::TempDir tmp;
  const std::string path = tmp / "rig.yaml";
  std::ofstream(path) << "image_size: [768, 576]\nleft: {model: radial2, kx: 1}\nright: {model: radial2}\n"
                         "T_right_left: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]\n";
  const auto r = RunCli("camera project --rig " + path + " --points '0,0,1'");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("rig.yaml:2"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("missing required parameter 'ky'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("rig.yaml:3"), std::string::npos) << r.err;  // both cameras reported
}

TEST(CameraCli, UndistortRefusesWrongSizeAndExistingOutput) {
  testing::TempDir tmp;
  // A 10x10 PGM is the wrong size for the 768x576 default rig.
  const std::string small = tmp / "small.pgm";
  {
    std::ofstream f(small, std::ios::binary);
    f << "P5\n10 10\n255\n" << std::string(100, '\x80');
  }
  auto r = RunCli("camera undistort --image " + small + " --out " + (tmp / "o.png"));
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_NE(r.err.find("image is 10x10 but the left camera of the rig is 768x576"), std::string::npos) << r.err;
  const std::string deep = tmp / "deep.pgm";  // 16-bit
  {
    std::ofstream f(deep, std::ios::binary);
    f << "P5\n768 576\n65535\n" << std::string(768 * 576 * 2, '\x10');
  }
  r = RunCli("camera undistort --image " + deep + " --out " + (tmp / "o.png"));
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_NE(r.err.find("expected an 8-bit grey or colour image"), std::string::npos) << r.err;
  r = RunCli("camera undistort --image " + (tmp / "none.png") + " --out " + (tmp / "o.png"));
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_NE(r.err.find("cannot read image"), std::string::npos) << r.err;
  const std::string big = tmp / "big.pgm";
  {
    std::ofstream f(big, std::ios::binary);
    f << "P5\n768 576\n255\n" << std::string(768 * 576, '\x80');
  }
  r = RunCli("camera undistort --image " + big + " --out " + (tmp / "o.png"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunCli("camera undistort --image " + big + " --out " + (tmp / "o.png"));
  EXPECT_EQ(r.exit_code, 9);
  EXPECT_NE(r.err.find("use --force"), std::string::npos) << r.err;
  r = RunCli("camera undistort --force --image " + big + " --out " + (tmp / "o.png"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  r = RunCli("camera undistort --image " + big + " --out " + (tmp / "no_such_dir/o.png"));
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_NE(r.err.find("cannot write image"), std::string::npos) << r.err;
}

// radial2 -> opencv in Kalibr format: the report's max disagreement bounds the
// pixel difference of `camera project` between the two rigs.
TEST(CameraCli, ConvertReportsDisagreementAndTheResultLoads) {
  testing::TempDir tmp;
  const std::string out = tmp / "camchain.yaml";
  auto r = RunCli("camera convert --to opencv --format kalibr --json --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Value rep = ParseJson(r.out);
  const double max_left = rep.At("cameras").At("left").At("max_px").AsDouble();
  EXPECT_GT(max_left, 0);
  EXPECT_LT(max_left, 3.0);
  const std::string pts = PointsArg(TestPoints());
  const auto a = RunCli("camera project --json --points '" + pts + "'");
  const auto b = RunCli("camera project --json --rig " + out + " --points '" + pts + "'");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const Value pa = ParseJson(a.out).At("pixels"), pb = ParseJson(b.out).At("pixels");
  EXPECT_EQ(ParseJson(b.out).At("model").AsString(), "opencv");
  for (size_t i = 0; i < pa.size(); ++i) {
    if (!ParseJson(a.out).At("in_image")[i].AsBool()) continue;
    EXPECT_LE(std::hypot(pa[i][0].AsDouble() - pb[i][0].AsDouble(), pa[i][1].AsDouble() - pb[i][1].AsDouble()),
              max_left + 1e-6);
  }
  r = RunCli("camera convert --format opencv --out " + (tmp / "cv.yml"));
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_NE(r.err.find("a radial2 camera cannot be written as an OpenCV file"), std::string::npos) << r.err;
  r = RunCli("camera convert --format ros --out " + (tmp / "ros.yml"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("ROS holds one camera"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace vgrasp
