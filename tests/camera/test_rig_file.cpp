// Rig files: the embedded default rig, save/load round trip, and every error a
// user can hit in a malformed rig file (each names the key and the line).
#include <gtest/gtest.h>

#include <fstream>

#include "camera_test_util.h"
#include "test_util.h"
#include "vgrasp/camera/rig_file.h"
#include "vgrasp/io/yaml.h"
#include "vgrasp/math/rotation.h"

namespace vgrasp {
namespace {

using testing::LoadTestPlugins;

TEST(RigFile, DefaultRigIsTheChaptersRig) {
  LoadTestPlugins();
  const StereoRig rig = LoadStereoRig();
  EXPECT_EQ(rig.left().model_name(), "radial2");
  EXPECT_EQ(rig.left().width(), 768);
  EXPECT_EQ(rig.right().height(), 576);
  EXPECT_EQ(rig.left().params(), (Eigen::VectorXd(6) << 1082.3, 1067.8, 324.6, 248.3, 4.2180e-7, 3.6959e-7).finished());
  EXPECT_EQ(rig.right().params(), (Eigen::VectorXd(6) << 1252.2, 1242.3, 335.0, 292.0, 3.4849e-7, 3.6927e-7).finished());
  // Rotation orthonormalised on load, and within the printed 4 digits of eq. 47.
  const Eigen::Matrix3d R = rig.T_right_left().linear();
  EXPECT_LT(OrthonormalityError(R), 1e-12);
  Eigen::Matrix3d printed;
  printed << 0.9998, -0.0198, -0.0063, 0.0195, 0.9990, -0.0403, 0.0071, 0.0402, 0.9991;
  EXPECT_LT((R - printed).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_EQ(rig.T_right_left().translation(), Eigen::Vector3d(-93.4482, 1.4111, 125.7946));
}

TEST(RigFile, SaveLoadRoundTrip) {
  LoadTestPlugins();
  const StereoRig rig = LoadStereoRig("chapter2007");
  testing::TempDir tmp;
  SaveStereoRig(tmp / "rig.yaml", rig, false);
  const StereoRig again = LoadStereoRig(tmp / "rig.yaml");
  EXPECT_EQ(again.left().params(), rig.left().params());
  EXPECT_EQ(again.right().params(), rig.right().params());
  EXPECT_LT((again.T_right_left().matrix() - rig.T_right_left().matrix()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_THROW(SaveStereoRig(tmp / "rig.yaml", rig, false), Error);  // no silent overwrite
}

TEST(RigFile, CopiesAreDeep) {
  LoadTestPlugins();
  StereoRig a = LoadStereoRig();
  StereoRig b = a;
  Eigen::VectorXd p = b.left().params();
  p[0] = 1.0;
  b.mutable_left().set_params(p);
  EXPECT_EQ(a.left().params()[0], 1082.3);
}

// A malformed rig: `edit` replaces a line of the default rig's text.
struct BadRig {
  std::string label, from, to, expect_key, expect_text;
  int expect_line;
  ExitCode code = ExitCode::kConfig;
};

const char* kRig =
    "units: mm\n"                                                                          // 1
    "image_size: [768, 576]\n"                                                             // 2
    "left:  {model: radial2, kx: 1082.3, ky: 1067.8, u0: 324.6, v0: 248.3, ku: 4.2180e-7, kv: 3.6959e-7}\n"  // 3
    "right: {model: radial2, kx: 1252.2, ky: 1242.3, u0: 335.0, v0: 292.0, ku: 3.4849e-7, kv: 3.6927e-7}\n"  // 4
    "T_right_left:\n"                                                                      // 5
    "  - [0.9998, -0.0198, -0.0063, -93.4482]\n"                                           // 6
    "  - [0.0195,  0.9990, -0.0403,   1.4111]\n"                                           // 7
    "  - [0.0071,  0.0402,  0.9991, 125.7946]\n"                                           // 8
    "  - [0, 0, 0, 1]\n";                                                                  // 9

class RigFileErrors : public ::testing::TestWithParam<BadRig> {};

TEST_P(RigFileErrors, NameKeyAndLine) {
  LoadTestPlugins();
  const BadRig& c = GetParam();
  std::string text = kRig;
  const size_t at = text.find(c.from);
  ASSERT_NE(at, std::string::npos) << c.from;
  text.replace(at, c.from.size(), c.to);
  testing::TempDir tmp;
  const std::string path = tmp / "bad_rig.yaml";
  std::ofstream(path) << text;
  try {
    LoadStereoRig(path);
    FAIL() << c.label << ": accepted";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_EQ(e.code(), c.code) << msg;
    EXPECT_NE(msg.find(c.expect_text), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.expect_key), std::string::npos) << msg;
    EXPECT_NE(msg.find("bad_rig.yaml:" + std::to_string(c.expect_line)), std::string::npos) << msg;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Malformed, RigFileErrors,
    ::testing::Values(
        BadRig{"missing_param", "kx: 1082.3, ", "", "left", "missing required parameter 'kx'", 3},
        BadRig{"missing_camera", "right: {", "rigth: {", "right", "missing required key", 1},
        BadRig{"wrong_type", "ky: 1242.3", "ky: wide", "right.ky", "parameter 'ky' must be a number", 4},
        BadRig{"unknown_model", "model: radial2, kx: 1252.2", "model: fisheye9, kx: 1252.2", "right.model",
               "unknown camera model 'fisheye9'; available:", 4},
        BadRig{"unknown_param", "kv: 3.6959e-7}", "kv: 3.6959e-7, k1: 0.1}", "left.k1", "unknown parameter 'k1'", 3},
        BadRig{"image_size", "[768, 576]", "[768.5, 576]", "image_size", "image_size must be a list of two integers", 2},
        BadRig{"not_orthonormal", "[0.9998, -0.0198", "[0.9898, -0.0198", "T_right_left",
               "rotation part is not orthonormal", 6},
        BadRig{"bottom_row", "[0, 0, 0, 1]", "[0, 0, 1, 1]", "T_right_left", "bottom row", 9},
        BadRig{"units", "units: mm", "units: m", "units", "units must be 'mm'", 1},
        BadRig{"camera_not_a_map", "left:  {model: radial2, kx: 1082.3, ky: 1067.8, u0: 324.6, v0: 248.3, ku: 4.2180e-7, kv: 3.6959e-7}",
               "left: 5", "left", "a camera must be a map", 3},
        BadRig{"model_not_string", "model: radial2, kx: 1252.2", "model: 7, kx: 1252.2", "right.model",
               "model must be a string", 4},
        BadRig{"size_not_positive", "[768, 576]", "[0, 576]", "image_size", "image_size must be positive", 2},
        BadRig{"size_in_camera", "kv: 3.6927e-7}", "kv: 3.6927e-7, width: 640}", "right.width",
               "is not a camera parameter here", 4}),
    [](const auto& info) { return info.param.label; });

TEST(RigFile, NotAMapAndUnequalSizes) {
  LoadTestPlugins();
  testing::TempDir tmp;
  std::ofstream(tmp / "list.yaml") << "- 1\n- 2\n";
  try {
    LoadStereoRig(tmp / "list.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("a rig file must be a map with image_size, left, right, T_right_left"),
              std::string::npos) << e.what();
  }
  StereoRig rig = LoadStereoRig();
  Value p = rig.right().ToValue();
  p.Erase("model");
  p.Set("width", Value(static_cast<int64_t>(640)));
  p.Set("height", Value(static_cast<int64_t>(480)));
  StereoRig odd(rig.left().Clone(), Registry::Default().Create<CameraModel>("radial2", p), rig.T_right_left());
  try {
    SaveStereoRig(tmp / "odd.yaml", odd, false);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("different image sizes"), std::string::npos) << e.what();
  }
}

TEST(RigFile, UnknownEmbeddedRigListsTheEmbeddedOnes) {
  LoadTestPlugins();
  try {
    LoadStereoRig("no_such_rig");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("chapter2007"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vgrasp
