// SerialChain: FK and Jacobian against KDL (built from urdfdom's model, not from
// our description) on random configurations, through fixed, prismatic, continuous
// and mimic joints; the Jacobian against finite differences; D-H chains converted
// into a description give DhChain's FK, Jacobian, IK and the engine's twist
// resolution.
#include <gtest/gtest.h>

#include "chain_test_util.h"
#include "vgrasp/engine/engine.h"
#include "vgrasp/io/resources.h"
#include "vgrasp/robot/urdf_reader.h"

namespace vgrasp {
namespace {

using testing::CompareWithKdl;
using testing::RandomConfiguration;

const std::string kEveryJoint = std::string(VGRASP_TEST_DATA_DIR) + "/urdf/every_joint_type.urdf";

// Double precision on a chain ~1 m long through ~8 transforms: errors ~1e-13 mm;
// 1e-9 leaves room for the order of operations and nothing for a wrong convention.
constexpr double kKdlTolerance = 1e-9;

TEST(SerialChain, ForwardAndJacobianAgreeWithKdlThroughEveryJointType) {
  const RobotDescription robot = ReadUrdfFile(kEveryJoint);
  for (const std::string tip : {"tool", "camera_optical_frame", "l5", "side_follower"}) {
    const auto worst = CompareWithKdl(kEveryJoint, robot, "base", tip, 300);
    EXPECT_LT(worst.fk_mm, kKdlTolerance) << tip;
    EXPECT_LT(worst.fk_rotation, kKdlTolerance) << tip;
    EXPECT_LT(worst.jacobian, kKdlTolerance) << tip;
  }
  // A chain that does not start at the root, and one through the mimic whose
  // master is off the chain.
  const auto worst = CompareWithKdl(kEveryJoint, robot, "l2", "tool", 300);
  EXPECT_LT(worst.fk_mm, kKdlTolerance);
  EXPECT_LT(worst.jacobian, kKdlTolerance);
}

TEST(SerialChain, VariablesAreTheMastersOfTheMovingJoints) {
  const RobotDescription robot = ReadUrdfFile(kEveryJoint);
  const SerialChain chain = SerialChain::FromDescription(robot, "base", "tool");
  // j5 and j7 follow j1; j6 follows side_joint, which is not on the chain.
  EXPECT_EQ(chain.variables(), (std::vector<std::string>{"j1", "j2", "j3", "side_joint"}));
  EXPECT_EQ(chain.steps().size(), 6u);  // j4 is fixed and folded in
  // j1 ∈ [-2, 2], and j7 = 50 mm/rad · j1 + 10 mm ∈ [-200, 200] mm keeps it there; j5 =
  // -0.5·j1 + 0.1 ∈ [-3, 3] too. side_joint: 2·q - 0.2 ∈ [-3, 3] → q ∈ [-1.4, 1.6] ∩ [-1, 1].
  EXPECT_DOUBLE_EQ(chain.lower()[0], -2);
  EXPECT_DOUBLE_EQ(chain.upper()[0], 2);
  EXPECT_FALSE(std::isfinite(chain.lower()[1]));  // continuous
  EXPECT_DOUBLE_EQ(chain.lower()[2], -50);
  EXPECT_DOUBLE_EQ(chain.upper()[3], 1);
  // Velocity: j7 moves at 50 mm/s per rad/s of j1, its limit 100 mm/s → j1 ≤ 2 rad/s;
  // j5 at 0.5 → 4 rad/s; j1's own 1.5 rad/s is the tightest.
  EXPECT_DOUBLE_EQ(chain.velocity_limits()[0], 1.5);
  const Eigen::VectorXd q = chain.Gather({{"j2", 0.3}, {"side_joint", -0.2}, {"j5", 9.0}});
  EXPECT_EQ(q, Eigen::Vector4d(0, 0.3, 0, -0.2));
}

TEST(SerialChain, JacobianMatchesFiniteDifferences) {
  const RobotDescription robot = ReadUrdfFile(kEveryJoint);
  const SerialChain chain = SerialChain::FromDescription(robot, "base", "camera_optical_frame");
  std::mt19937 rng(3);
  for (int s = 0; s < 100; ++s) {
    const Eigen::VectorXd q = RandomConfiguration(robot, chain, rng).q;
    const Eigen::MatrixXd J = chain.Jacobian(q);
    const double h = 1e-6;
    for (int i = 0; i < chain.dof(); ++i) {
      Eigen::VectorXd qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      const Transform Tp = chain.Forward(qp), Tm = chain.Forward(qm);
      const Eigen::Vector3d v = (Tp.translation() - Tm.translation()) / (2 * h);
      const Eigen::Vector3d w = AxisAngleFromRotation(Tp.linear() * Tm.linear().transpose()) / (2 * h);
      // Central differences: truncation ~h² · |third derivative| (~1e3 mm) plus
      // rounding ~1e-13 / h: both below 1e-5.
      EXPECT_LT((J.col(i).head<3>() - v).norm(), 1e-5) << "sample " << s << " variable " << i;
      EXPECT_LT((J.col(i).tail<3>() - w).norm(), 1e-7) << "sample " << s << " variable " << i;
    }
  }
}

TEST(SerialChain, RefusesChainsThatAreNotSerial) {
  const RobotDescription robot = ReadUrdfFile(kEveryJoint);
  try {
    SerialChain::FromDescription(robot, "tool", "base");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), 4);
    EXPECT_NE(std::string(e.what()).find("link 'tool' is not an ancestor of link 'base'"), std::string::npos) << e.what();
  }
  try {
    SerialChain::FromDescription(robot, "base", "drifter");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.problems().at(0).where.key, "joint 'drifter_joint'");
    EXPECT_NE(std::string(e.what()).find("a floating joint is on the chain"), std::string::npos) << e.what();
  }
  EXPECT_THROW(SerialChain::FromDescription(robot, "base", "nowhere"), Error);
}

