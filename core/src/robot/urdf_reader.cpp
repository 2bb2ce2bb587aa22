// URDF → RobotDescription through urdfdom. urdfdom never throws: it returns
// nullptr and says why through console_bridge, so its messages are captured with
// an OutputHandler and turned into our Error. Units change here only (m → mm).
#include "vgrasp/robot/urdf_reader.h"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>

#include <fstream>
#include <mutex>
#include <sstream>

#include "urdf_outline.h"

namespace vgrasp {
namespace {

// Collects what urdfdom says while it parses. console_bridge's handler is
// process-global, hence the lock around a whole parse.
class CapturingHandler : public console_bridge::OutputHandler {
 public:
  struct Message {
    console_bridge::LogLevel level;
    std::string text;
  };
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    messages.push_back({level, text});
  }
  std::vector<Message> messages;
};

std::mutex& ParserMutex() {
  static std::mutex m;
  return m;
}

Transform TransformFromUrdfPose(const urdf::Pose& pose) {
  const Eigen::Quaterniond q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  Transform T = Transform::Identity();
  T.linear() = q.norm() > 0 ? q.normalized().toRotationMatrix() : Eigen::Matrix3d::Constant(NAN);
  T.translation() << MillimetresFromMetres(pose.position.x), MillimetresFromMetres(pose.position.y),
      MillimetresFromMetres(pose.position.z);
  return T;
}

Geometry GeometryFromUrdf(const urdf::GeometrySharedPtr& g) {
  Geometry out;
  if (!g) return out;
  switch (g->type) {
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(*g);
      out.kind = Geometry::Kind::kBox;
      out.box_size_mm << MillimetresFromMetres(b.dim.x), MillimetresFromMetres(b.dim.y), MillimetresFromMetres(b.dim.z);
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(*g);
      out.kind = Geometry::Kind::kCylinder;
      out.radius_mm = MillimetresFromMetres(c.radius);
      out.length_mm = MillimetresFromMetres(c.length);
      break;
    }
    case urdf::Geometry::SPHERE:
      out.kind = Geometry::Kind::kSphere;
      out.radius_mm = MillimetresFromMetres(static_cast<const urdf::Sphere&>(*g).radius);
      break;
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(*g);
      out.kind = Geometry::Kind::kMesh;
      out.mesh_filename = m.filename;
      out.mesh_mm_per_unit << MillimetresFromMetres(m.scale.x), MillimetresFromMetres(m.scale.y),
          MillimetresFromMetres(m.scale.z);
      break;
    }
  }
  return out;
}

Material MaterialFromUrdf(const urdf::Material& m) {
  Material out;
  out.name = m.name;
  out.rgba << m.color.r, m.color.g, m.color.b, m.color.a;
  // urdfdom leaves a colourless material at 0 0 0 0 (clear()); say so.
  out.has_color = out.rgba != Eigen::Vector4d::Zero();
  if (!out.has_color) out.rgba = Material().rgba;
  out.texture_filename = m.texture_filename;
  return out;
}

LinkDescription LinkFromUrdf(const urdf::Link& l, const std::map<std::string, Material>& materials) {
  LinkDescription out;
  out.name = l.name;
  if (l.inertial) {
    Inertial in;
    in.T_link_com = TransformFromUrdfPose(l.inertial->origin);
    in.mass_kg = l.inertial->mass;
    const auto& I = *l.inertial;
    in.inertia_kg_mm2 << I.ixx, I.ixy, I.ixz, I.ixy, I.iyy, I.iyz, I.ixz, I.iyz, I.izz;
    in.inertia_kg_mm2 *= MillimetresFromMetres(MillimetresFromMetres(1.0));
    out.inertial = in;
  }
  for (const auto& v : l.visual_array) {
    if (!v) continue;
    VisualShape shape;
    shape.name = v->name;
    shape.T_link_shape = TransformFromUrdfPose(v->origin);
    shape.geometry = GeometryFromUrdf(v->geometry);
    if (v->material) {
      shape.material = MaterialFromUrdf(*v->material);
    } else if (auto it = materials.find(v->material_name); it != materials.end()) {
      shape.material = it->second;
    }
    out.visuals.push_back(shape);
  }
  for (const auto& c : l.collision_array) {
    if (!c) continue;
    out.collisions.push_back({c->name, TransformFromUrdfPose(c->origin), GeometryFromUrdf(c->geometry)});
  }
  return out;
}

JointType JointTypeFromUrdf(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE: return JointType::kRevolute;
    case urdf::Joint::CONTINUOUS: return JointType::kContinuous;
    case urdf::Joint::PRISMATIC: return JointType::kPrismatic;
    case urdf::Joint::FLOATING: return JointType::kFloating;
    case urdf::Joint::PLANAR: return JointType::kPlanar;
    default: return JointType::kFixed;  // urdfdom refuses UNKNOWN itself
  }
}

// mm for prismatic joints, rad otherwise.
double CoordinateFromUrdf(JointType type, double value) {
  return type == JointType::kPrismatic ? MillimetresFromMetres(value) : value;
}

