// HeadEyeMotionPlan (core/calib/head_eye_motion_plan.h) with the scenarios'
// BELIEVED robots: the neck ring stays within its amplitudes and turns the
// motion axes; the carrier's poses are reachable within the joint limits, aim
// at the board, keep it inside both images (checked here by projecting the
// corners again) and rotate enough between poses. Deterministic for a seed.
#include <gtest/gtest.h>

#include "test_util.h"
#include "vgrasp/calib/head_eye_motion_plan.h"
#include "vgrasp/io/resources.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/robot/scenario_backend.h"

namespace vgrasp {
namespace {

struct Scene {
  Value scenario;
  RobotModel model;
  StereoRig rig;
  CalibrationBoard board;
};

Scene Load(const std::string& name) {
  Scene s;
  s.scenario = LoadDocument(name, "scenarios");
  s.model = RobotModel::FromScenario(s.scenario);
  s.rig = StereoRig(s.model.camera("head_left")->Clone(), s.model.camera("head_right")->Clone(), s.model.T_right_left);
  s.board = CalibrationBoard::FromScenario(s.scenario, name);
  return s;
}

// Rotation axis of the head motion from pose a to pose b (head axes).
Eigen::Vector3d MotionAxis(const RobotModel& m, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return AxisAngleFromRotation(m.T_base_head(a).linear().transpose() * m.T_base_head(b).linear()).normalized();
}

TEST(HeadEyeMotionPlan, NeckRingStaysWithinItsAmplitudesAndTurnsTheAxes) {
  if (!testing::LoadBuildPlugins({{"camera_model", "radial2"}})) GTEST_FAIL() << "camera_models plugin not loaded";
  const Scene s = Load("headeye");
  const HeadEyeMotionPlan plan(s.model, s.rig, s.board, 7);
  ASSERT_FALSE(plan.carried());
  const Eigen::Vector2d q0(0.05, -0.14);
  const std::vector<Eigen::Vector2d> q = plan.NeckPoses(9, q0);
  ASSERT_EQ(q.size(), 9u);
  for (const auto& p : q) {
    // Ring radius 0.65..1.0 of (7°, 6°) plus ±0.3° jitter per axis.
    const Eigen::Vector2d d((p - q0).x() / RadFromDeg(7), (p - q0).y() / RadFromDeg(6));
    EXPECT_LT(d.norm(), 1.0 + 0.3 / 6 * 1.5);
    EXPECT_GT(d.norm(), 0.65 - 0.3 / 6 * 1.5);
  }
  for (size_t k = 2; k < q.size(); ++k) {
    const double angle = std::acos(std::abs(MotionAxis(s.model, q[k - 2], q[k - 1]).dot(MotionAxis(s.model, q[k - 1], q[k]))));
    EXPECT_GT(angle, RadFromDeg(5)) << "motions " << k - 1 << ", " << k;  // never (nearly) parallel
  }
  EXPECT_EQ(HeadEyeMotionPlan(s.model, s.rig, s.board, 7).NeckPoses(9, q0), q);
  EXPECT_NE(HeadEyeMotionPlan(s.model, s.rig, s.board, 8).NeckPoses(9, q0), q);
}

TEST(HeadEyeMotionPlan, CarrierPosesAimAtTheBoardAndKeepItInView) {
  if (!testing::LoadBuildPlugins({{"camera_model", "radial2"}, {"robot_backend", "sim"}}))
    GTEST_FAIL() << "camera_models or sim plugin not loaded";
  const Scene s = Load("headeye_carrier");
  const HeadEyeMotionPlan plan(s.model, s.rig, s.board, 7);
  ASSERT_TRUE(plan.carried());
  // The start: the simulator's true board pose in the left camera (believed = true here).
  auto backend = CreateScenarioBackend(s.scenario);
  backend->Reset(7);
  const Observation o = backend->Observe();
  const auto truth = backend->Truth();
  ASSERT_TRUE(truth);
  const Transform T_cam_pattern0 = truth->T_world.at("head_left").inverse() * truth->T_world.at(s.board.name);
  const Transform T_base_pattern = s.model.T_base_head(o.neck_q, o.carrier_q) * s.model.T_head_cam * T_cam_pattern0;
  const std::vector<Eigen::VectorXd> q = plan.CarrierPoses(8, o.neck_q, o.carrier_q, T_cam_pattern0);
  ASSERT_EQ(q.size(), 8u);
  Transform T_base_head_prev = s.model.T_base_head(o.neck_q, o.carrier_q);
  for (size_t k = 0; k < q.size(); ++k) {
    EXPECT_TRUE(s.model.head_carrier.WithinLimits(q[k])) << k;
    const Transform T_base_head = s.model.T_base_head(o.neck_q, q[k]);
    const Transform T_cam_pattern = (T_base_head * s.model.T_head_cam).inverse() * T_base_pattern;
    // Aimed within 4° per axis of the board's centre, plus the IK's 1e-4 rad.
    const Eigen::Vector3d to_centre = (T_cam_pattern * s.board.Centre()).normalized();
    EXPECT_LT(std::acos(to_centre.z()), RadFromDeg(4 * std::sqrt(2.0) + 0.1)) << k;
    for (const auto& p : s.board.Points()) {
      const std::optional<Eigen::Vector2d> ul = s.rig.ProjectLeft(T_cam_pattern * p);
      const std::optional<Eigen::Vector2d> ur = s.rig.ProjectRight(T_cam_pattern * p);
      ASSERT_TRUE(ul && ur) << k;
      for (const auto& [u, cam] : {std::pair{*ul, &s.rig.left()}, std::pair{*ur, &s.rig.right()}}) {
        EXPECT_GE(u.minCoeff(), 40.0 - 1e-9) << k;
        EXPECT_LE(u.x(), cam->width() - 40.0 + 1e-9) << k;
        EXPECT_LE(u.y(), cam->height() - 40.0 + 1e-9) << k;
      }
    }
    EXPECT_GE(RotationDistance(T_base_head_prev.linear(), T_base_head.linear()), RadFromDeg(8) - 1e-12) << k;
    T_base_head_prev = T_base_head;
  }
  const std::vector<Eigen::VectorXd> again = HeadEyeMotionPlan(s.model, s.rig, s.board, 7)
                                                 .CarrierPoses(8, o.neck_q, o.carrier_q, T_cam_pattern0);
  for (size_t k = 0; k < q.size(); ++k) EXPECT_EQ(again[k], q[k]);
}

}  // namespace
}  // namespace vgrasp
