// Triangulation on the chapter's rig: exact data is recovered by every method;
// with pixel noise the optimal method has the smallest reprojection error (it
// is the minimiser) and, on average, the smallest 3-D error.
#include <gtest/gtest.h>

#include <random>

#include "camera_test_util.h"
#include "vgrasp/camera/rig_file.h"
#include "vgrasp/camera/triangulation.h"

namespace vgrasp {
namespace {

std::vector<Eigen::Vector3d> ScenePoints(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> U(-1, 1);
  std::vector<Eigen::Vector3d> pts;
  while (static_cast<int>(pts.size()) < n) pts.emplace_back(250 * U(rng), 180 * U(rng), 900 + 300 * U(rng));
  return pts;
}

constexpr TriangulationMethod kAll[] = {TriangulationMethod::kMidpoint, TriangulationMethod::kDlt,
                                        TriangulationMethod::kOptimal};

// Exact pixels: 1e-6 mm at ~1 m (the linear methods work on exactly undistorted
// rays, so only rounding remains; 1e-6 mm is ~1e-9 relative).
TEST(Triangulation, ExactPixelsGiveThePoint) {
  testing::LoadTestPlugins();
  const StereoRig rig = LoadStereoRig();
  std::mt19937 rng(3);
  for (const auto& p : ScenePoints(200, rng)) {
    const Eigen::Vector2d pl = *rig.ProjectLeft(p), pr = *rig.ProjectRight(p);
    for (auto m : kAll) {
      const Triangulation t = Triangulate(rig, pl, pr, m);
      ASSERT_TRUE(t.ok) << TriangulationMethodName(m) << ": " << t.message;
      EXPECT_LT((t.p_left - p).norm(), 1e-6) << TriangulationMethodName(m);
      EXPECT_LT(t.rms_px, 1e-8) << TriangulationMethodName(m);
    }
  }
}

TEST(Triangulation, OptimalMinimisesReprojectionError) {
  testing::LoadTestPlugins();
  const StereoRig rig = LoadStereoRig();
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0, 0.5);  // px
  double err3d[3] = {0, 0, 0};
  const auto pts = ScenePoints(300, rng);
  for (const auto& p : pts) {
    const Eigen::Vector2d pl = *rig.ProjectLeft(p) + Eigen::Vector2d(noise(rng), noise(rng));
    const Eigen::Vector2d pr = *rig.ProjectRight(p) + Eigen::Vector2d(noise(rng), noise(rng));
    Triangulation t[3];
    for (int i = 0; i < 3; ++i) {
      t[i] = Triangulate(rig, pl, pr, kAll[i]);
      ASSERT_TRUE(t[i].ok);
      err3d[i] += (t[i].p_left - p).norm();
    }
    // The optimum is never worse than its starting point or the midpoint
    // (1e-9 px slack for the stopping tolerance).
    EXPECT_LE(t[2].rms_px, t[1].rms_px + 1e-9);
    EXPECT_LE(t[2].rms_px, t[0].rms_px + 1e-9);
    // Residuals are consistent with the reported point.
    EXPECT_LT((*rig.ProjectLeft(t[2].p_left) - pl - t[2].residual_left_px).norm(), 1e-12);
    EXPECT_LT((*rig.ProjectRight(t[2].p_left) - pr - t[2].residual_right_px).norm(), 1e-12);
    // Two views, 3 unknowns, 4 equations: one residual degree of freedom, so
    // the optimal residual is the epipolar error, not zero.
    EXPECT_GT(t[2].rms_px, 0);
  }
  EXPECT_LT(err3d[2], err3d[0]) << "optimal vs midpoint, mean 3-D error (mm) over " << pts.size();
}

TEST(Triangulation, ParallelRaysAndBehindCameraAreReported) {
  testing::LoadTestPlugins();
  const StereoRig rig = LoadStereoRig();
  // Rays diverging: a left pixel far left and a right pixel far right cannot
  // meet in front of both cameras.
  for (auto m : kAll) {
    const Triangulation t = Triangulate(rig, {5, 288}, {760, 288}, m);
    EXPECT_FALSE(t.ok) << TriangulationMethodName(m);
    EXPECT_FALSE(t.message.empty());
  }
}

}  // namespace
}  // namespace vgrasp
