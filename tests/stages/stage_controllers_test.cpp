// The five stage controllers on synthetic observations (exact projections of
// known marks, kinematic robot): convergence of each P-law, the error signs of
// eq. 45, completion conditions and the "lost" outcomes that trigger fallbacks.
#include <gtest/gtest.h>

#include "stage_harness.h"
#include "vgrasp/io/yaml.h"

namespace vgrasp {
namespace {

using testing::StageHarness;

// Mark facing the robot (its z, away from the camera, along +x world).
Transform MarkFacingRobot(const Eigen::Vector3d& p_world) {
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(0, -1, 0);  // x: right as the robot sees it
  R.col(1) = Eigen::Vector3d(0, 0, -1);  // y: down
  R.col(2) = Eigen::Vector3d(1, 0, 0);   // z: away from the robot
  return MakeTransform(R, p_world);
}

Value Params(const std::string& yaml) { return ParseYaml(yaml); }

TEST(ApproachStage, PLawOfEq42ConvergesToTheStopDistance) {
  StageHarness h("approach", Params("{detector_params: {color: red}, stop_distance_mm: 2000}"));
  h.world.T_world_rect = MarkFacingRobot({4500, 800, 150});
  h.Enter();
  const StageOutput first = h.Cycle();
  EXPECT_EQ(first.status.state, StageState::kRunning);
  const StageOutput out = h.RunUntilDone(60);
  ASSERT_EQ(out.status.state, StageState::kDone) << out.status.reason;
  // The base is now ~2 m from the mark and facing it.
  const Eigen::Vector3d p_base = h.T_world_base().inverse() * Eigen::Vector3d(4500, 800, 150);
  EXPECT_NEAR(p_base.head<2>().norm(), 2000, 100);  // tolerance_mm = 100
  EXPECT_LT(std::abs(std::atan2(p_base.y(), p_base.x())), 0.05);  // yaw_tolerance_rad
  EXPECT_GT(h.base_pose().x(), 2000);  // it drove towards the mark
}

TEST(ApproachStage, FirstMotionIsTowardsTheTarget) {
  StageHarness h("approach", Params("{detector_params: {color: red}}"));
  h.world.T_world_rect = MarkFacingRobot({5000, -600, 150});
  h.Enter();
  StageOutput out;
  for (int i = 0; i < 10 && out.intent.base_velocity.isZero(); ++i) out = h.Cycle();
  EXPECT_GT(out.intent.base_velocity.x(), 0);  // e_x = 2000 − 5000 < 0 → v_x = −K e_x > 0
  EXPECT_LT(out.intent.base_velocity.y(), 0);  // target to the right
  EXPECT_LT(out.intent.base_velocity.z(), 0);  // turn right
}

TEST(ApproachStage, ReportsLostWhenTheMarkDisappears) {
  StageHarness h("approach", Params("{detector_params: {color: red}, lost_timeout_s: 1.0}"));
  h.world.T_world_rect = MarkFacingRobot({4500, 0, 150});
  h.Enter();
  for (int i = 0; i < 50; ++i) h.Cycle();
  h.world.red_visible = false;
  const StageOutput out = h.RunUntilDone(10);
  EXPECT_EQ(out.status.state, StageState::kLost);
  EXPECT_NE(out.status.reason.find("lost"), std::string::npos);
}

TEST(SearchStage, FindsAMarkBehindTheRobot) {
  StageHarness h("search", Params("{detector_params: {color: red}}"));
  h.world.T_world_rect = MarkFacingRobot({-3000, 1500, 150});
  h.Enter();
  const StageOutput out = h.RunUntilDone(120);
  ASSERT_EQ(out.status.state, StageState::kDone) << out.status.reason;
  EXPECT_NE(std::abs(h.base_pose().z()), 0);  // it had to turn the body
}

TEST(SearchStage, IgnoresARedThingTooLargeToBeTheMark) {
  StageHarness h("search", Params("{detector_params: {color: red}}"));
  h.SetTask(ParseYaml("{target: {mark_size_mm: [100, 100]}}"));
  // A 400 × 300 mm red face straight ahead at 3 m; the real mark behind the robot.
  h.world.red_distractors.push_back({MarkFacingRobot({3000, 0, 150}), Eigen::Vector2d(400, 300)});
  h.world.T_world_rect = MarkFacingRobot({-3000, 1500, 150});
  h.Enter();
  const StageOutput out = h.RunUntilDone(120);
  ASSERT_EQ(out.status.state, StageState::kDone) << out.status.reason;
  // It ended facing the real mark, not the box: the mark is in front of the left camera.
  const Transform T_world_cam = h.T_world_base() * h.ctx().frames().T_base("head_left");
  const Eigen::Vector3d p_cam = T_world_cam.inverse() * Eigen::Vector3d(-3000, 1500, 150);
  EXPECT_GT(p_cam.z(), 0);
  const double off_axis = std::atan2(p_cam.head<2>().norm(), p_cam.z());
  EXPECT_LT(off_axis, 0.45);  // within the 768 px / f = 800 px field of view (±0.45 rad)
  ASSERT_TRUE(h.ctx().errors().Has("mark_area_mm2"));
  EXPECT_NEAR(h.ctx().errors().At("mark_area_mm2").AsDouble(), 10000, 3000);  // mark-sized, not 120 000
}

TEST(SearchStage, EndsAtOnceWhenTheMarkIsInViewOfBothCameras) {
  StageHarness h("search", Params("{detector_params: {color: red}, confirm_frames: 2}"));
  h.world.T_world_rect = MarkFacingRobot({4000, 0, 150});
  h.Enter();
  const StageOutput out = h.RunUntilDone(1.0);
  EXPECT_EQ(out.status.state, StageState::kDone);
  EXPECT_LE(h.cycles_, 10);  // two 25 Hz stereo frames
}

// Precise alignment fixture: the wrist camera (60 mm above the hand) looks at the
// left green mark from 150 mm; f* is what it sees at the taught pose.
struct PreciseFixture {
  StageHarness h;
  Transform T_base_taught;
  explicit PreciseFixture(const std::string& extra = "")
      : h("precise_align", Params("{detector_params: {color: green}, tolerance_px: 0.3, tolerance_s: 0.002, "
                                  "tolerance_rad: 0.002" + extra + "}")) {
    // Green mark 500 mm ahead of the base, in the base frame (world = base at start).
    h.world.T_world_green[0] = MarkFacingRobot({600, 150, -100});
    h.world.T_world_green[1] = MarkFacingRobot({600, -150, -100});
    // Taught hand pose: camera 150 mm in front of the mark, aligned with it.
    const Transform T_base_cam = h.world.T_world_green[0] * MakeTransform(Eigen::Matrix3d::Identity(), {0, 0, -150});
    T_base_taught = T_base_cam * h.model().T_hand_wrist[0].inverse();
    h.hands()[0] = T_base_taught;
    h.ctx().SetArms({0});
  }
  // f* as the fake detector reports it at the taught pose.
  Value FStar() {
    testing::FakeMarks det(&h.world, true);
    h.world.T_world_cam[h.model().camera("wrist_left")] = h.hands()[0] * h.model().T_hand_wrist[0];
    const Features f = det.Detect(Image(), h.model().camera("wrist_left"));
    EXPECT_FALSE(f.blobs.empty());
    const Blob& b = f.blobs.at(0);
    return ParseYaml("{left: {u: " + std::to_string(b.centroid.x()) + ", v: " + std::to_string(b.centroid.y()) +
                     ", s: " + std::to_string(b.area_px) + ", theta_rad: " + std::to_string(b.angle_rad) + "}}");
  }
};

TEST(PreciseAlignStage, ErrorSignsOfEq45MoveTheCameraTheRightWay) {
  // For each controlled DOF, displace the camera by +δ and check the commanded
  // camera velocity on that DOF is negative (it moves back).
  for (int dof = 0; dof < 4; ++dof) {
    PreciseFixture fx;
    Value task = Value::Map();
    task.Set("target", Value::Map());
    task.Set("f_star", fx.FStar());
    fx.h.SetTask(task);
    Twist d = Twist::Zero();
    if (dof < 3) d[dof] = 5;  // mm along camera x, y, z
    else d[5] = 0.05;          // rad about the optical axis
    const Transform T_cam_shift = MakeTransform(RotationFromAxisAngle(d.tail<3>()), d.head<3>());
    fx.h.hands()[0] = fx.T_base_taught * fx.h.model().T_hand_wrist[0] * T_cam_shift * fx.h.model().T_hand_wrist[0].inverse();
    fx.h.Enter();
    const StageOutput out = fx.h.Cycle();
    ASSERT_TRUE(out.intent.hand_twist_in_base[0].has_value());
    const Twist& tw = *out.intent.hand_twist_in_base[0];
    const Transform T_base_cam = fx.h.hands()[0] * fx.h.model().T_hand_wrist[0];
    // Camera-frame twist from the hand twist (rigid body).
    const Eigen::Vector3d w_cam = T_base_cam.linear().transpose() * tw.tail<3>();
    const Eigen::Vector3d v_cam_origin = tw.head<3>() + tw.tail<3>().cross(T_base_cam.translation() - fx.h.hands()[0].translation());
    const Eigen::Vector3d v_cam = T_base_cam.linear().transpose() * v_cam_origin;
    const double commanded = dof < 3 ? v_cam[dof] : w_cam[2];
    EXPECT_LT(commanded, 0) << "dof " << dof;
  }
}

TEST(PreciseAlignStage, DecoupledPLawConvergesToTheTaughtPose) {
  PreciseFixture fx;
  Value task = Value::Map();
  task.Set("target", Value::Map());
  task.Set("f_star", fx.FStar());
  fx.h.SetTask(task);
  Twist d;
  d << 8, -6, 15, 0, 0, RadFromDeg(4);
  const Transform T_cam_shift = MakeTransform(RotationFromAxisAngle(d.tail<3>()), d.head<3>());
  fx.h.hands()[0] = fx.T_base_taught * fx.h.model().T_hand_wrist[0] * T_cam_shift * fx.h.model().T_hand_wrist[0].inverse();
  fx.h.Enter();
  const StageOutput out = fx.h.RunUntilDone(30);
  ASSERT_EQ(out.status.state, StageState::kDone) << out.status.reason;
  const PoseDifference diff = ComparePoses(fx.T_base_taught, fx.h.hands()[0]);
  // 0.3 px at f = 500 px and 150 mm is 0.09 mm; |s/s* − 1| < 0.002 is 0.15 mm in depth.
  EXPECT_LT(diff.translation_mm, 0.3);
  EXPECT_LT(DegFromRad(diff.rotation_rad), 0.15);
}

TEST(PreciseAlignStage, ReportsLostWhenTheGreenMarkDisappears) {
  PreciseFixture fx(", lost_timeout_s: 0.5");
  Value task = Value::Map();
  task.Set("target", Value::Map());
  task.Set("f_star", fx.FStar());
  fx.h.SetTask(task);
  fx.h.world.green_visible = false;
  fx.h.Enter();
  const StageOutput out = fx.h.RunUntilDone(5);
  EXPECT_EQ(out.status.state, StageState::kLost);
  EXPECT_NE(out.status.reason.find("wrist_left"), std::string::npos) << out.status.reason;
}

TEST(PreciseAlignStage, MissingFStarIsAConfigurationError) {
  PreciseFixture fx;
  try {
    fx.h.Enter();
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kConfig);
    EXPECT_NE(std::string(e.what()).find("no desired features f*"), std::string::npos);
  }
}

Value ValveTask() {
  return ParseYaml(R"({target: {mark_size_mm: [100, 100],
    pregrasp: {left: {p_mm: [-150, 0, -150]}, right: {p_mm: [150, 0, -150]}}}})");
}

