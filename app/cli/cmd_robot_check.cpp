// vgrasp robot check FILE.urdf: what a URDF holds and what the task would miss
// (docs/cli.md, "Robots"; docs/robots.md). A bad file is exit 4 naming the element;
// a missing mesh is a warning, an error (exit 4) with --strict.
#include <filesystem>
#include <iostream>
#include <map>

#include "subcommand.h"
#include "vgrasp/robot/mesh_locator.h"
#include "vgrasp/robot/robot_survey.h"
#include "vgrasp/robot/urdf_reader.h"

namespace vgrasp::cli {
namespace {

struct RobotCheckOptions {
  std::string file;
  std::string root;
  std::vector<std::string> package_path;
  bool strict = false;
};

Value StringList(const std::vector<std::string>& items) {
  Value v = Value::List();
  for (const auto& s : items) v.Append(Value(s));
  return v;
}

Value ChainToValue(const ChainSummary& c) {
  Value v = Value::Map();
  v.Set("root", c.root);
  v.Set("tip", c.tip);
  v.Set("dof", c.dof);
  v.Set("joints", StringList(c.moving_joints));
  return v;
}

Value LimitsToValue(const JointDescription& j) {
  Value v = Value::Map();
  auto number = [](double x) { return std::isfinite(x) ? Value(x) : Value(); };
  v.Set("lower", number(j.limits.lower));
  v.Set("upper", number(j.limits.upper));
  v.Set("velocity", number(j.limits.velocity));
  v.Set("effort", number(j.limits.effort_si));
  return v;
}

Value SurveyToValue(const RobotDescription& robot, const RobotSurvey& s) {
  Value out = Value::Map();
  out.Set("robot", robot.name);
  out.Set("file", robot.source.file);
  out.Set("root", s.root);
  Value links = Value::List();
  for (const auto& l : robot.links) {
    Value v = Value::Map();
    v.Set("name", l.name);
    const JointDescription* parent = robot.ParentJoint(l.name);
    v.Set("parent_joint", parent ? Value(parent->name) : Value());
    v.Set("visuals", static_cast<int>(l.visuals.size()));
    v.Set("collisions", static_cast<int>(l.collisions.size()));
    v.Set("mass_kg", l.inertial ? Value(l.inertial->mass_kg) : Value());
    links.Append(v);
  }
  out.Set("links", links);
  Value joints = Value::List();
  for (const auto& j : robot.joints) {
    Value v = Value::Map();
    v.Set("name", j.name);
    v.Set("type", JointTypeName(j.type));
    v.Set("parent", j.parent_link);
    v.Set("child", j.child_link);
    if (IsOneDof(j.type)) v.Set("limits", LimitsToValue(j));
    if (j.mimic) v.Set("mimic", j.mimic->master_joint);
    joints.Append(v);
  }
  out.Set("joints", joints);
  Value chains = Value::List(), limbs = Value::List();
  for (const auto& c : s.chains) chains.Append(ChainToValue(c));
  for (const auto& l : s.limbs) {
    Value v = ChainToValue(l);
    v.Set("role", LimbRoleName(l.role));
    limbs.Append(v);
  }
  out.Set("chains", chains);
  out.Set("limbs", limbs);
  out.Set("camera_frames", StringList(s.camera_frames));
  Value meshes = Value::List();
  for (const auto& m : s.meshes) {
    Value v = Value::Map();
    v.Set("link", m.link);
    v.Set("filename", m.filename);
    v.Set("resolved", m.resolved ? Value(*m.resolved) : Value());
    meshes.Append(v);
  }
  out.Set("meshes", meshes);
  Value findings = Value::List();
  for (const auto& f : s.findings) {
    Value v = Value::Map();
    v.Set("topic", f.topic);
    v.Set("message", f.problem.message);
    v.Set("element", f.problem.where.key);
    v.Set("line", f.problem.where.line);
    findings.Append(v);
  }
  out.Set("findings", findings);
  return out;
}

// The tree, one link per line, indented by depth, with the joint that holds it.
void PrintTree(const RobotDescription& robot) {
  std::map<std::string, int> depth{{robot.root_link(), 0}};
  std::cout << "tree:\n  " << robot.root_link() << "\n";
  for (const auto& j : robot.joints) {  // tree order: depth first
    depth[j.child_link] = depth[j.parent_link] + 1;
    std::cout << std::string(2 + 2 * depth[j.child_link], ' ') << j.child_link << "  ← " << j.name << " ("
              << JointTypeName(j.type) << (j.mimic ? ", mimics " + j.mimic->master_joint : std::string()) << ")\n";
  }
}

void PrintSurvey(const RobotDescription& robot, const RobotSurvey& s) {
  std::map<std::string, int> by_type;
  for (const auto& j : robot.joints) ++by_type[JointTypeName(j.type)];
  std::cout << "robot '" << robot.name << "' (" << robot.source.file << "): " << robot.links.size() << " links, "
            << robot.joints.size() << " joints (";
  bool first = true;
  for (const auto& [type, n] : by_type) {
    std::cout << (first ? "" : ", ") << n << " " << type;
    first = false;
  }
  std::cout << "), root '" << robot.root_link() << "'\n";
  PrintTree(robot);
  auto joints_of = [](const ChainSummary& c) {
    std::string out;
    for (const auto& j : c.moving_joints) out += (out.empty() ? "" : ", ") + j;
    return out;
  };
  std::cout << "chains from '" << s.root << "':\n";
  for (const auto& c : s.chains)
    std::cout << "  " << c.root << " → " << c.tip << ": " << c.dof << (c.dof == 1 ? " joint" : " joints") << (c.dof ? " (" + joints_of(c) + ")" : "") << "\n";
  std::cout << "limbs:\n";
  for (const auto& l : s.limbs)
    std::cout << "  " << LimbRoleName(l.role) << " " << l.root << " → " << l.tip << ": " << l.dof << (l.dof == 1 ? " joint\n" : " joints\n");
  std::cout << "camera frames: " << (s.camera_frames.empty() ? "none" : joints_of({"", "", s.camera_frames, 0})) << "\n";
  std::cout << "meshes: " << s.meshes.size() << " referenced, " << s.missing_meshes() << " not found\n";
  for (const auto& f : s.findings) std::cout << "warning: [" << f.topic << "] " << f.problem.ToString() << "\n";
}

int RunRobotCheck(const RobotCheckOptions& o, const Context& ctx) {
  const RobotDescription robot = ReadUrdfFile(o.file);
  SurveyOptions so;
  so.root = o.root;
  so.urdf_folder = std::filesystem::path(o.file).parent_path().string();
  so.package_path = o.package_path;
  for (const auto& p : PackagePathFromEnvironment()) so.package_path.push_back(p);
  const RobotSurvey survey = SurveyRobot(robot, so);
  if (ctx.json)
    PrintJson(SurveyToValue(robot, survey));
  else
    PrintSurvey(robot, survey);
  if (o.strict && survey.missing_meshes() > 0) {
    ProblemList missing;
    for (const auto& f : survey.findings)
      if (f.topic == "mesh") missing.Add(f.problem.message + " (--strict)", f.problem.where);
    missing.ThrowIfAny(ExitCode::kBadInput);
  }
  return 0;
}

Action SetupRobotCheck(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<RobotCheckOptions>();
  app.add_option("file", o->file, "URDF file")->required();
  app.add_option("--root", o->root, "Link the listed chains start from (default: the URDF's root)");
  app.add_option("--package-path", o->package_path,
                 "Folder holding ROS packages, for package:// meshes (repeatable; $ROS_PACKAGE_PATH is searched too)");
  app.add_flag("--strict", o->strict, "A mesh that cannot be found is an error (exit 4), not a warning");
  AddJsonFlag(app, ctx);
  app.footer(
      "Reads the URDF with urdfdom and checks what urdfdom lets through (detached cycles, a link with two\n"
      "parents, lower > upper, zero or non-unit axes, mimics of missing joints). Lists links, joints, the\n"
      "tree, the chain from --root to each leaf, the limbs and their roles, camera frames, and what the\n"
      "task needs and the robot lacks. Exit 4 names the element at fault. See docs/robots.md.");
  return [o, &ctx] { return RunRobotCheck(*o, ctx); };
}

VGRASP_SUBCOMMAND("robot check", "Check a URDF: links, joints, chains, what the task would miss", SetupRobotCheck);

}  // namespace
}  // namespace vgrasp::cli
