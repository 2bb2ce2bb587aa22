// Import/export of OpenCV, ROS and Kalibr camera files, and radial2 <-> opencv
// conversion by fitting over the image.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <filesystem>
#include <fstream>

#include "camera_test_util.h"
#include "test_util.h"
#include "vgrasp/camera/camera_io.h"
#include "vgrasp/camera/rig_file.h"
#include "vgrasp/io/resources.h"

namespace vgrasp {
namespace {

using testing::MakeCamera;

std::unique_ptr<CameraModel> SampleOpenCv(double shift = 0) {
  Value p = Value::Map();
  p.Set("fx", 535.9 + shift);
  p.Set("fy", 536.2);
  p.Set("cx", 342.3);
  p.Set("cy", 235.6);
  p.Set("k1", -0.266);
  p.Set("k2", -0.0386);
  p.Set("p1", 1.78e-3);
  p.Set("p2", -2.8e-4);
  p.Set("k3", 0.238);
  return MakeCamera("opencv", p, 640, 480);
}

void Write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

TEST(CameraIo, ImportsOpenCvSampleFile) {
  const std::string path = "/usr/share/doc/opencv-doc/examples/data/left_intrinsics.yml";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " absent (package opencv-doc)";
  testing::LoadTestPlugins();
  const auto cam = ImportCamera(path);
  EXPECT_EQ(cam->model_name(), "opencv");
  EXPECT_EQ(cam->width(), 640);
  EXPECT_EQ(cam->height(), 480);
  // Values as printed in the file.
  EXPECT_DOUBLE_EQ(cam->params()[0], 5.3591573396163199e+02);
  EXPECT_DOUBLE_EQ(cam->params()[2], 3.4228315473308373e+02);
  EXPECT_DOUBLE_EQ(cam->params()[4], -2.6637260909660682e-01);
  EXPECT_DOUBLE_EQ(cam->params()[8], 2.3839153080878486e-01);
}

// What we write, OpenCV reads (exact: %.17g round-trips doubles).
TEST(CameraIo, OpenCvExportReadsBackInOpenCv) {
  testing::TempDir tmp;
  const auto cam = SampleOpenCv();
  Write(tmp / "cam.yml", ExportCamera(*cam, CameraFileFormat::kOpenCv));
  cv::FileStorage fs(tmp / "cam.yml", cv::FileStorage::READ);
  ASSERT_TRUE(fs.isOpened());
  cv::Mat K, D;
  fs["camera_matrix"] >> K;
  fs["distortion_coefficients"] >> D;
  EXPECT_EQ(static_cast<int>(fs["image_width"]), 640);
  EXPECT_EQ(K.at<double>(0, 0), 535.9);
  EXPECT_EQ(K.at<double>(1, 2), 235.6);
  ASSERT_EQ(D.total(), 5u);
  EXPECT_EQ(D.at<double>(4), 0.238);
  const auto again = ImportCamera(tmp / "cam.yml");
  EXPECT_EQ(again->params(), cam->params());
}

TEST(CameraIo, RosAndKalibrRoundTrips) {
  testing::TempDir tmp;
  const auto cam = SampleOpenCv();
  Write(tmp / "ros.yaml", ExportCamera(*cam, CameraFileFormat::kRos, "left"));
  const auto ros = ImportCamera(tmp / "ros.yaml");
  EXPECT_EQ(ros->params(), cam->params());
  EXPECT_EQ(DetectCameraFileFormat(LoadDocument(tmp / "ros.yaml")), CameraFileFormat::kRos);

  // Kalibr's radtan has no k3: a k3 = 0 rig round-trips, and T is written in metres.
  Eigen::VectorXd p = cam->params();
  p[8] = 0;
  auto left = cam->Clone(), right = cam->Clone();
  left->set_params(p);
  p[0] += 20;
  right->set_params(p);
  const Transform T = MakeTransform(Eigen::AngleAxisd(0.05, Eigen::Vector3d(0.2, 1, 0.1).normalized()).toRotationMatrix(),
                                    Eigen::Vector3d(-120.5, 1.25, 3.0));
  const StereoRig rig(std::move(left), std::move(right), T);
  const std::string text = ExportStereoRig(rig, CameraFileFormat::kKalibr);
  EXPECT_NE(text.find("-0.1205"), std::string::npos) << text;  // metres
  Write(tmp / "camchain.yaml", text);
  const StereoRig back = ImportStereoRig(tmp / "camchain.yaml");
  EXPECT_EQ(back.left().params(), rig.left().params());
  EXPECT_EQ(back.right().params(), rig.right().params());
  EXPECT_LT((back.T_right_left().matrix() - T.matrix()).cwiseAbs().maxCoeff(), 1e-12);

  // OpenCV stereo (M1 D1 M2 D2 R T) too.
  Write(tmp / "stereo.yml", ExportStereoRig(rig, CameraFileFormat::kOpenCv));
  const StereoRig cvrig = ImportStereoRig(tmp / "stereo.yml");
  EXPECT_EQ(cvrig.right().params(), rig.right().params());
  EXPECT_LT((cvrig.T_right_left().matrix() - T.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  cv::FileStorage fs(tmp / "stereo.yml", cv::FileStorage::READ);
  cv::Mat Tcv;
  fs["T"] >> Tcv;
  EXPECT_EQ(Tcv.at<double>(0), -120.5);
}

TEST(CameraIo, Radial2MustBeConvertedFirst) {
  try {
    ExportCamera(*testing::ChapterLeft(), CameraFileFormat::kRos);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kBadInput);
    EXPECT_NE(std::string(e.what()).find("a radial2 camera cannot be written as a ROS camera_info file"),
              std::string::npos) << e.what();
  }
}

TEST(CameraIo, UnsupportedContentNamesKeyAndLine) {
  testing::LoadTestPlugins();
  testing::TempDir tmp;
  Write(tmp / "fish.yaml",
        "cam0:\n  camera_model: pinhole\n  intrinsics: [400, 400, 320, 240]\n"
        "  distortion_model: equidistant\n  distortion_coeffs: [0.1, 0, 0, 0]\n  resolution: [640, 480]\n");
  try {
    ImportCamera(tmp / "fish.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("fish.yaml:4: cam0.distortion_model: Kalibr distortion_model 'equidistant' is not supported"),
              std::string::npos) << e.what();
  }
  Write(tmp / "other.yaml", "hello: 1\n");
  try {
    ImportCamera(tmp / "other.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not a camera file this version understands"), std::string::npos) << e.what();
  }
  Write(tmp / "short.yml", "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\ncamera_matrix: !!opencv-matrix\n"
                           "   rows: 3\n   cols: 3\n   dt: d\n   data: [ 500., 0., 320., 0., 500., 240., 0., 0. ]\n"
                           "distortion_coefficients: [0.1, 0.2, 0, 0]\n");
  try {
    ImportCamera(tmp / "short.yml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("short.yml:9: camera_matrix.data: has 8 numbers but rows x cols = 9"),
              std::string::npos) << e.what();
  }
  EXPECT_THROW(ParseCameraFileFormat("matlab"), Error);
}

// Every refusal of a foreign camera file names what is wrong (and where).
struct BadFile {
  std::string label, text, expect;
  bool stereo = false;
};

class CameraFileErrors : public ::testing::TestWithParam<BadFile> {};

TEST_P(CameraFileErrors, AreExplained) {
  testing::LoadTestPlugins();
  testing::TempDir tmp;
  const std::string path = tmp / "cam.yaml";
  Write(path, GetParam().text);
  try {
    if (GetParam().stereo)
      ImportStereoRig(path);
    else
      ImportCamera(path);
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(GetParam().expect), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cam.yaml"), std::string::npos) << e.what();
  }
}

const std::string kK = "camera_matrix: {rows: 3, cols: 3, data: [500, 0, 320, 0, 500, 240, 0, 0, 1]}\n";
const std::string kSize = "image_width: 640\nimage_height: 480\n";
const std::string kKalibr = "  camera_model: pinhole\n  intrinsics: [400, 400, 320, 240]\n  resolution: [640, 480]\n";

INSTANTIATE_TEST_SUITE_P(
    Foreign, CameraFileErrors,
    ::testing::Values(
        BadFile{"skew", kSize + "camera_matrix: {rows: 3, cols: 3, data: [500, 2, 320, 0, 500, 240, 0, 0, 1]}\n"
                        "distortion_coefficients: [0, 0, 0, 0, 0]\n", "camera matrix has skew"},
        BadFile{"coefficient_count", kSize + kK + "distortion_coefficients: [0.1, 0.2, 0.3]\n",
                "OpenCV distortion has 4, 5, 8, 12 or 14 coefficients, found 3"},
        BadFile{"thin_prism", kSize + kK + "distortion_coefficients: [0, 0, 0, 0, 0, 0, 0, 0, 0.01, 0, 0, 0]\n",
                "thin-prism and tilt coefficients (beyond k6) are not supported"},
        BadFile{"ros_model", kSize + kK + "distortion_model: equidistant\ndistortion_coefficients: [0, 0, 0, 0]\n",
                "ROS distortion_model 'equidistant' is not supported"},
        BadFile{"size_missing", kK + "distortion_coefficients: [0, 0, 0, 0, 0]\n", "missing required key"},
        BadFile{"kalibr_model", "cam0:\n  camera_model: omni\n  intrinsics: [1, 400, 400, 320, 240]\n  resolution: [640, 480]\n",
                "Kalibr camera_model 'omni' is not supported"},
        BadFile{"kalibr_intrinsics", "cam0:\n  camera_model: pinhole\n  intrinsics: [400, 400, 320]\n  resolution: [640, 480]\n",
                "Kalibr intrinsics must be [fu, fv, pu, pv]"},
        BadFile{"kalibr_radtan", "cam0:\n" + kKalibr + "  distortion_model: radtan\n  distortion_coeffs: [0.1, 0.2]\n",
                "Kalibr radtan has 4 coefficients"},
        BadFile{"opencv_stereo_keys", kSize + kK + "distortion_coefficients: [0, 0, 0, 0, 0]\n",
                "an OpenCV stereo file needs M1, D1, M2, D2, R, T", true},
        BadFile{"opencv_stereo_R", kSize + "M1: [[500, 0, 320], [0, 500, 240], [0, 0, 1]]\nD1: [0, 0, 0, 0]\n"
                "M2: [[500, 0, 320], [0, 500, 240], [0, 0, 1]]\nD2: [0, 0, 0, 0]\nR: [[1, 0, 0], [0, 2, 0], [0, 0, 1]]\n"
                "T: [-100, 0, 0]\n", "R is not a rotation", true},
        BadFile{"ros_is_mono", kSize + kK + "distortion_model: plumb_bob\ndistortion_coefficients: [0, 0, 0, 0, 0]\n",
                "a ROS camera_info file holds one camera", true},
        BadFile{"not_a_rig", "hello: 1\n", "not a stereo rig file this version understands", true}),
    [](const auto& info) { return info.param.label; });

TEST(CameraIo, KalibrExportRefusesK3) {
  try {
    ExportCamera(*SampleOpenCv(), CameraFileFormat::kKalibr);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("Kalibr's radtan model has only k1 k2 p1 p2"), std::string::npos) << e.what();
  }
}

// radial2 → opencv over the chapter's image. Brown–Conrady has one radial
// polynomial for both axes while radial2 has separate ku, kv, so the fit cannot
// be exact; we require the disagreement the fit reports to be the one we
// measure independently, and small compared with corner detection noise.
TEST(CameraFit, ChapterRadial2ToOpenCvAndBack) {
  const auto src = testing::ChapterLeft();
  const CameraFit fit = FitCameraModel(*src, "opencv");
  ASSERT_TRUE(fit.ok) << fit.message;
  EXPECT_EQ(fit.model->model_name(), "opencv");
  double worst = 0;
  for (int v = 0; v < 576; v += 4)
    for (int u = 0; u < 768; u += 4)
      worst = std::max(worst, (*fit.model->Project(src->Unproject({u, v})) - Eigen::Vector2d(u, v)).norm());
  EXPECT_LE(worst, fit.max_px + 1e-12);
  std::cout << "[ measure  ] chapter left radial2 -> opencv: max " << fit.max_px << " px, rms " << fit.rms_px << " px\n";
  CameraFitOptions rational;
  rational.rational = true;
  const CameraFit fit8 = FitCameraModel(*src, "opencv", rational);
  std::cout << "[ measure  ] chapter left radial2 -> opencv rational: max " << fit8.max_px << " px, rms " << fit8.rms_px << " px\n";
  // Regression guards at ~1.25x the measured values (1.96 px / 0.35 px rms on
  // 2026-12-12): the fit is deterministic, so a jump means the fitter broke.
  EXPECT_LT(fit.max_px, 2.5);
  EXPECT_LT(fit.rms_px, 0.45);
  EXPECT_LE(fit8.rms_px, fit.rms_px + 1e-9);  // more coefficients never fit worse

  // A radial2 camera fits itself exactly (sanity of the fitter).
  const CameraFit self = FitCameraModel(*src, "radial2");
  EXPECT_LT(self.max_px, 1e-6);
  EXPECT_LT((self.model->params() - src->params()).cwiseQuotient(src->params()).cwiseAbs().maxCoeff(), 1e-6);

  // opencv → radial2 of the OpenCV sample lens (k3 and tangential terms radial2 lacks).
  const CameraFit back = FitCameraModel(*SampleOpenCv(), "radial2");
  ASSERT_TRUE(back.ok);
  std::cout << "[ measure  ] opencv sample -> radial2: max " << back.max_px << " px, rms " << back.rms_px << " px\n";
  EXPECT_GT(back.max_px, 0);  // reported, not hidden
}

}  // namespace
}  // namespace vgrasp
