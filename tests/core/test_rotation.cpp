// Property tests for rotation parametrisations: random cases and the singular
// ones (θ = 0, θ = π, β = 0, β = π) round-trip to 1e-12.
#include <gtest/gtest.h>

#include <random>

#include "vgrasp/math/rotation.h"

namespace vgrasp {
namespace {

std::vector<Eigen::Matrix3d> TestRotations() {
  std::vector<Eigen::Matrix3d> Rs;
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0, 1);
  for (int i = 0; i < 500; ++i) {
    Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
    Rs.push_back(q.normalized().toRotationMatrix());
  }
  // Singular and near-singular cases.
  Rs.push_back(Eigen::Matrix3d::Identity());
  for (double t : {1e-15, 1e-10, 1e-6, M_PI - 1e-9, M_PI - 1e-6, M_PI}) {
    for (Eigen::Vector3d axis : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0),
                                 Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 2, -3).normalized()}) {
      Rs.push_back(Eigen::AngleAxisd(t, axis).toRotationMatrix());
    }
  }
  // Z-Y-Z gimbal cases: β = 0 and β = π with various α, γ.
  for (double a : {-2.0, 0.0, 0.7, 3.0})
    for (double g : {-1.0, 0.0, 2.5}) {
      Rs.push_back(RotZ(a) * RotY(0.0) * RotZ(g));
      Rs.push_back(RotZ(a) * RotY(M_PI) * RotZ(g));
      Rs.push_back(RotZ(a) * RotY(1e-10) * RotZ(g));
    }
  return Rs;
}

TEST(Rotation, AxisAngleRoundTrip) {
  for (const auto& R : TestRotations()) {
    const Eigen::Vector3d w = AxisAngleFromRotation(R);
    EXPECT_LE(w.norm(), M_PI + 1e-12);
    EXPECT_LT((RotationFromAxisAngle(w) - R).cwiseAbs().maxCoeff(), 1e-12) << R;
  }
}

TEST(Rotation, AxisAngleMatchesEigenAwayFromSingularities) {
  const Eigen::Vector3d w(0.3, -0.4, 1.2);
  const Eigen::Matrix3d expected = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  EXPECT_LT((RotationFromAxisAngle(w) - expected).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((AxisAngleFromRotation(expected) - w).norm(), 1e-14);
}

TEST(Rotation, QuaternionRoundTrip) {
  for (const auto& R : TestRotations()) {
    const Eigen::Quaterniond q = QuaternionFromRotation(R);
    EXPECT_GE(q.w(), 0);
    EXPECT_NEAR(q.norm(), 1.0, 1e-15);
    EXPECT_LT((RotationFromQuaternion(q) - R).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(Rotation, ZyzRoundTripIncludingGimbalLock) {
  for (const auto& R : TestRotations()) {
    const Eigen::Vector3d abg = ZyzFromRotation(R);
    EXPECT_GE(abg[1], 0);
    EXPECT_LE(abg[1], M_PI);
    EXPECT_LT((RotationFromZyz(abg) - R).cwiseAbs().maxCoeff(), 1e-12) << abg.transpose();
  }
}

TEST(Rotation, ZyzRecoversAnglesInTheRegularRange) {
  const Eigen::Vector3d abg(0.4, 1.1, -2.2);
  EXPECT_LT((ZyzFromRotation(RotationFromZyz(abg)) - abg).norm(), 1e-13);
  // Chapter eq. 21 is Rot(z, α)·Rot(y, β)·Rot(z, γ); check the order, not just a round trip.
  const Eigen::Matrix3d R = RotationFromZyz(abg);
  const Eigen::Matrix3d expected = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) *
                                   Eigen::AngleAxisd(1.1, Eigen::Vector3d::UnitY()) *
                                   Eigen::AngleAxisd(-2.2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_LT((R - expected).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(Rotation, OrthonormalizeFindsNearestRotation) {
  const Eigen::Matrix3d R = RotationFromAxisAngle({0.2, 0.5, -0.1});
  Eigen::Matrix3d noisy = R;
  noisy(0, 1) += 1e-3;
  noisy(2, 2) -= 2e-3;
  const Eigen::Matrix3d fixed = Orthonormalize(noisy);
  EXPECT_LT(OrthonormalityError(fixed), 1e-14);
  EXPECT_LT(RotationDistance(fixed, R), 3e-3);
  EXPECT_GT(OrthonormalityError(noisy), 5e-4);
  // A reflection becomes a proper rotation (det +1).
  Eigen::Matrix3d reflect = Eigen::Matrix3d::Identity();
  reflect(2, 2) = -1;
  EXPECT_NEAR(Orthonormalize(reflect).determinant(), 1.0, 1e-14);
}

TEST(Rotation, SkewIsCrossProduct) {
  const Eigen::Vector3d a(1, -2, 3), b(0.5, 4, -1);
  EXPECT_LT((Skew(a) * b - a.cross(b)).norm(), 1e-15);
}

}  // namespace
}  // namespace vgrasp
