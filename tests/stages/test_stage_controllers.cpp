// The five stage controllers on synthetic observations (exact projections of
// known marks, kinematic robot): convergence of each P-law, the error signs of
// eq. 45, completion conditions and the "lost" outcomes that trigger fallbacks.
#include <gtest/gtest.h>

#include "stage_harness.h"
#include "stages.h"
#include "vgrasp/io/yaml.h"

namespace vgrasp {
namespace {

using testing::StageHarness;
using stages::GraspStage;
using stages::PreciseAlignStage;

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
    // The mark's normal in the camera at the taught pose (truth: the fake detector is exact).
    const Eigen::Vector3d n = (h.world.T_world_cam[h.model().camera("wrist_left")].inverse() *
                               h.world.T_world_green[0]).linear().col(2);
    return ParseYaml("{left: {u: " + std::to_string(b.centroid.x()) + ", v: " + std::to_string(b.centroid.y()) +
                     ", s: " + std::to_string(b.area_px) + ", theta_rad: " + std::to_string(b.angle_rad) +
                     ", normal_in_cam: [" + std::to_string(n.x()) + ", " + std::to_string(n.y()) + ", " +
                     std::to_string(n.z()) + "]}}");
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

// --- Tilt control (our extension of eq. 45–46: the mark normal in the wrist camera).

TEST(PreciseAlignStage, TiltRateTurnsTheNormalOntoTheTaughtOne) {
  // Property over random pairs: with ω = λ (n* × n) the normal seen by the
  // camera, ṅ = −ω × n, approaches n* (d(n·n*)/dt > 0) and ω has no part along n*.
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0, 1);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d n_star = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    const Eigen::Vector3d n = Eigen::Vector3d(n_star + 0.3 * Eigen::Vector3d(g(rng), g(rng), g(rng))).normalized();
    const Eigen::Vector3d w = PreciseAlignStage::TiltRate(n_star, n, 1.0);
    const Eigen::Vector3d n_dot = -w.cross(n);
    EXPECT_GT(n_dot.dot(n_star), 0) << i;
    EXPECT_NEAR(w.dot(n_star), 0, 1e-12);
    EXPECT_NEAR(PreciseAlignStage::TiltError(n_star, n), std::acos(std::clamp(n.dot(n_star), -1.0, 1.0)), 1e-6);
  }
  // A camera tilted +δ about its own x axis sees the normal turned by −δ; the law
  // answers with ω_x < 0, turning back.
  const Eigen::Vector3d n_star(0, 0, 1);
  const Eigen::Vector3d n = RotX(-0.05) * n_star;
  EXPECT_LT(PreciseAlignStage::TiltRate(n_star, n, 1.0).x(), 0);
}

// The hand starts tilted (as after coarse alignment through a wrong head-eye
// calibration) with the 4-DOF features already nearly right.
Transform TiltedStart(PreciseFixture& fx) {
  Twist d;
  d << 4, -3, 6, RadFromDeg(2.0), RadFromDeg(-1.5), RadFromDeg(1);
  const Transform T_cam_shift = MakeTransform(RotationFromAxisAngle(d.tail<3>()), d.head<3>());
  return fx.T_base_taught * fx.h.model().T_hand_wrist[0] * T_cam_shift * fx.h.model().T_hand_wrist[0].inverse();
}

TEST(PreciseAlignStage, TiltControlRemovesTheTiltTheChapterLawLeaves) {
  double tilt_on = 0, tilt_off = 0, mm_on = 0;
  for (bool on : {true, false}) {
    PreciseFixture fx(on ? ", tolerance_tilt_rad: 0.001" : ", tilt_control: false");
    Value task = Value::Map();
    task.Set("target", Value::Map());
    task.Set("f_star", fx.FStar());
    fx.h.SetTask(task);
    fx.h.hands()[0] = TiltedStart(fx);
    fx.h.Enter();
    const StageOutput out = fx.h.RunUntilDone(30);
    ASSERT_EQ(out.status.state, StageState::kDone) << on << ": " << out.status.reason;
    const PoseDifference diff = ComparePoses(fx.T_base_taught, fx.h.hands()[0]);
    (on ? tilt_on : tilt_off) = DegFromRad(diff.rotation_rad);
    if (on) mm_on = diff.translation_mm;
  }
  // With tilt control the pose is the taught one: 0.001 rad tolerance on the
  // normal (0.06°) plus θ's 0.002 rad; 0.3 px ≈ 0.09 mm, and the 60 mm lever of
  // the residual tilt adds < 0.1 mm.
  EXPECT_LT(tilt_on, 0.15);
  EXPECT_LT(mm_on, 0.4);
  // The chapter's law converges in (u, v, s, θ) but keeps most of the 2.5° tilt.
  EXPECT_GT(tilt_off, 1.5);
}

