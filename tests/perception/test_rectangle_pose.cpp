// The chapter's monocular shape-constrained pose (eq. 27–41) and the shared
// rectangle helpers (core, no plugin): exactness, the n_z = 0 branch, the
// symmetric ambiguity rule, and error bounds under corner noise.
#include <gtest/gtest.h>

#include <random>

#include "perception_fixtures.h"
#include "vgrasp/camera/triangulation.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/perception/rectangle_pose.h"

namespace vgrasp {
namespace {

using testing::TestPinholeCamera;

std::array<Eigen::Vector2d, 4> NormalizedCorners(const Transform& T, double w, double h) {
  std::array<Eigen::Vector2d, 4> xn;
  const auto model = RectangleCorners(w, h);
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d P = T * model[i];
    xn[i] = P.head<2>() / P.z();
  }
  return xn;
}

void ExpectExact(const Transform& truth, double w, double h, bool expect_nz_zero = false) {
  const ShapeConstraintSolution s = SolveShapeConstraint(NormalizedCorners(truth, w, h), w, h);
  ASSERT_TRUE(s.ok) << s.message;
  const PoseDifference d = ComparePoses(truth, s.T_cam_rect);
  // "Exact": double rounding through a handful of cross products and a 4x3
  // least-squares solve; 1e-9 leaves ~5 orders of margin at these scales.
  EXPECT_LT(d.rotation_rad, 1e-9) << ToString(truth);
  EXPECT_LT(d.translation_mm, 1e-9) << ToString(truth);
  if (expect_nz_zero) EXPECT_TRUE(s.nz_zero_case);
}

TEST(ShapeConstraint, ExactFromExactCornersOverRandomPoses) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0, 1);
  // The working envelope: 0.3–2.5 m, tilt up to 65°, sides 60–200 mm. (Beyond
  // it — a 40 mm mark at 3 m, 70° — the translation is still right to 1e-11
  // relative, but the absolute 1e-9 mm is lost to conditioning.)
  for (int k = 0; k < 500; ++k) {
    const double dist = 300 + 2200 * U(rng);
    const double tilt = RadFromDeg(65) * U(rng);
    const Transform T = testing::MarkPose(dist, tilt, 2 * M_PI * U(rng), 2 * M_PI * U(rng),
                                          {(U(rng) - 0.5) * 0.4 * dist, (U(rng) - 0.5) * 0.3 * dist});
    const double w = 60 + 140 * U(rng), h = 60 + 140 * U(rng);
    ExpectExact(T, w, h);
  }
}

TEST(ShapeConstraint, OpticalAxisPerpendicularCaseEq33) {
  // n = (1, 0, 0): the width axis is perpendicular to the optical axis (n_z = 0),
  // with and without tilt about it, and with the mark off-centre.
  ExpectExact(testing::MarkPose(900, 0), 100, 100, true);
  ExpectExact(testing::MarkPose(900, RadFromDeg(40), 0), 140, 100, true);
  ExpectExact(testing::MarkPose(900, RadFromDeg(-55), 0, 0, {150, -80}), 140, 100, true);
  // n = (cos φ, sin φ, 0): rolled in plane, tilted about its own x axis.
  const double phi = RadFromDeg(30);
  Transform T = MakeTransform(
      Eigen::AngleAxisd(RadFromDeg(35), Eigen::Vector3d(std::cos(phi), std::sin(phi), 0)).toRotationMatrix() *
          RotZ(phi),
      Eigen::Vector3d(20, 30, 1200));
  ASSERT_NEAR(T.linear()(2, 0), 0, 1e-15);
  ExpectExact(T, 100, 60, true);
  // n_x = 0 (the chapter's eq. 37 would divide by it): rolled by 90°.
  ExpectExact(testing::MarkPose(800, RadFromDeg(30), RadFromDeg(20), M_PI / 2), 100, 140);
}

TEST(ShapeConstraint, RejectsDegenerateAndWrongOrientation) {
  // Edge-on view: every corner on one image line.
  std::array<Eigen::Vector2d, 4> line = {Eigen::Vector2d(0, 0), Eigen::Vector2d(0.1, 0),
                                         Eigen::Vector2d(0.2, 0), Eigen::Vector2d(0.3, 0)};
  EXPECT_FALSE(SolveShapeConstraint(line, 100, 100).ok);
  auto xn = NormalizedCorners(testing::MarkPose(900, 0.3, 0.2, 0.1), 100, 100);
  std::swap(xn[1], xn[3]);  // negative area
  const auto s = SolveShapeConstraint(xn, 100, 100);
  EXPECT_FALSE(s.ok);
  EXPECT_NE(s.message.find("canonical"), std::string::npos) << s.message;
  EXPECT_FALSE(SolveShapeConstraint(xn, -1, 100).ok);
}

