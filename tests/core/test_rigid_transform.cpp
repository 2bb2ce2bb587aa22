#include <gtest/gtest.h>

#include <random>

#include "vgrasp/math/rigid_transform.h"
#include "vgrasp/math/rotation.h"

namespace vgrasp {
namespace {

TEST(RigidTransform, ChainsComposeInnerNames) {
  // T_base_cam = T_base_head * T_head_cam maps p_cam to p_base.
  const Transform T_base_head = MakeTransform(RotZ(0.5), {100, 0, 50});
  const Transform T_head_cam = MakeTransform(RotX(-M_PI / 2), {0, 60, 0});
  const Eigen::Vector3d p_cam(1, 2, 300);
  const Eigen::Vector3d p_base = T_base_head * (T_head_cam * p_cam);
  EXPECT_LT(((T_base_head * T_head_cam) * p_cam - p_base).norm(), 1e-12);
  EXPECT_LT(((T_base_head * T_head_cam).inverse() * p_base - p_cam).norm(), 1e-12);
}

TEST(RigidTransform, ExpLogRoundTrip) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 300; ++i) {
    Twist xi;
    for (int k = 0; k < 3; ++k) xi[k] = 500 * u(rng);
    for (int k = 3; k < 6; ++k) xi[k] = 1.7 * u(rng);
    if (i == 0) xi.tail<3>().setZero();
    if (i == 1) xi.tail<3>() << 1e-9, 0, 0;
    const Transform T = ExpSe3(xi);
    EXPECT_LT((LogSe3(T) - xi).norm(), 1e-9 * (1 + xi.norm()));
  }
}

TEST(RigidTransform, ComparePoses) {
  const Transform A = MakeTransform(RotY(0.1), {1, 2, 3});
  const Transform B = A * MakeTransform(RotZ(0.02), {3, 4, 0});
  const PoseDifference d = ComparePoses(A, B);
  EXPECT_NEAR(d.rotation_rad, 0.02, 1e-12);
  EXPECT_NEAR(d.translation_mm, 5.0, 1e-12);
}

TEST(RigidTransform, FromMatrixAcceptsThreeByFour) {
  Eigen::MatrixXd M(3, 4);
  M << 1, 0, 0, 10, 0, 1, 0, 20, 0, 0, 1, 30;
  EXPECT_EQ(TransformFromMatrix(M).translation(), Eigen::Vector3d(10, 20, 30));
}

}  // namespace
}  // namespace vgrasp
