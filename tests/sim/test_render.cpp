// Renderer: mark corners found in the rendered image agree with the camera
// model's projection (≤ 0.3 px) for every camera model, with distortion; the
// same seed gives bit-identical images; noise and exposure behave.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <memory>

#include "renderer.h"
#include "scene.h"
#include "test_util.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/plugin/registry.h"

namespace vgrasp::sim {
namespace {

// Local fallback used only when the camera_models plugin is not available:
// an undistorted pinhole, enough to exercise the renderer.
class TestPinhole final : public CameraModel {
 public:
  TestPinhole(int w, int h, double f, double cx, double cy) : w_(w), h_(h), f_(f), cx_(cx), cy_(cy) {}
  std::string model_name() const override { return "test_pinhole"; }
  int width() const override { return w_; }
  int height() const override { return h_; }
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& p) const override {
    if (p.z() <= 0) return std::nullopt;
    return Eigen::Vector2d(f_ * p.x() / p.z() + cx_, f_ * p.y() / p.z() + cy_);
  }
  std::optional<Eigen::Vector2d> ProjectWithJacobians(const Eigen::Vector3d& p, Eigen::Matrix<double, 2, 3>*,
                                                      Eigen::MatrixXd*) const override {
    return Project(p);
  }
  Eigen::Vector3d Unproject(const Eigen::Vector2d& px) const override {
    return {(px.x() - cx_) / f_, (px.y() - cy_) / f_, 1};
  }
  Eigen::Vector2d Distort(const Eigen::Vector2d& n) const override {
    return {f_ * n.x() + cx_, f_ * n.y() + cy_};
  }
  Eigen::Vector4d intrinsics() const override { return {f_, f_, cx_, cy_}; }
  std::vector<std::string> param_names() const override { return {}; }
  Eigen::VectorXd params() const override { return {}; }
  void set_params(const Eigen::VectorXd&) override {}
  Value ToValue() const override { return Value::Map(); }
  std::unique_ptr<CameraModel> Clone() const override { return std::make_unique<TestPinhole>(*this); }

 private:
  int w_, h_;
  double f_, cx_, cy_;
};

bool LoadPlugins() { return ::vgrasp::testing::LoadBuildPlugins({{"camera_model", "radial2"}}); }

struct NamedCamera {
  std::string label;
  std::unique_ptr<CameraModel> camera;
};

std::vector<NamedCamera> Cameras() {
  std::vector<NamedCamera> out;
  if (!LoadPlugins()) {
    out.push_back({"test_pinhole", std::make_unique<TestPinhole>(768, 576, 1080, 380, 290)});
    return out;
  }
  auto make = [](const std::string& model, Value p) {
    p.Set("width", 768);
    p.Set("height", 576);
    return Registry::Default().Create<CameraModel>(model, p);
  };
  Value r2 = Value::Map();  // the chapter's left camera (Table 1)
  r2.Set("kx", 1082.3), r2.Set("ky", 1067.8), r2.Set("u0", 324.6), r2.Set("v0", 248.3);
  r2.Set("ku", 4.2180e-7), r2.Set("kv", 3.6959e-7);
  out.push_back({"radial2 (chapter left)", make("radial2", r2)});
  Value r2s = r2;  // stronger, unequal coefficients: ~10 % correction at the corners
  r2s.Set("ku", 1.2e-6), r2s.Set("kv", 0.8e-6);
  out.push_back({"radial2 strong", make("radial2", r2s)});
  Value cv = Value::Map();
  cv.Set("fx", 900.0), cv.Set("fy", 905.0), cv.Set("cx", 390.0), cv.Set("cy", 280.0);
  cv.Set("k1", -0.28), cv.Set("k2", 0.09), cv.Set("p1", 0.0012), cv.Set("p2", -0.0008);
  out.push_back({"opencv barrel", make("opencv", cv)});
  Value ph = Value::Map();
  ph.Set("fx", 1000.0), ph.Set("fy", 1010.0), ph.Set("cx", 384.0), ph.Set("cy", 288.0);
  out.push_back({"pinhole", make("pinhole", ph)});
  return out;
}

// A grey wall with a dark 100 x 100 mm square in front of it, seen by a camera at
// the world origin looking along world z (camera frame = world frame).
Scene MarkScene(const Transform& T_world_mark, double half = 50) {
  Scene s;
  s.light.direction_to_light_in_world = Eigen::Vector3d(0, 0, -1);  // flat shading from the camera side
  s.light.ambient = 0.3;
  s.light.diffuse = 0.6;
  Transform T_wall = T_world_mark;
  T_wall.translation() += T_world_mark.linear().col(2) * 2.0;  // 2 mm behind the mark
  s.AddRect("wall", T_wall, 2000, 2000, Material::Solid({0.9f, 0.9f, 0.9f}));
  s.AddRect("mark", T_world_mark, half, half, Material::Solid({0.15f, 0.15f, 0.15f}));
  return s;
}

double At(const Image& img, int u, int v) { return img.row(v)[u]; }

// Sub-pixel edge crossing along a row (dir 0) or column (dir 1) by the box-filter
// area method: a step from I_a to I_b in a window [a, b]; the coverage sum is
// exactly the edge position for a pixel-area-integrated step.
double AreaCrossing(const Image& img, int fixed, int a, int b, int dir) {
  auto I = [&](int k) { return dir == 0 ? At(img, k, fixed) : At(img, fixed, k); };
  const double Ia = I(a), Ib = I(b);
  double sum = 0;
  for (int k = a; k <= b; ++k) sum += (I(k) - Ib) / (Ia - Ib);
  return a - 0.5 + sum;
}

struct Line2 {
  Eigen::Vector2d point, dir;
};

Line2 FitLine(const std::vector<Eigen::Vector2d>& pts) {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& p : pts) c += p;
  c /= pts.size();
  Eigen::Matrix2d S = Eigen::Matrix2d::Zero();
  for (const auto& p : pts) S += (p - c) * (p - c).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(S);
  return {c, es.eigenvectors().col(1)};
}