TEST(RectangleCorners, CanonicalOrderHasPositiveImageArea) {
  TestPinholeCamera cam(1000, 1000, 320, 240, 640, 480);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(0, 1);
  for (int k = 0; k < 100; ++k) {
    const Transform T = testing::MarkPose(500 + 1000 * U(rng), RadFromDeg(75) * U(rng),
                                          2 * M_PI * U(rng), 2 * M_PI * U(rng));
    EXPECT_GT(SignedArea(testing::TrueCorners(cam, T, 140, 100)), 0);
  }
}

TEST(RectangleSymmetry, RectangleHas180AndSquareHas90) {
  EXPECT_EQ(RectangleSymmetries(140, 100).size(), 2u);
  EXPECT_EQ(RectangleSymmetries(100, 100).size(), 4u);
}

TEST(ResolveRectangle, AnyStartingVertexGivesTheSamePose) {
  TestPinholeCamera cam(1082.3, 1067.8, 324.6, 248.3, 768, 576);
  const Transform truth = testing::MarkPose(900, RadFromDeg(35), RadFromDeg(60), RadFromDeg(10), {30, -20});
  for (double w : {140.0, 100.0}) {
    const auto c = testing::TrueCorners(cam, truth, w, 100);
    for (int s = 0; s < 4; ++s) {
      std::array<Eigen::Vector2d, 4> q;
      for (int i = 0; i < 4; ++i) q[i] = c[(i + s) % 4];
      const ResolvedRectangle r = ResolveRectangle(q, cam, w, 100);
      ASSERT_TRUE(r.ok) << r.message;
      // truth has roll 10°: it is already the equivalent nearest the camera axes.
      const PoseDifference d = ComparePoses(truth, r.T_cam_rect);
      EXPECT_LT(d.rotation_rad, 1e-9) << "w " << w << " shift " << s;
      EXPECT_LT(d.translation_mm, 1e-8);
      for (int i = 0; i < 4; ++i) EXPECT_LT((r.corners[i] - c[i]).norm(), 1e-9);
      if (w != 100) EXPECT_GT(r.side_assignment_ratio, 1e3);  // wrong assignment does not fit
    }
    // Reversed orientation (clockwise list) is accepted too.
    std::array<Eigen::Vector2d, 4> rev = {c[0], c[3], c[2], c[1]};
    const ResolvedRectangle r = ResolveRectangle(rev, cam, w, 100);
    ASSERT_TRUE(r.ok);
    EXPECT_LT(ComparePoses(truth, r.T_cam_rect).rotation_rad, 1e-9);
  }
}

TEST(ResolveRectangle, SymmetricAmbiguity180AboutZForRectangles) {
  TestPinholeCamera cam(1082.3, 1067.8, 324.6, 248.3, 768, 576);
  // True x axis points LEFT in the image (roll 170°): the corners cannot tell it
  // from roll −10°, and the documented rule reports the equivalent nearest the
  // camera axes, truth·Rz(π).
  const Transform truth = testing::MarkPose(900, RadFromDeg(25), RadFromDeg(40), RadFromDeg(170));
  const ResolvedRectangle r = ResolveRectangle(testing::TrueCorners(cam, truth, 140, 100), cam, 140, 100);
  ASSERT_TRUE(r.ok);
  Transform expected = truth;
  expected.linear() = truth.linear() * RotZ(M_PI);
  EXPECT_LT(ComparePoses(expected, r.T_cam_rect).rotation_rad, 1e-9);
  EXPECT_LT(CompareRectanglePoses(truth, r.T_cam_rect, 140, 100).rotation_rad, 1e-9);
  EXPECT_NEAR(r.symmetry_margin_rad, RadFromDeg(160) - RadFromDeg(20), RadFromDeg(15));
  // With a prior (e.g. the tracked pose), the equivalent nearest the prior wins.
  const ResolvedRectangle rp =
      ResolveRectangle(testing::TrueCorners(cam, truth, 140, 100), cam, 140, 100, truth);
  EXPECT_LT(ComparePoses(truth, rp.T_cam_rect).rotation_rad, 1e-9);
}

