// Camera model properties over every model of the camera_models plugin:
// round trips over the whole image, analytic vs numeric Jacobians, and
// equivalence of the opencv model with cv::projectPoints / cv::undistortPoints.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>

#include <cmath>
#include <random>

#include "camera_test_util.h"
#include "vgrasp/error.h"

namespace vgrasp {
namespace {

using testing::MakeCamera;

struct Case {
  std::string label, model;
  Value params;
};

Value Params(std::initializer_list<std::pair<const char*, double>> kv) {
  Value v = Value::Map();
  for (const auto& [k, x] : kv) v.Set(k, x);
  return v;
}

std::vector<Case> Cases() {
  return {
      {"radial2_chapter_left", "radial2",
       Params({{"kx", 1082.3}, {"ky", 1067.8}, {"u0", 324.6}, {"v0", 248.3}, {"ku", 4.2180e-7}, {"kv", 3.6959e-7}})},
      {"radial2_chapter_right", "radial2",
       Params({{"kx", 1252.2}, {"ky", 1242.3}, {"u0", 335.0}, {"v0", 292.0}, {"ku", 3.4849e-7}, {"kv", 3.6927e-7}})},
      // Pincushion correction and very different u/v coefficients.
      {"radial2_negative", "radial2",
       Params({{"kx", 800}, {"ky", 820}, {"u0", 390}, {"v0", 280}, {"ku", -3e-7}, {"kv", 1e-7}})},
      {"opencv_plumb_bob", "opencv",
       Params({{"fx", 700}, {"fy", 705}, {"cx", 380}, {"cy", 290}, {"k1", -0.28}, {"k2", 0.09},
               {"p1", 1.2e-3}, {"p2", -6e-4}, {"k3", -0.01}})},
      {"opencv_rational", "opencv",
       Params({{"fx", 650}, {"fy", 648}, {"cx", 370}, {"cy", 300}, {"k1", 0.4}, {"k2", -0.05},
               {"p1", -8e-4}, {"p2", 5e-4}, {"k3", 0.002}, {"k4", 0.6}, {"k5", 0.01}, {"k6", 0.001}})},
      {"pinhole", "pinhole", Params({{"fx", 900}, {"fy", 910}, {"cx", 383.5}, {"cy", 287.5}})},
  };
}

class CameraModelProperty : public ::testing::TestWithParam<Case> {};

// project(unproject(p)) == p at every pixel centre of the image and at the
// image's outer corners. 1e-9 px: both directions are exact up to rounding
// (closed form one way, Newton to machine precision the other), so anything
// above ~1e-11 px would be a bug, not noise.
TEST_P(CameraModelProperty, RoundTripOverWholeImage) {
  const auto cam = MakeCamera(GetParam().model, GetParam().params);
  double worst = 0;
  auto check = [&](double u, double v) {
    const Eigen::Vector2d px(u, v);
    const Eigen::Vector3d ray = cam->Unproject(px);
    ASSERT_DOUBLE_EQ(ray.z(), 1.0);
    const auto back = cam->Project(ray * 937.0);  // any depth: the ray is what matters
    ASSERT_TRUE(back.has_value()) << u << "," << v;
    worst = std::max(worst, (*back - px).norm());
    // Ideal-pixel helpers are the same round trip through K.
    worst = std::max(worst, (cam->DistortPixel(cam->UndistortPixel(px)) - px).norm());
  };
  for (int v = 0; v < cam->height(); ++v)
    for (int u = 0; u < cam->width(); ++u) check(u, v);
  for (double u : {-0.5, cam->width() - 0.5})
    for (double v : {-0.5, cam->height() - 0.5}) check(u, v);
  EXPECT_LT(worst, 1e-9) << GetParam().label;
}

// Analytic Jacobians vs finite differences at random points across the field
// of view, relative tolerance 1e-6 (step sizes justified below).
TEST_P(CameraModelProperty, JacobiansMatchFiniteDifferences) {
  const auto cam = MakeCamera(GetParam().model, GetParam().params);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0, 1);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector2d px(U(rng) * (cam->width() - 1), U(rng) * (cam->height() - 1));
    const Eigen::Vector3d p = cam->Unproject(px) * (300 + 2000 * U(rng));
    Eigen::Matrix<double, 2, 3> Jp;
    Eigen::MatrixXd Jk;
    const auto proj = cam->ProjectWithJacobians(p, &Jp, &Jk);
    ASSERT_TRUE(proj);
    EXPECT_LT((*proj - *cam->Project(p)).norm(), 1e-12);
    ASSERT_EQ(Jk.rows(), 2);
    ASSERT_EQ(Jk.cols(), cam->num_params());
    for (int i = 0; i < 3; ++i) {
      const double h = 1e-6 * p.norm();
      Eigen::Vector3d a = p, b = p;
      a[i] += h;
      b[i] -= h;
      const Eigen::Vector2d num = (*cam->Project(a) - *cam->Project(b)) / (2 * h);
      EXPECT_LT((num - Jp.col(i)).norm(), 1e-6 * std::max(1.0, Jp.col(i).norm()))
          << GetParam().label << " point column " << i;
    }
    const Eigen::VectorXd theta = cam->params();
    auto moved = cam->Clone();
    for (int i = 0; i < theta.size(); ++i) {
      // Five-point stencil, h = 1e-3 of the parameter (1e-3 when it is 0):
      // truncation O((h/scale)^4) stays < 1e-12 even for ku, whose nonlinearity
      // scale is 1/r^2 ~ 3e-6, and the pixel moves by >1e-7 px, far above the
      // ~1e-13 px rounding of a projection.
      const double h = 1e-3 * (theta[i] == 0 ? 1.0 : std::abs(theta[i]));
      auto at = [&](double delta) {
        Eigen::VectorXd t = theta;
        t[i] += delta;
        moved->set_params(t);
        return *moved->Project(p);
      };
      const Eigen::Vector2d num = (-at(2 * h) + 8 * at(h) - 8 * at(-h) + at(-2 * h)) / (12 * h);
      EXPECT_LT((num - Jk.col(i)).norm(), 1e-6 * std::max(1.0, Jk.col(i).norm()))
          << GetParam().label << " parameter " << cam->param_names()[i];
    }
  }
}

