// ReadUrdfFile / ReadUrdfString: the description carries every element in mm and
// rad; what urdfdom rejects and what it accepts but a robot cannot be are errors
// with exit code 4 naming the element at fault and its line.
#include <gtest/gtest.h>

#include <string>

#include "vgrasp/robot/urdf_reader.h"

namespace vgrasp {
namespace {

const std::string kEveryJoint = std::string(VGRASP_TEST_DATA_DIR) + "/urdf/every_joint_type.urdf";

// Wraps link and joint elements in a <robot>; lines start at 1 with "<robot".
std::string Robot(const std::string& body) { return "<robot name=\"r\">\n" + body + "</robot>\n"; }

std::string Link(const std::string& name) { return "<link name=\"" + name + "\"/>\n"; }

std::string Revolute(const std::string& name, const std::string& parent, const std::string& child,
                     const std::string& extra = "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>") {
  return "<joint name=\"" + name + "\" type=\"revolute\"><parent link=\"" + parent + "\"/><child link=\"" + child +
         "\"/>" + extra + "</joint>\n";
}

// The single problem a bad file gives (asserting there is exactly one would be
// brittle against urdfdom's follow-up lines; the first is the cause).
Error ReadError(const std::string& xml) {
  try {
    ReadUrdfString(xml, "bad.urdf");
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << xml;
  return Error(ExitCode::kSuccess, "none");
}

bool Mentions(const Error& e, const std::string& key, int line, const std::string& words) {
  for (const Problem& p : e.problems())
    if (p.where.key == key && p.where.line == line && p.where.file == "bad.urdf" &&
        p.message.find(words) != std::string::npos)
      return true;
  return false;
}

TEST(UrdfReader, ConvertsEveryElementToMillimetresAndRadians) {
  const RobotDescription r = ReadUrdfFile(kEveryJoint);
  EXPECT_EQ(r.name, "every_joint_type");
  EXPECT_EQ(r.root_link(), "base");
  EXPECT_EQ(r.links.size(), 13u);
  EXPECT_EQ(r.joints.size(), 12u);

  const JointDescription& j1 = *r.FindJoint("j1");
  EXPECT_EQ(j1.type, JointType::kRevolute);
  EXPECT_NEAR(j1.T_parent_joint.translation().z(), 100.0, 1e-12);
  EXPECT_DOUBLE_EQ(j1.limits.lower, -2);
  EXPECT_DOUBLE_EQ(j1.limits.velocity, 1.5);
  EXPECT_DOUBLE_EQ(j1.limits.effort_si, 10);
  // rpy 0.1 0.2 0.3 is Rz(0.3)·Ry(0.2)·Rx(0.1).
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX())).toRotationMatrix();
  EXPECT_LT((j1.T_parent_joint.linear() - R).norm(), 1e-12);

  const JointDescription& j2 = *r.FindJoint("j2");
  EXPECT_EQ(j2.type, JointType::kContinuous);
  EXPECT_FALSE(j2.limits.has_position_limits());
  EXPECT_LT((j2.axis - Eigen::Vector3d(0.6, 0, 0.8)).norm(), 1e-15);

  const JointDescription& j3 = *r.FindJoint("j3");
  EXPECT_EQ(j3.type, JointType::kPrismatic);
  EXPECT_DOUBLE_EQ(j3.limits.lower, -50);   // -0.05 m
  EXPECT_DOUBLE_EQ(j3.limits.upper, 150);
  EXPECT_DOUBLE_EQ(j3.limits.velocity, 200);  // 0.2 m/s

  // A prismatic joint following a revolute one: 0.05 m/rad = 50 mm/rad, offset 10 mm.
  const JointDescription& j7 = *r.FindJoint("j7");
  ASSERT_TRUE(j7.mimic.has_value());
  EXPECT_EQ(j7.mimic->master_joint, "j1");
  EXPECT_DOUBLE_EQ(j7.mimic->multiplier, 50);
  EXPECT_DOUBLE_EQ(j7.mimic->offset, 10);
  EXPECT_EQ(r.FindJoint("side_follower_joint")->mimic->multiplier, 1.0);  // URDF's default
  EXPECT_EQ(r.FindJoint("drifter_joint")->type, JointType::kFloating);
  EXPECT_EQ(r.FindJoint("slider_joint")->type, JointType::kPlanar);
  EXPECT_EQ(r.FindJoint("j4")->type, JointType::kFixed);

