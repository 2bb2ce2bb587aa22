// vgrasp robot fk FILE.urdf --from LINK --to LINK --q name=value,...: the pose of
// one link in another, T_from_to (mm), through any two links of the tree
// (docs/cli.md, "Robots"). Joint values: rad (revolute, continuous), mm (prismatic).
#include <cstdio>
#include <iostream>
#include <sstream>

#include "subcommand.h"
#include "vgrasp/io/yaml.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/robot/serial_chain.h"
#include "vgrasp/robot/urdf_reader.h"

namespace vgrasp::cli {
namespace {

struct RobotFkOptions {
  std::string file, from, to, q;
};

// "a=0.1,b=-2" → {a: 0.1, b: -2}; every name must be a joint that moves by itself.
std::map<std::string, double> ParseJointValues(const std::string& text, const RobotDescription& robot) {
  std::map<std::string, double> out;
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ',')) {
    if (item.find_first_not_of(" \t") == std::string::npos) continue;
    const size_t eq = item.find('=');
    const std::string name = item.substr(0, eq);
    double value = 0;
    bool ok = eq != std::string::npos;
    if (ok) {
      try {
        size_t used = 0;
        const std::string number = item.substr(eq + 1);
        value = std::stod(number, &used);
        ok = used == number.size() && std::isfinite(value);
      } catch (const std::exception&) {
        ok = false;
      }
    }
    if (!ok) throw Error(ExitCode::kUsage, "--q: '" + item + "' is not name=number");
    const JointDescription* j = robot.FindJoint(name);
    if (!j) throw Error(ExitCode::kUsage, "--q: robot '" + robot.name + "' has no joint '" + name + "'");
    if (!IsOneDof(j->type))
      throw Error(ExitCode::kUsage, "--q: joint '" + name + "' is " + JointTypeName(j->type) + ", it has no single value");
    if (j->mimic)
      throw Error(ExitCode::kUsage, "--q: joint '" + name + "' mimics '" + j->mimic->master_joint + "'; give '" +
                                        j->mimic->master_joint + "' instead");
    if (out.count(name)) throw Error(ExitCode::kUsage, "--q: joint '" + name + "' given twice");
    out[name] = value;
  }
  return out;
}

std::string Fmt(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9f", x);
  return buf;
}

int RunRobotFk(const RobotFkOptions& o, const Context& ctx) {
  const RobotDescription robot = ReadUrdfFile(o.file);
  for (const std::string* link : {&o.from, &o.to})
    if (!robot.FindLink(*link))
      throw Error(ExitCode::kUsage, "robot '" + robot.name + "' has no link '" + *link + "'", {.file = o.file});
  const std::map<std::string, double> q = ParseJointValues(o.q, robot);
  // Both links from their common ancestor: T_from_to = T_anc_from⁻¹ · T_anc_to.
  const std::string ancestor = robot.CommonAncestor(o.from, o.to);
  const SerialChain to_from = SerialChain::FromDescription(robot, ancestor, o.from);
  const SerialChain to_to = SerialChain::FromDescription(robot, ancestor, o.to);
  const Transform T_from_to = to_from.Forward(to_from.Gather(q)).inverse() * to_to.Forward(to_to.Gather(q));
  // The joints that moved the result, with the value used (0 unless given).
  std::map<std::string, double> used;
  for (const SerialChain* c : {&to_from, &to_to})
    for (const auto& name : c->variables()) used[name] = q.count(name) ? q.at(name) : 0.0;

  const Eigen::Quaterniond quat = QuaternionFromRotation(T_from_to.linear());
  if (ctx.json) {
    Value out = Value::Map();
    out.Set("robot", robot.name);
    out.Set("from", o.from);
    out.Set("to", o.to);
    out.Set("T_from_to", TransformToValue(T_from_to));
    out.Set("translation_mm", VectorToValue(T_from_to.translation()));
    Value qv = Value::Map();
    qv.Set("w", quat.w());
    qv.Set("x", quat.x());
    qv.Set("y", quat.y());
    qv.Set("z", quat.z());
    out.Set("quaternion", qv);
    Value joints = Value::Map();
    for (const auto& [name, value] : used) joints.Set(name, value);
    out.Set("joints", joints);
    PrintJson(out);
    return 0;
  }
  std::cout << "T_" << o.from << "_" << o.to << " (mm):\n";
  for (int r = 0; r < 4; ++r) {
    std::cout << " ";
    for (int c = 0; c < 4; ++c) std::cout << " " << Fmt(T_from_to.matrix()(r, c));
    std::cout << "\n";
  }
  std::cout << "quaternion {w, x, y, z}: " << Fmt(quat.w()) << " " << Fmt(quat.x()) << " " << Fmt(quat.y()) << " "
            << Fmt(quat.z()) << "\n";
  std::cout << "joints (" << used.size() << "):";
  for (const auto& [name, value] : used) std::cout << " " << name << "=" << value;
  std::cout << "\n";
  return 0;
}

Action SetupRobotFk(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<RobotFkOptions>();
  app.add_option("file", o->file, "URDF file")->required();
  app.add_option("--from", o->from, "Link whose frame the result is expressed in")->required();
  app.add_option("--to", o->to, "Link whose pose is computed")->required();
  app.add_option("--q", o->q,
                 "Joint values name=value,... in rad (revolute, continuous) or mm (prismatic); others are 0, "
                 "mimic joints follow their master");
  AddJsonFlag(app, ctx);
  app.footer(
      "Prints T_from_to, the pose of --to in --from (translation in mm), through their common ancestor:\n"
      "any two links of the tree. Meshes are not needed. A floating or planar joint on the way is exit 4.");
  return [o, &ctx] { return RunRobotFk(*o, ctx); };
}

VGRASP_SUBCOMMAND("robot fk", "Forward kinematics of a URDF: T_from_to (mm) for given joint values", SetupRobotFk);

}  // namespace
}  // namespace vgrasp::cli
