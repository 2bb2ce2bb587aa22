// End to end on rendered images: chessboard views rendered through the TRUE
// chapter rig (radial2, both cameras), corners found by OpenCV, calibrated by
// `vgrasp calibrate stereo`; the recovered parameters must match the truth.
//
// The renderer is local to this test (the project's simulator is developed
// separately): each real pixel is split into 4x4 sub-samples, each sample's ray
// (CameraModel::Unproject, i.e. eq. 5–6 exactly) is intersected with the board
// plane and coloured by the checker, so the image is what the lens model says
// a real camera would record, anti-aliased.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <random>

#include "camera_test_util.h"
#include "test_util.h"
#include "vgrasp/camera/rig_file.h"
#include "vgrasp/io/yaml.h"
#include "vgrasp/math/rotation.h"

namespace vgrasp {
namespace {

constexpr int kCols = 9, kRows = 6;   // inner corners
constexpr double kSquare = 30;         // mm
constexpr double kBorder = 30;         // white margin around the squares (mm)

// Board frame: origin at the first inner corner, x along columns, y along rows.
double BoardIntensity(double x, double y) {
  const double x0 = -kSquare - kBorder, x1 = kCols * kSquare + kBorder;
  const double y0 = -kSquare - kBorder, y1 = kRows * kSquare + kBorder;
  if (x < x0 || x > x1 || y < y0 || y > y1) return 90;   // grey background
  const int i = static_cast<int>(std::floor(x / kSquare)) + 1, j = static_cast<int>(std::floor(y / kSquare)) + 1;
  const bool inside = i >= 0 && i <= kCols && j >= 0 && j <= kRows;
  if (!inside) return 220;                                // white margin
  return ((i + j) % 2 == 0) ? 25 : 220;
}

cv::Mat Render(const CameraModel& cam, const Transform& T_cam_board, std::mt19937& rng) {
  cv::Mat img(cam.height(), cam.width(), CV_8UC1);
  const Transform T_board_cam = T_cam_board.inverse();
  const Eigen::Vector3d origin = T_board_cam.translation();  // camera centre in the board frame
  std::normal_distribution<double> noise(0, 1.5);
  for (int v = 0; v < cam.height(); ++v)
    for (int u = 0; u < cam.width(); ++u) {
      double acc = 0;
      for (int sv = 0; sv < 4; ++sv)
        for (int su = 0; su < 4; ++su) {
          const Eigen::Vector2d px(u - 0.375 + 0.25 * su, v - 0.375 + 0.25 * sv);
          const Eigen::Vector3d d = T_board_cam.linear() * cam.Unproject(px);
          const double t = -origin.z() / d.z();
          acc += t > 0 ? BoardIntensity(origin.x() + t * d.x(), origin.y() + t * d.y()) : 90;
        }
      img.at<uint8_t>(v, u) = cv::saturate_cast<uint8_t>(acc / 16 + noise(rng));
    }
  return img;
}

bool BoardVisible(const StereoRig& rig, const Transform& T) {
  for (double x : {-kSquare - kBorder, kCols * kSquare + kBorder})
    for (double y : {-kSquare - kBorder, kRows * kSquare + kBorder}) {
      const Eigen::Vector3d p = T * Eigen::Vector3d(x, y, 0);
      const auto l = rig.ProjectLeft(p), r = rig.ProjectRight(p);
      if (!l || !r || !rig.left().InImage(*l, 10) || !rig.right().InImage(*r, 10)) return false;
    }
  return true;
}

// Tolerances, ~3x the errors measured with this seed (2026-12-12: focal 0.05%,
// principal point 1.3 px, ku/kv 0.5%, T_right_left 0.55 mm / 0.09 deg, RMS
// 0.07 px): focal 0.3%, principal point 4 px, ku/kv 3%, T_right_left 1.5 mm /
// 0.3 deg, RMS 0.2 px. The principal point and the rig rotation are the weakly
// determined ones: with boards tilted at most ~30 deg at 0.9 m, a 1 px shift of
// the principal point trades against ~0.05 deg of pattern/rig rotation, and
// the right camera sits 126 mm behind the left one, so rotation errors move its
// centre. Corner-detector bias (it assumes locally straight edges in a
// distorted image) is part of what these bounds absorb.
TEST(CalibrateRendered, StereoRecoversTheChapterRig) {
  testing::LoadTestPlugins();
  const StereoRig truth = LoadStereoRig();
  testing::TempDir tmp;
  std::mt19937 rng(2007);
  std::uniform_real_distribution<double> U(-1, 1);
  int n = 0;
  while (n < 12) {
    const Eigen::Vector3d axis(U(rng), U(rng), 0.3 * U(rng));
    const Eigen::Matrix3d R = RotationFromAxisAngle(axis.normalized() * (0.15 + 0.35 * std::abs(U(rng))));
    const Eigen::Vector3d centre(60 * U(rng), 40 * U(rng), 850 + 100 * U(rng));
    const Transform T = MakeTransform(R, centre - R * Eigen::Vector3d(4 * kSquare, 2.5 * kSquare, 0));
    if (!BoardVisible(truth, T)) continue;
    char name[32];
    std::snprintf(name, sizeof name, "%02d.png", n);
    cv::imwrite(tmp / (std::string("left") + name), Render(truth.left(), T, rng));
    cv::imwrite(tmp / (std::string("right") + name), Render(truth.right(), truth.T_right_left() * T, rng));
    ++n;
  }
  const auto r = testing::RunCli("calibrate stereo --images '" + (tmp / "left*.png") + "' --right '" +
                                 (tmp / "right*.png") + "' --pattern chessboard:9x6:30 --model radial2 --loss none --json --out " +
                                 (tmp / "rig.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Value out = ParseJson(r.out);
  EXPECT_EQ(out.At("views").AsInt(), 12);
  const StereoRig est = LoadStereoRig(tmp / "rig.yaml");
  std::cout << "[ measure  ] rendered stereo: RMS " << out.At("rms_px").AsDouble() << " px\n";
  for (int c = 0; c < 2; ++c) {
    const Eigen::VectorXd t = (c ? truth.right() : truth.left()).params();
    const Eigen::VectorXd e = (c ? est.right() : est.left()).params();
    std::cout << "[ measure  ] " << (c ? "right" : "left") << " truth " << t.transpose() << "\n"
              << "[ measure  ]       estimate " << e.transpose() << "\n";
    EXPECT_NEAR(e[0] / t[0], 1, 0.003);
    EXPECT_NEAR(e[1] / t[1], 1, 0.003);
    EXPECT_NEAR(e[2], t[2], 4);
    EXPECT_NEAR(e[3], t[3], 4);
    EXPECT_NEAR(e[4] / t[4], 1, 0.03);
    EXPECT_NEAR(e[5] / t[5], 1, 0.03);
  }
  const auto d = ComparePoses(est.T_right_left(), truth.T_right_left());
  std::cout << "[ measure  ] T_right_left error " << d.translation_mm << " mm, " << DegFromRad(d.rotation_rad) << " deg\n";
  EXPECT_LT(d.translation_mm, 1.5);
  EXPECT_LT(DegFromRad(d.rotation_rad), 0.3);
  EXPECT_LT(out.At("rms_px").AsDouble(), 0.2);
}

}  // namespace
}  // namespace vgrasp