Eigen::Vector2d Intersect(const Line2& a, const Line2& b) {
  Eigen::Matrix2d A;
  A << a.dir, -b.dir;
  const Eigen::Vector2d s = A.colPivHouseholderQr().solve(b.point - a.point);
  return a.point + s[0] * a.dir;
}

// Finds the 4 corners of the mark in the image: edge points by the area method
// along rows/columns, undistorted to normalised coordinates with the camera model
// (where the edges are straight lines), line fits, intersections, re-distorted.
std::vector<Eigen::Vector2d> FindCorners(const Image& img, const CameraModel& cam,
                                         const std::vector<Eigen::Vector3d>& corners_cam,
                                         int* points_used) {
  std::vector<Line2> lines;
  *points_used = 0;
  for (int e = 0; e < 4; ++e) {
    const Eigen::Vector3d A = corners_cam[e], B = corners_cam[(e + 1) % 4];
    // The projected (curved) edge, densely sampled, as the search guide.
    std::vector<Eigen::Vector2d> curve;
    for (int k = 0; k <= 400; ++k) curve.push_back(*cam.Project(A + (B - A) * (k / 400.0)));
    const Eigen::Vector2d d = curve.back() - curve.front();
    const int dir = std::fabs(d.x()) < std::fabs(d.y()) ? 0 : 1;  // 0: near-vertical, scan rows
    std::vector<Eigen::Vector2d> pts;
    for (size_t k = 40; k + 40 < curve.size(); k += 1) {
      // One measurement per row (or column) the edge crosses.
      const double along = dir == 0 ? curve[k].y() : curve[k].x();
      const double prev = dir == 0 ? curve[k - 1].y() : curve[k - 1].x();
      const double line = std::round(along);
      if (!((prev < line && along >= line) || (prev > line && along <= line))) continue;
      const double across = dir == 0 ? curve[k].x() : curve[k].y();
      const int c = static_cast<int>(std::round(across));
      const int a = c - 5, b = c + 5;
      const int limit = dir == 0 ? img.width : img.height;
      if (a < 0 || b >= limit) continue;
      const double x = AreaCrossing(img, static_cast<int>(line), a, b, dir);
      const Eigen::Vector2d px = dir == 0 ? Eigen::Vector2d(x, line) : Eigen::Vector2d(line, x);
      const Eigen::Vector3d ray = cam.Unproject(px);
      pts.emplace_back(ray.x(), ray.y());
    }
    EXPECT_GE(pts.size(), 30u) << "edge " << e;
    *points_used += static_cast<int>(pts.size());
    lines.push_back(FitLine(pts));
  }
  std::vector<Eigen::Vector2d> found;
  for (int c = 0; c < 4; ++c) {
    // Corner c is shared by edge c-1 (ending at it) and edge c (starting at it).
    const Eigen::Vector2d n = Intersect(lines[(c + 3) % 4], lines[c]);
    found.push_back(cam.Distort(n));
  }
  return found;
}

