// MeasureStereoBoardPose (core/calib/stereo_board_pose.h) on exact synthetic
// corners through the embedded chapter2007 rig (radial2 cameras, with their
// distortion): exact pixels give the exact pose; noisy pixels give errors
// whose spread the reported covariance predicts (Monte Carlo); a bad pair fails
// with a message.
#include <gtest/gtest.h>

#include <random>

#include "test_util.h"
#include "vgrasp/calib/calibration_board.h"
#include "vgrasp/calib/stereo_board_pose.h"
#include "vgrasp/camera/rig_file.h"
#include "vgrasp/math/rotation.h"

namespace vgrasp {
namespace {

struct Views {
  std::vector<Eigen::Vector2d> left, right;
};

Views Project(const StereoRig& rig, const std::vector<Eigen::Vector3d>& points, const Transform& T_left_pattern) {
  Views v;
  for (const auto& p : points) {
    const Eigen::Vector3d p_left = T_left_pattern * p;
    v.left.push_back(*rig.ProjectLeft(p_left));
    v.right.push_back(*rig.ProjectRight(p_left));
  }
  return v;
}

// The board ~1.1 m ahead, facing the rig, tilted by (rx, ry) and rolled by rz.
Transform BoardPose(double rx_deg, double ry_deg, double rz_deg) {
  const Eigen::Matrix3d R = RotX(RadFromDeg(rx_deg)) * RotY(RadFromDeg(ry_deg)) * RotZ(RadFromDeg(rz_deg)) *
                            Eigen::Vector3d(1, -1, -1).asDiagonal();
  return MakeTransform(R, Eigen::Vector3d(-80, 60, 1100));
}

class StereoBoardPoseTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!testing::LoadBuildPlugins({{"camera_model", "radial2"}})) GTEST_FAIL() << "camera_models plugin not loaded";
    rig_ = LoadStereoRig();
    points_ = CalibrationBoard().Points();  // 9 × 6, 30 mm
  }
  StereoRig rig_;
  std::vector<Eigen::Vector3d> points_;
};

TEST_F(StereoBoardPoseTest, ExactCornersGiveTheExactPose) {
  for (const Transform& T : {BoardPose(0, 0, 0), BoardPose(25, -10, 40), BoardPose(-20, 30, 170)}) {
    const Views v = Project(rig_, points_, T);
    const StereoBoardPose p = MeasureStereoBoardPose(rig_, points_, v.left, v.right);
    ASSERT_TRUE(p.ok) << p.message;
    const PoseDifference d = ComparePoses(T, p.T_cam_pattern);
    // Exact data: only the solvers' convergence tolerances remain.
    EXPECT_LT(d.rotation_rad, 1e-9);
    EXPECT_LT(d.translation_mm, 1e-6);
    EXPECT_LT(p.rms_px, 1e-7);
  }
}

TEST_F(StereoBoardPoseTest, CovariancePredictsTheErrorSpread) {
  const Transform T = BoardPose(15, -20, 30);
  const Views exact = Project(rig_, points_, T);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0, 0.2);  // px
  const int trials = 400;
  Matrix6d empirical = Matrix6d::Zero(), predicted = Matrix6d::Zero();
  for (int k = 0; k < trials; ++k) {
    Views v = exact;
    for (auto* side : {&v.left, &v.right})
      for (auto& px : *side) px += Eigen::Vector2d(noise(rng), noise(rng));
    const StereoBoardPose p = MeasureStereoBoardPose(rig_, points_, v.left, v.right);
    ASSERT_TRUE(p.ok) << p.message;
    // The covariance's coordinates: R_true = R·Exp(δθ), t_true = t + δt.
    Twist e;
    e << AxisAngleFromRotation(p.T_cam_pattern.linear().transpose() * T.linear()),
        T.translation() - p.T_cam_pattern.translation();
    empirical += e * e.transpose() / trials;
    predicted += p.cov / trials;
  }
  // 400 trials: a variance is estimated to ±7 % (1σ, √(2/400)), a standard
  // deviation to ±3.5 %; σ̂ from the residuals adds ~1 %. 12 % is ~3.5σ.
  for (int i = 0; i < 6; ++i)
    EXPECT_NEAR(std::sqrt(empirical(i, i) / predicted(i, i)), 1.0, 0.12) << "coordinate " << i;
}

TEST_F(StereoBoardPoseTest, SwappedImagesAreNotTriangulated) {
  const Views v = Project(rig_, points_, BoardPose(0, 0, 0));
  const StereoBoardPose p = MeasureStereoBoardPose(rig_, points_, v.right, v.left);  // rays diverge
  EXPECT_FALSE(p.ok);
  EXPECT_NE(p.message.find("not triangulated"), std::string::npos) << p.message;
}

}  // namespace
}  // namespace vgrasp
