// The checks behind `vgrasp robot check`: chains, limbs and their roles by the
// words vendors use in link and joint names, suspicious limits, meshes on disk.
#include "vgrasp/robot/robot_survey.h"

#include <algorithm>
#include <cctype>
#include <set>

#include "vgrasp/robot/mesh_locator.h"

namespace vgrasp {

const char* LimbRoleName(LimbSummary::Role role) {
  switch (role) {
    case LimbSummary::Role::kOther: return "other";
    case LimbSummary::Role::kArm: return "arm";
    case LimbSummary::Role::kLeg: return "leg";
    case LimbSummary::Role::kHead: return "head";
    case LimbSummary::Role::kGripper: return "gripper";
  }
  return "?";
}

int RobotSurvey::missing_meshes() const {
  return static_cast<int>(std::count_if(meshes.begin(), meshes.end(), [](const MeshReference& m) { return !m.resolved; }));
}

namespace {

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool NameHasAny(const std::string& name, std::initializer_list<const char*> words) {
  const std::string n = Lower(name);
  for (const char* w : words)
    if (n.find(w) != std::string::npos) return true;
  return false;
}

ChainSummary Summarise(const RobotDescription& robot, const std::string& root, const std::string& tip) {
  ChainSummary c{root, tip, {}, 0};
  const auto path = robot.PathDown(root, tip);  // held: a range-for over *temporary dangles
  for (const JointDescription* j : *path) {
    if (!IsOneDof(j->type)) continue;
    c.moving_joints.push_back(j->name);
    if (!j->mimic) ++c.dof;
  }
  return c;
}

// The role a limb plays, from the words in its links' and joints' names.
LimbSummary::Role RoleOf(const RobotDescription& robot, const ChainSummary& limb) {
  std::string names = limb.tip;
  const auto path = robot.PathDown(limb.root, limb.tip);
  for (const JointDescription* j : *path) names += " " + j->name + " " + j->child_link;
  // Fingers first: a finger's names often carry its hand's ("L_hand_thumb").
  if (NameHasAny(names, {"finger", "gripper", "thumb", "index", "middle", "ring", "pinky"}))
    return LimbSummary::Role::kGripper;
  if (NameHasAny(names, {"shoulder", "elbow", "wrist", "arm", "hand"})) return LimbSummary::Role::kArm;
  if (NameHasAny(names, {"hip", "knee", "ankle", "leg", "foot"})) return LimbSummary::Role::kLeg;
  if (NameHasAny(names, {"neck", "head"})) return LimbSummary::Role::kHead;
  return LimbSummary::Role::kOther;
}

void CheckLimits(const RobotDescription& robot, std::vector<Finding>& findings) {
  for (const auto& j : robot.joints) {
    if (!IsOneDof(j.type)) continue;
    auto add = [&](const std::string& m) { findings.push_back({"limits", {m, robot.Where("joint", j.name)}}); };
    const JointLimits& L = j.limits;
    if (j.type != JointType::kContinuous && L.lower == L.upper) add("lower = upper: the joint cannot move");
    if (j.type == JointType::kRevolute && L.upper - L.lower > 2 * M_PI + 1e-6)
      add("range " + std::to_string(L.upper - L.lower) + " rad is more than a turn: continuous, or degrees written as radians?");
    if (j.type == JointType::kPrismatic && L.upper - L.lower > 10000)
      add("range of more than 10 m: millimetres written as metres?");
    if (L.velocity == 0 && !j.mimic) add("velocity limit 0: the joint cannot be driven");
    if (L.effort_si == 0 && !j.mimic) add("effort limit 0: the joint cannot be driven");
  }
}

void CheckMeshes(const RobotDescription& robot, const SurveyOptions& o, RobotSurvey& s) {
  for (const auto& l : robot.links) {
    auto look = [&](const Geometry& g, bool visual) {
      if (g.kind != Geometry::Kind::kMesh) return;
      MeshReference m{l.name, g.mesh_filename, visual, ResolveMeshPath(g.mesh_filename, o.urdf_folder, o.package_path)};
      if (!m.resolved)
        s.findings.push_back({"mesh", {std::string(visual ? "visual" : "collision") + " mesh '" + g.mesh_filename +
                                           "' not found (package path: --package-path, ROS_PACKAGE_PATH)",
                                       robot.Where("link", l.name)}});
      s.meshes.push_back(m);
    };
    for (const auto& v : l.visuals) look(v.geometry, true);
    for (const auto& c : l.collisions) look(c.geometry, false);
  }
}

void CheckTaskNeeds(const RobotDescription& robot, const SurveyOptions& o, RobotSurvey& s) {
  int arms = 0;
  for (const auto& limb : s.limbs) {
    if (limb.role != LimbSummary::Role::kArm) continue;
    ++arms;
    if (limb.dof < o.arm_joints_needed)
      s.findings.push_back({"arm", {"arm '" + limb.root + "' → '" + limb.tip + "' has " + std::to_string(limb.dof) +
                                        " joints; the alignment stages need ≥ " + std::to_string(o.arm_joints_needed),
                                    robot.Where("link", limb.tip)}});
  }
  if (arms == 0)
    s.findings.push_back({"arm", {"no arm (a limb whose links or joints are named shoulder/elbow/wrist/arm/hand)",
                                  {.file = robot.source.file}}});
  const bool has_neck = std::any_of(s.limbs.begin(), s.limbs.end(), [](const LimbSummary& l) { return l.role == LimbSummary::Role::kHead; });
  if (!has_neck)
    s.findings.push_back({"head", {"no neck joints (a moving limb named neck/head): the search stage turns the head",
                                   {.file = robot.source.file}}});
  if (s.camera_frames.empty()) {
    s.findings.push_back({"camera", {"no camera frame (a link named camera/optical_frame)", {.file = robot.source.file}}});
  } else if (std::none_of(s.camera_frames.begin(), s.camera_frames.end(),
                          [](const std::string& n) { return NameHasAny(n, {"optical"}); })) {
    s.findings.push_back({"camera", {"camera link '" + s.camera_frames.front() +
                                         "' has no optical frame (REP 103: '<camera>_optical_frame', z forward, x right, y down)",
                                     robot.Where("link", s.camera_frames.front())}});
  }
}

}  // namespace

RobotSurvey SurveyRobot(const RobotDescription& robot, const SurveyOptions& o) {
  RobotSurvey s;
  s.root = o.root.empty() ? robot.root_link() : o.root;
  if (!robot.FindLink(s.root))
    throw Error(ExitCode::kBadInput, "no link '" + s.root + "' to start the chains from", {.file = robot.source.file});
  std::set<std::string> in_subtree{s.root};
  for (const auto& j : robot.joints)  // tree order: a parent is seen before its children
    if (in_subtree.count(j.parent_link)) in_subtree.insert(j.child_link);
  for (const auto& l : robot.links) {
    if (!in_subtree.count(l.name)) continue;
    if (NameHasAny(l.name, {"camera", "optical", "d435", "realsense", "zed", "_cam", "cam_"})) s.camera_frames.push_back(l.name);
    const size_t children = robot.ChildJoints(l.name).size();
    if (children == 0) s.chains.push_back(Summarise(robot, s.root, l.name));
    // A limb runs between branching links (or the root, or a leaf): up from a leaf
    // or a branching link to the next branching link above it.
    if (l.name == s.root || children == 1) continue;
    std::string base = l.name;
    while (base != s.root) {
      base = robot.ParentJoint(base)->parent_link;
      if (robot.ChildJoints(base).size() > 1) break;
    }
    LimbSummary limb;
    static_cast<ChainSummary&>(limb) = Summarise(robot, base, l.name);
    if (limb.dof == 0) continue;
    limb.role = RoleOf(robot, limb);
    s.limbs.push_back(limb);
  }
  for (const auto& w : robot.warnings) s.findings.push_back({"parser", w});
  CheckTaskNeeds(robot, o, s);
  CheckLimits(robot, s.findings);
  CheckMeshes(robot, o, s);
  return s;
}

}  // namespace vgrasp