TEST(Renderer, MarkCornersMatchTheCameraModel) {
  const auto cameras = Cameras();
  struct Pose {
    Eigen::Vector3d omega, p;
  };
  // Mark poses that put the corners well off-centre (where distortion is largest)
  // and the edges oblique (so no edge is axis-aligned).
  const std::vector<Pose> poses = {
      {{0.25, -0.35, 0.35}, {-80, -40, 700}},
      {{-0.3, 0.2, -0.5}, {120, 90, 600}},
      {{0.1, 0.5, 1.1}, {-150, 120, 800}},
  };
  for (const auto& nc : cameras) {
    const RayTable table = RayTable::Build(*nc.camera, 4);
    double worst = 0;
    for (const auto& pose : poses) {
      const Transform T_world_mark = MakeTransform(RotationFromAxisAngle(pose.omega), pose.p);
      const Scene scene = MarkScene(T_world_mark);
      RenderOptions opt;
      opt.grayscale = true;
      const Image img = Render(scene, table, Transform::Identity(), opt);
      std::vector<Eigen::Vector3d> corners;
      for (const auto& c : {Eigen::Vector2d(-50, -50), Eigen::Vector2d(50, -50), Eigen::Vector2d(50, 50),
                            Eigen::Vector2d(-50, 50)})
        corners.push_back(T_world_mark * Eigen::Vector3d(c.x(), c.y(), 0));
      int used = 0;
      const auto found = FindCorners(img, *nc.camera, corners, &used);
      for (int c = 0; c < 4; ++c) {
        const Eigen::Vector2d expected = *nc.camera->Project(corners[c]);
        ASSERT_TRUE(nc.camera->InImage(expected, 10)) << nc.label;
        // Done-when tolerance: 0.3 px. The 4-sample anti-aliasing quantises each
        // row's coverage to 1/4 px; a line fit over ~100 oblique rows averages that
        // to a few hundredths, so 0.3 px leaves room but catches a wrong ray table.
        EXPECT_LT((found[c] - expected).norm(), 0.3)
            << nc.label << " corner " << c << " expected " << expected.transpose() << " found "
            << found[c].transpose();
        worst = std::max(worst, (found[c] - expected).norm());
      }
    }
    std::printf("  %-24s worst corner error %.3f px\n", nc.label.c_str(), worst);
  }
}

TEST(Renderer, DistortionIsActuallyApplied) {
  // The same mark seen through the strong radial2 camera and through an
  // undistorted one with equal intrinsics: corners differ by pixels, so the
  // previous test would fail if the ray table ignored distortion.
  if (!LoadPlugins()) GTEST_SKIP() << "camera_models plugin not built";
  Value p = Value::Map();
  p.Set("kx", 1082.3), p.Set("ky", 1067.8), p.Set("u0", 324.6), p.Set("v0", 248.3);
  p.Set("width", 768), p.Set("height", 576);
  p.Set("ku", 1.2e-6), p.Set("kv", 0.8e-6);
  const auto distorted = Registry::Default().Create<CameraModel>("radial2", p);
  const Eigen::Vector3d corner(-250, -180, 700);
  const Eigen::Vector2d real = *distorted->Project(corner);
  const Eigen::Vector2d ideal = distorted->UndistortPixel(real);
  EXPECT_GT((real - ideal).norm(), 5.0);
}

