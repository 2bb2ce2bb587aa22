// The independent renderer (independent_renderer.h) against definitions it does
// not use itself: polygon areas by the shoelace formula and by clipping, point
// sampling of the coverage integral, and the ray-cast (Unproject) view of the
// same distorted outline.
#include <gtest/gtest.h>

#include <random>

#include "perception/independent_renderer.h"
#include "perception/perception_fixtures.h"
#include "perception/stereo_sources.h"
#include "vgrasp/camera/rig_file.h"
#include "vgrasp/perception/rectangle_pose.h"

namespace vgrasp::testing {
namespace {

using Polygon = std::vector<Eigen::Vector2d>;

double Shoelace(const Polygon& p) {
  double a = 0;
  for (size_t i = 0; i < p.size(); ++i) a += p[i].x() * p[(i + 1) % p.size()].y() - p[(i + 1) % p.size()].x() * p[i].y();
  return 0.5 * a;
}

// Sutherland–Hodgman against one half-plane n·x ≤ d.
Polygon ClipHalfPlane(const Polygon& p, const Eigen::Vector2d& n, double d) {
  Polygon out;
  for (size_t i = 0; i < p.size(); ++i) {
    const Eigen::Vector2d& a = p[i];
    const Eigen::Vector2d& b = p[(i + 1) % p.size()];
    const double da = n.dot(a) - d, db = n.dot(b) - d;
    if (da <= 0) out.push_back(a);
    if ((da < 0) != (db < 0) && da != db) out.push_back(a + (b - a) * (da / (da - db)));
  }
  return out;
}

double AreaInsideImage(Polygon p, int W, int H) {
  p = ClipHalfPlane(p, {-1, 0}, 0.5);
  p = ClipHalfPlane(p, {1, 0}, W - 0.5);
  p = ClipHalfPlane(p, {0, -1}, 0.5);
  p = ClipHalfPlane(p, {0, 1}, H - 0.5);
  return p.size() < 3 ? 0 : std::abs(Shoelace(p));
}

double Sum(const std::vector<float>& c) {
  double s = 0;
  for (float x : c) s += x;
  return s;
}

Polygon RandomPolygon(std::mt19937& rng, double cx, double cy, double r) {
  // A star-shaped (simple, generally concave) polygon around (cx, cy).
  std::uniform_real_distribution<double> U(0.3, 1.0);
  const int n = 3 + static_cast<int>(rng() % 8);
  Polygon p;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * (k + 0.8 * U(rng) - 0.3) / n;
    p.emplace_back(cx + r * U(rng) * std::cos(a), cy + r * U(rng) * std::sin(a));
  }
  return p;
}

TEST(PolygonCoverage, SumsToTheShoelaceAreaInsideAndToTheClippedAreaAcrossTheBorder) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(0, 1);
  for (int k = 0; k < 200; ++k) {
    const bool across = k % 2;  // every other polygon sticks out of the 64 × 48 image
    const Polygon p = across ? RandomPolygon(rng, 64 * U(rng), 48 * U(rng), 30)
                             : RandomPolygon(rng, 20 + 24 * U(rng), 18 + 12 * U(rng), 12);
    const std::vector<float> c = PolygonCoverage(p, 64, 48);
    // Float coverage per pixel (≤ 6e-8 relative) over ≤ 3072 pixels: 1e-3 px² is
    // far above rounding and far below one mis-assigned sliver.
    EXPECT_NEAR(Sum(c), AreaInsideImage(p, 64, 48), 1e-3) << "polygon " << k;
    for (float x : c) ASSERT_TRUE(x >= 0 && x <= 1);
  }
}

TEST(PolygonCoverage, AgreesWithDensePointSamplingInEveryPixel) {
  std::mt19937 rng(5);
  constexpr int kN = 64;  // samples per pixel side
  for (int k = 0; k < 6; ++k) {
    const Polygon p = RandomPolygon(rng, 16, 12, 9);
    const std::vector<float> c = PolygonCoverage(p, 32, 24);
    for (int v = 0; v < 24; ++v)
      for (int u = 0; u < 32; ++u) {
        int in = 0;
        for (int j = 0; j < kN; ++j)
          for (int i = 0; i < kN; ++i) {
            const Eigen::Vector2d x(u - 0.5 + (i + 0.5) / kN, v - 0.5 + (j + 0.5) / kN);
            bool inside = false;  // even-odd crossing test
            for (size_t e = 0; e < p.size(); ++e) {
              const Eigen::Vector2d& a = p[e];
              const Eigen::Vector2d& b = p[(e + 1) % p.size()];
              if ((a.y() > x.y()) != (b.y() > x.y()) &&
                  x.x() < a.x() + (x.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y()))
                inside = !inside;
            }
            in += inside;
          }
        // An n × n grid misjudges at most one sample per column (row) an edge
        // crosses: ≤ 1/n per edge; a pixel holding a vertex has two edges (three
        // for the odd sliver), hence 3/n.
        EXPECT_NEAR(c[v * 32 + u], double(in) / (kN * kN), 3.0 / kN) << "polygon " << k << " pixel " << u << "," << v;
      }
  }
}

// The chapter rig's left camera (radial2: the outline of a straight side is curved).
const CameraModel& LeftCamera() {
  static const StereoRig rig = ChapterRigFromFile();
  return rig.left();
}

