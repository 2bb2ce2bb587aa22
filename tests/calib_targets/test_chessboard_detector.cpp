// feature_detector `chessboard` on chessboards rendered here through a known
// homography (a pinhole camera looking at the board), so that every inner
// corner's true pixel is exact: the detector must find all of them, at the
// right place, and — in dark_first_square order — each at its board index.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <Eigen/Dense>

#include "vgrasp/error.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/perception/feature_detector.h"
#include "vgrasp/plugin/registry.h"

namespace vgrasp {
namespace {

constexpr int kRows = 6, kCols = 9;
constexpr double kSquareMm = 30;

Registry& CalibTargets() {
  static Registry* reg = [] {
    auto* r = new Registry();
    r->LoadFile(std::string(VGRASP_PLUGIN_DIR) + "/calib_targets.so");
    return r;
  }();
  return *reg;
}

std::unique_ptr<FeatureDetector> Chessboard(const std::string& order) {
  Value p = Value::Map();
  p.Set("rows", kRows);
  p.Set("cols", kCols);
  p.Set("order", order);
  return CalibTargets().Create<FeatureDetector>("chessboard", p);
}

// A board seen by a pinhole camera (f = 600 px, 640 × 480) at 700 mm, its
// normal towards the camera (board x right, y up in the image), turned by
// `roll` about the line of sight and tilted by `tilt` about the image x axis.
struct RenderedBoard {
  Image image;
  std::vector<Eigen::Vector2d> corners;  // true pixel of inner corner r * cols + c
};

RenderedBoard Render(double roll, double tilt, int channels = 1) {
  Eigen::Matrix3d K;
  K << 600, 0, 319.5, 0, 600, 239.5, 0, 0, 1;
  const Eigen::Matrix3d R = RotX(tilt) * RotZ(roll) * Eigen::Vector3d(1, -1, -1).asDiagonal();
  const Eigen::Vector3d centre((kCols - 1) * kSquareMm / 2, (kRows - 1) * kSquareMm / 2, 0);
  const Eigen::Vector3d t = Eigen::Vector3d(0, 0, 700) - R * centre;
  Eigen::Matrix3d H;  // board (x, y, 1) → pixel
  H << R.col(0), R.col(1), t;
  H = K * H;
  const Eigen::Matrix3d H_inv = H.inverse();
  RenderedBoard b;
  b.image = Image(640, 480, channels);
  // 4 × 4 sub-samples per pixel (box filter): edges are anti-aliased like a camera's.
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) {
      double sum = 0;
      for (int sv = 0; sv < 4; ++sv)
        for (int su = 0; su < 4; ++su) {
          const Eigen::Vector3d x = H_inv * Eigen::Vector3d(u - 0.375 + 0.25 * su, v - 0.375 + 0.25 * sv, 1);
          const double bx = x.x() / x.z(), by = x.y() / x.z();
          const bool on_board = bx >= -kSquareMm && bx < kCols * kSquareMm && by >= -kSquareMm && by < kRows * kSquareMm;
          const int i = static_cast<int>(std::floor(bx / kSquareMm)), j = static_cast<int>(std::floor(by / kSquareMm));
          sum += on_board && (i + j) % 2 == 0 ? 30 : 220;  // square (0, 0) dark
        }
      for (int ch = 0; ch < channels; ++ch) b.image.row(v)[u * channels + ch] = static_cast<uint8_t>(sum / 16 + 0.5);
    }
  for (int r = 0; r < kRows; ++r)
    for (int c = 0; c < kCols; ++c) {
      const Eigen::Vector3d p = H * Eigen::Vector3d(c * kSquareMm, r * kSquareMm, 1);
      b.corners.push_back(p.hnormalized());
    }
  return b;
}

// Sub-pixel accuracy on the synthetic board: 4 × 4 sub-samples place an edge
// that runs along the pixel grid only to 1/4 px (±1/8 px per axis), and 8-bit
// levels and the 20° perspective skew the 11 × 11 refinement window a little:
// measured up to 0.27 px per corner at rolls of 0°/90°, 0.07 px at 33°. The
// errors do not add up to a shift of the whole board: their mean stays within
// 0.03 px (measured 0.021 px).
constexpr double kTolPx = 0.35;
constexpr double kMeanTolPx = 0.04;

TEST(ChessboardDetector, BoardFrameOrderAtEveryRoll) {
  const auto detector = Chessboard("dark_first_square");
  for (double roll_deg : {0.0, 90.0, 180.0, 270.0, 33.0}) {
    const RenderedBoard b = Render(RadFromDeg(roll_deg), RadFromDeg(20));
    const Features f = detector->Detect(b.image, nullptr);
    ASSERT_EQ(f.grid.corners.size(), b.corners.size()) << "roll " << roll_deg << ": " << f.message;
    EXPECT_EQ(f.grid.rows, kRows);
    EXPECT_EQ(f.grid.cols, kCols);
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    double worst = 0;
    for (size_t i = 0; i < b.corners.size(); ++i) {
      mean += (f.grid.corners[i] - b.corners[i]) / b.corners.size();
      worst = std::max(worst, (f.grid.corners[i] - b.corners[i]).norm());
    }
    EXPECT_LT(worst, kTolPx) << "roll " << roll_deg;
    EXPECT_LT(mean.norm(), kMeanTolPx) << "roll " << roll_deg;
  }
}

TEST(ChessboardDetector, AsFoundOrderFindsTheSameCorners) {
  const RenderedBoard b = Render(RadFromDeg(180), RadFromDeg(-15), 3);  // BGR image
  const Features f = Chessboard("as_found")->Detect(b.image, nullptr);
  ASSERT_EQ(f.grid.corners.size(), b.corners.size()) << f.message;
  for (const Eigen::Vector2d& p : f.grid.corners) {
    double nearest = 1e9;
    for (const Eigen::Vector2d& q : b.corners) nearest = std::min(nearest, (p - q).norm());
    EXPECT_LT(nearest, kTolPx);
  }
}

TEST(ChessboardDetector, SearchesOnlyTheValidRegion) {
  RenderedBoard b = Render(0, RadFromDeg(10));
  const auto detector = Chessboard("dark_first_square");
  const Features whole = detector->Detect(b.image, nullptr);
  ASSERT_EQ(whole.grid.corners.size(), b.corners.size()) << whole.message;
  b.image.valid = {100, 60, 440, 360};  // holds the board (about 150..490 × 90..390 px)
  const Features window = detector->Detect(b.image, nullptr);
  ASSERT_EQ(window.grid.corners.size(), b.corners.size()) << window.message;
  // Full-image pixel coordinates, as found in the whole frame (the same
  // refinement converges to within its 1e-4 px step).
  for (size_t i = 0; i < b.corners.size(); ++i)
    EXPECT_LT((window.grid.corners[i] - whole.grid.corners[i]).norm(), 0.01) << i;
  b.image.valid = {0, 0, 120, 480};  // left of the board
  const Features outside = detector->Detect(b.image, nullptr);
  EXPECT_TRUE(outside.grid.corners.empty());
  EXPECT_EQ(outside.message, "chessboard 9x6 not found");
}

TEST(ChessboardDetector, NothingOnABlankImage) {
  Image blank(640, 480, 1);
  const Features f = Chessboard("as_found")->Detect(blank, nullptr);
  EXPECT_TRUE(f.grid.corners.empty());
  EXPECT_EQ(f.message, "chessboard 9x6 not found");
  EXPECT_TRUE(Chessboard("as_found")->Detect(Image(), nullptr).grid.corners.empty());
}

TEST(ChessboardDetector, BadOptionsNameTheKey) {
  auto expect_error = [](const std::string& key, const Value& value) {
    Value p = Value::Map();
    p.Set(key, value);
    try {
      CalibTargets().Create<FeatureDetector>("chessboard", p);
      ADD_FAILURE() << key << " accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ExitCode::kConfig) << e.what();
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  expect_error("rows", Value(1));
  expect_error("subpix_epsilon_px", Value(std::nan("")));
  expect_error("order", Value("diagonal"));
  expect_error("colums", Value(9));
}

}  // namespace
}  // namespace vgrasp