TEST(PreciseAlignStage, TiltControlConvergesWithPixelNoise) {
  PreciseFixture fx(", tolerance_tilt_rad: 0.004");
  Value task = Value::Map();
  task.Set("target", Value::Map());
  task.Set("f_star", fx.FStar());
  fx.h.SetTask(task);
  fx.h.world.pixel_noise = 0.1;  // px per corner, about what rect_vertices achieves on the renders
  fx.h.hands()[0] = TiltedStart(fx);
  fx.h.Enter();
  const StageOutput out = fx.h.RunUntilDone(30);
  ASSERT_EQ(out.status.state, StageState::kDone) << out.status.reason;
  // 0.004 rad tolerance on the filtered normal (0.23°) + θ 0.002 rad + filter lag.
  EXPECT_LT(DegFromRad(ComparePoses(fx.T_base_taught, fx.h.hands()[0]).rotation_rad), 0.5);
}

TEST(PreciseAlignStage, TiltControlWithoutTaughtNormalIsAConfigurationError) {
  PreciseFixture fx;
  Value task = Value::Map();
  task.Set("target", Value::Map());
  task.Set("f_star", ParseYaml("{left: {u: 320, v: 240, s: 5000, theta_rad: 0}}"));
  fx.h.SetTask(task);
  try {
    fx.h.Enter();
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kConfig);
    EXPECT_NE(std::string(e.what()).find("tilt_control needs f*.left.normal_in_cam"), std::string::npos) << e.what();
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
  ASSERT_TRUE(h.ctx().blackboard().T_world_valve.has_value());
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
    h.ctx().blackboard().T_world_valve = T_base_valve;  // base at the world origin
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

TEST(GraspStage, TurnLawYieldsInTheConstrainedDirectionsOnly) {
  const Eigen::Vector3d c(0, 0, 0), a(1, 0, 0), p(0, 150, 0);  // tangent a × r = +z
  GraspStage::TurnGains g;  // 1.5 mm/s/N, 2e-4 rad/s/N·mm, 15 N
  const double w = 0.2;
  auto tw = [&](const Eigen::Vector3d& F, const Eigen::Vector3d& tau) {
    return GraspStage::TurnTwist(p, F, tau, c, a, w, g);
  };
  // No load: exactly the position-controlled turn (ω·r along the tangent).
  EXPECT_NEAR((tw({0, 0, 0}, {0, 0, 0}).head<3>() - Eigen::Vector3d(0, 0, 30)).norm(), 0, 1e-12);
  // A radial or axial force moves the hand along it (admittance).
  EXPECT_NEAR(tw({0, 10, 0}, {0, 0, 0})[1], 15, 1e-9);
  EXPECT_NEAR(tw({-8, 0, 0}, {0, 0, 0})[0], -12, 1e-9);
  // A tangential force the turn needs (≤ 15 N) does not slow it…
  EXPECT_NEAR(tw({0, 0, -10}, {0, 0, 0})[2], 30, 1e-9);
  // …beyond it the hand yields: 25 N resisting → 10 N excess → 15 mm/s slower.
  EXPECT_NEAR(tw({0, 0, -25}, {0, 0, 0})[2], 15, 1e-9);
  // Torque off the valve axis turns the hand along it; about the axis it does not.
  EXPECT_NEAR(tw({0, 0, 0}, {0, 1000, 0})[4], 0.2, 1e-12);
  EXPECT_NEAR(tw({0, 0, 0}, {1000, 0, 0})[3], w, 1e-12);
  // The first cut (compliant: false) has no yield along the tangent.
  g.compliant = false;
  EXPECT_NEAR(tw({0, 0, -25}, {0, 0, 0})[2], 30, 1e-9);
}

// A valve the hands actually hold: handles tied to the hands by 10 N/mm springs,
// Coulomb + viscous friction (the simulator's model and numbers), turning about
// the TRUE axis; the stage believes a valve pose from the head cameras that is
// off by `believed_error` (as with 2° / 10 mm of head-eye error).
struct HeldValve {
  Transform T_base_valve;  // truth
  double phi = 0, last_t = -1, max_force = 0;
  std::array<bool, 2> held = {false, false};
  std::array<Eigen::Vector3d, 2> r0;
  std::array<double, 2> contact_depth;
};

struct CompliantGraspFixture {
  StageHarness h;
  std::shared_ptr<HeldValve> valve = std::make_shared<HeldValve>();
  CompliantGraspFixture(const std::string& params, const Transform& believed_error) : h("grasp", Params(params)) {
    valve->T_base_valve = MarkFacingRobot({700, 0, -100});
    h.SetTask(ValveTask());
    h.ctx().blackboard().T_world_valve = valve->T_base_valve * believed_error;  // base at the world origin
    for (int arm = 0; arm < 2; ++arm) {
      // Precise alignment put each hand at its taught pose relative to the TRUE valve.
      h.hands()[arm] = valve->T_base_valve * MakeTransform(Eigen::Matrix3d::Identity(), {arm == 0 ? -150.0 : 150.0, 0, -150});
      valve->contact_depth[arm] = -150 + 60;
    }
    auto v = valve;
    h.sense = [v](Observation& obs, const std::array<Transform, 2>& hands) {
      const double dt = v->last_t < 0 ? 0 : obs.time_s - v->last_t;
      v->last_t = obs.time_s;
      const Eigen::Vector3d c = v->T_base_valve.translation(), a = -v->T_base_valve.linear().col(2);
      double torque = 0;
      for (int arm = 0; arm < 2; ++arm) {
        const Eigen::Vector3d p = hands[arm].translation();
        if (!v->held[arm] && obs.arms[arm].gripper_closed) {
          v->held[arm] = true;
          v->r0[arm] = RotationFromAxisAngle(-v->phi * a) * (p - c);
        }
        Eigen::Vector3d F = Eigen::Vector3d::Zero();
        if (v->held[arm]) {
          const Eigen::Vector3d attach = c + RotationFromAxisAngle(v->phi * a) * v->r0[arm];
          F = 10.0 * (attach - p);
          torque += a.dot((attach - c).cross(-F));
          v->max_force = std::max(v->max_force, F.norm());
        } else {
          const double pen = (v->T_base_valve.inverse() * p).z() - v->contact_depth[arm];
          if (pen > 0) F = 2.0 * pen * a;  // the handle's end pushes the palm back
        }
        obs.arms[arm].wrench.head<3>() = hands[arm].linear().transpose() * F;
        obs.arms[arm].wrench.tail<3>().setZero();
      }
      const double tau_s = 800, visc = 3000;  // N·mm, N·mm·s/rad (valve.yaml)
      if (std::abs(torque) > tau_s) v->phi += dt * (torque - std::copysign(tau_s, torque)) / visc;
    };
  }
};

Transform HeadCameraValveError() {
  // 25 mm beside the true axis and 2° tilted: what 2° / 10 mm of head-eye error
  // did to the valve pose in the trials (the debugged seed: 30 mm).
  return MakeTransform(RotationFromAxisAngle(Eigen::Vector3d(RadFromDeg(1.5), RadFromDeg(1.3), 0)), {25, -8, 5});
}

TEST(GraspStage, CompliantTurnKeepsTheForceBoundedWithAWrongValveAxis) {
  // The head cameras' axis (axis_from_hands: false): only the admittance law protects.
  CompliantGraspFixture fx("{turn_angle_deg: 30, max_advance_mm: 100, axis_from_hands: false}", HeadCameraValveError());
  fx.h.Enter();
  const StageOutput out = fx.h.RunUntilDone(60);
  ASSERT_EQ(out.status.state, StageState::kDone) << out.status.reason;
  EXPECT_NEAR(DegFromRad(fx.valve->phi), 30, 4);
  // turn_force_n (15 N) + the yield needed to absorb the hands' mismatch
  // (ω·25 mm ≈ 6 mm/s at 1.5 mm/s/N ≈ 4 N) + the radial part: well under 30 N.
  EXPECT_LT(fx.valve->max_force, 30);
}

TEST(GraspStage, RigidTurnOnAWrongValveAxisHitsTheForceLimit) {
  // The same with the first cut's law: the hands fight the valve and each other.
  CompliantGraspFixture fx("{turn_angle_deg: 30, max_advance_mm: 100, axis_from_hands: false, compliant: false}",
                           HeadCameraValveError());
  fx.h.Enter();
  const StageOutput out = fx.h.RunUntilDone(60);
  EXPECT_EQ(out.status.state, StageState::kFailed);
  EXPECT_NE(out.status.reason.find("above max_force_n"), std::string::npos) << out.status.reason;
}

TEST(GraspStage, AxisFromTheHandsRemovesTheHeadCameraError) {
  CompliantGraspFixture fx("{turn_angle_deg: 30, max_advance_mm: 100}", HeadCameraValveError());
  fx.h.Enter();
  const StageOutput out = fx.h.RunUntilDone(60);
  ASSERT_EQ(out.status.state, StageState::kDone) << out.status.reason;
  EXPECT_NEAR(DegFromRad(fx.valve->phi), 30, 2);
  // Only the valve's friction: (800 + 3000·0.25) N·mm shared by two hands at
  // 150 mm ≈ 5 N each, plus the spring's lag behind the start of the turn.
  EXPECT_LT(fx.valve->max_force, 10);
  EXPECT_EQ(fx.h.ctx().blackboard().grasp_axis_source.value_or(""), "hands (taught pre-grasp poses)");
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