TEST(ProjectedOutline, ChordsStayWithinTheToleranceOfTheDistortedSide) {
  const CameraModel& cam = LeftCamera();
  // A large tilted square reaching the image corners, where distortion is strongest.
  const Transform T = MarkPose(700, 0.5, 0.3, 0.2, {40, -20});
  const auto model = RectangleCorners(420, 320);
  std::vector<Eigen::Vector3d> poly;
  for (const auto& X : model) poly.push_back(T * X);
  const auto outline = ProjectedOutline(cam, poly, 1e-4);
  ASSERT_GT(outline.size(), 400u);  // the sides really are subdivided
  const Transform T_rect_cam = T.inverse();
  double worst_px = 0;
  for (size_t i = 0; i < outline.size(); ++i) {
    // The chord's midpoint cast back (Unproject) onto the mark's plane must lie on
    // one of the rectangle's sides; its distance from it, in pixels at that depth.
    const Eigen::Vector2d m = 0.5 * (outline[i] + outline[(i + 1) % outline.size()]);
    const Eigen::Vector3d d = T_rect_cam.linear() * cam.Unproject(m), o = T_rect_cam.translation();
    const Eigen::Vector3d q = o - o.z() / d.z() * d;
    const double off_mm = std::min(std::abs(std::abs(q.x()) - 210), std::abs(std::abs(q.y()) - 160));
    const double depth = (T * Eigen::Vector3d(q.x(), q.y(), 0)).z();
    worst_px = std::max(worst_px, off_mm / depth * cam.K()(0, 0));
  }
  // 1e-4 px asked; the sagitta test measures the 3-D midpoint's image, which is
  // within a factor ~1 of the curve's farthest point from the chord.
  EXPECT_LT(worst_px, 2e-4);
}

TEST(IndependentRenderer, CoverageOfTheDistortedMarkMatchesRayCasting) {
  const CameraModel& cam = LeftCamera();
  const Transform T = MarkPose(600, 0.6, 1.0, 0.1, {120, 90});  // off-centre: strong distortion
  std::vector<Eigen::Vector3d> poly;
  for (const auto& X : RectangleCorners(100, 100)) poly.push_back(T * X);
  const std::vector<float> c = PolygonCoverage(ProjectedOutline(cam, poly), cam.width(), cam.height());
  const Transform T_rect_cam = T.inverse();
  constexpr int kN = 32;
  double sum_abs = 0, worst = 0;
  int edge_pixels = 0;
  for (int v = 0; v < cam.height(); ++v)
    for (int u = 0; u < cam.width(); ++u) {
      const float a = c[v * cam.width() + u];
      if (a <= 0 || a >= 1) continue;  // edge pixels only
      int in = 0;
      for (int j = 0; j < kN; ++j)
        for (int i = 0; i < kN; ++i) {
          const Eigen::Vector3d d =
              T_rect_cam.linear() * cam.Unproject({u - 0.5 + (i + 0.5) / kN, v - 0.5 + (j + 0.5) / kN});
          const Eigen::Vector3d o = T_rect_cam.translation();
          const Eigen::Vector3d q = o - o.z() / d.z() * d;
          in += std::abs(q.x()) <= 50 && std::abs(q.y()) <= 50;
        }
      const double e = std::abs(a - double(in) / (kN * kN));
      sum_abs += e, worst = std::max(worst, e), ++edge_pixels;
    }
  ASSERT_GT(edge_pixels, 300);
  // Point sampling with 32 × 32 rays errs by ≤ 1/32 per edge in a pixel (2/32 at
  // a corner); on average by about a quarter of that. A wrong distortion direction
  // (Project vs Unproject) would shift the sides by pixels here.
  EXPECT_LT(worst, 2.0 / kN + 1e-3);
  EXPECT_LT(sum_abs / edge_pixels, 0.5 / kN);
}

TEST(IndependentRenderer, LightingAndCastScaleTheMarkAndGroundTruthIsBothCameras) {
  const StereoRig rig = ChapterRigFromFile();
  IndependentStereoSource src(rig);
  IndependentScene s;
  s.T_left_rect = MarkPose(800, 0.3, 0.5, 0, {46, 0});
  const IndependentStereoPair a = src.Render(s);
  s.conditions.lighting = 0.5;
  s.conditions.cast_rgb = {1.0, 0.6, 1.4};
  const IndependentStereoPair b = src.Render(s);
  for (const IndependentStereoPair* p : {&a, &b}) {
    EXPECT_TRUE(p->right.T_cam_rect.isApprox(rig.T_right_left() * s.T_left_rect));
    const auto model = RectangleCorners(100, 100);
    for (int i = 0; i < 4; ++i)
      EXPECT_LT((p->right.corners_px[i] - *rig.right().Project(rig.T_right_left() * s.T_left_rect * model[i])).norm(), 1e-9);
  }
  // The mark's centre pixel (flat shading, no noise): BGR scaled by lighting × cast,
  // up to the 8-bit rounding of both images (±1 level, ×2 after scaling).
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& x : a.left.corners_px) c += x / 4;
  const int u = static_cast<int>(std::lround(c.x())), v = static_cast<int>(std::lround(c.y()));
  const uint8_t* pa = a.left.image.data() + 3 * (v * a.left.image.width + u);
  const uint8_t* pb = b.left.image.data() + 3 * (v * b.left.image.width + u);
  const double gain_bgr[3] = {0.5 * 1.4, 0.5 * 0.6, 0.5 * 1.0};
  EXPECT_GT(pa[2], 150);  // red
  for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(pb[ch], gain_bgr[ch] * pa[ch], 1.5) << "channel " << ch;
}

}  // namespace
}  // namespace vgrasp::testing