TEST(Renderer, SameSeedGivesBitIdenticalImages) {
  const auto cameras = Cameras();
  const CameraModel& cam = *cameras.front().camera;
  const RayTable table = RayTable::Build(cam);
  Scene scene = MarkScene(MakeTransform(RotationFromAxisAngle({0.2, 0.1, 0.3}), {0, 0, 800}));
  scene.AddRect("floor", MakeTransform(RotX(M_PI / 2), {0, 300, 0}), 3000, 3000,
                Material::Noise({0.5f, 0.4f, 0.3f}, 200, 0.3f));
  scene.AddSphere("ball", MakeTransform(Eigen::Matrix3d::Identity(), {200, 100, 600}), 60,
                  Material::Solid({0.1f, 0.2f, 0.8f}));
  RenderOptions opt;
  opt.noise_sigma = 2.5;
  opt.seed = 42;
  opt.frame_index = 7;
  const Image a = Render(scene, table, Transform::Identity(), opt);
  const Image b = Render(scene, table, Transform::Identity(), opt);
  ASSERT_EQ(a.pixels->size(), b.pixels->size());
  EXPECT_TRUE(*a.pixels == *b.pixels);
  // Another seed (or frame) changes the noise, not the scene.
  opt.seed = 43;
  const Image c = Render(scene, table, Transform::Identity(), opt);
  EXPECT_FALSE(*a.pixels == *c.pixels);
  double mean_diff = 0;
  for (size_t i = 0; i < a.pixels->size(); ++i) mean_diff += std::abs(int((*a.pixels)[i]) - int((*c.pixels)[i]));
  mean_diff /= a.pixels->size();
  // Two independent N(0, 2.5²) samples differ by 2.5·√2·√(2/π) ≈ 2.8 levels on average.
  EXPECT_NEAR(mean_diff, 2.8, 0.5);
}

TEST(Renderer, LambertShadingAndExposure) {
  TestPinhole cam(64, 48, 60, 32, 24);
  const RayTable table = RayTable::Build(cam, 1);
  Scene s;
  s.light.ambient = 0.2;
  s.light.diffuse = 0.8;
  // Wall facing the camera; light at 60° from its normal → 0.2 + 0.8 · 0.5 = 0.6.
  s.AddRect("wall", MakeTransform(Eigen::Matrix3d::Identity(), {0, 0, 1000}), 5000, 5000,
            Material::Solid({0.5f, 0.5f, 0.5f}));
  s.light.direction_to_light_in_world = Eigen::Vector3d(std::sin(M_PI / 3), 0, -std::cos(M_PI / 3));
  RenderOptions opt;
  opt.grayscale = true;
  Image img = Render(s, table, Transform::Identity(), opt);
  EXPECT_NEAR(At(img, 32, 24), 255 * 0.5 * 0.6, 0.6);
  opt.exposure = 1.5;
  img = Render(s, table, Transform::Identity(), opt);
  EXPECT_NEAR(At(img, 32, 24), 1.5 * 255 * 0.5 * 0.6, 0.6);
}

TEST(Renderer, NearestSurfaceWinsAndBackgroundElsewhere) {
  TestPinhole cam(80, 60, 70, 40, 30);
  const RayTable table = RayTable::Build(cam, 4);
  Scene s;
  s.light.ambient = 1.0;
  s.light.diffuse = 0.0;
  s.background = {0, 0, 0};
  s.AddRect("far", MakeTransform(Eigen::Matrix3d::Identity(), {0, 0, 2000}), 300, 300,
            Material::Solid({0.2f, 0.2f, 0.2f}));
  s.AddCylinder("near", MakeTransform(RotX(-M_PI / 2), {0, -500, 1000}), 50, 1000,
                Material::Solid({1.0f, 1.0f, 1.0f}));
  RenderOptions opt;
  opt.grayscale = true;
  const Image img = Render(s, table, Transform::Identity(), opt);
  EXPECT_EQ(At(img, 40, 30), 255);          // cylinder in front of the wall
  EXPECT_NEAR(At(img, 40 + 8, 30), 51, 1);  // wall beside it (0.2 · 255)
  EXPECT_EQ(At(img, 1, 1), 0);              // nothing: background
}