TEST(CoarseAlignStage, BodyThenArmsConvergeToThePreGraspPoses) {
  StageHarness h("coarse_align", Params("{quad_detector_params: {color: red}, wrist_detector_params: {color: green},"
                                        " standoff_mm: 700, green_area_px: 1e9}"));
  h.SetTask(ValveTask());
  const Transform T_world_mark = MarkFacingRobot({1500, 300, 100});
  h.world.T_world_rect = T_world_mark;
  h.base_pose() = {0, 0, 0.15};
  h.Enter();
  const StageOutput out = h.RunUntilDone(60);
  ASSERT_EQ(out.status.state, StageState::kDone) << out.status.reason;
  // eq. 43: the body stands 700 mm in front of the mark, facing it.
  EXPECT_NEAR(h.base_pose().x(), 800, 15);   // body_tolerance_mm
  EXPECT_NEAR(h.base_pose().y(), 300, 15);
  EXPECT_NEAR(h.base_pose().z(), 0, 0.02);   // body_tolerance_rad (+ settling)
  // eq. 44: each hand at its pre-grasp pose (goal_tolerance 2 mm / 0.01 rad).
  const Transform T_base_mark = h.T_world_base().inverse() * T_world_mark;
  for (int arm = 0; arm < 2; ++arm) {
    const Transform goal = T_base_mark * MakeTransform(Eigen::Matrix3d::Identity(), {arm == 0 ? -150.0 : 150.0, 0, -150});
    const PoseDifference d = ComparePoses(goal, h.hands()[arm]);
    EXPECT_LT(d.translation_mm, 2.5) << arm;
    EXPECT_LT(d.rotation_rad, 0.012) << arm;
  }
  ASSERT_TRUE(h.ctx().poses().count("T_world_valve"));
}

