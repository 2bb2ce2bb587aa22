// rect_vertices and the pose estimators on SIMULATOR-rendered stereo pairs
// (sim_stereo.h: plugins/sim renderer, radial2 cameras of the chapter's rig):
//  - the sub-pixel edges carry no common inward/outward bias under noise (the
//    bias a size-constrained estimator turns into depth);
//  - shape_constraint_stereo resolves the width/height assignment from both
//    images where one camera's shape cannot (140 x 100 mm seen at 60 degrees);
//  - shape_constraint_stereo's errors are within a multiple of the Cramér–Rao
//    bound of the stereo corner model at the detector's measured corner noise,
//    and below stereo_triangulation's in rotation.
#include <gtest/gtest.h>

#include <random>

#include "sim_stereo.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/perception/feature_detector.h"
#include "vgrasp/perception/pose_estimator.h"

namespace vgrasp {
namespace {

using namespace vgrasp::testing;

Registry& Reg() { return PerceptionRegistry(); }

const SimRig& Rig() {
  static SimRig r(Reg());
  return r;
}

struct Sample {
  Transform truth;
  RectangleObservation obs;
  double corner_ss = 0;  // squared corner errors, 8 corners
  double outward = 0;    // mean outward corner offset over both images (px)
};

// `n` random poses at `dist` mm, tilt `tilt_deg` about a random in-plane axis.
std::vector<Sample> Render(int n, double w, double h, double dist, double tilt_deg, double noise, unsigned seed) {
  auto det = Reg().Create<FeatureDetector>("rect_vertices");
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1, 1);
  std::vector<Sample> out;
  for (int k = 0; k < n; ++k) {
    const Transform T = MarkPose(dist, RadFromDeg(tilt_deg), M_PI * U(rng), RadFromDeg(10) * U(rng),
                                 {46 + 0.04 * dist * U(rng), 0.04 * dist * U(rng)});
    const SimPair p = RenderSimPair(Rig(), T, w, h, noise, seed * 1000 + k);
    const Features fl = det->Detect(p.left_img, Rig().left.get());
    const Features fr = det->Detect(p.right_img, Rig().right.get());
    EXPECT_EQ(fl.quads.size(), 1u) << fl.message;
    EXPECT_EQ(fr.quads.size(), 1u) << fr.message;
    if (fl.quads.size() != 1 || fr.quads.size() != 1) continue;
    Sample s;
    s.truth = T;
    s.obs.width_mm = w;
    s.obs.height_mm = h;
    s.obs.left = Rig().left.get();
    s.obs.right = Rig().right.get();
    s.obs.T_right_left = Rig().T_rl;
    s.obs.left_quad = fl.quads[0];
    s.obs.right_quad = fr.quads[0];
    const auto tl = TrueCorners(*Rig().left, T, w, h), tr = TrueCorners(*Rig().right, Rig().T_rl * T, w, h);
    s.outward = 0.5 * (OutwardOffset(fl.quads[0], tl) + OutwardOffset(fr.quads[0], tr));
    for (int i = 0; i < 4; ++i) {
      double a = 1e9, b = 1e9;
      for (int j = 0; j < 4; ++j) {
        a = std::min(a, (fl.quads[0].corners[i] - tl[j]).squaredNorm());
        b = std::min(b, (fr.quads[0].corners[i] - tr[j]).squaredNorm());
      }
      s.corner_ss += a + b;
    }
    out.push_back(s);
  }
  return out;
}

TEST(SimRenders, EdgesCarryNoCommonInwardOrOutwardBias) {
  // 100 x 100 mm at 0.6 m, fronto-parallel and tilted 40°, noise σ = 8 grey
  // levels. Before the fix (normalised edge profile clipped to [0, 1] in a
  // window not centred on the edge) the mean outward corner offset was −0.02
  // to −0.04 px at this noise; now it is within ±0.004 px in the benchmark.
  // Standard error of the mean here: ~0.03 px per pair / √48 ≈ 0.004 px, so
  // 0.012 px (3 standard errors) separates the two cleanly.
  for (double tilt : {0.0, 40.0}) {
    const auto samples = Render(24, 100, 100, 600, tilt, 8, tilt > 0 ? 11 : 12);
    ASSERT_GE(samples.size(), 22u);
    double mean = 0;
    for (const auto& s : samples) mean += s.outward / samples.size();
    EXPECT_LT(std::abs(mean), 0.012) << "tilt " << tilt;
  }
}

TEST(SimRenders, StereoResolvesTheWidthHeightAssignment) {
  // 140 x 100 mm at 2 m tilted 60°: the foreshortened 140 mm side can look
  // shorter than the 100 mm one to one camera; the stereo estimator checks
  // the other assignment against both images (without that check 2 of these 40
  // poses came out 85° / 350–460 mm off).
  const auto samples = Render(40, 140, 100, 2000, 60, 8, 21);
  auto est = Reg().Create<PoseEstimator>("shape_constraint_stereo");
  for (const auto& s : samples) {
    const PoseEstimate e = est->Estimate(s.obs);
    ASSERT_TRUE(e.ok) << e.message;
    const PoseDifference d = CompareRectanglePoses(s.truth, e.T_cam_rect, 140, 100);
    // At σc ≈ 0.15 px and 2 m the bound is ~0.2° / 2.6 mm RMS; 1° / 15 mm
    // cannot be met by a wrong assignment (≥ 10° off).
    EXPECT_LT(DegFromRad(d.rotation_rad), 1.0);
    EXPECT_LT(d.translation_mm, 15);
  }
}

TEST(SimRenders, StereoWithinCramerRaoMultipleAndBeatsTriangulation) {
  // 100 x 100 mm at 1 m, tilt 30°, noise σ = 4. The bound: the stereo corner
  // model at the measured corner noise σc. The benchmark measures 0.8–1.4x of it
  // over 48 configurations; 1.8x leaves room for the 16-pose sampling error of
  // an RMS (~±18 %). stereo_triangulation's rotation is 3–10x worse there.
  const auto samples = Render(16, 100, 100, 1000, 30, 4, 31);
  ASSERT_GE(samples.size(), 15u);
  double ss = 0;
  for (const auto& s : samples) ss += s.corner_ss;
  const double sigma_c = std::sqrt(ss / (16.0 * samples.size()));
  EXPECT_LT(sigma_c, 0.06);  // the detector's corners: ~0.03 px at this noise
  auto stereo = Reg().Create<PoseEstimator>("shape_constraint_stereo");
  auto tri = Reg().Create<PoseEstimator>("stereo_triangulation");
  double rs = 0, ts = 0, rt = 0, crb_r = 0, crb_t = 0;
  for (const auto& s : samples) {
    const PoseEstimate a = stereo->Estimate(s.obs), b = tri->Estimate(s.obs);
    ASSERT_TRUE(a.ok && b.ok);
    const PoseDifference da = CompareRectanglePoses(s.truth, a.T_cam_rect, 100, 100);
    const PoseDifference db = CompareRectanglePoses(s.truth, b.T_cam_rect, 100, 100);
    rs += da.rotation_rad * da.rotation_rad;
    ts += da.translation_mm * da.translation_mm;
    rt += db.rotation_rad * db.rotation_rad;
    const Matrix6d C = CornerPoseCovariance(s.truth, 100, 100, *Rig().left, Rig().right.get(), &Rig().T_rl, sigma_c);
    crb_r += C.block<3, 3>(3, 3).trace();
    crb_t += C.block<3, 3>(0, 0).trace();
  }
  EXPECT_LT(std::sqrt(rs / crb_r), 1.8);
  EXPECT_LT(std::sqrt(ts / crb_t), 1.8);
  EXPECT_LT(rs, rt / 4);  // RMS rotation at least 2x better than triangulation
}

}  // namespace
}  // namespace vgrasp