JointDescription JointFromUrdf(const urdf::Joint& j) {
  JointDescription out;
  out.name = j.name;
  out.type = JointTypeFromUrdf(j.type);
  out.parent_link = j.parent_link_name;
  out.child_link = j.child_link_name;
  out.T_parent_joint = TransformFromUrdfPose(j.parent_to_joint_origin_transform);
  out.axis << j.axis.x, j.axis.y, j.axis.z;
  if (j.limits) {
    if (out.type == JointType::kRevolute || out.type == JointType::kPrismatic) {
      out.limits.lower = CoordinateFromUrdf(out.type, j.limits->lower);
      out.limits.upper = CoordinateFromUrdf(out.type, j.limits->upper);
    }
    out.limits.velocity = CoordinateFromUrdf(out.type, j.limits->velocity);
    out.limits.effort_si = j.limits->effort;
  }
  if (j.dynamics) {
    out.damping = j.dynamics->damping;
    out.friction = j.dynamics->friction;
  }
  if (j.mimic) out.mimic = Mimic{j.mimic->joint_name, j.mimic->multiplier, CoordinateFromUrdf(out.type, j.mimic->offset)};
  return out;
}

// The mimic multiplier relates the two joints' coordinates: mm per rad when a
// prismatic joint follows a revolute one, and so on.
void ConvertMimicMultipliers(RobotDescription& robot) {
  std::map<std::string, JointType> type_of;
  for (const auto& j : robot.joints) type_of[j.name] = j.type;
  for (auto& j : robot.joints) {
    if (!j.mimic) continue;
    auto master = type_of.find(j.mimic->master_joint);
    if (master == type_of.end()) continue;  // Validate names it
    j.mimic->multiplier = CoordinateFromUrdf(j.type, j.mimic->multiplier);
    if (master->second == JointType::kPrismatic) j.mimic->multiplier /= MillimetresFromMetres(1.0);
  }
}

RobotDescription DescriptionFromUrdf(const urdf::ModelInterface& model, const internal::UrdfOutline& outline,
                                     const std::string& source_name) {
  RobotDescription robot;
  robot.name = model.getName();
  robot.source.file = source_name;
  robot.source.link_lines = outline.link_lines;
  robot.source.joint_lines = outline.joint_lines;
  for (const auto& [name, m] : model.materials_)
    if (m) robot.materials[name] = MaterialFromUrdf(*m);
  for (const auto& [_, l] : model.links_)
    if (l) robot.links.push_back(LinkFromUrdf(*l, robot.materials));
  for (const auto& [_, j] : model.joints_)
    if (j) robot.joints.push_back(JointFromUrdf(*j));
  ConvertMimicMultipliers(robot);
  return robot;
}

std::string Capitalised(std::string s) {
  if (!s.empty() && s[0] >= 'a' && s[0] <= 'z') s[0] = static_cast<char>(s[0] - 'a' + 'A');
  return s;
}

}  // namespace

RobotDescription ReadUrdfString(const std::string& xml, const std::string& source_name, const UrdfReadLimits& limits) {
  if (xml.size() > limits.max_bytes)
    throw Error(ExitCode::kBadInput, "URDF is " + std::to_string(xml.size()) + " bytes; the limit is " +
                                         std::to_string(limits.max_bytes), {.file = source_name});
  const internal::UrdfOutline outline = internal::OutlineUrdf(xml);
  if (outline.max_depth > limits.max_depth)
    throw Error(ExitCode::kBadInput, "XML nested " + std::to_string(outline.max_depth) + " deep; the limit is " +
                                         std::to_string(limits.max_depth),
                {.file = source_name, .line = outline.deepest_line});
  CapturingHandler handler;
  urdf::ModelInterfaceSharedPtr model;
  {
    std::lock_guard<std::mutex> lock(ParserMutex());
    console_bridge::useOutputHandler(&handler);
    try {
      model = urdf::parseURDF(xml);
    } catch (const std::exception& e) {  // not documented to throw; be safe at the boundary
      handler.messages.push_back({console_bridge::CONSOLE_BRIDGE_LOG_ERROR, e.what()});
    }
    console_bridge::restorePreviousOutputHandler();
  }
  std::vector<Problem> warnings;
  ProblemList errors;
  for (const auto& m : handler.messages) {
    Problem p{Capitalised(m.text), internal::LocateMessage(m.text, outline, source_name)};
    if (m.level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR)
      errors.Add(p.message, p.where);
    else if (m.level == console_bridge::CONSOLE_BRIDGE_LOG_WARN)
      warnings.push_back(p);
  }
  if (!model) {
    if (errors.empty()) errors.Add("not a URDF robot (urdfdom gave no reason)", {.file = source_name});
    errors.ThrowIfAny(ExitCode::kBadInput);
  }
  RobotDescription robot = DescriptionFromUrdf(*model, outline, source_name);
  robot.warnings = warnings;
  robot.Validate();
  return robot;
}

RobotDescription ReadUrdfFile(const std::string& path, const UrdfReadLimits& limits) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ExitCode::kBadInput, "cannot open the URDF file", {.file = path});
  in.seekg(0, std::ios::end);
  const auto size = static_cast<size_t>(in.tellg());
  if (size > limits.max_bytes)
    throw Error(ExitCode::kBadInput, "URDF is " + std::to_string(size) + " bytes; the limit is " +
                                         std::to_string(limits.max_bytes), {.file = path});
  in.seekg(0);
  std::ostringstream text;
  text << in.rdbuf();
  return ReadUrdfString(text.str(), path, limits);
}

}  // namespace vgrasp