// The scenario's D-H chains (the default humanoid's arms and neck).
std::vector<DhChain> ScenarioChains() {
  const Value scenario = LoadDocument("scenarios/valve.yaml");
  const Value& robot = scenario.At("robot");
  return {DhChain::FromValue(robot.At("arms").At("left")), DhChain::FromValue(robot.At("arms").At("right")),
          DhChain::FromValue(robot.At("neck"))};
}

Eigen::VectorXd RandomWithin(const DhChain& dh, std::mt19937& rng) {
  Eigen::VectorXd q(dh.dof());
  for (int i = 0; i < dh.dof(); ++i)
    q[i] = std::uniform_real_distribution<double>(dh.links()[i].q_min, dh.links()[i].q_max)(rng);
  return q;
}

TEST(SerialChain, FromDhChainGivesTheDhKinematics) {
  std::mt19937 rng(11);
  for (const DhChain& dh : ScenarioChains()) {
    const SerialChain chain = SerialChain::FromDhChain(dh);
    ASSERT_EQ(chain.dof(), dh.dof());
    for (int i = 0; i < dh.dof(); ++i) {
      EXPECT_DOUBLE_EQ(chain.lower()[i], dh.links()[i].q_min);
      EXPECT_DOUBLE_EQ(chain.velocity_limits()[i], dh.links()[i].q_dot_max);
    }
    for (int s = 0; s < 200; ++s) {
      const Eigen::VectorXd q = RandomWithin(dh, rng);
      EXPECT_LT((chain.Forward(q).matrix() - dh.Forward(q).matrix()).cwiseAbs().maxCoeff(), 1e-9);
      EXPECT_LT((chain.Jacobian(q) - dh.Jacobian(q)).cwiseAbs().maxCoeff(), 1e-9);
      // The engine's hand servoing through either gives the same joint velocities.
      Twist xi;
      for (int k = 0; k < 6; ++k) xi[k] = std::uniform_real_distribution<double>(-50, 50)(rng);
      xi.tail<3>() *= 0.01;
      EXPECT_LT((chain.ResolveTwist(q, xi) - ResolveHandTwist(dh, q, xi)).cwiseAbs().maxCoeff(), 1e-9);
    }
  }
}

TEST(SerialChain, SolveIkMatchesDhChainOnSixJointArms) {
  const DhChain dh = ScenarioChains()[0];
  const SerialChain chain = SerialChain::FromDhChain(dh);
  std::mt19937 rng(5);
  int reached = 0, same = 0;
  for (int s = 0; s < 40; ++s) {
    const Transform goal = dh.Forward(RandomWithin(dh, rng));
    const Eigen::VectorXd start = RandomWithin(dh, rng);
    const IkResult a = dh.SolveIk(goal, start);
    const IkResult b = chain.SolveIk(goal, start);
    // The same steps; the two FKs differ by rounding (~1e-13 mm), which can move the
    // last accept/reject decisions near the 0.01 mm tolerance (a few iterations) or,
    // rarely, send a stalled descent to its restart a step apart: the same solution
    // to within what the tolerance leaves free, nearly always.
    EXPECT_EQ(a.reachable, b.reachable);
    same += (a.q - b.q).cwiseAbs().maxCoeff() < 1e-3;
    reached += b.reachable;
  }
  EXPECT_GE(same, 36);
  EXPECT_GT(reached, 30);
}

}  // namespace
}  // namespace vgrasp
