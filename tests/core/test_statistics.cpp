#include <gtest/gtest.h>

#include <cmath>

#include "vgrasp/math/rotation.h"
#include "vgrasp/math/statistics.h"

namespace vgrasp {
namespace {

TEST(Statistics, MedianOddEvenEmpty) {
  EXPECT_DOUBLE_EQ(Median({3, 1, 2}), 2);
  EXPECT_DOUBLE_EQ(Median({4, 1, 3, 2}), 2.5);
  EXPECT_DOUBLE_EQ(Median({}), 0);
}

TEST(Statistics, QuantileInterpolatesBetweenRanks) {
  const std::vector<double> v = {10, 0, 20, 30};  // sorted 0 10 20 30
  EXPECT_DOUBLE_EQ(Quantile(v, 0), 0);
  EXPECT_DOUBLE_EQ(Quantile(v, 1), 30);
  EXPECT_DOUBLE_EQ(Quantile(v, 0.5), 15);
  EXPECT_NEAR(Quantile(v, 0.9), 27, 1e-12);
  EXPECT_TRUE(std::isnan(Quantile({}, 0.5)));
}

TEST(Rotation, LeftJacobianMatchesFiniteDifferences) {
  // Exp(ω + δ) ≈ Exp(J_l(ω) δ) Exp(ω) to first order.
  for (const Eigen::Vector3d w : {Eigen::Vector3d(0.3, -0.2, 0.9), Eigen::Vector3d(1e-8, 0, 0),
                                  Eigen::Vector3d(0, 2.5, 0.4)}) {
    const Eigen::Matrix3d J = LeftJacobianSo3(w);
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d d = Eigen::Vector3d::Zero();
      d[k] = 1e-7;
      const Eigen::Matrix3d lhs = RotationFromAxisAngle(w + d);
      const Eigen::Matrix3d rhs = RotationFromAxisAngle(J * d) * RotationFromAxisAngle(w);
      EXPECT_LT((lhs - rhs).cwiseAbs().maxCoeff(), 1e-12);
    }
  }
}

}  // namespace
}  // namespace vgrasp
