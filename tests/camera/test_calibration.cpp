// ceres_ba calibration: exact recovery on synthetic views (both models, mono
// and stereo), refusals, and the real-data check against cv::stereoCalibrate.
#include <gtest/gtest.h>

#include <fstream>
#include <iomanip>
#include <random>

#include "camera_test_util.h"
#include "opencv_stereo_data.h"
#include "test_util.h"
#include "vgrasp/camera/camera_io.h"
#include "vgrasp/camera/rig_file.h"
#include "vgrasp/io/yaml.h"
#include "vgrasp/math/rotation.h"

namespace vgrasp {
namespace {

std::unique_ptr<CameraCalibrator> MakeCalibrator(Value params = Value::Map()) {
  testing::LoadTestPlugins();
  return Registry::Default().Create<CameraCalibrator>("ceres_ba", params);
}

// Views of a 9x6 board (30 mm squares) seen by the chapter's rig from varied
// poses ~0.6-1 m away; noise in pixels added to every corner.
CameraCalibrationProblem Synthetic(const StereoRig& rig, int n_views, double noise_px, bool stereo,
                                   std::vector<Transform>* truth_poses = nullptr) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> U(-1, 1);
  std::normal_distribution<double> N(0, noise_px);
  CameraCalibrationProblem p;
  p.model = rig.left().model_name();
  p.width = rig.left().width();
  p.height = rig.left().height();
  while (static_cast<int>(p.left.size()) < n_views) {
    const Eigen::Vector3d axis = Eigen::Vector3d(U(rng), U(rng), 0.3 * U(rng));
    const Eigen::Matrix3d R = RotationFromAxisAngle(axis.normalized() * (0.2 + 0.4 * std::abs(U(rng))));
    const Eigen::Vector3d centre(120 * U(rng), 90 * U(rng), 800 + 150 * U(rng));
    const Transform T = MakeTransform(R, centre - R * Eigen::Vector3d(120, 75, 0));
    PatternView l, r;
    bool all = true;
    for (int y = 0; y < 6 && all; ++y)
      for (int x = 0; x < 9 && all; ++x) {
        const Eigen::Vector3d X(30.0 * x, 30.0 * y, 0);
        const auto ql = rig.ProjectLeft(T * X);
        const auto qr = rig.ProjectRight(T * X);
        all = ql && qr && rig.left().InImage(*ql, 5) && rig.right().InImage(*qr, 5);
        if (!all) break;
        l.object_points.push_back(X);
        r.object_points.push_back(X);
        l.image_points.push_back(*ql + Eigen::Vector2d(N(rng), N(rng)));
        r.image_points.push_back(*qr + Eigen::Vector2d(N(rng), N(rng)));
      }
    if (!all) continue;
    l.source = "view" + std::to_string(p.left.size());
    r.source = l.source;
    p.left.push_back(l);
    if (stereo) p.right.push_back(r);
    if (truth_poses) truth_poses->push_back(T);
  }
  return p;
}

// Noise-free synthetic views: the bundle adjustment must return the true
// parameters up to solver tolerance (1e-6 relative; the data carry no noise,
// so only convergence limits it).
TEST(CeresBa, RecoversTheChapterRigExactly) {
  testing::LoadTestPlugins();
  const StereoRig rig = LoadStereoRig();
  std::vector<Transform> poses;
  const auto problem = Synthetic(rig, 10, 0.0, true, &poses);
  const auto r = MakeCalibrator()->Calibrate(problem);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_LT(r.rms_px, 1e-6);
  const Eigen::VectorXd tl = rig.left().params(), tr = rig.right().params();
  EXPECT_LT(((r.left->params() - tl).cwiseQuotient(tl)).cwiseAbs().maxCoeff(), 1e-6) << r.left->params().transpose();
  EXPECT_LT(((r.right->params() - tr).cwiseQuotient(tr)).cwiseAbs().maxCoeff(), 1e-6) << r.right->params().transpose();
  const auto d = ComparePoses(r.T_right_left, rig.T_right_left());
  EXPECT_LT(d.translation_mm, 1e-4);
  EXPECT_LT(d.rotation_rad, 1e-8);
  ASSERT_EQ(r.T_cam_pattern.size(), poses.size());
  EXPECT_LT(ComparePoses(r.T_cam_pattern[3], poses[3]).translation_mm, 1e-4);
  EXPECT_TRUE(r.outlier_views.empty());
}

// 0.2 px noise, 15 views: parameters within tolerances that scale with the
// noise. Bounds are ~5x the spread seen over seeds (focal ±0.3%, principal
// point ±1.5 px, ku within 3% of 4e-7, baseline ±0.3 mm at ~155 mm).
TEST(CeresBa, NoisyStereoWithinTolerance) {
  testing::LoadTestPlugins();
  const StereoRig rig = LoadStereoRig();
  const auto problem = Synthetic(rig, 15, 0.2, true);
  const auto r = MakeCalibrator()->Calibrate(problem);
  ASSERT_TRUE(r.ok) << r.message;
  // RMS of the 2-D error is sigma*sqrt(2) (minus the few fitted degrees of
  // freedom): the fit explains exactly the noise, no more.
  EXPECT_NEAR(r.rms_px, 0.2 * std::sqrt(2.0), 0.02);
  const Eigen::VectorXd tl = rig.left().params(), el = r.left->params();
  EXPECT_NEAR(el[0] / tl[0], 1, 0.01);
  EXPECT_NEAR(el[1] / tl[1], 1, 0.01);
  EXPECT_NEAR(el[2], tl[2], 5);
  EXPECT_NEAR(el[3], tl[3], 5);
  EXPECT_NEAR(el[4] / tl[4], 1, 0.1);
  EXPECT_NEAR(el[5] / tl[5], 1, 0.1);
  EXPECT_NEAR(r.T_right_left.translation().norm(), rig.T_right_left().translation().norm(), 1.5);
}

TEST(CeresBa, MonoOpenCvModelAndOutlierView) {
  testing::LoadTestPlugins();
  Value p = Value::Map();
  p.Set("fx", 700.0);
  p.Set("fy", 702.0);
  p.Set("cx", 380.0);
  p.Set("cy", 290.0);
  p.Set("k1", -0.25);
  p.Set("k2", 0.08);
  p.Set("p1", 5e-4);
  p.Set("p2", -3e-4);
  auto cam = testing::MakeCamera("opencv", p);
  const StereoRig rig(cam->Clone(), cam->Clone(), Transform::Identity());
  auto problem = Synthetic(rig, 12, 0.1, false);
  // One view with 8 px of error on a third of its corners: flagged, and
  // its pull limited by the Huber loss.
  for (size_t i = 0; i < problem.left[5].image_points.size(); i += 3) problem.left[5].image_points[i].x() += 8;
  const auto r = MakeCalibrator()->Calibrate(problem);
  ASSERT_TRUE(r.ok) << r.message;
  ASSERT_EQ(r.outlier_views, std::vector<int>{5});
  const Eigen::VectorXd e = r.left->params(), t = cam->params();
  EXPECT_NEAR(e[0] / t[0], 1, 0.01);
  EXPECT_NEAR(e[4], t[4], 0.02);
}

// Ceres compares our analytic Jacobians of the pattern pose, T_right_left and
// the camera parameters with its numeric ones at every iterate and fails the
// solve if they disagree by 1e-4 relative. Run on the pinhole model: Ceres
// compares entry by entry, and the distortion columns near the image centre
// (~1e-10) differ from numeric ones by ~1e-13 of pure noise; the models' own
// parameter Jacobians are checked with scaled stencils in test_camera_models.
TEST(CeresBa, AnalyticJacobiansPassCeresGradientCheck) {
  testing::LoadTestPlugins();
  Value p = Value::Map();
  p.Set("check_gradients", true);
  p.Set("max_iterations", 5);
  Value k = Value::Map();
  k.Set("fx", 700.0);
  k.Set("fy", 702.0);
  k.Set("cx", 380.0);
  k.Set("cy", 290.0);
  auto cam = testing::MakeCamera("pinhole", k);
  const StereoRig rig(cam->Clone(), cam->Clone(), LoadStereoRig().T_right_left());
  const auto r = MakeCalibrator(p)->Calibrate(Synthetic(rig, 4, 0.3, true));
  EXPECT_TRUE(r.ok) << r.message;
}

TEST(CeresBa, RefusesTooFewViewsOrPoints) {
  testing::LoadTestPlugins();
  const StereoRig rig = LoadStereoRig();
  auto problem = Synthetic(rig, 2, 0.0, true);
  auto r = MakeCalibrator()->Calibrate(problem);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("too few views: 2 stereo pairs with the pattern; at least 3 are needed"), std::string::npos)
      << r.message;
  problem = Synthetic(rig, 4, 0.0, false);
  problem.left[1].object_points.resize(5);
  problem.left[1].image_points.resize(5);
  r = MakeCalibrator()->Calibrate(problem);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("view view1 has 5 points; at least 6 are needed"), std::string::npos) << r.message;
  problem = Synthetic(rig, 4, 0.0, true);
  problem.right.pop_back();
  r = MakeCalibrator()->Calibrate(problem);
  EXPECT_NE(r.message.find("stereo views must be paired: 4 left and 3 right views"), std::string::npos) << r.message;
  problem = Synthetic(rig, 4, 0.0, false);
  problem.model = "fisheye9";
  r = MakeCalibrator()->Calibrate(problem);
  EXPECT_NE(r.message.find("unknown camera model 'fisheye9'"), std::string::npos) << r.message;
  problem.model = "radial2";
  problem.width = 0;
  r = MakeCalibrator()->Calibrate(problem);
  EXPECT_NE(r.message.find("the image size is not set"), std::string::npos) << r.message;
  problem.width = 768;
  problem.left[2].image_points.pop_back();
  r = MakeCalibrator()->Calibrate(problem);
  EXPECT_NE(r.message.find("view view2: object and image point counts differ"), std::string::npos) << r.message;
}

