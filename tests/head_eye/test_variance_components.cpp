// ForstnerUpdate (plugins/head_eye/variance_components.h) on a linear model
// with a known block covariance Σ_i = θ₁C_i + θ₂I: iterated with the GLS
// solve, the estimate is unbiased (REML), and a component the data do not
// contain shrinks towards 0. (With few blocks, or a component seen in few
// directions, the estimates keep a positive bias from the constraint θ ≥ 0:
// with 12 blocks and θ = (2, 0.5), θ₂ came out 0.9; so the model has 60
// blocks and components of comparable size.)
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <random>

#include "variance_components.h"

namespace vgrasp::head_eye {
namespace {

struct LinearModel {
  Eigen::MatrixXd A;
  std::vector<Eigen::MatrixXd> C;  // per-block covariance shape (component 1)
};

constexpr int kBlocks = 60;
constexpr int kRows = 3 * kBlocks;

// kBlocks blocks of 3 rows, 4 unknowns; C_i random SPD with condition 30.
LinearModel MakeModel(std::mt19937& rng) {
  std::normal_distribution<double> g(0, 1);
  LinearModel m;
  m.A = Eigen::MatrixXd(kRows, 4);
  for (int r = 0; r < kRows; ++r)
    for (int c = 0; c < 4; ++c) m.A(r, c) = g(rng);
  for (int i = 0; i < kBlocks; ++i) {
    Eigen::Matrix3d B;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) B(r, c) = g(rng);
    const Eigen::HouseholderQR<Eigen::Matrix3d> qr(B);
    const Eigen::Matrix3d Q = qr.householderQ();
    m.C.push_back(Q * Eigen::Vector3d(30, 3, 1).asDiagonal() * Q.transpose());
  }
  return m;
}

// Draws y with Σ_i = θ₁C_i + θ₂I, then iterates GLS solve + ForstnerUpdate.
Eigen::Vector2d Estimate(const LinearModel& m, const Eigen::Vector2d& truth, std::mt19937& rng) {
  std::normal_distribution<double> g(0, 1);
  Eigen::VectorXd y(kRows);
  for (int i = 0; i < kBlocks; ++i) {
    const Eigen::Matrix3d S = truth[0] * m.C[i] + truth[1] * Eigen::Matrix3d::Identity();
    const Eigen::Matrix3d L = S.llt().matrixL();
    y.segment<3>(3 * i) = L * Eigen::Vector3d(g(rng), g(rng), g(rng));  // x_true = 0
  }
  VarianceComponentProblem p;
  p.J = m.A;
  for (int i = 0; i < kBlocks; ++i) p.Q.push_back({m.C[i], Eigen::MatrixXd::Identity(3, 3)});
  Eigen::VectorXd theta = Eigen::Vector2d(1, 1);
  for (int round = 0; round < 200; ++round) {
    Eigen::MatrixXd W = Eigen::MatrixXd::Zero(kRows, kRows);
    for (int i = 0; i < kBlocks; ++i)
      W.block<3, 3>(3 * i, 3 * i) = (theta[0] * m.C[i] + theta[1] * Eigen::Matrix3d::Identity()).inverse();
    const Eigen::VectorXd x = (m.A.transpose() * W * m.A).ldlt().solve(m.A.transpose() * W * y);
    p.e = y - m.A * x;
    const Eigen::VectorXd next = ForstnerUpdate(p, theta, Eigen::Vector2d(1e-12, 1e-12));
    const bool done = ((next - theta).array().abs() / theta.array()).maxCoeff() < 1e-6;
    theta = next;
    if (done) break;
  }
  return Eigen::Vector2d(theta);
}

TEST(VarianceComponents, ForstnerIterationIsUnbiasedForTwoComponents) {
  std::mt19937 rng(11);
  const LinearModel m = MakeModel(rng);
  const Eigen::Vector2d truth(1.0, 2.0);
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  const int trials = 200;
  for (int t = 0; t < trials; ++t) mean += Estimate(m, truth, rng) / trials;
  // Unbiased: means within 10 % (standard error of the mean ~1-3 % here).
  EXPECT_NEAR(mean[0], truth[0], 0.1 * truth[0]) << mean.transpose();
  EXPECT_NEAR(mean[1], truth[1], 0.1 * truth[1]) << mean.transpose();
}

TEST(VarianceComponents, AnAbsentComponentShrinksTowardsZero) {
  std::mt19937 rng(12);
  const LinearModel m = MakeModel(rng);
  double sum0 = 0, sum1 = 0;
  for (int t = 0; t < 50; ++t) {
    const Eigen::Vector2d th = Estimate(m, Eigen::Vector2d(1.0, 0.0), rng);
    sum0 += th[0] / 50;
    sum1 += th[1] / 50;
  }
  EXPECT_NEAR(sum0, 1.0, 0.15);
  // Against 2.0 when present (test above) and 1-30 per direction from the real
  // component. Not 0: the mean of an estimate held ≥ 0 whose standard error
  // is ~0.3 (about 0.4 SE, measured 0.13 with 60 blocks, 0.28 with 12).
  EXPECT_LT(sum1, 0.2);
  EXPECT_GT(sum1, 0.0);
}

}  // namespace
}  // namespace vgrasp::head_eye