TEST_P(CameraModelProperty, ParamsAndValueRoundTrip) {
  const auto cam = MakeCamera(GetParam().model, GetParam().params);
  EXPECT_EQ(cam->model_name(), GetParam().model);
  EXPECT_EQ(static_cast<int>(cam->params().size()), cam->num_params());
  Value v = cam->ToValue();
  EXPECT_EQ(v.At("model").AsString(), GetParam().model);
  v.Erase("model");
  const auto again = MakeCamera(GetParam().model, v);
  EXPECT_EQ(again->params(), cam->params());
  for (const auto& [key, value] : GetParam().params.entries())
    EXPECT_EQ(cam->ToValue().At(key).AsDouble(), value.AsDouble()) << key;
}

TEST_P(CameraModelProperty, BehindTheCameraIsNotProjected) {
  const auto cam = MakeCamera(GetParam().model, GetParam().params);
  EXPECT_FALSE(cam->Project({10, 20, 0}).has_value());
  EXPECT_FALSE(cam->Project({10, 20, -500}).has_value());
  // The optical axis hits the principal point, in every model.
  const auto c = cam->Project({0, 0, 1000});
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->x(), cam->intrinsics()[2], 1e-12);
  EXPECT_NEAR(c->y(), cam->intrinsics()[3], 1e-12);
}

INSTANTIATE_TEST_SUITE_P(AllModels, CameraModelProperty, ::testing::ValuesIn(Cases()),
                         [](const auto& info) { return info.param.label; });

// eq. 5 written out by hand: the radial2 model's Unproject is exactly it.
TEST(Radial2Camera, UnprojectIsEquation5) {
  const auto cam = testing::ChapterLeft();
  const double kx = 1082.3, ky = 1067.8, u0 = 324.6, v0 = 248.3, ku = 4.2180e-7, kv = 3.6959e-7;
  for (double u : {0.0, 100.0, 324.6, 500.0, 767.0})
    for (double v : {0.0, 248.3, 400.0, 575.0}) {
      const double r2 = (u - u0) * (u - u0) + (v - v0) * (v - v0);
      const double ui = u0 + (u - u0) * (1 + ku * r2), vi = v0 + (v - v0) * (1 + kv * r2);
      const Eigen::Vector3d ray = cam->Unproject({u, v});
      EXPECT_NEAR(ray.x(), (ui - u0) / kx, 1e-15);
      EXPECT_NEAR(ray.y(), (vi - v0) / ky, 1e-15);
    }
  // The chapter's coefficients correct the far corner by ~13% of its radius
  // (positive ku: the real image is compressed towards the centre).
  const Eigen::Vector2d corner(767, 575);
  const Eigen::Vector2d ideal = cam->UndistortPixel(corner);
  EXPECT_GT((ideal - Eigen::Vector2d(u0, v0)).norm(), 1.1 * (corner - Eigen::Vector2d(u0, v0)).norm());
}