// A bad parameter is an Error(kConfig) at creation, naming the component and
// the key: NaN, out of range, wrong type, a value outside the choices, unknown.
TEST(CeresBa, BadParameterIsAConfigErrorNamingTheKey) {
  struct Case {
    std::string key;
    Value value;
    std::string says;
  };
  const std::vector<Case> cases = {
      {"loss_scale_px", Value(-1.0), "must be > 0"},
      {"loss_scale_px", Value(std::nan("")), "must be a finite number"},
      {"min_points", Value(int64_t{3}), "must be in [4, "},
      {"max_iterations", Value("many"), "must be an integer"},
      {"loss", Value("l2"), "choose one of"},
      {"outlier_factr", Value(3.0), "unknown parameter"},
  };
  for (const Case& c : cases) {
    Value bad = Value::Map();
    bad.Set(c.key, c.value);
    try {
      MakeCalibrator(bad);
      ADD_FAILURE() << "accepted " << c.key;
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_EQ(e.code(), ExitCode::kConfig) << what;
      EXPECT_NE(what.find("camera_calibrator/ceres_ba: "), std::string::npos) << what;
      EXPECT_NE(what.find("'" + c.key + "'"), std::string::npos) << what;
      EXPECT_NE(what.find(c.says), std::string::npos) << what;
    }
  }
}

