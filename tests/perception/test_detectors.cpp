// feature_detector color_marks and rect_vertices on synthetic images (test
// fixtures: ray-cast marks through the chapter's radial lens, blur, noise,
// clutter) with known truth.
#include <gtest/gtest.h>

#include "perception_fixtures.h"
#include "plugin_loader.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/perception/feature_detector.h"

namespace vgrasp {
namespace {

using namespace vgrasp::testing;

std::unique_ptr<FeatureDetector> Detector(const std::string& name, Value params = Value::Map()) {
  return PerceptionRegistry().Create<FeatureDetector>(name, params);
}

double MaxCornerError(const Quad& q, const std::array<Eigen::Vector2d, 4>& truth) {
  // Same orientation; find the cyclic shift (the detector starts at the top-left).
  double best = 1e9;
  for (int s = 0; s < 4; ++s) {
    double e = 0;
    for (int i = 0; i < 4; ++i) e = std::max(e, (q.corners[(i + s) % 4] - truth[i]).norm());
    best = std::min(best, e);
  }
  return best;
}

TEST(ColorMarks, EllipseCentroidAreaAndAngle) {
  cv::Mat img(480, 640, CV_8UC3, cv::Scalar(150, 150, 140));
  // Drawn with 8 fractional bits: centre (300.25, 200.5), axes 60x25, 30° (+u towards +v).
  cv::ellipse(img, cv::Point(300 * 256 + 64, 200 * 256 + 128), cv::Size(60 * 256, 25 * 256), 30, 0, 360,
              cv::Scalar(40, 170, 40), cv::FILLED, cv::LINE_8, 8);
  cv::circle(img, {500, 380}, 20, cv::Scalar(35, 35, 205), cv::FILLED);  // red: ignored
  const Features f = Detector("color_marks")->Detect(ToImage(img), nullptr);
  ASSERT_EQ(f.blobs.size(), 1u) << f.message;
  const Blob& b = f.blobs[0];
  // A rasterised ellipse: centroid to ~0.05 px and angle to ~0.3° of the
  // geometric truth at this size; the area is exactly the pixels drawn (no
  // anti-aliasing), which exceed π·a·b by about half the perimeter.
  EXPECT_NEAR(b.centroid.x(), 300.25, 0.1);
  EXPECT_NEAR(b.centroid.y(), 200.5, 0.1);
  cv::Mat green;
  cv::inRange(img, cv::Scalar(40, 170, 40), cv::Scalar(40, 170, 40), green);
  EXPECT_EQ(b.area_px, cv::countNonZero(green));
  EXPECT_NEAR(b.area_px, M_PI * 60 * 25, 0.04 * M_PI * 60 * 25);
  EXPECT_NEAR(b.angle_rad, RadFromDeg(30), RadFromDeg(0.5));
}

TEST(ColorMarks, AngleRangeAndNoBlobMessage) {
  cv::Mat img(240, 320, CV_8UC3, cv::Scalar(150, 150, 140));
  cv::ellipse(img, cv::Point(160, 120), cv::Size(50, 15), -60, 0, 360, cv::Scalar(40, 170, 40), cv::FILLED);
  Features f = Detector("color_marks")->Detect(ToImage(img), nullptr);
  ASSERT_EQ(f.blobs.size(), 1u);
  EXPECT_NEAR(f.blobs[0].angle_rad, RadFromDeg(-60), RadFromDeg(1));
  cv::Mat empty(240, 320, CV_8UC3, cv::Scalar(150, 150, 140));
  f = Detector("color_marks")->Detect(ToImage(empty), nullptr);
  EXPECT_TRUE(f.blobs.empty());
  EXPECT_NE(f.message.find("no green region"), std::string::npos) << f.message;
  // Grey images are refused with a message, not a crash.
  Image grey(320, 240, 1);
  EXPECT_NE(Detector("color_marks")->Detect(grey, nullptr).message.find("3-channel"), std::string::npos);
}

TEST(ColorMarks, BadColourParametersAreConfigErrors) {
  auto expect_config_error = [](Value p, const std::string& what) {
    try {
      Detector("color_marks", p);
      ADD_FAILURE() << "accepted: " << what;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ExitCode::kConfig);
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  Value p = Value::Map();
  p.Set("color", "custom");
  expect_config_error(p, "custom needs hue_deg");
  p = Value::Map();
  p.Set("hue_deg", Value::List({Value(10.0), Value(400.0)}));
  expect_config_error(p, "'hue_deg' element 1 must be in [0, 360]");
  p = Value::Map();
  p.Set("sat_min", 300);
  expect_config_error(p, "'sat_min' must be in [0, 255]");
  p = Value::Map();
  p.Set("val_min", -1);
  expect_config_error(p, "'val_min' must be in [0, 255]");
}

TEST(RectVertices, TwoHiddenCornersAreRejected) {
  const auto cam = ChapterLeft();
  SceneSpec spec;
  MarkSpec m;
  m.T_cam_rect = MarkPose(800, RadFromDeg(20), RadFromDeg(30), RadFromDeg(5));
  spec.marks = {m};
  spec.clutter = false;
  const auto truth = TrueCorners(*cam, m.T_cam_rect, 100, 100);
  cv::Mat img = RenderMarkScene(*cam, spec);
  for (int i : {0, 2})
    cv::circle(img, cv::Point(int(truth[i].x()), int(truth[i].y())), 14, cv::Scalar(120, 125, 130), cv::FILLED);
  const Features f = Detector("rect_vertices")->Detect(ToImage(img), cam.get());
  EXPECT_TRUE(f.quads.empty());
  EXPECT_NE(f.message.find("corners hidden"), std::string::npos) << f.message;
}

struct PoseCase {
  double dist, tilt_deg, axis_deg, roll_deg, w, h;
};

class RectVerticesAccuracy : public ::testing::TestWithParam<PoseCase> {};

TEST_P(RectVerticesAccuracy, CornersSubPixelWithDistortionAndClutter) {
  const PoseCase c = GetParam();
  const auto cam = ChapterLeft();
  SceneSpec spec;
  MarkSpec m;
  m.T_cam_rect = MarkPose(c.dist, RadFromDeg(c.tilt_deg), RadFromDeg(c.axis_deg), RadFromDeg(c.roll_deg), {40, -25});
  m.width_mm = c.w;
  m.height_mm = c.h;
  spec.marks = {m};
  spec.red_circle = true;
  const Features f = Detector("rect_vertices")->Detect(ToImage(RenderMarkScene(*cam, spec)), cam.get());
  ASSERT_EQ(f.quads.size(), 1u) << f.message;  // the red circle is not a quadrilateral
  const Quad& q = f.quads[0];
  const auto truth = TrueCorners(*cam, m.T_cam_rect, c.w, c.h);
  // Bound: with 2 grey levels of noise on a ~170-level edge, each edge point is
  // good to ~0.03 px and ~50 of them fit a side; blur is symmetric; what is left
  // is the renderer's 4x4 super-sampling (≤ 1/8 px) and the lens model's
  // curvature across the side's length. 0.25 px is 2x the worst we measured.
  const double err = MaxCornerError(q, truth);
  std::cout << "max corner error " << err << " px, edge rms " << q.edge_rms_px << " px\n";
  EXPECT_LT(err, 0.25);
  EXPECT_FALSE(q.occluded_corner);
  EXPECT_LT(q.edge_rms_px, 0.3);
  EXPECT_GT(SignedArea(q.corners), 0);
  for (int i = 1; i < 4; ++i) EXPECT_LE(q.corners[0].sum(), q.corners[i].sum());  // top-left first
  // Ideal corners are the undistorted real ones.
  for (int i = 0; i < 4; ++i) EXPECT_LT((cam->UndistortPixel(q.corners[i]) - q.ideal_corners[i]).norm(), 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Poses, RectVerticesAccuracy,
                         ::testing::Values(PoseCase{900, 0, 0, 0, 100, 100}, PoseCase{900, 30, 40, 10, 100, 100},
                                           PoseCase{600, 50, 90, -20, 140, 100},
                                           PoseCase{1500, 20, 0, 35, 140, 100},
                                           PoseCase{2000, 60, 10, 5, 100, 100},
                                           PoseCase{700, 45, 135, 80, 140, 100}));

TEST(RectVertices, OccludedCornerIsInferredFromTheSides) {
  const auto cam = ChapterLeft();
  SceneSpec spec;
  MarkSpec m;
  m.T_cam_rect = MarkPose(800, RadFromDeg(25), RadFromDeg(30), RadFromDeg(8));
  spec.marks = {m};
  const auto truth = TrueCorners(*cam, m.T_cam_rect, 100, 100);
  spec.occluder_at = cv::Point2d(truth[2].x(), truth[2].y());
  spec.occluder_radius_px = 14;
  const Features f = Detector("rect_vertices")->Detect(ToImage(RenderMarkScene(*cam, spec)), cam.get());
  ASSERT_EQ(f.quads.size(), 1u) << f.message;
  const Quad& q = f.quads[0];
  EXPECT_TRUE(q.occluded_corner);
  ASSERT_GE(q.occluded_index, 0);
  // The hidden corner is the intersection of the two partly visible sides; the
  // sides are shorter, so allow 2x the unoccluded bound.
  std::cout << "occluded corner error " << (q.corners[q.occluded_index] - truth[2]).norm() << " px\n";
  EXPECT_LT((q.corners[q.occluded_index] - truth[2]).norm(), 0.5);
  EXPECT_LT(MaxCornerError(q, truth), 0.5);
}

TEST(RectVertices, TwoMarksGiveTwoQuadsLargestFirst) {
  const auto cam = ChapterLeft();
  SceneSpec spec;
  MarkSpec a, b;
  a.T_cam_rect = MarkPose(900, 0.2, 0, 0, {-150, 0});
  b.T_cam_rect = MarkPose(1200, 0.2, 0, 0, {180, 60});
  spec.marks = {a, b};
  const Features f = Detector("rect_vertices")->Detect(ToImage(RenderMarkScene(*cam, spec)), cam.get());
  ASSERT_EQ(f.quads.size(), 2u) << f.message;
  EXPECT_GT(f.quads[0].area_px, f.quads[1].area_px);
  EXPECT_LT(MaxCornerError(f.quads[0], TrueCorners(*cam, a.T_cam_rect, 100, 100)), 0.25);
}

TEST(RectVertices, NoMarkNonQuadsAndBorderAreRejectedWithMessages) {
  const auto cam = ChapterLeft();
  SceneSpec spec;  // clutter only
  Features f = Detector("rect_vertices")->Detect(ToImage(RenderMarkScene(*cam, spec)), cam.get());
  EXPECT_TRUE(f.quads.empty());
  EXPECT_NE(f.message.find("no red region"), std::string::npos) << f.message;

  spec.red_circle = true;  // same colour, not a quadrilateral
  f = Detector("rect_vertices")->Detect(ToImage(RenderMarkScene(*cam, spec)), cam.get());
  EXPECT_TRUE(f.quads.empty());
  EXPECT_NE(f.message.find("not a quadrilateral"), std::string::npos) << f.message;

  cv::Mat tri(576, 768, CV_8UC3, cv::Scalar(150, 150, 140));
  std::vector<cv::Point> pts = {{300, 200}, {450, 230}, {340, 380}};
  cv::fillConvexPoly(tri, pts, cv::Scalar(35, 35, 205), cv::LINE_AA);
  f = Detector("rect_vertices")->Detect(ToImage(tri), cam.get());
  EXPECT_TRUE(f.quads.empty()) << "triangle accepted";

  SceneSpec edge;
  MarkSpec m;
  m.T_cam_rect = MarkPose(600, 0, 0, 0, {-180, 0});  // across the left edge
  edge.marks = {m};
  f = Detector("rect_vertices")->Detect(ToImage(RenderMarkScene(*cam, edge)), cam.get());
  EXPECT_TRUE(f.quads.empty());
  EXPECT_NE(f.message.find("image border"), std::string::npos) << f.message;
}

}  // namespace
}  // namespace vgrasp