TEST(CoarseAlignStage, EndsEarlyWhenTheWristCameraSeesTheGreenMark) {
  StageHarness h("coarse_align", Params("{quad_detector_params: {color: red}, wrist_detector_params: {color: green},"
                                        " standoff_mm: 700, green_area_px: 500, green_near_mm: 40, green_near_rad: 0.2}"));
  h.SetTask(ValveTask());
  h.world.T_world_rect = MarkFacingRobot({1500, 0, 100});
  // Green marks 140 mm behind the pre-grasp poses' origins (as the valve's handles).
  h.world.T_world_green[0] = MarkFacingRobot({1500, 150, 100});
  h.world.T_world_green[1] = MarkFacingRobot({1500, -150, 100});
  h.Enter();
  const StageOutput out = h.RunUntilDone(60);
  ASSERT_EQ(out.status.state, StageState::kDone) << out.status.reason;
  const Transform T_base_mark = h.T_world_base().inverse() * h.world.T_world_rect;
  const Transform goal = T_base_mark * MakeTransform(Eigen::Matrix3d::Identity(), {-150, 0, -150});
  const double err = ComparePoses(goal, h.hands()[0]).translation_mm;
  EXPECT_LT(err, 40);   // ended within green_near_mm…
  EXPECT_GT(err, 2.0);  // …before the goal tolerance: the green mark ended it
}