// The real-data check of issue 3: same corners, our opencv-model stereo RMS no
// worse than cv::stereoCalibrate's (both minimise the same sum of squares; we
// allow 1e-4 px for OpenCV's stopping rule). The radial2 fit is reported.
TEST(CeresBa, RealOpenCvStereoSetNoWorseThanOpenCv) {
  const auto set = testing::LoadOpenCvStereoSet();
  if (!set.available) GTEST_SKIP() << set.why_not;
  const auto cv = testing::OpenCvStereoCalibrate(set);
  Value plain = Value::Map();
  plain.Set("loss", "none");
  const auto ours = MakeCalibrator(plain)->Calibrate(set.Problem("opencv"));
  ASSERT_TRUE(ours.ok) << ours.message;
  const auto robust = MakeCalibrator()->Calibrate(set.Problem("opencv"));
  const auto radial2 = MakeCalibrator(plain)->Calibrate(set.Problem("radial2"));
  ASSERT_TRUE(radial2.ok) << radial2.message;
  std::cout << std::setprecision(9) << "[ measure  ] " << set.used.size() << " pairs: cv::stereoCalibrate RMS " << cv.rms_px
            << " px (from per-view errors " << cv.rms_from_views << "), ceres_ba opencv " << ours.rms_px
            << " px (huber: " << robust.rms_px << "), ceres_ba radial2 " << radial2.rms_px << " px\n";
  EXPECT_NEAR(cv.rms_px, cv.rms_from_views, 1e-6);  // same RMS definition as ours
  EXPECT_LE(ours.rms_px, cv.rms_px + 1e-4);
  // Same data, same model: the two solutions agree closely.
  EXPECT_NEAR(ours.left->params()[0], cv.K1.at<double>(0, 0), 0.01 * cv.K1.at<double>(0, 0));
  EXPECT_NEAR(ours.T_right_left.translation().norm(), cv::norm(cv.T), 0.01 * cv::norm(cv.T));
  EXPECT_LT(radial2.rms_px, 1.0);
}

