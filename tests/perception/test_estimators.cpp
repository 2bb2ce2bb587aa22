// The four pose_estimator components against ground truth: exact corners,
// Monte Carlo corner noise vs the Cramér–Rao bound of the corner model,
// rendered images end to end, the symmetric ambiguity, and failure paths.
#include <gtest/gtest.h>

#include <random>

#include "perception_fixtures.h"
#include "plugin_loader.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/perception/feature_detector.h"
#include "vgrasp/perception/pose_estimator.h"

namespace vgrasp {
namespace {

using namespace vgrasp::testing;

const std::vector<std::string> kAll = {"shape_constraint", "shape_constraint_stereo", "stereo_triangulation", "ippe"};

std::unique_ptr<PoseEstimator> Estimator(const std::string& name) {
  return PerceptionRegistry().Create<PoseEstimator>(name);
}

struct Rig {
  std::unique_ptr<CameraModel> left = ChapterLeft(), right = ChapterRight();
  Transform T_rl = ChapterTRightLeft();
};

RectangleObservation Observe(const Rig& rig, const Transform& T, double w, double h, double sigma = 0,
                             std::mt19937* rng = nullptr, int left_shift = 0, int right_shift = 0) {
  RectangleObservation obs;
  obs.width_mm = w;
  obs.height_mm = h;
  obs.left = rig.left.get();
  obs.right = rig.right.get();
  obs.T_right_left = rig.T_rl;
  std::normal_distribution<double> N(0, sigma);
  auto quad = [&](const CameraModel& cam, const Transform& Tc, int shift) {
    const auto c = TrueCorners(cam, Tc, w, h);
    Quad q;
    for (int i = 0; i < 4; ++i) {
      q.corners[i] = c[(i + shift) % 4];
      if (sigma > 0) q.corners[i] += Eigen::Vector2d(N(*rng), N(*rng));
      q.ideal_corners[i] = cam.UndistortPixel(q.corners[i]);
    }
    return q;
  };
  obs.left_quad = quad(*rig.left, T, left_shift);
  obs.right_quad = quad(*rig.right, rig.T_rl * T, right_shift);
  return obs;
}

TEST(PoseEstimators, ExactFromExactCornersThroughTheLens) {
  Rig rig;
  for (const auto& name : kAll) {
    auto est = Estimator(name);
    for (const Transform& T : {MarkPose(900, RadFromDeg(30), RadFromDeg(40), RadFromDeg(5), {20, 10}),
                               MarkPose(1500, RadFromDeg(55), RadFromDeg(100), RadFromDeg(-15), {-60, 40}),
                               MarkPose(600, 0, 0, 0)}) {
      for (int shift = 0; shift < 4; ++shift) {
        const PoseEstimate e = est->Estimate(Observe(rig, T, 140, 100, 0, nullptr, shift, (shift + 1) % 4));
        ASSERT_TRUE(e.ok) << name << ": " << e.message;
        const PoseDifference d = ComparePoses(T, e.T_cam_rect);
        // Through the radial2 lens the only inexactness is its Newton inverse
        // (1e-12 px); IPPE's closed form is exact to ~1e-8.
        EXPECT_LT(d.rotation_rad, 1e-7) << name << " shift " << shift << " " << ToString(T) << " got " << ToString(e.T_cam_rect);
        EXPECT_LT(d.translation_mm, 1e-5) << name << " shift " << shift;
        EXPECT_LT(e.rms_px, 1e-6) << name;
        ASSERT_TRUE(e.left_corners.has_value());
      }
    }
  }
}

// Monte Carlo with independent Gaussian corner noise. Bounds are multiples of
// the Cramér–Rao bound (RMS rotation/translation from σ²(JᵀJ)⁻¹) of the corner
// measurement model for the cameras each method uses; the multiples are what
// the method can achieve: the stereo ML refinement reaches the bound (≤ 1.2x),
// the others are not ML and are allowed more (measured values in comments).
TEST(PoseEstimators, NoiseErrorsWithinCramerRaoMultiples) {
  Rig rig;
  const Transform T = MarkPose(900, RadFromDeg(35), RadFromDeg(60), RadFromDeg(5), {30, -20});
  const double sigma = 0.3;
  const Matrix6d crb_mono = CornerPoseCovariance(T, 100, 100, *rig.left, nullptr, nullptr, sigma);
  const Matrix6d crb_st = CornerPoseCovariance(T, 100, 100, *rig.left, rig.right.get(), &rig.T_rl, sigma);
  struct Bound { std::string name; bool stereo; double rot_x, pos_x; };
  const std::vector<Bound> bounds = {
      {"shape_constraint", false, 6.0, 3.0},       // not ML (n from the width sides alone): 4.1x, 1.7x
      {"ippe", false, 2.0, 2.0},                   // near-ML on one camera: 1.04x, 1.01x
      {"shape_constraint_stereo", true, 1.2, 1.2}, // ML on both images: 1.02x, 1.05x
      {"stereo_triangulation", true, 10.0, 3.0},   // unweighted triangulation + 3-D fit: 8.1x, 1.6x
  };
  for (const Bound& b : bounds) {
    const Matrix6d& crb = b.stereo ? crb_st : crb_mono;
    const double crb_rot = std::sqrt(crb.block<3, 3>(3, 3).trace());
    const double crb_pos = std::sqrt(crb.block<3, 3>(0, 0).trace());
    auto est = Estimator(b.name);
    std::mt19937 rng(5);
    double ss_r = 0, ss_p = 0;
    const int trials = 300;
    for (int k = 0; k < trials; ++k) {
      RectangleObservation obs = Observe(rig, T, 100, 100, sigma, &rng);
      obs.prior_T_cam_rect = T;  // compare on the same symmetric branch
      const PoseEstimate e = est->Estimate(obs);
      ASSERT_TRUE(e.ok) << b.name << ": " << e.message;
      const PoseDifference d = ComparePoses(T, e.T_cam_rect);
      ss_r += d.rotation_rad * d.rotation_rad;
      ss_p += d.translation_mm * d.translation_mm;
    }
    const double rr = std::sqrt(ss_r / trials), rp = std::sqrt(ss_p / trials);
    std::cout << b.name << ": rot " << DegFromRad(rr) << " deg (" << rr / crb_rot << "x CRB), pos " << rp
              << " mm (" << rp / crb_pos << "x CRB)\n";
    // 300 trials: the RMS itself is uncertain by ~4%, inside these margins.
    EXPECT_LT(rr, b.rot_x * crb_rot) << b.name;
    EXPECT_LT(rp, b.pos_x * crb_pos) << b.name;
  }
}

TEST(PoseEstimators, CovarianceFromResidualsRecoversTheCornerNoise) {
  // sigma_from_residuals: the covariance is scaled by the a-posteriori σ² =
  // SSR / (16 − 6) of the 8 stereo corners. Under independent corner noise of
  // σ = 0.3 px its mean over 300 trials (3000 degrees of freedom: ±2.6 %) must
  // match σ² = 0.09 px² — so the covariance matches the fixed-σ one — within 10 %;
  // at σ = 0.05 px it must follow the noise down (ratio 0.05² / 0.3²).
  Rig rig;
  const Transform T = MarkPose(1100, RadFromDeg(25), RadFromDeg(40), RadFromDeg(-5), {20, 10});
  Value p = Value::Map();
  p.Set("sigma_from_residuals", true);
  auto est = PerceptionRegistry().Create<PoseEstimator>("shape_constraint_stereo", p);
  auto fixed = Estimator("shape_constraint_stereo");  // pixel_sigma 0.3
  for (double sigma : {0.3, 0.05}) {
    std::mt19937 rng(9);
    double ratio = 0;
    const int trials = 300;
    for (int k = 0; k < trials; ++k) {
      const RectangleObservation obs = Observe(rig, T, 100, 100, sigma, &rng);
      const PoseEstimate a = est->Estimate(obs), b = fixed->Estimate(obs);
      ASSERT_TRUE(a.ok && b.ok);
      ratio += a.covariance.trace() / b.covariance.trace() / trials;
    }
    EXPECT_NEAR(ratio, sigma * sigma / 0.09, 0.1 * sigma * sigma / 0.09) << "sigma " << sigma;
  }
}

TEST(PoseEstimators, RenderedStereoPairEndToEnd) {
  Rig rig;
  auto det = PerceptionRegistry().Create<FeatureDetector>("rect_vertices");
  const Transform T = MarkPose(900, RadFromDeg(30), RadFromDeg(20), RadFromDeg(6), {10, 30});
  SceneSpec sl, sr;
  MarkSpec m;
  m.T_cam_rect = T;
  sl.marks = {m};
  m.T_cam_rect = rig.T_rl * T;
  sr.marks = {m};
  sr.seed = 2;
  const Features fl = det->Detect(ToImage(RenderMarkScene(*rig.left, sl)), rig.left.get());
  const Features fr = det->Detect(ToImage(RenderMarkScene(*rig.right, sr)), rig.right.get());
  ASSERT_EQ(fl.quads.size(), 1u) << fl.message;
  ASSERT_EQ(fr.quads.size(), 1u) << fr.message;
  RectangleObservation obs;
  obs.left = rig.left.get();
  obs.right = rig.right.get();
  obs.T_right_left = rig.T_rl;
  obs.left_quad = fl.quads[0];
  obs.right_quad = fr.quads[0];
  // The detector's corners are good to ~0.1 px here (test_detectors); bounds are
  // 3σ of the CRB at σ = 0.15 px, times each method's CRB multiple above.
  const Matrix6d crb_m = CornerPoseCovariance(T, 100, 100, *rig.left, nullptr, nullptr, 0.15);
  const Matrix6d crb_s = CornerPoseCovariance(T, 100, 100, *rig.left, rig.right.get(), &rig.T_rl, 0.15);
  for (const auto& name : kAll) {
    const bool stereo = name.find("stereo") != std::string::npos;
    const double mult = name == "shape_constraint" || name == "stereo_triangulation" ? 6 : 2;
    const Matrix6d& crb = stereo ? crb_s : crb_m;
    const PoseEstimate e = Estimator(name)->Estimate(obs);
    ASSERT_TRUE(e.ok) << name << ": " << e.message;
    const PoseDifference d = CompareRectanglePoses(T, e.T_cam_rect, 100, 100);
    EXPECT_LT(d.rotation_rad, 3 * mult * std::sqrt(crb.block<3, 3>(3, 3).trace())) << name;
    EXPECT_LT(d.translation_mm, 3 * mult * std::sqrt(crb.block<3, 3>(0, 0).trace())) << name;
    EXPECT_LT(e.rms_px, 0.5) << name;
  }
}

TEST(PoseEstimators, SymmetricAmbiguity180ForRectangles90ForSquares) {
  Rig rig;
  for (const auto& name : kAll) {
    auto est = Estimator(name);
    // 140x100, x axis pointing left (roll 175°): reported as truth·Rz(π).
    const Transform T = MarkPose(900, RadFromDeg(20), RadFromDeg(30), RadFromDeg(175));
    PoseEstimate e = est->Estimate(Observe(rig, T, 140, 100));
    ASSERT_TRUE(e.ok) << name;
    Transform expect = T;
    expect.linear() = T.linear() * RotZ(M_PI);
    EXPECT_LT(ComparePoses(expect, e.T_cam_rect).rotation_rad, 1e-6) << name;
    EXPECT_TRUE(std::find(e.flags.begin(), e.flags.end(), "symmetry_ambiguous") == e.flags.end()) << name;
    // With the truth as prior, the truth's branch is kept.
    RectangleObservation obs = Observe(rig, T, 140, 100);
    obs.prior_T_cam_rect = T;
    EXPECT_LT(ComparePoses(T, est->Estimate(obs).T_cam_rect).rotation_rad, 1e-6) << name;
    // Square rolled by 95°: reported rolled by 5° (truth·Rz(−90°)).
    const Transform Ts = MarkPose(900, RadFromDeg(20), RadFromDeg(30), RadFromDeg(95));
    e = est->Estimate(Observe(rig, Ts, 100, 100));
    ASSERT_TRUE(e.ok) << name;
    expect = Ts;
    expect.linear() = Ts.linear() * RotZ(-M_PI / 2);
    EXPECT_LT(ComparePoses(expect, e.T_cam_rect).rotation_rad, 1e-6) << name;
    // A square at 45° roll is flagged: the two nearest equivalents tie.
    e = est->Estimate(Observe(rig, MarkPose(900, RadFromDeg(20), RadFromDeg(30), RadFromDeg(45)), 100, 100));
    EXPECT_TRUE(std::find(e.flags.begin(), e.flags.end(), "symmetry_ambiguous") != e.flags.end()) << name;
  }
}

TEST(PoseEstimators, FlagsAndAlternatives) {
  Rig rig;
  // Fronto-parallel (mark normal along the line of sight).
  const Transform Tf = MarkPose(900, 0, 0, 0);
  for (const auto& name : kAll) {
    const PoseEstimate e = Estimator(name)->Estimate(Observe(rig, Tf, 100, 100));
    ASSERT_TRUE(e.ok);
    EXPECT_TRUE(std::find(e.flags.begin(), e.flags.end(), "near_fronto_parallel") != e.flags.end()) << name;
    EXPECT_TRUE(e.covariance.allFinite());
    EXPECT_GT(e.covariance(2, 2), 0);
  }
  // IPPE returns its second planar solution; far and nearly fronto-parallel it is ambiguous.
  const PoseEstimate far = Estimator("ippe")->Estimate(Observe(rig, MarkPose(2500, RadFromDeg(8), 0.3), 100, 100));
  ASSERT_TRUE(far.alternative.has_value());
  EXPECT_TRUE(std::find(far.flags.begin(), far.flags.end(), "ambiguous") != far.flags.end());
  EXPECT_GT(RotationDistance(far.T_cam_rect.linear(), far.alternative->linear()), RadFromDeg(5));
}

TEST(PoseEstimators, BadParameterIsAConfigError) {
  Value p = Value::Map();
  p.Set("pixel_sigma", 0.0);
  try {
    PerceptionRegistry().Create<PoseEstimator>("shape_constraint", p);
    ADD_FAILURE() << "pixel_sigma 0 accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'pixel_sigma' must be > 0"), std::string::npos) << e.what();
  }
}

TEST(PoseEstimators, MissingInputsGiveMessagesNotCrashes) {
  Rig rig;
  RectangleObservation obs = Observe(rig, MarkPose(900, 0.3, 0.2), 100, 100);
  obs.right_quad.reset();
  PoseEstimate e = Estimator("stereo_triangulation")->Estimate(obs);
  EXPECT_FALSE(e.ok);
  EXPECT_NE(e.message.find("right"), std::string::npos);
  e = Estimator("shape_constraint_stereo")->Estimate(obs);
  ASSERT_TRUE(e.ok);
  EXPECT_TRUE(std::find(e.flags.begin(), e.flags.end(), "monocular_fallback") != e.flags.end());
  obs.left_quad.reset();
  for (const auto& name : kAll) EXPECT_FALSE(Estimator(name)->Estimate(obs).ok) << name;
  obs = Observe(rig, MarkPose(900, 0.3, 0.2), 100, 100);
  obs.width_mm = 0;
  for (const auto& name : kAll) EXPECT_FALSE(Estimator(name)->Estimate(obs).ok) << name;
}

}  // namespace
}  // namespace vgrasp
