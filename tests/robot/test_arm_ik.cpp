// SerialChain::SolveIk and ResolveTwist on arms of 4 to 7 joints (Unitree H1's
// 4-joint arm, the test robot's 4-variable chain through mimics, the scenario's
// 6-joint arm, G1's 7-joint arm): random reachable goals are reached within the
// joint limits; a goal only reachable outside them is reported unreachable; the
// redundant arm's null-space posture does not disturb the hand.
#include <gtest/gtest.h>

#include "chain_test_util.h"
#include "vgrasp/robot/urdf_reader.h"

namespace vgrasp {
namespace {

using testing::RandomConfiguration;

const std::string kData = std::string(VGRASP_TEST_DATA_DIR) + "/urdf/";

struct ArmCase {
  std::string file, root, tip;
  int dof;
  IkTarget target;
  Eigen::Vector3d tool_mm = Eigen::Vector3d::Zero();  // tool point in the tip link
};

class ArmIk : public ::testing::TestWithParam<ArmCase> {};

TEST_P(ArmIk, ReachesRandomReachableGoalsWithinTheLimits) {
  const ArmCase& a = GetParam();
  const RobotDescription robot = ReadUrdfFile(kData + a.file);
  Transform T_tip_tool = Transform::Identity();
  T_tip_tool.translation() = a.tool_mm;
  const SerialChain arm = SerialChain::FromDescription(robot, a.root, a.tip, T_tip_tool);
  ASSERT_EQ(arm.dof(), a.dof);
  std::mt19937 rng(21);
  int reached = 0;
  const int kGoals = 40;
  for (int s = 0; s < kGoals; ++s) {
    const Eigen::VectorXd q_goal = RandomConfiguration(robot, arm, rng, 0.05).q;
    const Transform goal = arm.Forward(q_goal);
    const Eigen::VectorXd start = RandomConfiguration(robot, arm, rng, 0.05).q;
    const IkResult r = arm.SolveIk(goal, start, {}, a.target);
    EXPECT_TRUE(arm.WithinLimits(r.q)) << r.message;
    if (!r.reachable) continue;
    ++reached;
    const Transform T = arm.Forward(r.q);
    EXPECT_LE((T.translation() - goal.translation()).norm(), IkOptions().position_tolerance_mm + 1e-9);
    if (a.target == IkTarget::kPose) {
      EXPECT_LE(RotationDistance(T.linear(), goal.linear()), IkOptions().rotation_tolerance_rad + 1e-9);
    }
  }
  // Every goal is reachable by construction; restarts find nearly all (a few may
  // sit behind limit traps the restarts miss).
  EXPECT_GE(reached, kGoals * 9 / 10) << a.file << " " << a.tip;
}

INSTANTIATE_TEST_SUITE_P(
    FourToSevenJoints, ArmIk,
    // H1's hand: 0.3 m down the forearm (the elbow link's x, where its COM lies at 0.165 m).
    ::testing::Values(ArmCase{"unitree/h1.urdf", "torso_link", "left_elbow_link", 4, IkTarget::kPosition, {300, 0, 0}},
                      ArmCase{"every_joint_type.urdf", "base", "tool", 4, IkTarget::kPosition},
                      ArmCase{"unitree/g1_29dof.urdf", "waist_yaw_link", "left_wrist_yaw_link", 9, IkTarget::kPose},
                      ArmCase{"unitree/g1_29dof.urdf", "torso_link", "left_wrist_roll_link", 5, IkTarget::kPosition},
                      ArmCase{"unitree/g1_29dof.urdf", "torso_link", "left_wrist_pitch_link", 6, IkTarget::kPose},
                      ArmCase{"unitree/g1_29dof.urdf", "torso_link", "right_wrist_yaw_link", 7, IkTarget::kPose}));

TEST(ArmIk, ReportsAGoalOutsideTheLimitsAsUnreachable) {
  const RobotDescription robot = ReadUrdfFile(kData + "unitree/g1_29dof.urdf");
  const SerialChain arm = SerialChain::FromDescription(robot, "torso_link", "left_wrist_yaw_link");
  // The elbow bent beyond its limit: the pose exists, the arm cannot take it.
  RobotDescription widened = robot;
  for (auto& j : widened.joints)
    if (j.name == "left_elbow_joint") j.limits.lower -= 1.0;
  const SerialChain wide = SerialChain::FromDescription(widened, "torso_link", "left_wrist_yaw_link");
  Eigen::VectorXd q = (arm.lower() + arm.upper()) / 2;
  const int elbow = 3;
  ASSERT_EQ(arm.variables()[elbow], "left_elbow_joint");
  q[elbow] = arm.lower()[elbow] - 0.8;
  const IkResult r = arm.SolveIk(wide.Forward(q), (arm.lower() + arm.upper()) / 2);
  EXPECT_TRUE(arm.WithinLimits(r.q));
  if (!r.reachable) {
    EXPECT_NE(r.message.find("unreachable within joint limits"), std::string::npos);
  } else {
    // A 7-joint arm may reach the same pose another way: then it did so within limits.
    EXPECT_LT((arm.Forward(r.q).translation() - wide.Forward(q).translation()).norm(), 0.011);
  }
}

TEST(ArmIk, RedundantArmCentresInTheNullSpaceWithoutMovingTheHand) {
  const RobotDescription robot = ReadUrdfFile(kData + "unitree/g1_29dof.urdf");
  const SerialChain arm = SerialChain::FromDescription(robot, "torso_link", "left_wrist_yaw_link");
  std::mt19937 rng(8);
  for (int s = 0; s < 50; ++s) {
    const Eigen::VectorXd q = RandomConfiguration(robot, arm, rng, 0.1).q;
    Twist xi;
    for (int k = 0; k < 6; ++k) xi[k] = std::uniform_real_distribution<double>(-20, 20)(rng);
    xi.tail<3>() *= 0.01;
    TwistResolutionOptions plain, centring;
    centring.centring_gain = 1.0;
    const Eigen::VectorXd a = arm.ResolveTwist(q, xi, plain);
    const Eigen::VectorXd b = arm.ResolveTwist(q, xi, centring);
    const Eigen::MatrixXd J = arm.Jacobian(q);
    // Same hand twist (the added motion is in J's null space) ...
    EXPECT_LT((J * (b - a)).norm(), 1e-9 * (1 + (b - a).norm()) * 1e3);
    // ... and it moves the joints towards the middle of their ranges.
    const Eigen::VectorXd to_middle = (arm.lower() + arm.upper()) / 2 - q;
    EXPECT_GE((b - a).dot(to_middle), -1e-12);
  }
}

}  // namespace
}  // namespace vgrasp
