// SafetyLayer: property tests over random commands and states — no command ever
// exceeds the velocity limits, the change per cycle stays within the acceleration
// limit unless a position/workspace stop forced a brake, joints are never driven
// past their limits, abort gives all-zero commands.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "fake_robot.h"
#include "vgrasp/engine/safety_layer.h"
#include "vgrasp/engine/telemetry.h"
#include "vgrasp/io/yaml.h"

namespace vgrasp {
namespace {

using testing::FakeModel;

constexpr double kEps = 1e-9;  // floating-point slack on exact clamps

Command RandomCommand(std::mt19937& rng, double scale) {
  std::normal_distribution<double> n(0, 1);
  Command c = Command::Zero(6);
  c.base_velocity = Eigen::Vector3d(n(rng) * 500 * scale, n(rng) * 500 * scale, n(rng) * scale);
  c.neck_q_dot = Eigen::Vector2d(n(rng) * scale, n(rng) * scale);
  for (auto& q : c.arm_q_dot)
    for (int j = 0; j < 6; ++j) q[j] = n(rng) * scale;
  return c;
}

TEST(SafetyLayer, NeverExceedsVelocityAccelerationOrJointLimits) {
  const RobotModel model = FakeModel();
  SafetyLimits limits;
  SafetyLayer safety(limits, &model);
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0, 1);
  const double dt = 0.01;
  for (int trial = 0; trial < 50; ++trial) {
    safety.Reset();
    Observation obs;
    for (int i = 0; i < 2; ++i) obs.arms[i].q = Eigen::VectorXd::Zero(6);
    Command prev = Command::Zero(6);
    for (int cycle = 0; cycle < 200; ++cycle) {
      const Command wanted = RandomCommand(rng, u(rng) * 5);
      uint32_t flags = 0;
      const Command c = safety.Clamp(wanted, obs, dt, &flags);
      for (int k = 0; k < 3; ++k) {
        ASSERT_LE(std::abs(c.base_velocity[k]), limits.base_velocity_max[k] + kEps);
        ASSERT_LE(std::abs(c.base_velocity[k] - prev.base_velocity[k]), limits.base_acceleration_max[k] * dt + kEps);
      }
      for (int k = 0; k < 2; ++k) {
        ASSERT_LE(std::abs(c.neck_q_dot[k]), limits.neck_velocity_max[k] + kEps);
        if (!(flags & kClampJointLimit))
          ASSERT_LE(std::abs(c.neck_q_dot[k] - prev.neck_q_dot[k]), limits.neck_acceleration_max * dt + kEps);
        const double next = obs.neck_q[k] + c.neck_q_dot[k] * dt;
        ASSERT_LE(next, model.neck.links()[k].q_max - limits.joint_limit_margin + 1e-6);
        ASSERT_GE(next, model.neck.links()[k].q_min + limits.joint_limit_margin - 1e-6);
      }
      for (int i = 0; i < 2; ++i) {
        ASSERT_EQ(c.arm_q_dot[i].size(), 6);
        for (int j = 0; j < 6; ++j) {
          const DhLink& l = model.arms[i].links()[j];
          ASSERT_LE(std::abs(c.arm_q_dot[i][j]), std::min(limits.arm_velocity_max, l.q_dot_max) + kEps);
          if (!(flags & (kClampJointLimit | kClampWorkspace)))
            ASSERT_LE(std::abs(c.arm_q_dot[i][j] - prev.arm_q_dot[i][j]), limits.arm_acceleration_max * dt + kEps);
          const double next = obs.arms[i].q[j] + c.arm_q_dot[i][j] * dt;
          ASSERT_LE(next, l.q_max - limits.joint_limit_margin + 1e-6);
          ASSERT_GE(next, l.q_min + limits.joint_limit_margin - 1e-6);
        }
      }
      // Integrate, as a robot would.
      obs.neck_q += c.neck_q_dot * dt;
      for (int i = 0; i < 2; ++i) obs.arms[i].q += c.arm_q_dot[i] * dt;
      prev = c;
    }
  }
}

TEST(SafetyLayer, DirectionIsKeptWhenScaling) {
  const RobotModel model = FakeModel();
  SafetyLayer safety(SafetyLimits{}, &model);
  Observation obs;
  for (auto& a : obs.arms) a.q = Eigen::VectorXd::Zero(6);
  Command c = Command::Zero(6);
  c.base_velocity = {4000, 2000, 0};  // 10× the limit in x
  Command out = safety.Clamp(c, obs, 0.01, nullptr);  // from rest: acceleration-limited
  EXPECT_NEAR(out.base_velocity.x() / out.base_velocity.y(), 2.0, 1e-12);
  EXPECT_NEAR(out.base_velocity.x(), 8, 1e-9);  // 800 mm/s² · 0.01 s
  for (int i = 0; i < 100; ++i) out = safety.Clamp(c, obs, 0.01, nullptr);
  EXPECT_NEAR(out.base_velocity.x() / out.base_velocity.y(), 2.0, 1e-12);
  EXPECT_NEAR(out.base_velocity.x(), 400, 1e-9);
}

TEST(SafetyLayer, AbortGivesZeroImmediatelyAndLatches) {
  const RobotModel model = FakeModel();
  SafetyLayer safety(SafetyLimits{}, &model);
  Observation obs;
  for (auto& a : obs.arms) a.q = Eigen::VectorXd::Zero(6);
  Command c = Command::Zero(6);
  c.base_velocity = {300, 0, 0};
  for (int i = 0; i < 100; ++i) safety.Clamp(c, obs, 0.01, nullptr);  // at full speed
  safety.Abort();
  uint32_t flags = 0;
  Command out = safety.Clamp(c, obs, 0.01, &flags);
  EXPECT_TRUE(out.IsZero());  // no deceleration ramp: emergency stop
  EXPECT_TRUE(flags & kSafetyAbort);
  out = safety.Clamp(c, obs, 0.01, &flags);
  EXPECT_TRUE(out.IsZero());
  safety.Reset();
  EXPECT_FALSE(safety.Clamp(c, obs, 0.01, nullptr).IsZero());
}

TEST(SafetyLayer, NonFiniteBecomesZero) {
  const RobotModel model = FakeModel();
  SafetyLayer safety(SafetyLimits{}, &model);
  Observation obs;
  for (auto& a : obs.arms) a.q = Eigen::VectorXd::Zero(6);
  Command c = Command::Zero(6);
  c.arm_q_dot[0][2] = std::nan("");
  c.base_velocity.x() = 5;  // within the first-cycle acceleration step (8 mm/s)
  uint32_t flags = 0;
  const Command out = safety.Clamp(c, obs, 0.01, &flags);
  EXPECT_TRUE(out.arm_q_dot[0].isZero(0));
  EXPECT_EQ(out.base_velocity.x(), 5);
  EXPECT_TRUE(flags & kNonFiniteCommand);
}

TEST(SafetyLayer, WorkspaceStopsHandLeavingTheBox) {
  const RobotModel model = FakeModel();
  Observation obs;
  for (auto& a : obs.arms) a.q = testing::FakeArmStart();
  Command c = Command::Zero(6);
  c.arm_q_dot[0][0] = 0.05;
  const double dt = 0.01;
  const Eigen::Vector3d p0 = model.arms[0].Forward(obs.arms[0].q).translation();
  const Eigen::Vector3d d = model.arms[0].Forward(obs.arms[0].q + c.arm_q_dot[0] * dt).translation() - p0;
  int k;
  d.cwiseAbs().maxCoeff(&k);
  // A box whose face along axis k is 1 mm behind the hand, so this motion leaves it further.
  SafetyLimits limits;
  limits.hand_workspace_min = p0 - Eigen::Vector3d::Constant(2000);
  limits.hand_workspace_max = p0 + Eigen::Vector3d::Constant(2000);
  if (d[k] > 0) limits.hand_workspace_max[k] = p0[k] - 1;
  else limits.hand_workspace_min[k] = p0[k] + 1;
  limits.arm_acceleration_max = 1e6;  // isolate the workspace rule
  SafetyLayer safety(limits, &model);
  uint32_t flags = 0;
  const Command out = safety.Clamp(c, obs, dt, &flags);
  EXPECT_TRUE(out.arm_q_dot[0].isZero(0));
  EXPECT_TRUE(flags & kClampWorkspace);
  // Moving back towards the box is allowed.
  c.arm_q_dot[0] *= -1;
  safety.Reset();
  EXPECT_FALSE(safety.Clamp(c, obs, dt, nullptr).arm_q_dot[0].isZero(0));
}

TEST(SafetyLayer, EveryJointLimitedByTheTighterOfGlobalAndLinkLimit) {
  // Neck links at 5°/s under a global 1.5 rad/s; a head carrier with 0.2 rad/s
  // links under arm_velocity_max 1 rad/s.
  RobotModel model = FakeModel();
  std::vector<DhLink> neck = model.neck.links();
  for (auto& l : neck) l.q_dot_max = 5 * M_PI / 180;
  model.neck = DhChain(neck, model.neck.T_mount());
  model.head_carrier = DhChain({{.a = 0, .alpha = 0, .d = 100, .offset = 0, .q_min = -2, .q_max = 2, .q_dot_max = 0.2},
                                {.a = 200, .alpha = 0, .d = 0, .offset = 0, .q_min = -2, .q_max = 2, .q_dot_max = 0.2}});
  SafetyLimits limits;
  limits.neck_acceleration_max = limits.arm_acceleration_max = 1e6;  // isolate the velocity rule
  SafetyLayer safety(limits, &model);
  Observation obs;
  for (auto& a : obs.arms) a.q = Eigen::VectorXd::Zero(6);
  obs.carrier_q = Eigen::VectorXd::Zero(2);
  Command c = Command::Zero(6);
  c.neck_q_dot = {1.0, -0.5};
  c.carrier_q_dot = Eigen::Vector2d(0.9, 0.3);
  uint32_t flags = 0;
  const Command out = safety.Clamp(c, obs, 0.01, &flags);
  EXPECT_NEAR(std::abs(out.neck_q_dot[0]), 5 * M_PI / 180, 1e-12);  // before: 1.0 (the global limit)
  EXPECT_NEAR(out.neck_q_dot[1] / out.neck_q_dot[0], -0.5, 1e-12);   // direction kept
  ASSERT_EQ(out.carrier_q_dot.size(), 2);
  EXPECT_NEAR(out.carrier_q_dot[0], 0.2, 1e-12);  // before: passed through unclamped
  EXPECT_NEAR(out.carrier_q_dot[1], 0.2 / 3, 1e-12);
  EXPECT_TRUE(flags & kClampVelocity);
  // No carrier in the model: a carrier command does not reach the robot.
  const RobotModel plain = FakeModel();
  SafetyLayer plain_safety(limits, &plain);
  EXPECT_EQ(plain_safety.Clamp(c, obs, 0.01, nullptr).carrier_q_dot.size(), 0);
}

TEST(SafetyLayer, NonFiniteJointReadingHoldsThatChain) {
  const RobotModel model = FakeModel();
  SafetyLimits limits;
  limits.arm_acceleration_max = 1e6;
  SafetyLayer safety(limits, &model);
  Observation obs;
  for (auto& a : obs.arms) a.q = Eigen::VectorXd::Zero(6);
  obs.arms[0].q[1] = model.arms[0].links()[1].q_max;  // at its limit ...
  obs.arms[0].q[3] = std::nan("");                    // ... and one reading broken
  Command c = Command::Zero(6);
  c.arm_q_dot[0].setConstant(0.5);  // joint 1 would go past its limit
  c.arm_q_dot[1].setConstant(0.5);
  uint32_t flags = 0;
  const Command out = safety.Clamp(c, obs, 0.01, &flags);
  EXPECT_TRUE(out.arm_q_dot[0].isZero(0));  // before: the NaN made every check pass
  EXPECT_TRUE(flags & kNonFiniteObservation);
  EXPECT_FALSE(out.arm_q_dot[1].isZero(0));  // the other arm is fine
  obs.arms[0].q[3] = 0;
  obs.neck_q[0] = std::numeric_limits<double>::infinity();
  c.neck_q_dot = {0.1, 0.1};
  EXPECT_TRUE(safety.Clamp(c, obs, 0.01, &flags).neck_q_dot.isZero(0));
}

TEST(SafetyLayer, AbortStopsTheGrippersWhereTheyAre) {
  const RobotModel model = FakeModel();
  SafetyLayer safety(SafetyLimits{}, &model);
  Observation obs;
  for (auto& a : obs.arms) a.q = Eigen::VectorXd::Zero(6);
  Command c = Command::Zero(6);
  c.gripper = {GripperCommand::kClose, GripperCommand::kOpen};
  safety.Abort();
  const Command out = safety.Clamp(c, obs, 0.01, nullptr);
  // kHold would let a closing gripper go on closing.
  EXPECT_EQ(out.gripper[0], GripperCommand::kStop);
  EXPECT_EQ(out.gripper[1], GripperCommand::kStop);
}

TEST(SafetyLayer, FirstNonFiniteNamesTheField) {
  Observation obs;
  for (auto& a : obs.arms) a.q = a.q_dot = Eigen::VectorXd::Zero(6);
  EXPECT_EQ(FirstNonFinite(obs), "");
  obs.arms[1].wrench[4] = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(FirstNonFinite(obs), "arms[1].wrench[4] = -inf");
  obs.neck_q[1] = std::nan("");
  EXPECT_EQ(FirstNonFinite(obs).rfind("neck_q[1] = ", 0), 0u) << FirstNonFinite(obs);
  Command c = Command::Zero(6);
  EXPECT_EQ(FirstNonFinite(c), "");
  c.arm_q_dot[1][5] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(FirstNonFinite(c), "arm_q_dot[1][5] = inf");
}

TEST(SafetyLimits, NonFiniteLimitsAreRefused) {
  // A NaN limit would pass every comparison and limit nothing.
  for (const char* yaml : {"{arm_velocity_max: .nan}", "{neck_velocity_max: [1, .inf]}",
                           "{hand_workspace_max: [.nan, 1, 1]}", "{joint_limit_margin: .nan}"}) {
    try {
      SafetyLimits::FromValue(ParseYaml(yaml, "s.yaml"));
      FAIL() << yaml;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ExitCode::kConfig) << yaml;
      EXPECT_NE(std::string(e.what()).find("finite"), std::string::npos) << e.what();
    }
  }
}

TEST(SafetyLimits, FromValueReportsUnknownKeysAndBadValues) {
  const Value v = ParseYaml("{base_velocity_max: [1, 2], speed: 3, arm_velocity_max: -1}", "s.yaml");
  try {
    SafetyLimits::FromValue(v);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("unknown safety key 'speed'"), std::string::npos) << what;
    EXPECT_NE(what.find("expected 3 numbers"), std::string::npos) << what;
    EXPECT_EQ(e.code(), ExitCode::kConfig);
  }
  try {
    SafetyLimits::FromValue(ParseYaml("{arm_velocity_max: -1}"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("velocity limits must be >= 0"), std::string::npos);
  }
  const SafetyLimits ok = SafetyLimits::FromValue(ParseYaml("{arm_velocity_max: 0.5}"));
  EXPECT_EQ(ok.arm_velocity_max, 0.5);
}

}  // namespace
}  // namespace vgrasp
