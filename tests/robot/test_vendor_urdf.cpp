// Unitree's H1 and G1 URDFs (tests/data/urdf/unitree, BSD-3): FK and Jacobian of
// their arm and leg chains agree with KDL, including the 7-joint arms, the 10-joint
// pelvis-to-wrist chains and the Inspire hands' mimic fingers.
#include <gtest/gtest.h>

#include "chain_test_util.h"
#include "vgrasp/robot/urdf_reader.h"

namespace vgrasp {
namespace {

const std::string kUnitree = std::string(VGRASP_TEST_DATA_DIR) + "/urdf/unitree/";

struct VendorChain {
  std::string file, root, tip;
  int dof;
};

class VendorUrdf : public ::testing::TestWithParam<VendorChain> {};

TEST_P(VendorUrdf, ForwardAndJacobianAgreeWithKdl) {
  const VendorChain& c = GetParam();
  const RobotDescription robot = ReadUrdfFile(kUnitree + c.file);
  EXPECT_EQ(SerialChain::FromDescription(robot, c.root, c.tip).dof(), c.dof);
  const auto worst = testing::CompareWithKdl(kUnitree + c.file, robot, c.root, c.tip, 500);
  // The issue asks 1e-6 mm; double precision gives ~1e-13 mm on a 1 m chain, so
  // hold it to 1e-9 (a convention error would show at the mm level).
  EXPECT_LT(worst.fk_mm, 1e-9);
  EXPECT_LT(worst.fk_rotation, 1e-12);
  EXPECT_LT(worst.jacobian, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(
    Unitree, VendorUrdf,
    ::testing::Values(VendorChain{"h1.urdf", "torso_link", "left_elbow_link", 4},
                      VendorChain{"h1.urdf", "pelvis", "right_elbow_link", 5},
                      VendorChain{"h1.urdf", "pelvis", "left_ankle_link", 5},
                      VendorChain{"h1.urdf", "pelvis", "d435_rgb_module_link", 1},
                      VendorChain{"g1_29dof.urdf", "torso_link", "left_wrist_yaw_link", 7},
                      VendorChain{"g1_29dof.urdf", "torso_link", "right_rubber_hand", 7},
                      VendorChain{"g1_29dof.urdf", "pelvis", "left_wrist_yaw_link", 10},
                      VendorChain{"g1_29dof.urdf", "pelvis", "right_ankle_roll_link", 6},
                      VendorChain{"g1_29dof_with_inspire_hand_dfq.urdf", "torso_link", "L_thumb_distal", 9},
                      VendorChain{"g1_29dof_with_inspire_hand_dfq.urdf", "pelvis", "R_index_intermediate", 11}));

}  // namespace
}  // namespace vgrasp