TEST(ResolveRectangle, SymmetricAmbiguity90ForSquares) {
  TestPinholeCamera cam(1082.3, 1067.8, 324.6, 248.3, 768, 576);
  for (double roll_deg : {80.0, 100.0, -100.0, 190.0}) {
    const Transform truth = testing::MarkPose(900, RadFromDeg(30), RadFromDeg(15), RadFromDeg(roll_deg));
    const ResolvedRectangle r = ResolveRectangle(testing::TrueCorners(cam, truth, 100, 100), cam, 100, 100);
    ASSERT_TRUE(r.ok);
    // Nearest-to-camera-axes equivalent: the roll folded into (−45°, 45°].
    double best = 1e9;
    Transform expected;
    for (int k = 0; k < 4; ++k) {
      Transform c = truth;
      c.linear() = truth.linear() * RotZ(k * M_PI / 2);
      const double d = RotationDistance(Eigen::Matrix3d::Identity(), c.linear());
      if (d < best) best = d, expected = c;
    }
    EXPECT_LT(ComparePoses(expected, r.T_cam_rect).rotation_rad, 1e-9) << roll_deg;
    EXPECT_LT(CompareRectanglePoses(truth, r.T_cam_rect, 100, 100).rotation_rad, 1e-9);
    // Reordered corners match the reported pose.
    const auto c = testing::TrueCorners(cam, r.T_cam_rect, 100, 100);
    for (int i = 0; i < 4; ++i) EXPECT_LT((r.corners[i] - c[i]).norm(), 1e-6);
  }
}

TEST(FitRigid, RecoversTransformExactly) {
  const Transform T = MakeTransform(RotationFromAxisAngle({0.3, -0.2, 1.1}), {10, -20, 900});
  std::vector<Eigen::Vector3d> model, meas;
  for (const auto& X : RectangleCorners(140, 100)) {
    model.push_back(X);
    meas.push_back(T * X);
  }
  const PoseDifference d = ComparePoses(T, FitRigid(model, meas));
  EXPECT_LT(d.rotation_rad, 1e-12);
  EXPECT_LT(d.translation_mm, 1e-9);
}

TEST(TriangulateRayMidpoint, ExactForExactRaysAndRangesAlongTheRays) {
  const Transform T_rl = testing::ChapterTRightLeft();
  const Eigen::Vector3d P(35, -60, 950);
  const Eigen::Vector3d pr = T_rl * P;
  const RayMidpoint m = TriangulateRayMidpoint(P / P.z(), pr / pr.z(), T_rl);
  ASSERT_TRUE(m.ok);
  EXPECT_LT((m.p_left - P).norm(), 1e-9);
  EXPECT_NEAR(m.range_left, P.norm(), 1e-9);
  EXPECT_NEAR(m.range_right, pr.norm(), 1e-9);
  // Parallel rays (a point at infinity) are refused, not answered.
  EXPECT_FALSE(TriangulateRayMidpoint({0, 0, 1}, T_rl.linear() * Eigen::Vector3d(0, 0, 1), T_rl).ok);
}

// Monte Carlo: independent Gaussian corner noise σ. The chapter's estimator is
// not the ML one, so its spread may exceed the Cramér–Rao bound (translation
// measured 1.3x, rotation 4.1x); and it cannot beat the bound (a check on the
// covariance).
TEST(ShapeConstraint, ErrorsWithinBoundsDerivedFromCornerNoise) {
  TestPinholeCamera cam(1082.3, 1067.8, 324.6, 248.3, 768, 576);
  const Transform truth = testing::MarkPose(900, RadFromDeg(30), RadFromDeg(50), RadFromDeg(5));
  const double sigma = 0.3;
  const auto c = testing::TrueCorners(cam, truth, 100, 100);
  const Matrix6d crb = CornerPoseCovariance(truth, 100, 100, cam, nullptr, nullptr, sigma);
  const double crb_rot = std::sqrt(crb.block<3, 3>(3, 3).trace());
  const double crb_pos = std::sqrt(crb.block<3, 3>(0, 0).trace());
  std::mt19937 rng(11);
  std::normal_distribution<double> N(0, sigma);
  double ss_rot = 0, ss_pos = 0;
  const int trials = 400;
  for (int k = 0; k < trials; ++k) {
    std::array<Eigen::Vector2d, 4> q = c;
    for (auto& p : q) p += Eigen::Vector2d(N(rng), N(rng));
    const ResolvedRectangle r = ResolveRectangle(q, cam, 100, 100, truth);
    ASSERT_TRUE(r.ok);
    const PoseDifference d = ComparePoses(truth, r.T_cam_rect);
    ss_rot += d.rotation_rad * d.rotation_rad;
    ss_pos += d.translation_mm * d.translation_mm;
  }
  const double rms_rot = std::sqrt(ss_rot / trials), rms_pos = std::sqrt(ss_pos / trials);
  // Rotation: the chapter's closed form takes n from the two width sides alone
  // (their vanishing point), so it is not the ML estimator: measured 4.1x the
  // bound here; 6x is the limit. (shape_constraint_stereo is what reaches it.)
  EXPECT_LT(rms_rot, 6 * crb_rot) << "crb " << crb_rot;
  EXPECT_LT(rms_pos, 3 * crb_pos) << "crb " << crb_pos;
  EXPECT_GT(rms_rot, 0.8 * crb_rot);  // 400 trials: the RMS estimate is within ~10%
  EXPECT_GT(rms_pos, 0.8 * crb_pos);
}

}  // namespace
}  // namespace vgrasp