TEST(CoarseAlignStage, ReportsLostWithoutTheRectangle) {
  StageHarness h("coarse_align", Params("{quad_detector_params: {color: red}, lost_timeout_s: 0.5}"));
  h.SetTask(ValveTask());
  h.world.red_visible = false;
  h.Enter();
  EXPECT_EQ(h.RunUntilDone(5).status.state, StageState::kLost);
}

// Grasp: the handle plane is 60 mm ahead of the pre-grasp pose; contact force is
// a spring (2 N/mm) once the hand passes it.
struct GraspFixture {
  StageHarness h;
  Transform T_base_valve;
  explicit GraspFixture(const std::string& params, double contact_depth_mm = 60)
      : h("grasp", Params(params)) {
    T_base_valve = MarkFacingRobot({700, 0, -100});
    h.SetTask(ValveTask());
    h.ctx().poses()["T_world_valve"] = T_base_valve;  // base at the world origin
    for (int arm = 0; arm < 2; ++arm)
      h.hands()[arm] = T_base_valve * MakeTransform(Eigen::Matrix3d::Identity(), {arm == 0 ? -150.0 : 150.0, 0, -150});
    const Transform Tv = T_base_valve;
    h.sense = [Tv, contact_depth_mm](Observation& obs, const std::array<Transform, 2>& hands) {
      for (int arm = 0; arm < 2; ++arm) {
        const Eigen::Vector3d p_valve = Tv.inverse() * hands[arm].translation();
        const double pen = p_valve.z() - (-150 + contact_depth_mm);
        // Reaction on the hand: pushes it back (−z of the valve), in the hand frame.
        const Eigen::Vector3d f_base = pen > 0 ? Eigen::Vector3d(-2.0 * pen * Tv.linear().col(2)) : Eigen::Vector3d::Zero();
        obs.arms[arm].wrench.head<3>() = hands[arm].linear().transpose() * f_base;
      }
    };
  }
};

TEST(GraspStage, AdvancesToContactClosesAndTurnsTheValve) {
  GraspFixture fx("{turn_angle_deg: 90, contact_force_n: 2, max_advance_mm: 100}");
  fx.h.Enter();
  const std::array<Eigen::Vector3d, 2> p0 = {fx.h.hands()[0].translation(), fx.h.hands()[1].translation()};
  const StageOutput out = fx.h.RunUntilDone(60);
  ASSERT_EQ(out.status.state, StageState::kDone) << out.status.reason;
  // Both hands turned about the valve axis (mark normal through its centre) by ≥ 90°.
  const Eigen::Vector3d a = -fx.T_base_valve.linear().col(2), c = fx.T_base_valve.translation();
  for (int arm = 0; arm < 2; ++arm) {
    Eigen::Vector3d r0 = p0[arm] - c, r = fx.h.hands()[arm].translation() - c;
    r0 -= r0.dot(a) * a;
    r -= r.dot(a) * a;
    const double angle = std::atan2(r0.cross(r).dot(a), r0.dot(r));
    EXPECT_NEAR(DegFromRad(angle), 90, 3) << arm;  // one control step at 0.25 rad/s is 0.14°
    // The hand stayed on its circle: the force law kept the radius.
    EXPECT_NEAR(r.norm(), r0.norm(), 3) << arm;
  }
}

TEST(GraspStage, FailsWithoutContact) {
  GraspFixture fx("{max_advance_mm: 30}", /*contact_depth_mm=*/500);
  fx.h.Enter();
  const StageOutput out = fx.h.RunUntilDone(30);
  EXPECT_EQ(out.status.state, StageState::kFailed);
  EXPECT_NE(out.status.reason.find("no contact"), std::string::npos) << out.status.reason;
}

}  // namespace
}  // namespace vgrasp