TEST(Renderer, MotionBlurSmearsEdges) {
  TestPinhole cam(120, 90, 100, 60, 45);
  const RayTable table = RayTable::Build(cam, 4);
  Scene s;
  s.light.ambient = 1.0;
  s.light.diffuse = 0.0;
  s.AddRect("wall", MakeTransform(Eigen::Matrix3d::Identity(), {0, 0, 1000}), 5000, 5000,
            Material::Solid({0.1f, 0.1f, 0.1f}));
  s.AddRect("bar", MakeTransform(Eigen::Matrix3d::Identity(), {0, 0, 999}), 50, 2000,
            Material::Solid({0.9f, 0.9f, 0.9f}));
  RenderOptions opt;
  opt.grayscale = true;
  const Transform T0 = Transform::Identity();
  Transform T1 = T0;
  T1.translation().x() = 100;  // the camera moves 10 px sideways during the exposure
  auto mid_tones = [](const Image& img) {
    int n = 0;
    for (int u = 0; u < img.width; ++u) n += img.row(45)[u] > 40 && img.row(45)[u] < 215;
    return n;
  };
  const Image sharp = Render(s, table, T0, opt);
  opt.blur_steps = 9;
  const Image blurred = Render(s, table, T0, opt, &T1);
  // Sharp: only the anti-aliased edge pixels are mid-grey (≤ 2 per edge);
  // blurred: ramps about 10 px wide on both sides of the bar.
  EXPECT_LE(mid_tones(sharp), 4);
  EXPECT_GE(mid_tones(blurred), 14);
}

// The anti-aliasing sub-sample rays are bilinear in the tile's exact centre
// rays (extrapolated at tile borders), not the model's own Unproject: they must
// stay within 3e-3 px of the exact ray for every model, including the strong
// lenses here (radial2 strong, opencv barrel k1 = -0.28). The bound: bilinear
// error ~ |d2ray/dpixel2| / 8 px^2; measured worst 1.5e-3 px (radial2 strong,
// 16 samples reaching 0.47 px from the centre), 0.9e-3 px (opencv barrel),
// 4e-5 px (pinhole: float rounding). A wrong offset or weight (a sample from the
// neighbouring position of a 16-sample grid) is >= 1/16 px off.
TEST(Renderer, InterpolatedSubSampleRaysMatchTheModel) {
  const auto cameras = Cameras();
  for (const auto& nc : cameras) {
    SCOPED_TRACE(nc.label);
    const CameraModel& cam = *nc.camera;
    for (int samples : {4, 16}) {
      const RayTable table = RayTable::Build(cam, samples);
      const double f = cam.intrinsics()[0];  // normalised units -> pixels
      double worst = 0;
      for (int v = 0; v < table.height; v += 7)
        for (int u = 0; u < table.width; u += 5) {
          const size_t q = table.SampleIndex(u, v);
          for (int k = 0; k < samples; ++k) {
            const Eigen::Vector3d r = cam.Unproject(
                {u + table.sub_offsets[2 * k], v + table.sub_offsets[2 * k + 1]});
            const double e = std::hypot(table.sx[q + k] - r.x() / r.z(), table.sy[q + k] - r.y() / r.z()) * f;
            worst = std::max(worst, e);
          }
        }
      EXPECT_LT(worst, 3e-3) << samples << " samples";
      // The lazy table computes the same rays tile by tile.
      const auto lazy = RayTable::BuildLazy(cam, samples);
      const int tile = table.tiles_x + 1;
      lazy->PrepareSamples(tile);
      const size_t q0 = table.SampleIndex(RayTable::kTile, RayTable::kTile);
      for (size_t i = q0; i < q0 + RayTable::kTile * RayTable::kTile * samples; ++i) {
        ASSERT_EQ(lazy->sx[i], table.sx[i]);
        ASSERT_EQ(lazy->sy[i], table.sy[i]);
      }
    }
  }
}

TEST(Renderer, RejectsBadSampleCount) {
  TestPinhole cam(8, 8, 10, 4, 4);
  try {
    RayTable::Build(cam, 3);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("antialias samples must be 1, 4, 8 or 16"), std::string::npos);
  }
}

}  // namespace
}  // namespace vgrasp::sim
