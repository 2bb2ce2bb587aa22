// RobotModel::HeadPoseCovariance (joint-angle noise through the kinematics)
// against the chains' analytic geometric Jacobians (DhChain::Jacobian), for a
// neck alone and for a neck held by a 6-joint carrier, at random joint angles.
#include <gtest/gtest.h>

#include <random>

#include <Eigen/Dense>

#include "vgrasp/engine/robot_model.h"
#include "vgrasp/math/rotation.h"

namespace vgrasp {
namespace {

DhChain Neck() {
  return DhChain({{.a = 0, .alpha = M_PI / 2, .d = 180}, {.a = 95, .alpha = 0, .d = 0}},
                 MakeTransform(RotZ(0.3), Eigen::Vector3d(20, 0, 1350)));
}

DhChain Carrier() {
  return DhChain({{.alpha = M_PI / 2, .d = 340},
                  {.a = 400},
                  {.alpha = M_PI / 2},
                  {.alpha = -M_PI / 2, .d = 400},
                  {.alpha = M_PI / 2},
                  {.d = 120}},
                 MakeTransform(Eigen::Matrix3d::Identity(), Eigen::Vector3d(300, 0, 0)));
}

// ∂[δθ (head axes); δt (base axes)]/∂q from the geometric Jacobians: a neck
// joint moves the head through the neck's Jacobian (neck root axes, turned into
// the base by the carrier); a carrier joint moves the neck root rigidly, so the
// head origin moves by v + ω × (p_head − p_root).
Eigen::MatrixXd PoseDerivative(const RobotModel& m, const Eigen::Vector2d& qn, const Eigen::VectorXd& qc) {
  const Transform T_base_head = m.T_base_head(qn, qc);
  const Transform T_base_root = qc.size() ? m.head_carrier.Forward(qc) : Transform::Identity();
  const Eigen::Matrix3d R_head_base = T_base_head.linear().transpose();
  Eigen::MatrixXd G(6, 2 + qc.size());
  const Eigen::MatrixXd Jn = m.neck.Jacobian(qn);  // [v; ω] in the neck root
  for (int j = 0; j < 2; ++j) {
    G.block<3, 1>(0, j) = R_head_base * T_base_root.linear() * Jn.block<3, 1>(3, j);
    G.block<3, 1>(3, j) = T_base_root.linear() * Jn.block<3, 1>(0, j);
  }
  if (qc.size()) {
    const Eigen::MatrixXd Jc = m.head_carrier.Jacobian(qc);
    const Eigen::Vector3d lever = T_base_head.translation() - T_base_root.translation();
    for (int j = 0; j < qc.size(); ++j) {
      const Eigen::Vector3d w = Jc.block<3, 1>(3, j);
      G.block<3, 1>(0, 2 + j) = R_head_base * w;
      G.block<3, 1>(3, 2 + j) = Jc.block<3, 1>(0, j) + w.cross(lever);
    }
  }
  return G;
}

void ExpectMatchesJacobian(const RobotModel& m, int carrier_dof, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> q(-1.2, 1.2);
  const double sigma = RadFromDeg(0.05);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector2d qn(q(rng), q(rng));
    Eigen::VectorXd qc(carrier_dof);
    for (int j = 0; j < carrier_dof; ++j) qc[j] = q(rng);
    const Eigen::MatrixXd G = PoseDerivative(m, qn, qc);
    const Matrix6d expected = sigma * sigma * G * G.transpose();
    const Matrix6d C = m.HeadPoseCovariance(qn, qc, sigma);
    // Forward differences with h = 1e-6 rad: truncation ~h·|∂²T| and rounding
    // ~1e-16·|T|/h, both below 1e-5 of the largest entry for arms of ~1 m.
    EXPECT_LT((C - expected).cwiseAbs().maxCoeff(), 1e-5 * expected.cwiseAbs().maxCoeff()) << "trial " << trial;
    EXPECT_TRUE(C.isApprox(C.transpose()));
  }
}

TEST(HeadPoseCovariance, NeckAloneMatchesTheJacobian) {
  RobotModel m;
  m.neck = Neck();
  ExpectMatchesJacobian(m, 0, 1);
}

TEST(HeadPoseCovariance, CarriedNeckMatchesTheJacobians) {
  RobotModel m;
  m.neck = Neck();
  m.head_carrier = Carrier();
  ExpectMatchesJacobian(m, 6, 2);
}

TEST(HeadPoseCovariance, RankIsTheNumberOfJoints) {
  RobotModel m;
  m.neck = Neck();
  const Matrix6d C = m.HeadPoseCovariance(Eigen::Vector2d(0.2, -0.1), Eigen::VectorXd(), RadFromDeg(0.1));
  Eigen::SelfAdjointEigenSolver<Matrix6d> eig(C);
  const double largest = eig.eigenvalues().maxCoeff();
  int rank = 0;
  for (int i = 0; i < 6; ++i) rank += eig.eigenvalues()[i] > 1e-9 * largest;
  EXPECT_EQ(rank, 2);
  EXPECT_GT(eig.eigenvalues().minCoeff(), -1e-12 * largest);  // positive semi-definite
}

}  // namespace
}  // namespace vgrasp