TEST(CalibrateCli, RealStereoSetWritesALoadableRig) {
  testing::LoadTestPlugins();
  const auto set = testing::LoadOpenCvStereoSet();
  if (!set.available) GTEST_SKIP() << set.why_not;
  testing::TempDir tmp;
  const std::string d = testing::kOpenCvDataDir;
  const auto r = testing::RunCli("calibrate stereo --images '" + d + "/left[0-9]*.jpg' --right '" + d +
                                 "/right[0-9]*.jpg' --pattern chessboard:9x6:25 --model radial2 --json --out " +
                                 (tmp / "rig.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Value out = ParseJson(r.out);
  EXPECT_EQ(out.At("views").AsInt(), static_cast<int64_t>(set.used.size()));
  EXPECT_LT(out.At("rms_px").AsDouble(), 1.0);
  EXPECT_NE(r.err.find("detecting corners"), std::string::npos);  // progress on stderr
  const StereoRig rig = LoadStereoRig(tmp / "rig.yaml");
  EXPECT_EQ(rig.left().model_name(), "radial2");
  EXPECT_EQ(rig.left().width(), 640);
}

TEST(CalibrateCli, MonoCameraFileImports) {
  testing::LoadTestPlugins();
  const std::string d = testing::kOpenCvDataDir;
  if (!std::filesystem::exists(d + "/left01.jpg")) GTEST_SKIP() << "opencv-doc images absent";
  testing::TempDir tmp;
  const auto r = testing::RunCli("calibrate camera --images '" + d + "/left[0-9]*.jpg' --pattern chessboard:9x6:25 "
                                 "--model opencv --json --out " + (tmp / "cam.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Value out = ParseJson(r.out);
  EXPECT_LT(out.At("rms_px").AsDouble(), 0.5);
  const auto cam = ImportCamera(tmp / "cam.yaml");
  EXPECT_EQ(cam->model_name(), "opencv");
  EXPECT_DOUBLE_EQ(cam->params()[0], out.At("left").At("fx").AsDouble());
}

TEST(CalibrateCli, RefusalsAreClear) {
  testing::TempDir tmp;
  auto r = testing::RunCli("calibrate camera --images '" + (tmp / "*.png") +
                           "' --pattern chessboard:9x6:25 --out " + (tmp / "cam.yaml"));
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_NE(r.err.find("--images: no images match"), std::string::npos) << r.err;
  // A bad calibrator parameter is a configuration error (exit 3) naming the key,
  // raised before any image is read.
  r = testing::RunCli("calibrate camera --images x --pattern chessboard:9x6:25 --loss l2 --out " + (tmp / "cam.yaml"));
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("camera_calibrator/ceres_ba: parameter 'loss' is 'l2'"), std::string::npos) << r.err;
  r = testing::RunCli("calibrate camera --images x --pattern checker:9:25 --out " + (tmp / "cam.yaml"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("expected chessboard:COLSxROWS:SQUARE_MM"), std::string::npos) << r.err;
  const std::string d = testing::kOpenCvDataDir;
  if (!std::filesystem::exists(d + "/left01.jpg")) GTEST_SKIP() << "opencv-doc images absent";
  // A wrong pattern size finds nothing: refused with a hint.
  r = testing::RunCli("calibrate camera --images '" + d + "/left0[1-4].jpg' --pattern chessboard:7x7:25 --out " +
                      (tmp / "cam.yaml"));
  EXPECT_EQ(r.exit_code, 8);
  EXPECT_NE(r.err.find("chessboard was found in only 0 of 4 images; at least 3 views are needed"), std::string::npos)
      << r.err;
  r = testing::RunCli("calibrate camera --images '" + d + "/left0[1-4].jpg' --pattern chessboard:9x6:25 --model fisheye9 --out " +
                      (tmp / "cam.yaml"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--model: unknown camera model 'fisheye9'"), std::string::npos) << r.err;
  {
    // A second image of another size.
    const std::string other = tmp / "left99.pgm";
    std::ofstream(other, std::ios::binary) << "P5\n32 32\n255\n" << std::string(32 * 32, '\x80');
    std::filesystem::copy_file(d + "/left01.jpg", tmp / "left01.jpg");
    r = testing::RunCli("calibrate camera --images " + tmp.path().string() + " --pattern chessboard:9x6:25 --out " +
                        (tmp / "cam.yaml"));
    EXPECT_EQ(r.exit_code, 4);
    EXPECT_NE(r.err.find("image is 32x32 but the first image is 640x480"), std::string::npos) << r.err;
  }
  r = testing::RunCli("calibrate stereo --images '" + d + "/left0[1-4].jpg' --right '" + d +
                      "/right0[1-3].jpg' --pattern chessboard:9x6:25 --out " + (tmp / "rig.yaml"));
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_NE(r.err.find("--images gives 4 images but --right gives 3"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace vgrasp