TEST(Radial2Camera, FoldedRegionIsNotProjected) {
  // With ku < 0 eq. 5 folds over at 1 + 3 ku r² = 0 (r ≈ 577 px for ku = -1e-6):
  // ideal points beyond its image have no real pixel.
  const auto cam = MakeCamera("radial2", Params({{"kx", 500}, {"ky", 500}, {"u0", 384}, {"v0", 288}, {"ku", -1e-6}, {"kv", -1e-6}}));
  EXPECT_TRUE(cam->Project({0.2, 0.1, 1}).has_value());
  EXPECT_FALSE(cam->Project({3, 0, 1}).has_value());
  EXPECT_FALSE(cam->Distort({3, 0}).allFinite());
}

TEST(CameraModelErrors, BadParametersAreRejectedWithTheirKey) {
  try {
    MakeCamera("radial2", Params({{"kx", -5}, {"ky", 1000}, {"u0", 1}, {"v0", 1}}));
    FAIL() << "negative focal length accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("kx must be a positive focal length"), std::string::npos) << e.what();
  }
  try {
    MakeCamera("opencv", Params({{"fx", 500}, {"fy", 500}, {"cx", 1}, {"cy", 1}}), 0, 480);
    FAIL() << "zero width accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("image width must be a positive pixel count"), std::string::npos) << e.what();
  }
}

// ----- OpenCV equivalence -----

cv::Mat CvK(const CameraModel& cam) {
  const Eigen::Vector4d k = cam.intrinsics();
  return (cv::Mat_<double>(3, 3) << k[0], 0, k[2], 0, k[1], k[3], 0, 0, 1);
}
cv::Mat CvDist(const CameraModel& cam) {
  const Eigen::VectorXd p = cam.params();
  cv::Mat d = cv::Mat::zeros(1, 8, CV_64F);
  if (cam.model_name() == "opencv")
    for (int i = 0; i < 8; ++i) d.at<double>(i) = p[4 + i];
  return d;
}

class OpenCvEquivalence : public ::testing::TestWithParam<int> {};

// Same formula, both in double: agreement to rounding (1e-9 px is ~1e4 ulps at
// 1000 px, generous for a few dozen flops).
TEST_P(OpenCvEquivalence, ProjectPointsAgrees) {
  const Case c = Cases()[GetParam()];
  const auto cam = MakeCamera(c.model, c.params);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1, 1);
  std::vector<cv::Point3d> pts;
  for (int i = 0; i < 500; ++i) pts.emplace_back(400 * U(rng), 300 * U(rng), 900 + 300 * U(rng));
  std::vector<cv::Point2d> cv_px;
  cv::projectPoints(pts, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), CvK(*cam), CvDist(*cam), cv_px);
  for (size_t i = 0; i < pts.size(); ++i) {
    const auto px = cam->Project({pts[i].x, pts[i].y, pts[i].z});
    ASSERT_TRUE(px);
    EXPECT_NEAR(px->x(), cv_px[i].x, 1e-9);
    EXPECT_NEAR(px->y(), cv_px[i].y, 1e-9);
  }
}

// cv::undistortPoints iterates a fixed point; with its default 5 iterations it
// is not converged for strong distortion, so we ask it to converge (EPS 1e-14,
// up to 1000 iterations) and compare normalised coordinates to 1e-9 (≈1e-6 px).
// The fixed point converges linearly; its residual, not ours, sets the bound:
// our own Newton solution round-trips to 1e-9 px (test above).
TEST_P(OpenCvEquivalence, UndistortPointsAgrees) {
  const Case c = Cases()[GetParam()];
  const auto cam = MakeCamera(c.model, c.params);
  std::vector<cv::Point2d> px;
  for (int v = 0; v < cam->height(); v += 23)
    for (int u = 0; u < cam->width(); u += 29) px.emplace_back(u, v);
  std::vector<cv::Point2d> cv_n;
  cv::undistortPoints(px, cv_n, CvK(*cam), CvDist(*cam), cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 1000, 1e-14));
  double worst = 0;
  for (size_t i = 0; i < px.size(); ++i) {
    const Eigen::Vector3d ray = cam->Unproject({px[i].x, px[i].y});
    worst = std::max(worst, (Eigen::Vector2d(ray.x(), ray.y()) - Eigen::Vector2d(cv_n[i].x, cv_n[i].y)).norm());
  }
  EXPECT_LT(worst, 1e-9) << c.label;
}

INSTANTIATE_TEST_SUITE_P(OpenCvModels, OpenCvEquivalence, ::testing::Values(3, 4, 5));

}  // namespace
}  // namespace vgrasp