  const LinkDescription& base = *r.FindLink("base");
  ASSERT_TRUE(base.inertial.has_value());
  EXPECT_DOUBLE_EQ(base.inertial->mass_kg, 2.5);
  EXPECT_NEAR(base.inertial->inertia_kg_mm2(0, 0), 1e4, 1e-9);  // 0.01 kg·m²
  EXPECT_NEAR(base.inertial->inertia_kg_mm2(1, 0), 1e3, 1e-9);
  EXPECT_NEAR(base.inertial->T_link_com.translation().x(), 10, 1e-12);
  ASSERT_EQ(base.visuals.size(), 1u);
  EXPECT_EQ(base.visuals[0].name, "body");
  EXPECT_EQ(base.visuals[0].geometry.kind, Geometry::Kind::kBox);
  EXPECT_LT((base.visuals[0].geometry.box_size_mm - Eigen::Vector3d(200, 100, 50)).norm(), 1e-12);
  ASSERT_TRUE(base.visuals[0].material.has_value());
  EXPECT_EQ(base.visuals[0].material->name, "blue");
  EXPECT_EQ(base.visuals[0].material->rgba, Eigen::Vector4d(0, 0, 1, 1));
  ASSERT_EQ(base.collisions.size(), 1u);
  EXPECT_EQ(base.collisions[0].geometry.kind, Geometry::Kind::kCylinder);
  EXPECT_DOUBLE_EQ(base.collisions[0].geometry.radius_mm, 50);
  EXPECT_DOUBLE_EQ(base.collisions[0].geometry.length_mm, 100);

  const VisualShape& ball = r.FindLink("l1")->visuals.at(0);
  EXPECT_EQ(ball.geometry.kind, Geometry::Kind::kSphere);
  EXPECT_DOUBLE_EQ(ball.geometry.radius_mm, 30);
  EXPECT_EQ(ball.material->rgba, Eigen::Vector4d(1, 0, 0, 1));  // inline material
  const Geometry& mesh = r.FindLink("l2")->visuals.at(0).geometry;
  EXPECT_EQ(mesh.kind, Geometry::Kind::kMesh);
  EXPECT_EQ(mesh.mesh_filename, "package://every_joint_type/meshes/l2.stl");
  EXPECT_LT((mesh.mesh_mm_per_unit - Eigen::Vector3d::Ones()).norm(), 1e-12);  // mm-unit mesh
  EXPECT_LT((r.FindLink("l3")->visuals.at(0).geometry.mesh_mm_per_unit - Eigen::Vector3d::Constant(1000)).norm(), 1e-12);

