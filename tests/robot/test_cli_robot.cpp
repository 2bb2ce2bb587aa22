// `vgrasp robot check` and `vgrasp robot fk` on the test robot and on Unitree's
// H1 and G1: what check reports, FK against KDL through the CLI's JSON (6-digit
// text would hide errors, JSON carries 17), the exit codes of bad input.
#include <gtest/gtest.h>

#include <fstream>

#include "kdl_reference.h"
#include "test_util.h"
#include "vgrasp/io/yaml.h"

namespace vgrasp {
namespace {

using testing::RunCli;

const std::string kData = std::string(VGRASP_TEST_DATA_DIR) + "/urdf/";

Value Json(const testing::CliResult& r) {
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return ParseYaml(r.out, "stdout");
}

bool HasFinding(const Value& check, const std::string& topic, const std::string& words) {
  for (size_t i = 0; i < check.At("findings").size(); ++i) {
    const Value& f = check.At("findings")[i];
    if (f.At("topic").AsString() == topic && f.At("message").AsString().find(words) != std::string::npos) return true;
  }
  return false;
}

TEST(RobotCheck, ReportsWhatTheTaskWouldMissOnH1) {
  const Value check = Json(RunCli("robot check --json " + kData + "unitree/h1.urdf"));
  EXPECT_EQ(check.At("root").AsString(), "pelvis");
  EXPECT_EQ(check.At("links").size(), 25u);
  EXPECT_EQ(check.At("joints").size(), 24u);
  EXPECT_TRUE(HasFinding(check, "arm", "arm 'torso_link' → 'left_elbow_link' has 4 joints; the alignment stages need ≥ 6"));
  EXPECT_TRUE(HasFinding(check, "head", "no neck joints"));
  EXPECT_TRUE(HasFinding(check, "camera", "has no optical frame"));
  // Meshes are package:// and not committed: named warnings, not a failure.
  EXPECT_TRUE(HasFinding(check, "mesh", "visual mesh 'package://h1_description/meshes/pelvis.STL' not found"));
  // A chain per leaf.
  bool ankle = false;
  for (size_t i = 0; i < check.At("chains").size(); ++i) {
    const Value& c = check.At("chains")[i];
    if (c.At("tip").AsString() == "left_ankle_link") ankle = c.At("dof").AsInt() == 5;
  }
  EXPECT_TRUE(ankle);
}

TEST(RobotCheck, FindsSevenJointArmsOnG1AndNoArmWarning) {
  const Value check = Json(RunCli("robot check --json " + kData + "unitree/g1_29dof.urdf"));
  int arms = 0;
  for (size_t i = 0; i < check.At("limbs").size(); ++i) {
    const Value& l = check.At("limbs")[i];
    if (l.At("role").AsString() != "arm") continue;
    ++arms;
    EXPECT_EQ(l.At("dof").AsInt(), 7) << l.At("tip").AsString();
  }
  EXPECT_EQ(arms, 2);
  EXPECT_FALSE(HasFinding(check, "arm", "the alignment stages need"));
}

TEST(RobotCheck, MissingMeshIsAnErrorOnlyWithStrict) {
  testing::TempDir dir;
  // The package folder found through --package-path: one of H1's meshes present.
  std::filesystem::create_directories(dir / "h1_description/meshes");
  std::ofstream(dir / "h1_description/meshes/pelvis.STL") << "solid x\nendsolid x\n";
  const Value check = Json(RunCli("robot check --json --package-path " + dir.path().string() + " " + kData + "unitree/h1.urdf"));
  bool pelvis_found = false;
  for (size_t i = 0; i < check.At("meshes").size(); ++i) {
    const Value& m = check.At("meshes")[i];
    if (m.At("filename").AsString() == "package://h1_description/meshes/pelvis.STL")
      pelvis_found = !m.At("resolved").IsNull();
  }
  EXPECT_TRUE(pelvis_found);
  EXPECT_FALSE(HasFinding(check, "mesh", "pelvis.STL"));
  const auto strict = RunCli("robot check --strict " + kData + "unitree/h1.urdf");
  EXPECT_EQ(strict.exit_code, 4);
  EXPECT_NE(strict.err.find("link 'pelvis': visual mesh 'package://h1_description/meshes/pelvis.STL' not found"),
            std::string::npos) << strict.err;
  // $ROS_PACKAGE_PATH is searched too (the CLI inherits this process's environment).
  ::setenv("ROS_PACKAGE_PATH", ("/nonexistent:" + dir.path().string() + "/").c_str(), 1);
  const auto env = RunCli("robot check --strict " + kData + "unitree/h1.urdf");
  ::unsetenv("ROS_PACKAGE_PATH");
  EXPECT_EQ(env.exit_code, 4);  // the other meshes are still missing
  EXPECT_EQ(env.err.find("pelvis.STL"), std::string::npos) << env.err;
  EXPECT_NE(env.err.find("left_hip_yaw_link.STL"), std::string::npos) << env.err;
}

TEST(RobotCheck, BadFilesAreExit4NamingTheElement) {
  testing::TempDir dir;
  std::ofstream(dir / "bad.urdf") << "<robot name=\"r\">\n<link name=\"a\"/>\n<link name=\"b\"/>\n"
                                     "<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/>"
                                     "<limit lower=\"2\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n</robot>\n";
  const auto r = RunCli("robot check " + (dir / "bad.urdf"));
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_NE(r.err.find("bad.urdf:4: joint 'j': lower limit 2.000000 is above upper limit 1.000000"), std::string::npos) << r.err;
  EXPECT_EQ(RunCli("robot fk " + (dir / "bad.urdf") + " --from a --to b").exit_code, 4);
  EXPECT_EQ(RunCli("robot check /nonexistent.urdf").exit_code, 4);
}

TEST(RobotFk, AgreesWithKdlOnTheSevenJointArmOfG1) {
  const std::string file = kData + "unitree/g1_29dof.urdf";
  const std::string q = "waist_yaw_joint=0.3,waist_roll_joint=-0.1,waist_pitch_joint=0.2,left_shoulder_pitch_joint=-0.7,"
                        "left_shoulder_roll_joint=0.4,left_shoulder_yaw_joint=0.5,left_elbow_joint=0.9,"
                        "left_wrist_roll_joint=-0.6,left_wrist_pitch_joint=0.3,left_wrist_yaw_joint=-0.8";
  std::map<std::string, double> si;
  std::stringstream items(q);
  for (std::string item; std::getline(items, item, ',');)
    si[item.substr(0, item.find('='))] = std::stod(item.substr(item.find('=') + 1));
  for (const std::string& root : {"torso_link", "pelvis"}) {
    const Value fk = Json(RunCli("robot fk --json " + file + " --from " + root + " --to left_wrist_yaw_link --q " + q));
    const Eigen::Matrix4d T_kdl = testing::KdlChainFromUrdf(file, root, "left_wrist_yaw_link").ForwardMm(si);
    const Eigen::Matrix4d T = ReadTransform(fk.At("T_from_to")).matrix();
    // JSON carries doubles to 17 digits: the 1e-6 mm, with margin.
    EXPECT_LT((T - T_kdl).cwiseAbs().maxCoeff(), 1e-9) << root;
  }
  // Between two limbs: the right hand in the left hand's frame goes through the torso.
  const Value across = Json(RunCli("robot fk --json " + file + " --from left_wrist_yaw_link --to right_rubber_hand --q " + q));
  const Eigen::Matrix4d T_l = testing::KdlChainFromUrdf(file, "torso_link", "left_wrist_yaw_link").ForwardMm(si);
  const Eigen::Matrix4d T_r = testing::KdlChainFromUrdf(file, "torso_link", "right_rubber_hand").ForwardMm(si);
  EXPECT_LT((ReadTransform(across.At("T_from_to")).matrix() - T_l.inverse() * T_r).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(RobotFk, MimicJointsFollowTheirMaster) {
  const std::string file = kData + "unitree/g1_29dof_with_inspire_hand_dfq.urdf";
  const Value fk = Json(RunCli("robot fk --json " + file + " --from L_hand_base_link --to L_thumb_distal "
                               "--q L_thumb_proximal_yaw_joint=0.4,L_thumb_proximal_pitch_joint=0.3"));
  const Eigen::Matrix4d T_kdl = testing::KdlChainFromUrdf(file, "L_hand_base_link", "L_thumb_distal")
                                    .ForwardMm({{"L_thumb_proximal_yaw_joint", 0.4}, {"L_thumb_proximal_pitch_joint", 0.3}});
  EXPECT_LT((ReadTransform(fk.At("T_from_to")).matrix() - T_kdl).cwiseAbs().maxCoeff(), 1e-9);
  const auto r = RunCli("robot fk " + file + " --from L_hand_base_link --to L_thumb_distal --q L_thumb_distal_joint=1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("joint 'L_thumb_distal_joint' mimics 'L_thumb_proximal_pitch_joint'"), std::string::npos) << r.err;
}

TEST(RobotFk, NamesBadArguments) {
  const std::string file = kData + "every_joint_type.urdf";
  auto r = RunCli("robot fk " + file + " --from base --to nowhere");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("has no link 'nowhere'"), std::string::npos) << r.err;
  r = RunCli("robot fk " + file + " --from base --to tool --q j1=abc");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("'j1=abc' is not name=number"), std::string::npos) << r.err;
  r = RunCli("robot fk " + file + " --from base --to tool --q ghost=1");
  EXPECT_NE(r.err.find("has no joint 'ghost'"), std::string::npos) << r.err;
  r = RunCli("robot fk " + file + " --from base --to drifter");
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_NE(r.err.find("joint 'drifter_joint': a floating joint is on the chain"), std::string::npos) << r.err;
  // Text output: the 4x4 and the joints used.
  r = RunCli("robot fk " + file + " --from base --to l1 --q j1=0");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("T_base_l1 (mm):"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("100.000000000"), std::string::npos) << r.out;  // j1's origin z = 0.1 m
  EXPECT_EQ(RunCli("robot fk --help").exit_code, 0);
  EXPECT_EQ(RunCli("robot check --help").exit_code, 0);
}

}  // namespace
}  // namespace vgrasp
