// Whole-image undistortion with cached remap tables, against OpenCV.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>

#include "camera_test_util.h"
#include "vgrasp/camera/undistorter.h"

namespace vgrasp {
namespace {

// The table entry of each output pixel is the real pixel that eq. 5 corrects to
// it. Tables are float: 1e-3 px covers float rounding at ~800 px (6e-5) with margin.
TEST(Undistorter, TableInvertsTheCorrection) {
  const auto cam = testing::ChapterLeft();
  const Undistorter und(*cam);
  double worst = 0;
  for (int v = 0; v < und.height(); v += 7)
    for (int u = 0; u < und.width(); u += 5) {
      const Eigen::Vector2f s = und.SourcePixel(u, v);
      ASSERT_TRUE(s.allFinite());
      worst = std::max(worst, (cam->UndistortPixel(s.cast<double>()) - Eigen::Vector2d(u, v)).norm());
    }
  EXPECT_LT(worst, 1e-3);
}

TEST(Undistorter, CacheReturnsTheSameTable) {
  const auto cam = testing::ChapterLeft();
  const Undistorter& a = CachedUndistorter(*cam);
  const Undistorter& b = CachedUndistorter(*cam->Clone());
  EXPECT_EQ(&a, &b);
  auto other = cam->Clone();
  Eigen::VectorXd p = other->params();
  p[4] *= 1.01;
  other->set_params(p);
  EXPECT_NE(&CachedUndistorter(*other), &a);
}

// Same maps as cv::initUndistortRectifyMap, and the same image as cv::remap up
// to OpenCV's 1/32-px fixed-point interpolation (≤ 1 grey level on this smooth
// pattern, whose gradient is below 4 levels per pixel).
TEST(Undistorter, MatchesOpenCvRemap) {
  Value p = Value::Map();
  p.Set("fx", 600.0);
  p.Set("fy", 602.0);
  p.Set("cx", 320.5);
  p.Set("cy", 240.2);
  p.Set("k1", -0.3);
  p.Set("k2", 0.1);
  p.Set("p1", 1e-3);
  p.Set("p2", -1e-3);
  const auto cam = testing::MakeCamera("opencv", p, 640, 480);
  const Undistorter und(*cam);
  const cv::Mat K = (cv::Mat_<double>(3, 3) << 600, 0, 320.5, 0, 602, 240.2, 0, 0, 1);
  const cv::Mat D = (cv::Mat_<double>(1, 5) << -0.3, 0.1, 1e-3, -1e-3, 0);
  cv::Mat mx, my;
  cv::initUndistortRectifyMap(K, D, cv::Mat(), K, cv::Size(640, 480), CV_32FC1, mx, my);
  double worst = 0;
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) {
      const Eigen::Vector2f s = und.SourcePixel(u, v);
      worst = std::max(worst, double(std::hypot(s.x() - mx.at<float>(v, u), s.y() - my.at<float>(v, u))));
    }
  EXPECT_LT(worst, 1e-3);

  Image img(640, 480, 3);
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u)
      for (int c = 0; c < 3; ++c)
        img.row(v)[u * 3 + c] = static_cast<uint8_t>(127.5 + 120 * std::sin(0.03 * u + 0.02 * v + c));
  const Image ours = und.Apply(img);
  const cv::Mat src(480, 640, CV_8UC3, img.data());
  cv::Mat ref;
  cv::remap(src, ref, mx, my, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  int max_diff = 0;
  for (int v = 2; v < 478; ++v)  // borders: OpenCV blends with the constant differently
    for (int u = 2; u < 638; ++u)
      for (int c = 0; c < 3; ++c)
        max_diff = std::max(max_diff, std::abs(int(ours.row(v)[u * 3 + c]) - int(ref.at<cv::Vec3b>(v, u)[c])));
  EXPECT_LE(max_diff, 1);
}

TEST(Undistorter, WrongImageSizeIsRejected) {
  const auto cam = testing::ChapterLeft();
  try {
    CachedUndistorter(*cam).Apply(Image(640, 480, 1));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("image is 640x480 but the camera model is 768x576"), std::string::npos);
  }
}

}  // namespace
}  // namespace vgrasp