  // Lines of the elements, for messages.
  EXPECT_EQ(r.Where("joint", "j5").line, 67);
  EXPECT_EQ(r.Where("link", "l1").line, 24);
}

TEST(UrdfReader, PutsLinksAndJointsInTreeOrder) {
  const RobotDescription r = ReadUrdfFile(kEveryJoint);
  // Each joint's parent link comes before its child; the root first.
  std::map<std::string, size_t> at;
  for (size_t i = 0; i < r.links.size(); ++i) at[r.links[i].name] = i;
  for (const auto& j : r.joints) EXPECT_LT(at[j.parent_link], at[j.child_link]) << j.name;
  EXPECT_EQ(r.ParentJoint("tool")->name, "j7");
  EXPECT_EQ(r.ParentJoint("base"), nullptr);
  EXPECT_EQ(r.CommonAncestor("tool", "side_follower"), "base");
  EXPECT_EQ(r.CommonAncestor("tool", "l4"), "l4");
  const auto path = r.PathDown("l1", "l5");
  ASSERT_TRUE(path.has_value());
  ASSERT_EQ(path->size(), 4u);
  EXPECT_EQ((*path)[0]->name, "j2");
  EXPECT_FALSE(r.PathDown("l5", "l1").has_value());
}

TEST(UrdfReader, ResolvesMimicChains) {
  std::string xml = Robot(Link("a") + Link("b") + Link("c") + Link("d") + Revolute("ja", "a", "b") +
                          Revolute("jb", "b", "c", "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/><mimic joint=\"ja\" multiplier=\"2\" offset=\"0.5\"/>") +
                          Revolute("jc", "c", "d", "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/><mimic joint=\"jb\" multiplier=\"-3\" offset=\"0.1\"/>"));
  const RobotDescription r = ReadUrdfString(xml, "mimic.urdf");
  // q_c = -3·(2·q_a + 0.5) + 0.1 = -6·q_a - 1.4
  const Mimic m = r.ResolveMimic(*r.FindJoint("jc"));
  EXPECT_EQ(m.master_joint, "ja");
  EXPECT_DOUBLE_EQ(m.multiplier, -6);
  EXPECT_DOUBLE_EQ(m.offset, -1.4);
}

TEST(UrdfReader, NamesWhatUrdfdomRejects) {
  // Missing parent link.
  Error e = ReadError(Robot(Link("a") + Link("b") + Revolute("j", "zz", "b")));
  EXPECT_EQ(e.exit_code(), 4);
  EXPECT_TRUE(Mentions(e, "joint 'j'", 4, "parent link [zz]")) << e.what();
  // Unknown joint type.
  e = ReadError(Robot(Link("a") + Link("b") +
                      "<joint name=\"h\" type=\"hinge\"><parent link=\"a\"/><child link=\"b\"/></joint>\n"));
  EXPECT_TRUE(Mentions(e, "joint 'h'", 4, "no known type [hinge]")) << e.what();
  // NaN in an origin.
  e = ReadError(Robot(Link("a") + Link("b") +
                      Revolute("j", "a", "b", "<origin xyz=\"0 nan 0\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>")));
  EXPECT_TRUE(Mentions(e, "joint 'j'", 4, "Malformed parent origin")) << e.what();
  // A full cycle (no root at all).
  e = ReadError(Robot(Link("a") + Link("b") + Revolute("j", "a", "b") + Revolute("k", "b", "a")));
  EXPECT_EQ(e.exit_code(), 4);
  EXPECT_NE(std::string(e.what()).find("No root link found"), std::string::npos) << e.what();
  // Not XML, duplicate link.
  EXPECT_EQ(ReadError("<robot name=\"r\"><link name=\"a\">").exit_code(), 4);
  e = ReadError(Robot(Link("a") + Link("a")));
  EXPECT_TRUE(Mentions(e, "link 'a'", 2, "is not unique")) << e.what();
}

TEST(UrdfReader, RejectsWhatUrdfdomAcceptsButARobotCannotBe) {
  const std::string ab = Link("a") + Link("b");
  // A cycle detached from the root: b and c are each other's parents.
  Error e = ReadError(Robot(ab + Link("c") + Revolute("j", "a", "b") + Revolute("k", "b", "c") +
                            Revolute("m", "c", "b")));
  EXPECT_TRUE(Mentions(e, "joint 'm'", 7, "link 'b' is the child of two joints")) << e.what();
  e = ReadError(Robot(ab + Link("c") + Link("d") + Revolute("j", "a", "b") + Revolute("k", "c", "d") +
                      Revolute("m", "d", "c")));
  EXPECT_TRUE(Mentions(e, "link 'c'", 4, "cycle detached from root 'a'")) << e.what();
  // A link that is the child of two joints.
  e = ReadError(Robot(ab + Link("c") + Revolute("j", "a", "b") + Revolute("k", "a", "c") + Revolute("m", "b", "c")));
  EXPECT_TRUE(Mentions(e, "joint 'm'", 7, "child of two joints ('k' and 'm')")) << e.what();
  // lower > upper.
  e = ReadError(Robot(ab + Revolute("j", "a", "b", "<limit lower=\"2\" upper=\"1\" effort=\"1\" velocity=\"1\"/>")));
  EXPECT_TRUE(Mentions(e, "joint 'j'", 4, "lower limit 2.000000 is above upper limit 1.000000")) << e.what();
  // Axis 0 0 0, and one far from unit length.
  const std::string lim = "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>";
  e = ReadError(Robot(ab + Revolute("j", "a", "b", "<axis xyz=\"0 0 0\"/>" + lim)));
  EXPECT_TRUE(Mentions(e, "joint 'j'", 4, "axis must be a non-zero finite vector")) << e.what();
  e = ReadError(Robot(ab + Revolute("j", "a", "b", "<axis xyz=\"0 0 2\"/>" + lim)));
  EXPECT_TRUE(Mentions(e, "joint 'j'", 4, "axis is not a unit vector (norm 2")) << e.what();
  // A mimic of a joint that does not exist.
  e = ReadError(Robot(ab + Revolute("j", "a", "b", lim + "<mimic joint=\"ghost\"/>")));
  EXPECT_TRUE(Mentions(e, "joint 'j'", 4, "mimics joint 'ghost', which does not exist")) << e.what();
  // Mimic loop.
  e = ReadError(Robot(ab + Link("c") + Revolute("j", "a", "b", lim + "<mimic joint=\"k\"/>") +
                      Revolute("k", "b", "c", lim + "<mimic joint=\"j\"/>")));
  EXPECT_NE(std::string(e.what()).find("mimic joints form a loop"), std::string::npos) << e.what();
  // Negative velocity, non-positive box.
  e = ReadError(Robot(ab + Revolute("j", "a", "b", "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"-1\"/>")));
  EXPECT_TRUE(Mentions(e, "joint 'j'", 4, "velocity limit is negative")) << e.what();
  e = ReadError(Robot("<link name=\"a\"><visual><geometry><box size=\"0 1 1\"/></geometry></visual></link>\n"));
  EXPECT_TRUE(Mentions(e, "link 'a'", 2, "visual box size must be positive")) << e.what();
}

TEST(UrdfReader, NormalisesAnAxisOffByRounding) {
  const RobotDescription r = ReadUrdfString(
      Robot(Link("a") + Link("b") +
            Revolute("j", "a", "b", "<axis xyz=\"0 0.70711 0.70711\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>")),
      "rounded.urdf");
  EXPECT_NEAR(r.FindJoint("j")->axis.norm(), 1.0, 1e-15);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].message.find("axis normalised"), std::string::npos);
}

