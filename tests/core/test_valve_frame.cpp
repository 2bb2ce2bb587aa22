// The valve frame shared by the stages and `vgrasp teach`: z along the mark
// normal, y "down" in the mark plane, right-handed, origin at the mark centre.
#include <gtest/gtest.h>

#include "vgrasp/control/valve_frame.h"
#include "vgrasp/math/rotation.h"

namespace vgrasp {
namespace {

TEST(ValveFrame, ZIsTheNormalYPointsDownXCompletesARightHandedFrame) {
  // A mark facing the robot (normal along +x of base), rolled 30° in its plane.
  const Eigen::Matrix3d R_base_rect = RotY(M_PI / 2) * RotZ(0.5236);
  const Transform T_base_rect = MakeTransform(R_base_rect, {2000, 100, 900});
  const Transform T = ValveFrameFromRect(T_base_rect);
  const Eigen::Matrix3d R = T.linear();
  EXPECT_LT((R.col(2) - R_base_rect.col(2)).norm(), 1e-12);
  EXPECT_LT((R.col(1) - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);  // the plane is vertical
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_EQ(T.translation(), Eigen::Vector3d(2000, 100, 900));
  // The in-plane roll of the mark does not change the frame (a square's ambiguity).
  const Transform T2 = ValveFrameFromRect(MakeTransform(RotY(M_PI / 2) * RotZ(-1.2), {2000, 100, 900}));
  EXPECT_LT((T2.linear() - R).norm(), 1e-12);
}

TEST(ValveFrame, AMarkFacingUpKeepsItsOwnY) {
  const Transform T_base_rect = MakeTransform(RotZ(0.3), {0, 0, 0});  // normal = +z_base
  const Transform T = ValveFrameFromRect(T_base_rect);
  EXPECT_LT((T.linear() - RotZ(0.3)).norm(), 1e-12);
}

}  // namespace
}  // namespace vgrasp
