// DhChain: forward kinematics against the D-H formulas (the chapter's eq. 2 for
// the neck), Jacobian against finite differences, IK on random reachable poses
// and on unreachable ones.
#include <gtest/gtest.h>

#include <random>

#include "vgrasp/io/yaml.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/robot/dh_chain.h"

namespace vgrasp {
namespace {

// A human-size 6-DOF arm (upper arm 300 mm, forearm 280 mm, spherical wrist),
// the same table the default scenario uses.
DhChain HumanArm() {
  std::vector<DhLink> links(6);
  links[0] = {.a = 0, .alpha = -M_PI / 2, .d = 0, .offset = 0, .q_min = -2.0, .q_max = 2.0};
  links[1] = {.a = 300, .alpha = 0, .d = 0, .offset = 0, .q_min = -1.6, .q_max = 1.6};
  links[2] = {.a = 0, .alpha = M_PI / 2, .d = 0, .offset = M_PI / 2, .q_min = -2.4, .q_max = 0.2};
  links[3] = {.a = 0, .alpha = -M_PI / 2, .d = 280, .offset = 0, .q_min = -2.5, .q_max = 2.5};
  links[4] = {.a = 0, .alpha = M_PI / 2, .d = 0, .offset = 0, .q_min = -1.8, .q_max = 1.8};
  links[5] = {.a = 0, .alpha = 0, .d = 80, .offset = 0, .q_min = -2.8, .q_max = 2.8};
  Transform T_tool = Transform::Identity();
  T_tool.translation() = Eigen::Vector3d(0, 0, 100);
  return DhChain(links, Transform::Identity(), T_tool);
}

Eigen::VectorXd RandomWithin(const DhChain& chain, std::mt19937& rng, double margin = 0.05) {
  Eigen::VectorXd q(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) {
    std::uniform_real_distribution<double> u(chain.links()[i].q_min + margin,
                                             chain.links()[i].q_max - margin);
    q[i] = u(rng);
  }
  return q;
}

TEST(DhChain, LinkTransformIsTheDhProduct) {
  // Rot(z, θ) Trans(z, d) Trans(x, a) Rot(x, α), composed from elementary transforms.
  const DhLink l{.a = 37, .alpha = 0.7, .d = -12, .offset = 0.3};
  const double q = -1.1;
  Transform Rz = Transform::Identity(), Tz = Transform::Identity(), Tx = Transform::Identity(),
            Rx = Transform::Identity();
  Rz.linear() = RotZ(q + l.offset);
  Tz.translation() = Eigen::Vector3d(0, 0, l.d);
  Tx.translation() = Eigen::Vector3d(l.a, 0, 0);
  Rx.linear() = RotX(l.alpha);
  const Transform expected = Rz * Tz * Tx * Rx;
  EXPECT_LT((DhChain::LinkTransform(l, q).matrix() - expected.matrix()).cwiseAbs().maxCoeff(), 1e-12);
}

// The neck: joint 1 yaws about the base z axis, joint 2 pitches; D-H links
// {d1, α1 = π/2} and {a2}. Multiplying the two link matrices by hand gives
//   ⁿT_h = [c1c2  -c1s2   s1  a2c1c2;
//           s1c2  -s1s2  -c1  a2s1c2;
//           s2     c2     0   a2s2 + d1]   (eq. 2 in this frame assignment).
TEST(DhChain, NeckMatchesEq2DerivedFromDh) {
  const double d1 = 120, a2 = 85;
  const DhChain neck({{.alpha = M_PI / 2, .d = d1}, {.a = a2}});
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int k = 0; k < 50; ++k) {
    const double t1 = u(rng), t2 = u(rng);
    const double c1 = std::cos(t1), s1 = std::sin(t1), c2 = std::cos(t2), s2 = std::sin(t2);
    Eigen::Matrix4d expected;
    expected << c1 * c2, -c1 * s2, s1, a2 * c1 * c2,
                s1 * c2, -s1 * s2, -c1, a2 * s1 * c2,
                s2, c2, 0, a2 * s2 + d1,
                0, 0, 0, 1;
    const Eigen::Matrix4d got = neck.Forward(Eigen::Vector2d(t1, t2)).matrix();
    EXPECT_LT((got - expected).cwiseAbs().maxCoeff(), 1e-9) << "θ = " << t1 << ", " << t2;
    // Structure: the yaw joint never moves the pitch axis off the horizontal, and
    // the head origin sits at height d1 + a2 sin θ2 regardless of yaw.
    EXPECT_NEAR(got(2, 3), d1 + a2 * s2, 1e-9);
  }
}

// The chapter's printed eq. 2 (OCR) reads, row by row,
//   [cθ1, -sθ1sθ2, -sθ1cθ2,  a2sθ1sθ2; sθ1, cθ1sθ2, cθ1cθ2, -a2cθ1sθ2; 0, -cθ2, sθ2, a2cθ2 + d1].
// It is the same D-H chain with joint offsets of π/2 on both joints and a fixed
// head-frame rotation (x_h = z_2, y_h = -x_2, z_h = -y_2): check that exactly.
TEST(DhChain, ChapterPrintedEq2IsTheSameChainWithOffsets) {
  const double d1 = 120, a2 = 85;
  Eigen::Matrix3d R_flange_head;
  R_flange_head << 0, -1, 0,
                   0, 0, -1,
                   1, 0, 0;
  const DhChain neck({{.alpha = M_PI / 2, .d = d1, .offset = M_PI / 2}, {.a = a2, .offset = M_PI / 2}},
                     Transform::Identity(), MakeTransform(R_flange_head, Eigen::Vector3d::Zero()));
  for (double t1 : {-0.9, 0.0, 0.4, 1.3}) {
    for (double t2 : {-0.7, 0.0, 0.25, 1.1}) {
      const double c1 = std::cos(t1), s1 = std::sin(t1), c2 = std::cos(t2), s2 = std::sin(t2);
      Eigen::Matrix4d printed;
      printed << c1, -s1 * s2, -s1 * c2, a2 * s1 * s2,
                 s1, c1 * s2, c1 * c2, -a2 * c1 * s2,
                 0, -c2, s2, a2 * c2 + d1,
                 0, 0, 0, 1;
      EXPECT_LT((neck.Forward(Eigen::Vector2d(t1, t2)).matrix() - printed).cwiseAbs().maxCoeff(), 1e-9);
    }
  }
}

TEST(DhChain, MountAndToolCompose) {
  DhChain arm = HumanArm();
  Transform T_mount = MakeTransform(RotationFromAxisAngle({0.1, -0.4, 0.2}), {10, 200, -50});
  const DhChain mounted(arm.links(), T_mount, Transform::Identity());
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(6, 0.3);
  const std::vector<Transform> frames = mounted.LinkFrames(q);
  ASSERT_EQ(frames.size(), 7u);
  EXPECT_LT((frames[0].matrix() - T_mount.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((mounted.Forward(q).matrix() - (T_mount * arm.Forward(q) * arm.T_flange_tool().inverse()).matrix())
                .cwiseAbs().maxCoeff(), 1e-9);
}

TEST(DhChain, JacobianMatchesFiniteDifferences) {
  const DhChain arm = HumanArm();
  std::mt19937 rng(11);
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd q = RandomWithin(arm, rng);
    const Eigen::MatrixXd J = arm.Jacobian(q);
    const Transform T0 = arm.Forward(q);
    const double h = 1e-6;
    for (int i = 0; i < 6; ++i) {
      Eigen::VectorXd qp = q;
      qp[i] += h;
      const Transform T1 = arm.Forward(qp);
      const Eigen::Vector3d v = (T1.translation() - T0.translation()) / h;
      const Eigen::Vector3d w = AxisAngleFromRotation(T1.linear() * T0.linear().transpose()) / h;
      // Forward differences: error O(h · |second derivative|) ≈ 1e-6 · 700 mm.
      EXPECT_LT((J.block<3, 1>(0, i) - v).norm(), 1e-3);
      EXPECT_LT((J.block<3, 1>(3, i) - w).norm(), 1e-5);
    }
  }
}

TEST(DhChain, IkReachesRandomReachablePoses) {
  const DhChain arm = HumanArm();
  std::mt19937 rng(7);
  int reached = 0;
  const int n = 100;
  for (int k = 0; k < n; ++k) {
    const Eigen::VectorXd q_true = RandomWithin(arm, rng);
    const Transform T_goal = arm.Forward(q_true);
    // Start somewhere else within the limits (up to ~0.6 rad per joint away).
    Eigen::VectorXd q_start = q_true;
    std::uniform_real_distribution<double> du(-0.6, 0.6);
    for (int i = 0; i < 6; ++i) q_start[i] += du(rng);
    q_start = arm.ClampToLimits(q_start);
    const IkResult r = arm.SolveIk(T_goal, q_start);
    ASSERT_TRUE(r.reachable) << r.message;
    const PoseDifference d = ComparePoses(T_goal, arm.Forward(r.q));
    // The done-when tolerances: 0.1 mm and 0.05°.
    EXPECT_LT(d.translation_mm, 0.1);
    EXPECT_LT(DegFromRad(d.rotation_rad), 0.05);
    EXPECT_TRUE(arm.WithinLimits(r.q));
    ++reached;
  }
  EXPECT_EQ(reached, n);
}

TEST(DhChain, IkReportsUnreachablePoses) {
  const DhChain arm = HumanArm();
  const Eigen::VectorXd q0 = Eigen::VectorXd::Constant(6, 0.1);
  // Too far: the arm's reach is 300 + 280 + 80 + 100 = 760 mm.
  Transform far = Transform::Identity();
  far.translation() = Eigen::Vector3d(1500, 0, 0);
  IkResult r = arm.SolveIk(far, q0);
  EXPECT_FALSE(r.reachable);
  EXPECT_GT(r.position_error_mm, 500);
  EXPECT_NE(r.message.find("unreachable"), std::string::npos);
  EXPECT_TRUE(arm.WithinLimits(r.q));

  // In reach for the bare geometry but only with a joint beyond its limits: with
  // every joint limited to ±0.3 rad, a pose that needs the wrist pitch at 1.2 rad
  // (every other IK branch needs flips of ±π) cannot be reached.
  Eigen::VectorXd q_bad(6);
  q_bad << 0.1, 0.2, -0.2, 0.1, 1.2, 0.1;
  std::vector<DhLink> tight = arm.links();
  for (auto& l : tight) { l.q_min = -0.3; l.q_max = 0.3; }
  const DhChain limited(tight, Transform::Identity(), arm.T_flange_tool());
  const Transform T_bad = arm.Forward(q_bad);
  ASSERT_TRUE(arm.SolveIk(T_bad, q0).reachable);
  r = limited.SolveIk(T_bad, Eigen::VectorXd::Zero(6));
  EXPECT_FALSE(r.reachable) << r.message;
  EXPECT_TRUE(limited.WithinLimits(r.q));
  EXPECT_GT(r.rotation_error_rad + r.position_error_mm, 0.1);
}

TEST(DhChain, ResolveTwistFollowsTheTwist) {
  const DhChain arm = HumanArm();
  Eigen::VectorXd q(6);
  q << 0.2, -0.3, -1.0, 0.4, 0.6, -0.2;
  Twist xi;
  xi << 10, -5, 3, 0.01, 0.02, -0.01;
  const Eigen::VectorXd q_dot = arm.ResolveTwist(q, xi, 1e-4);
  const Twist achieved = arm.Jacobian(q) * q_dot;
  // Nearly undamped away from singularities: the twist is followed to < 0.1 %.
  EXPECT_LT((achieved - xi).norm(), 1e-3 * xi.norm());
}

TEST(DhChain, FromValueRoundTripAndErrors) {
  const DhChain arm = HumanArm();
  const Value v = arm.ToValue();
  const DhChain back = DhChain::FromValue(ParseYaml(ToYaml(v)));
  ASSERT_EQ(back.dof(), 6);
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(6, -0.2);
  EXPECT_LT((back.Forward(q).matrix() - arm.Forward(q).matrix()).cwiseAbs().maxCoeff(), 1e-9);

  const Value deg = ParseYaml("links:\n  - {d: 100, alpha_deg: 90}\n  - {a: 50, q_min_deg: -30, q_max_deg: 30}\n");
  const DhChain neck = DhChain::FromValue(deg);
  EXPECT_NEAR(neck.links()[0].alpha, M_PI / 2, 1e-12);
  EXPECT_NEAR(neck.links()[1].q_max, RadFromDeg(30), 1e-12);

  try {
    DhChain::FromValue(ParseYaml("links:\n  - {d: 100, alfa: 1}\n  - {a: 1, q_min: 1, q_max: 0}\n", "arm.yaml"));
    FAIL() << "expected an error";
  } catch (const Error& e) {
    ASSERT_EQ(e.problems().size(), 2u) << e.what();
    EXPECT_NE(std::string(e.what()).find("unknown D-H key 'alfa'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("arm.yaml:2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("q_min < q_max"), std::string::npos) << e.what();
  }
  EXPECT_THROW(DhChain::FromValue(ParseYaml("links: []\n")), Error);
  EXPECT_THROW(DhChain::FromValue(ParseYaml("links:\n  - {alpha: 1, alpha_deg: 2}\n")), Error);
}

}  // namespace
}  // namespace vgrasp
