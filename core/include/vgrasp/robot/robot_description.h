// vgrasp::RobotDescription — a robot's links and joints as a tree, the way a URDF
// describes them (every joint type, mimic joints, limits, visual and collision
// geometry, materials, inertials), in vgrasp's units: mm and rad inside (inertia in
// kg·mm², effort as written in the URDF). It is read from a URDF (ReadUrdfFile,
// robot/urdf_reader.h) or built from D-H chains (DescriptionFromDhChain), and
// SerialChain (robot/serial_chain.h) takes any of its chains for kinematics.
//
//   RobotDescription robot = ReadUrdfFile("h1.urdf");
//   const JointDescription* elbow = robot.FindJoint("left_elbow_joint");
//   SerialChain arm = SerialChain::FromDescription(robot, "torso_link", "left_elbow_link");
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "vgrasp/error.h"
#include "vgrasp/math/rigid_transform.h"

namespace vgrasp {

class DhChain;

enum class JointType { kFixed, kRevolute, kContinuous, kPrismatic, kFloating, kPlanar };
// "fixed", "revolute", ... as URDF spells them.
const char* JointTypeName(JointType type);
// Revolute, continuous or prismatic: one coordinate.
bool IsOneDof(JointType type);

struct Geometry {
  enum class Kind { kNone, kBox, kCylinder, kSphere, kMesh };
  Kind kind = Kind::kNone;
  Eigen::Vector3d box_size_mm = Eigen::Vector3d::Zero();
  double radius_mm = 0;                 // cylinder, sphere
  double length_mm = 0;                 // cylinder, along its z
  std::string mesh_filename;            // as written: "package://p/x.stl", "meshes/x.STL"
  // Mesh file units → mm: the URDF's scale (mesh units → m) times 1000.
  Eigen::Vector3d mesh_mm_per_unit = Eigen::Vector3d::Constant(1000.0);
};
const char* GeometryKindName(Geometry::Kind kind);

struct Material {
  std::string name;
  Eigen::Vector4d rgba = Eigen::Vector4d(0.8, 0.8, 0.8, 1.0);
  bool has_color = false;
  std::string texture_filename;
};

struct VisualShape {
  std::string name;
  Transform T_link_shape = Transform::Identity();
  Geometry geometry;
  std::optional<Material> material;     // resolved from the robot's named materials
};

struct CollisionShape {
  std::string name;
  Transform T_link_shape = Transform::Identity();
  Geometry geometry;
};

struct Inertial {
  Transform T_link_com = Transform::Identity();
  double mass_kg = 0;
  Eigen::Matrix3d inertia_kg_mm2 = Eigen::Matrix3d::Zero();  // about the COM, in the COM frame
};

struct LinkDescription {
  std::string name;
  std::optional<Inertial> inertial;
  std::vector<VisualShape> visuals;
  std::vector<CollisionShape> collisions;
};

// Position limits in rad (revolute) or mm (prismatic); ±infinity for continuous and
// for joints without limits. velocity in rad/s or mm/s; effort as in the URDF (N·m or N).
struct JointLimits {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  double velocity = std::numeric_limits<double>::infinity();
  double effort_si = std::numeric_limits<double>::infinity();
  bool has_position_limits() const { return std::isfinite(lower) && std::isfinite(upper); }
};

// q_joint = multiplier · q_master + offset (offset in rad or mm).
struct Mimic {
  std::string master_joint;
  double multiplier = 1;
  double offset = 0;
};

struct JointDescription {
  std::string name;
  JointType type = JointType::kFixed;
  std::string parent_link, child_link;
  // The joint frame in the parent link at q = 0; the child link's frame is the joint
  // frame moved by q about (along) `axis`.
  Transform T_parent_joint = Transform::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // unit, in the joint frame
  JointLimits limits;
  std::optional<Mimic> mimic;
  double damping = 0, friction = 0;  // as in the URDF
};

// Where an element came from, for messages: "file:line: joint 'elbow'".
struct DescriptionSource {
  std::string file;
  std::map<std::string, int> link_lines, joint_lines;  // 1-based, when known
};

class RobotDescription {
 public:
  std::string name;
  // Links in tree order (root first, depth first); joints likewise (parent joint first).
  std::vector<LinkDescription> links;
  std::vector<JointDescription> joints;
  std::map<std::string, Material> materials;
  DescriptionSource source;
  // Things the reader noticed but accepted (urdfdom's warnings, normalised axes).
  std::vector<Problem> warnings;

  const std::string& root_link() const;
  const LinkDescription* FindLink(const std::string& name) const;
  const JointDescription* FindJoint(const std::string& name) const;
  // The joint whose child is `link`; nullptr for the root (or an unknown link).
  const JointDescription* ParentJoint(const std::string& link) const;
  std::vector<const JointDescription*> ChildJoints(const std::string& link) const;
  // Joints from `ancestor` down to `descendant`, in that order; nullopt when
  // `ancestor` is not on the descendant's path to the root.
  std::optional<std::vector<const JointDescription*>> PathDown(const std::string& ancestor,
                                                               const std::string& descendant) const;
  // The nearest link that has both on its subtree.
  std::string CommonAncestor(const std::string& a, const std::string& b) const;
  // The joint a mimic chain ends at (itself when it is not a mimic), with the
  // composed multiplier and offset: q = multiplier · q_master + offset.
  Mimic ResolveMimic(const JointDescription& joint) const;

  // Every structural problem at once (exit 4), each naming the element at fault:
  // duplicate names, a joint whose parent or child link is missing, a link that is
  // the child of two joints, no root or several, a cycle (links unreachable from the
  // root), non-finite origins, axis 0 0 0 or not unit, lower > upper, negative
  // velocity or effort, a mimic of a missing, fixed or mimicking-back joint,
  // non-positive geometry sizes, negative mass. Also puts links and joints in tree order.
  void Validate();

  ErrorContext Where(const std::string& element_kind, const std::string& name) const;

 private:
  void Index();
  std::map<std::string, size_t> link_index_, joint_index_, parent_joint_of_link_;
};

// The robot a D-H chain describes, rooted at `root_link`: a fixed joint
// `<prefix>mount` to link `<prefix>0` (the chain's frame 0, T_mount); for each D-H row
// i a revolute joint `<prefix>joint<i>` about z (origin Rz(offset), limits and
// velocity from the row) to link `<prefix><i>_rotor`, then a fixed joint
// `<prefix>link<i>` (Trans(z,d)·Trans(x,a)·Rot(x,α)) to link `<prefix><i>` — the D-H
// frame i itself; last a fixed joint `<prefix>tool` to link `<prefix>tool`.
// FK from `root_link` to `<prefix>tool` equals DhChain::Forward.
RobotDescription DescriptionFromDhChain(const DhChain& chain, const std::string& prefix = "",
                                        const std::string& root_link = "base");

}  // namespace vgrasp