TEST(UrdfReader, RefusesDeepNestingBeforeTheParserOverflows) {
  // TinyXML recurses per level and segfaults around 40 000 levels.
  std::string xml = "<robot name=\"r\">\n<link name=\"a\">";
  for (int i = 0; i < 50000; ++i) xml += "<x>";
  for (int i = 0; i < 50000; ++i) xml += "</x>";
  xml += "</link></robot>";
  const Error e = ReadError(xml);
  EXPECT_EQ(e.exit_code(), 4);
  EXPECT_TRUE(Mentions(e, "", 2, "XML nested 50002 deep; the limit is 256")) << e.what();
  UrdfReadLimits small;
  small.max_bytes = 10;
  EXPECT_THROW(ReadUrdfString(Robot(Link("a")), "big.urdf", small), Error);
}

TEST(UrdfReader, NamesAFileItCannotOpen) {
  try {
    ReadUrdfFile("/nonexistent/robot.urdf");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), 4);
    EXPECT_EQ(e.problems().at(0).where.file, "/nonexistent/robot.urdf");
  }
}

TEST(UrdfReader, ReadsTheVendorHumanoids) {
  const std::string dir = std::string(VGRASP_TEST_DATA_DIR) + "/urdf/unitree/";
  const RobotDescription h1 = ReadUrdfFile(dir + "h1.urdf");
  EXPECT_EQ(h1.root_link(), "pelvis");
  EXPECT_EQ(h1.joints.size(), 24u);  // the floating base joint is commented out
  const RobotDescription g1 = ReadUrdfFile(dir + "g1_29dof_with_inspire_hand_dfq.urdf");
  int mimics = 0;
  for (const auto& j : g1.joints) mimics += j.mimic.has_value();
  EXPECT_EQ(mimics, 12);
}

}  // namespace
}  // namespace vgrasp
