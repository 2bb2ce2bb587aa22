// The `sim` robot backend: registration, kinematics and frames against the
// scenario's D-H tables, base limits, camera rates, determinism, the valve not
// in view at the start, grasping and turning a handle, contact force, and the
// scenario's error messages.
#include <gtest/gtest.h>

#include "facing_valve.h"
#include "sim_backend.h"
#include "vgrasp/io/resources.h"
#include "vgrasp/io/yaml.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/plugin/registry.h"

namespace vgrasp::sim {
namespace {

void LoadPluginsOrSkip() {
  static const bool ok = [] {
    try {
      Registry::Default().AddSearchPath(VGRASP_PLUGIN_DIR);
      Registry::Default().Load();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "plugin load problems: %s\n", e.what());
    }
    return Registry::Default().Find("camera_model", "radial2") != nullptr;
  }();
  if (!ok) GTEST_SKIP() << "camera_models plugin not built";
}

Value DefaultScenario() { return LoadDocument("valve", "scenarios"); }

// The same scenario with the robot placed `distance` mm in front of the valve,
// facing it, and optionally without cameras (fast physics-only tests).
Value NearValve(double distance, bool cameras) {
  Value doc = WithRobotFacingValve(DefaultScenario(), distance);
  if (!cameras) {
    Value sim = doc.At("sim");
    sim.Set("cameras", Value::List());
    doc.Set("sim", sim);
  }
  return doc;
}

// Drives arm `arm` to q_goal with a proportional joint-velocity law.
void DriveArm(SimBackend& sim, int arm, const Eigen::VectorXd& q_goal, double seconds,
              GripperCommand gripper = GripperCommand::kHold) {
  const int steps = static_cast<int>(seconds * 100);
  for (int k = 0; k < steps; ++k) {
    const Observation o = sim.Observe();
    Command c = Command::Zero(6);
    c.arm_q_dot[arm] = 8.0 * (q_goal - o.arms[arm].q);
    c.gripper[arm] = gripper;
    sim.Apply(c);
    sim.Advance(0.01);
  }
}

Eigen::VectorXd IkTo(const SimBackend& sim, int arm, const Transform& T_world_goal, const Eigen::VectorXd& q0) {
  const Transform T_base_goal = sim.T_world_base().inverse() * T_world_goal;
  const IkResult r = sim.scenario().robot.arms[arm].SolveIk(T_base_goal, q0);
  EXPECT_TRUE(r.reachable) << r.message;
  return r.q;
}

TEST(SimBackend, RegisteredAndCreatedFromTheDefaultScenario) {
  LoadPluginsOrSkip();
  ASSERT_NE(Registry::Default().Find("robot_backend", "sim"), nullptr);
  auto backend = Registry::Default().Create<RobotBackend>("sim");
  ASSERT_TRUE(backend);
  EXPECT_TRUE(backend->clock().IsSimulated());
  const Observation o = backend->Observe();
  EXPECT_EQ(o.cameras.size(), 4u);
  EXPECT_EQ(o.cameras.at("head_left").image.width, 768);
  EXPECT_EQ(o.cameras.at("wrist_left").image.width, 640);
  EXPECT_TRUE(o.cameras.at("head_left").fresh);
  ASSERT_TRUE(backend->Truth().has_value());
}

TEST(SimBackend, FramesFollowTheDhTablesAndTheTrueCalibration) {
  LoadPluginsOrSkip();
  SimBackend sim(ParseSimScenario(NearValve(1500, false)), 0);
  const SimScenario& s = sim.scenario();
  const GroundTruth t = *sim.Truth();
  const Observation o = sim.Observe();
  const Transform T_wb = t.T_world.at("base");
  EXPECT_NEAR(T_wb.translation().z(), s.robot.base.chest_height, 1e-9);
  // Neck: eq. 2 derived from D-H (yaw about base z, then pitch), mount and head tool.
  const double t1 = o.neck_q[0], t2 = o.neck_q[1];
  const double d1 = s.robot.neck.links()[0].d, a2 = s.robot.neck.links()[1].a;
  Eigen::Matrix4d nTh;
  nTh << std::cos(t1) * std::cos(t2), -std::cos(t1) * std::sin(t2), std::sin(t1), a2 * std::cos(t1) * std::cos(t2),
         std::sin(t1) * std::cos(t2), -std::sin(t1) * std::sin(t2), -std::cos(t1), a2 * std::sin(t1) * std::cos(t2),
         std::sin(t2), std::cos(t2), 0, a2 * std::sin(t2) + d1,
         0, 0, 0, 1;
  const Transform T_base_head = s.robot.neck.T_mount() * Transform(nTh) * s.robot.neck.T_flange_tool();
  EXPECT_LT(ComparePoses(T_wb * T_base_head, t.T_world.at("head")).translation_mm, 1e-9);
  EXPECT_LT(ComparePoses(T_wb * T_base_head * s.robot.T_head_cam, t.T_world.at("head_left")).translation_mm, 1e-9);
  // Right camera: p_right = T_right_left p_left.
  const Transform T_right_left = t.T_world.at("head_right").inverse() * t.T_world.at("head_left");
  EXPECT_LT(ComparePoses(T_right_left, s.robot.T_right_left).translation_mm, 1e-9);
  // Hands: base * FK.
  EXPECT_LT(ComparePoses(T_wb * s.robot.arms[0].Forward(o.arms[0].q), t.T_world.at("hand_left")).translation_mm, 1e-9);
  // The engine believes a different head-eye transform than the truth (scenario `believed:`).
  const Transform believed = ReadTransform(DefaultScenario().At("believed").At("T_head_cam"));
  const PoseDifference d = ComparePoses(believed, s.robot.T_head_cam);
  EXPECT_GT(DegFromRad(d.rotation_rad), 0.3);
  EXPECT_GT(d.translation_mm, 1.0);
}

// Scenario `headeye_carrier`: a 6-DOF arm holds the neck's root. The head and
// its cameras follow carrier FK · neck FK; the carrier's joints take velocity
// commands within their limits and are observed.
TEST(SimBackend, HeadCarrierMovesTheHead) {
  LoadPluginsOrSkip();
  Value doc = LoadDocument("headeye_carrier", "scenarios");
  Value sim_node = doc.At("sim");
  sim_node.Set("cameras", Value::List());
  doc.Set("sim", sim_node);
  SimBackend sim(ParseSimScenario(doc), 0);
  const RobotSpec& r = sim.scenario().robot;
  ASSERT_EQ(r.head_carrier.dof(), 6);
  const Transform T_wb = sim.T_world_base();
  // At q0 the carrier's tool is the base frame: the head is where `headeye` has it.
  Observation o = sim.Observe();
  ASSERT_EQ(o.carrier_q.size(), 6);
  EXPECT_LT((o.carrier_q - r.carrier_q0).norm(), 1e-12);
  EXPECT_LT(ComparePoses(T_wb * r.neck.Forward(o.neck_q), sim.Truth()->T_world.at("head")).translation_mm, 1e-6);
  // One second of joint 1 at 0.2 rad/s and joint 5 beyond its speed limit (90°/s).
  Command c = Command::Zero(6);
  c.carrier_q_dot = Eigen::VectorXd::Zero(6);
  c.carrier_q_dot[0] = 0.2;
  c.carrier_q_dot[4] = 10.0;
  for (int k = 0; k < 100; ++k) {
    sim.Apply(c);
    sim.Advance(0.01);
  }
  o = sim.Observe();
  EXPECT_NEAR(o.carrier_q[0] - r.carrier_q0[0], 0.2, 1e-9);
  EXPECT_NEAR(o.carrier_q[4], std::min(r.carrier_q0[4] + RadFromDeg(90), r.head_carrier.links()[4].q_max), 1e-9);
  EXPECT_NEAR(o.carrier_q[1], r.carrier_q0[1], 1e-12);
  const GroundTruth t = *sim.Truth();
  const Transform T_base_head = r.head_carrier.Forward(o.carrier_q) * r.neck.Forward(o.neck_q);
  EXPECT_LT(ComparePoses(T_wb * T_base_head, t.T_world.at("head")).translation_mm, 1e-9);
  EXPECT_LT(ComparePoses(T_wb * T_base_head * r.T_head_cam, t.T_world.at("head_left")).translation_mm, 1e-9);
  // The head really moved: a 0.2 rad turn of the carrier's base joint ~1 m away.
  EXPECT_GT((t.T_world.at("head").translation() - (T_wb * r.neck.Forward(o.neck_q)).translation()).norm(), 100);
}

TEST(SimBackend, ValveIsFourToSixMetresAwayAndNotInViewAtStart) {
  LoadPluginsOrSkip();
  SimBackend sim(ParseSimScenario(DefaultScenario()), 0);
  const GroundTruth t = *sim.Truth();
  const Transform T_wv = t.T_world.at("valve");
  const Eigen::Vector3d d = T_wv.translation() - t.T_world.at("base").translation();
  const double range = d.head<2>().norm();
  EXPECT_GT(range, 4000);
  EXPECT_LT(range, 6000);
  for (const char* cam : {"head_left", "head_right"}) {
    const CameraModel& model =
        std::string(cam) == "head_left" ? *sim.scenario().robot.head_left : *sim.scenario().robot.head_right;
    const Eigen::Vector3d p_cam = t.T_world.at(cam).inverse() * t.T_world.at("red_mark").translation();
    const auto px = model.Project(p_cam);
    EXPECT_TRUE(!px || !model.InImage(*px, -150)) << cam << " sees the valve at the start";
  }
  // ...and the neck can turn far enough to see it (the search stage's job).
  const double bearing = std::atan2(d.y(), d.x());
  EXPECT_LT(std::fabs(bearing), sim.scenario().robot.neck.links()[0].q_max + 0.3);
}

TEST(SimBackend, RedMarkRenderedWhereTheTrueCameraProjectsIt) {
  LoadPluginsOrSkip();
  Value doc = NearValve(1400, true);
  Value robot = doc.At("robot");
  robot.Set("neck_q0_deg", ParseYaml("[0, -22]"));  // look down at the valve
  doc.Set("robot", robot);
  Value sim_v = doc.At("sim");
  Value render = sim_v.At("render");
  render.Set("noise_sigma", 0.0);
  sim_v.Set("render", render);
  doc.Set("sim", sim_v);
  SimBackend sim(ParseSimScenario(doc), 0);
  const GroundTruth t = *sim.Truth();
  const Image img = sim.RenderCamera("head_left");
  // Red pixels: R high, G and B low (BGR order).
  double su = 0, sv = 0, n = 0;
  for (int v = 0; v < img.height; ++v)
    for (int u = 0; u < img.width; ++u) {
      const uint8_t* p = img.row(v) + 3 * u;
      if (p[2] > 80 && p[2] > 2.5 * p[1] && p[2] > 2.5 * p[0]) su += u, sv += v, ++n;
    }
  ASSERT_GT(n, 200) << "red mark not visible";
  const Eigen::Vector3d p_cam = t.T_world.at("head_left").inverse() * t.T_world.at("red_mark").translation();
  const Eigen::Vector2d px = *sim.scenario().robot.head_left->Project(p_cam);
  // The centroid of a projected square is within a pixel or two of the projected
  // centre (perspective shifts it slightly); a wrong frame chain would be far off.
  EXPECT_LT((Eigen::Vector2d(su / n, sv / n) - px).norm(), 2.0);
}

TEST(SimBackend, BaseRespectsVelocityAndAccelerationLimits) {
  LoadPluginsOrSkip();
  SimBackend sim(ParseSimScenario(NearValve(3000, false)), 0);
  const BaseSpec& b = sim.scenario().robot.base;
  Command c = Command::Zero(6);
  c.base_velocity = Eigen::Vector3d(5000, 0, 0);  // far beyond v_max
  sim.Apply(c);
  sim.Advance(0.1);
  EXPECT_NEAR(sim.Observe().base_velocity.x(), b.a_max * 0.1, 1e-6);  // still accelerating
  for (int k = 0; k < 200; ++k) {  // a command each cycle (the contract's command timeout)
    sim.Apply(c);
    sim.Advance(0.01);
  }
  EXPECT_NEAR(sim.Observe().base_velocity.x(), b.v_max, 1e-6);
  // Travelled distance after reaching v_max: x = v²/(2a) + v (t - v/a).
  const double T = 2.1, v = b.v_max, a = b.a_max;
  const Eigen::Vector3d start = ParseSimScenario(NearValve(3000, false)).robot.base.initial_pose;
  const Eigen::Vector3d now = sim.Observe().base_pose;
  EXPECT_NEAR((now.head<2>() - start.head<2>()).norm(), v * v / (2 * a) + v * (T - v / a), 1.0);
}

// The default scenario rendered without anti-aliasing: tests that count frames
// need the renders, not their quality.
Value DefaultScenarioWithoutAntialiasing() {
  Value doc = DefaultScenario();
  Value sim_v = doc.At("sim");
  Value render = sim_v.At("render");
  render.Set("antialias_samples", 1);
  sim_v.Set("render", render);
  doc.Set("sim", sim_v);
  return doc;
}

TEST(SimBackend, CommandTimeoutStopsEveryActuator) {
  // The RobotBackend contract: no Apply() for command_timeout_s → every actuator
  // stops (a paused or dead engine must not leave the robot moving).
  LoadPluginsOrSkip();
  SimBackend sim(ParseSimScenario(NearValve(3000, false)), 0, 0.1);
  Command c = Command::Zero(6);
  c.base_velocity = Eigen::Vector3d(100, 0, 0);
  c.neck_q_dot = Eigen::Vector2d(0.2, 0);
  c.arm_q_dot[0][0] = 0.3;
  c.gripper[0] = GripperCommand::kClose;
  for (int k = 0; k < 50; ++k) {  // reach the commanded velocities
    sim.Apply(c);
    sim.Advance(0.01);
  }
  ASSERT_NEAR(sim.Observe().neck_q_dot[0], 0.2, 1e-12);
  // The last command holds for 0.1 s after its Apply (the Advance above and
  // nine more) without a new one ...
  for (int k = 0; k < 9; ++k) sim.Advance(0.01);
  Observation o = sim.Observe();
  EXPECT_NEAR(o.neck_q_dot[0], 0.2, 1e-12);
  EXPECT_NEAR(o.arms[0].q_dot[0], 0.3, 1e-12);
  const double opening = o.arms[0].gripper_opening_mm;
  // ... then the joints stop at once, the gripper where it is, the base under
  // its deceleration limit.
  sim.Advance(0.01);
  o = sim.Observe();
  EXPECT_EQ(o.neck_q_dot[0], 0.0);
  EXPECT_EQ(o.arms[0].q_dot[0], 0.0);
  EXPECT_EQ(o.arms[0].gripper_opening_mm, opening);
  for (int k = 0; k < 100; ++k) sim.Advance(0.01);
  o = sim.Observe();
  EXPECT_EQ(o.base_velocity.norm(), 0.0);
  EXPECT_EQ(o.arms[0].gripper_opening_mm, opening);
  // A new command moves it again.
  sim.Apply(c);
  sim.Advance(0.01);
  EXPECT_NEAR(sim.Observe().neck_q_dot[0], 0.2, 1e-12);
}

TEST(SimBackend, StopHaltsAClosingGripperWhereItIs) {
  LoadPluginsOrSkip();
  SimBackend sim(ParseSimScenario(NearValve(3000, false)), 0);
  Command c = Command::Zero(6);
  c.gripper[1] = GripperCommand::kClose;
  sim.Apply(c);
  sim.Advance(0.05);
  c.gripper[1] = GripperCommand::kHold;  // hold = go on with the last order: still closing
  sim.Apply(c);
  const double before = sim.Observe().arms[1].gripper_opening_mm;
  sim.Advance(0.05);
  const double after_hold = sim.Observe().arms[1].gripper_opening_mm;
  EXPECT_LT(after_hold, before);
  sim.Apply(Command::Stop(6));
  for (int k = 0; k < 5; ++k) {
    sim.Apply(Command::Stop(6));
    sim.Advance(0.01);
  }
  EXPECT_EQ(sim.Observe().arms[1].gripper_opening_mm, after_hold);
}

TEST(SimBackend, CamerasCaptureAtTheirRates) {
  LoadPluginsOrSkip();
  SimBackend sim(ParseSimScenario(DefaultScenarioWithoutAntialiasing()), 0);
  std::map<std::string, int> fresh;
  for (int k = 0; k < 100; ++k) {  // one simulated second at 100 Hz
    const Observation o = sim.Observe();
    for (const auto& [name, f] : o.cameras) fresh[name] += f.fresh ? 1 : 0;
    sim.Apply(Command::Zero(6));
    sim.Advance(0.01);
  }
  EXPECT_NEAR(sim.clock().Now(), 1.0, 1e-9);
  EXPECT_EQ(fresh["head_left"], 25);
  EXPECT_EQ(fresh["head_right"], 25);
  EXPECT_EQ(fresh["wrist_left"], 30);
  EXPECT_EQ(fresh["wrist_right"], 30);
}

TEST(SimBackend, OnlyActiveCamerasRender) {
  LoadPluginsOrSkip();
  SimBackend sim(ParseSimScenario(DefaultScenarioWithoutAntialiasing()), 0);
  auto run_half_second = [&] {
    std::map<std::string, int> fresh;
    for (int k = 0; k < 50; ++k) {
      const Observation o = sim.Observe();
      for (const auto& [name, f] : o.cameras) fresh[name] += f.fresh ? 1 : 0;
      sim.Apply(Command::Zero(6));
      sim.Advance(0.01);
    }
    return fresh;
  };
  sim.SetActiveCameras({"wrist_left", "no_such_camera"});  // unknown names are ignored
  auto fresh = run_half_second();
  EXPECT_EQ(fresh["wrist_left"], 15);
  EXPECT_EQ(fresh["head_left"], 0);
  EXPECT_EQ(fresh["wrist_right"], 0);
  EXPECT_EQ(sim.frames_rendered("head_left"), 0);
  // Reactivated cameras resume on their own 25 Hz slots.
  sim.SetActiveCameras({});
  fresh = run_half_second();
  EXPECT_EQ(fresh["head_left"], 12);  // its 25 Hz slots in [0.5, 1) s: 0.52, 0.56, ..., 0.96
  EXPECT_EQ(fresh["wrist_right"], 15);
  // Only unknown names: nothing renders (a stage that needs no camera here).
  sim.SetActiveCameras({"no_such_camera"});
  fresh = run_half_second();
  EXPECT_EQ(fresh["head_left"] + fresh["head_right"] + fresh["wrist_left"] + fresh["wrist_right"], 0);
}

TEST(SimBackend, SameSeedGivesBitIdenticalRuns) {
  LoadPluginsOrSkip();
  auto run = [](uint64_t seed) {
    SimBackend sim(ParseSimScenario(NearValve(1500, true)), 0);
    sim.Reset(seed);
    Observation o;
    for (int k = 0; k < 5; ++k) {
      o = sim.Observe();
      Command c = Command::Zero(6);
      c.neck_q_dot = Eigen::Vector2d(0.3, -0.1);
      c.base_velocity = Eigen::Vector3d(100, 0, 0.05);
      sim.Apply(c);
      sim.Advance(0.01);
    }
    return sim.Observe();
  };
  const Observation a = run(5), b = run(5), c = run(6);
  for (const char* cam : {"head_left", "head_right", "wrist_left", "wrist_right"}) {
    EXPECT_TRUE(*a.cameras.at(cam).image.pixels == *b.cameras.at(cam).image.pixels) << cam;
    EXPECT_FALSE(*a.cameras.at(cam).image.pixels == *c.cameras.at(cam).image.pixels) << cam;
  }
  EXPECT_EQ(a.arms[0].wrench, b.arms[0].wrench);
}

TEST(SimBackend, GraspingAHandleAndTurningTheValve) {
  LoadPluginsOrSkip();
  SimBackend sim(ParseSimScenario(NearValve(650, false)), 0);
  const int arm = 0;  // left hand, handle_0 (the robot's left)
  const Transform T_grasp = sim.Truth()->T_world.at("handle_0_grasp");
  const Eigen::VectorXd q0 = sim.Observe().arms[arm].q;
  // Pre-grasp 80 mm out along the handle, then onto it, then close.
  Transform T_pre = T_grasp;
  T_pre.translation() += sim.Truth()->T_world.at("valve").linear().col(2) * 80;
  const Eigen::VectorXd q_pre = IkTo(sim, arm, T_pre, q0);
  DriveArm(sim, arm, q_pre, 3.0, GripperCommand::kOpen);
  const Eigen::VectorXd q_grasp = IkTo(sim, arm, T_grasp, q_pre);
  DriveArm(sim, arm, q_grasp, 2.0);
  EXPECT_FALSE(sim.Truth()->flags.at("grasped_left"));
  DriveArm(sim, arm, q_grasp, 1.0, GripperCommand::kClose);
  ASSERT_TRUE(sim.Truth()->flags.at("grasped_left"));
  EXPECT_TRUE(sim.Observe().arms[arm].gripper_closed);
  EXPECT_NEAR(sim.Observe().arms[arm].gripper_opening_mm, 2 * sim.scenario().world.valve.handle_radius, 1e-9);

  // Turn: move the hand along the circle about the valve axis by 20 degrees.
  const Transform T_wv = sim.Truth()->T_world.at("valve");
  Eigen::VectorXd q = q_grasp;
  double max_force = 0;
  const double turn = RadFromDeg(20);
  for (int k = 1; k <= 40; ++k) {
    const Transform T_goal = T_wv * Transform(Eigen::AngleAxisd(turn * k / 40, Eigen::Vector3d::UnitZ())) *
                             T_wv.inverse() * T_grasp;
    q = IkTo(sim, arm, T_goal, q);
    DriveArm(sim, arm, q, 0.1);
    max_force = std::max(max_force, sim.Observe().arms[arm].wrench.head<3>().norm());
  }
  DriveArm(sim, arm, q, 1.0);
  const double angle = sim.Truth()->scalars.at("valve_angle_rad");
  // The handle lags the hand by the grasp spring (static friction 800 N·mm at
  // 150 mm needs 5.3 N, i.e. ~0.5 mm at 10 N/mm): within 1 degree of the hand.
  EXPECT_NEAR(DegFromRad(angle), 20.0, 1.0);
  // Turning against friction loads the F/T sensor by at least friction / radius.
  EXPECT_GT(max_force, 800.0 / 150.0 * 0.8);
  EXPECT_TRUE(sim.Truth()->flags.at("grasped_left"));
  // Opening releases the handle.
  DriveArm(sim, arm, q, 0.3, GripperCommand::kOpen);
  EXPECT_FALSE(sim.Truth()->flags.at("grasped_left"));
}

TEST(SimBackend, ClosingBesideTheHandleDoesNotGrasp) {
  LoadPluginsOrSkip();
  SimBackend sim(ParseSimScenario(NearValve(650, false)), 0);
  const int arm = 0;
  // 30 mm off the handle axis across the closing direction (tolerance 10 mm):
  // the fingers close on nothing. (Off along the closing direction, a finger
  // would push the handle, and with it the wheel, into the grasp.)
  Transform T_off = sim.Truth()->T_world.at("handle_0_grasp");
  T_off.translation() += sim.Truth()->T_world.at("valve").linear().col(0) * 30;
  Transform T_pre = T_off;
  T_pre.translation() += sim.Truth()->T_world.at("valve").linear().col(2) * 80;
  Eigen::VectorXd q = IkTo(sim, arm, T_pre, sim.Observe().arms[arm].q);
  DriveArm(sim, arm, q, 3.0, GripperCommand::kOpen);
  q = IkTo(sim, arm, T_off, q);
  DriveArm(sim, arm, q, 2.0);
  DriveArm(sim, arm, q, 1.0, GripperCommand::kClose);
  EXPECT_FALSE(sim.Truth()->flags.at("grasped_left"));
  EXPECT_NEAR(sim.Observe().arms[arm].gripper_opening_mm, 0.0, 1e-9);
  EXPECT_TRUE(sim.Observe().arms[arm].gripper_closed);
}

TEST(SimBackend, OdometryDriftScalesReportedDistance) {
  LoadPluginsOrSkip();
  Value doc = NearValve(3000, false);
  Value robot = doc.At("robot");
  Value base = robot.At("base");
  base.Set("odometry_drift", 0.05);
  robot.Set("base", base);
  doc.Set("robot", robot);
  SimBackend sim(ParseSimScenario(doc), 0);
  const Eigen::Vector3d start = sim.Observe().base_pose;
  Command c = Command::Zero(6);
  c.base_velocity = Eigen::Vector3d(300, 0, 0);
  for (int k = 0; k < 200; ++k) {
    sim.Apply(c);
    sim.Advance(0.01);
  }
  const double reported = (sim.Observe().base_pose - start).head<2>().norm();
  const GroundTruth t = *sim.Truth();
  const double truth = (Eigen::Vector2d(t.scalars.at("base_x"), t.scalars.at("base_y")) - start.head<2>()).norm();
  EXPECT_GT(truth, 400);
  EXPECT_NEAR(reported / truth, 1.05, 1e-9);
}

TEST(SimBackend, PressingOnTheWheelGivesSpringForce) {
  LoadPluginsOrSkip();
  SimBackend sim(ParseSimScenario(NearValve(560, false)), 0);
  const int arm = 1;  // right hand, on the wheel face right of the hub
  const Transform T_wheel = sim.Truth()->T_world.at("wheel");
  auto goal = [&](double depth) {
    // Hand z into the wheel (against its axis), fingertips `depth` mm behind the face.
    return T_wheel * MakeTransform(RotX(M_PI), {100, -40, -depth});
  };
  Eigen::VectorXd q = IkTo(sim, arm, goal(-30), sim.Observe().arms[arm].q);
  DriveArm(sim, arm, q, 3.0);
  EXPECT_LT(sim.Observe().arms[arm].wrench.head<3>().norm(), 1.0);  // not touching yet (noise 0.1 N)
  // (Reaching the start pose may have brushed a handle; only the push is checked.)
  const double angle_before = sim.Truth()->scalars.at("valve_angle_rad");
  q = IkTo(sim, arm, goal(10), q);
  DriveArm(sim, arm, q, 2.0);
  const Eigen::Matrix<double, 6, 1> w = sim.Observe().arms[arm].wrench;
  // Two fingertips 10 mm deep at 2 N/mm: 40 N, pushing the hand back along -z.
  EXPECT_NEAR(w[2], -40.0, 2.0);
  EXPECT_NEAR(w.head<2>().norm(), 0.0, 1.0);
  EXPECT_NEAR(sim.Truth()->scalars.at("valve_angle_rad"), angle_before, 1e-12);  // axial push: no turn
}

TEST(SimScenario, ErrorsNameKeyAndLine) {
  LoadPluginsOrSkip();
  std::string text = ToYaml(DefaultScenario());
  // Inject three mistakes; all must be reported together.
  Value doc = ParseYaml(text, "bad.yaml");
  Value world = doc.At("world");
  Value valve = world.At("valve");
  valve.Set("colour", Value("red"));
  valve.Set("mark_color", Value::List({Value(1.0), Value(0.0)}));
  world.Set("valve", valve);
  Value sim_v = doc.At("sim");
  sim_v.Set("control_rate_hz", -5.0);
  doc.Set("world", world);
  doc.Set("sim", sim_v);
  try {
    ParseSimScenario(doc);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_EQ(e.code(), ExitCode::kConfig);
    EXPECT_GE(e.problems().size(), 3u) << msg;
    EXPECT_NE(msg.find("unknown key 'colour'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("a colour is [r, g, b]"), std::string::npos) << msg;
    EXPECT_NE(msg.find("rates must be positive"), std::string::npos) << msg;
  }
  // From a file: the message carries file and line.
  const Value parsed = ParseYaml("units: mm\nrig: rigs/chapter2007.yaml\nrobot: {}\nworld:\n  valve:\n    pose: {p_mm: [0, 0]}\n", "tiny.yaml");
  try {
    ParseSimScenario(parsed);
    FAIL();
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("tiny.yaml:6"), std::string::npos) << msg;
    EXPECT_NE(msg.find("expected 3 numbers"), std::string::npos) << msg;
    EXPECT_NE(msg.find("neck"), std::string::npos) << msg;  // missing robot.neck also reported
  }
  EXPECT_THROW(sim::SimBackend(ParseSimScenario(NearValve(1000, false)), 0).RenderCamera("nose"), Error);
}

// Sets a dotted path ("world.valve.mount") in a copy of `doc`.
Value WithPath(Value doc, const std::string& path, const Value& v) {
  const size_t dot = path.find('.');
  if (dot == std::string::npos) {
    doc.Set(path, v);
    return doc;
  }
  const std::string head = path.substr(0, dot);
  const Value child = doc.Find(head) ? doc.At(head) : Value::Map();
  doc.Set(head, WithPath(child, path.substr(dot + 1), v));
  return doc;
}

TEST(SimScenario, EveryErrorMessage) {
  LoadPluginsOrSkip();
  const Value doc = DefaultScenario();
  struct Case {
    std::string path, yaml, expected;
  };
  const std::vector<Case> cases = {
      {"world.valve.mount", "ceiling", "mount must be 'stand' or 'wall'"},
      {"world.valve.viscous_friction", "0", "viscous_friction must be positive"},
      {"world.valve.grasp_stiffness", "-1", "grasp_stiffness must be positive"},
      {"world.valve.handle_offset", "300", "handles (handle_offset + handle_radius) must lie on the wheel"},
      {"world.valve.mark_size", "[180, 180]", "must fit between the handles"},
      {"world.valve.mark_size", "[100]", "mark_size: [width, height]"},
      {"world.valve.green_size", "[0, 10]", "green_size: [length, width]"},
      {"world.valve.mark_color", "[2, 0, 0]", "colour components must be in 0..1"},
      {"world.floor", "{texture: marble}", "texture must be solid, checker or noise"},
      {"world.distractors", "[{shape: cone, pose: {p_mm: [0, 0, 0]}, size: [1, 1, 1]}]", "shape must be box, cylinder or sphere"},
      {"world.distractors", "[{shape: box, pose: {p_mm: [0, 0, 0], rot: [1]}, size: [1, 1, 1]}]", "unknown pose key 'rot'"},
      {"world.distractors", "[{shape: box, pose: 5, size: [1, 1, 1]}]", "a pose is a 4x4 matrix or {p_mm"},
      {"world.boards", "[{pose: {p_mm: [0, 0, 0]}, rows: 1}]", "a board needs rows, cols >= 2"},
      {"sim.physics_substeps", "0", "physics_substeps must be >= 1"},
      {"sim.cameras", "[head_left, nose]", "unknown camera 'nose'"},
      {"sim.render.antialias_samples", "3", "antialias_samples must be 1, 4, 8 or 16"},
      {"sim.render.noise_sigma", "-1", "noise_sigma must be >= 0"},
      {"sim.render.exposure", "0", "exposure must be positive"},
      {"robot.base.v_max", "-5", "base velocity and acceleration limits must be positive"},
      {"robot.neck_q0_deg", "[0]", "neck_q0_deg: [yaw, pitch]"},
      {"robot.arm_q0_deg.left", "[0, 0, 0]", "one angle per arm joint"},
      {"robot.arm_q0_deg.left", "[0, 0, 90, 0, 0, 0]", "initial arm pose outside the joint limits"},
      {"robot.neck.links", "[{d: 100}]", "the neck must have 2 joints"},
      {"robot.neck.links", "[{d: 100, q_dot_max: 0}, {a: 1}]", "q_dot_max must be positive"},
      {"robot.neck.links", "[{alpha: 1, alpha_deg: 2}, {a: 1}]", "give either 'alpha' (rad) or 'alpha_deg', not both"},
      {"robot.neck.links", "[]", "'links' must be a non-empty list"},
      {"robot.neck.joints", "2", "unknown key 'joints'"},
      {"robot.nose", "1", "unknown key 'nose'"},
      {"robot.head_carrier_q0_deg", "[0]", "one angle per head_carrier joint (0)"},
      {"robot.head_carrier", "{links: []}", "'links' must be a non-empty list"},
  };
  for (const auto& c : cases) {
    const Value bad = WithPath(doc, c.path, ParseYaml(c.yaml, "case.yaml"));
    try {
      ParseSimScenario(bad);
      ADD_FAILURE() << c.path << " = " << c.yaml << ": no error";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ExitCode::kConfig) << c.path;
      EXPECT_NE(std::string(e.what()).find(c.expected), std::string::npos)
          << c.path << " = " << c.yaml << " gave: " << e.what();
    }
  }
}

TEST(SimScenario, BoardsAreRenderedAsCheckerboards) {
  LoadPluginsOrSkip();
  Value doc = NearValve(3000, true);
  Value world = doc.At("world");
  world.Set("boards", ParseYaml("- {name: board, pose: {p_mm: [0, 0, 0]}, rows: 6, cols: 9, square: 30}\n"));
  doc.Set("world", world);
  SimBackend probe(ParseSimScenario(doc), 0);
  // Put the board 800 mm in front of the left head camera, facing it.
  const Transform T_wc = probe.T_world_camera("head_left");
  const Transform T_wboard = T_wc * MakeTransform(RotX(M_PI), {-120, -75, 800});
  Value pose = MatrixToValue(T_wboard.matrix());
  world.Set("boards", Value::List());
  Value b = ParseYaml("{name: board, rows: 6, cols: 9, square: 30}");
  b.Set("pose", pose);
  Value boards = Value::List();
  boards.Append(b);
  world.Set("boards", boards);
  doc.Set("world", world);
  SimBackend sim(ParseSimScenario(doc), 0);
  ASSERT_TRUE(sim.Truth()->T_world.count("board"));
  const Image img = sim.RenderCamera("head_left");
  // Inner corner (0, 0) and its neighbours: the four squares around it alternate dark/bright.
  const CameraModel& cam = *sim.scenario().robot.head_left;
  auto intensity = [&](double bx, double by) {
    const Eigen::Vector3d p_cam = T_wc.inverse() * T_wboard * Eigen::Vector3d(bx, by, 0);
    const Eigen::Vector2d px = *cam.Project(p_cam);
    const uint8_t* q = img.row(static_cast<int>(std::lround(px.y()))) + 3 * std::lround(px.x());
    return (q[0] + q[1] + q[2]) / 3.0;
  };
  const double a = intensity(-15, -15), b2 = intensity(15, -15), c = intensity(15, 15), d = intensity(-15, 15);
  // Albedo 0.05 vs 0.95 under the same light: dark squares below 40, bright
  // ones (lit at a grazing angle by the default sun) above 100.
  EXPECT_LT(a, 40);   // the corner squares are dark
  EXPECT_GT(b2, 100);
  EXPECT_LT(c, 40);
  EXPECT_GT(d, 100);
}

}  // namespace
}  // namespace vgrasp::sim
