// The robot tree: queries, and the structural checks every description passes
// through (whether it came from a URDF or from D-H rows).
#include "vgrasp/robot/robot_description.h"

#include <algorithm>
#include <set>

namespace vgrasp {

const char* JointTypeName(JointType type) {
  switch (type) {
    case JointType::kFixed: return "fixed";
    case JointType::kRevolute: return "revolute";
    case JointType::kContinuous: return "continuous";
    case JointType::kPrismatic: return "prismatic";
    case JointType::kFloating: return "floating";
    case JointType::kPlanar: return "planar";
  }
  return "?";
}

bool IsOneDof(JointType type) {
  return type == JointType::kRevolute || type == JointType::kContinuous || type == JointType::kPrismatic;
}

const char* GeometryKindName(Geometry::Kind kind) {
  switch (kind) {
    case Geometry::Kind::kNone: return "none";
    case Geometry::Kind::kBox: return "box";
    case Geometry::Kind::kCylinder: return "cylinder";
    case Geometry::Kind::kSphere: return "sphere";
    case Geometry::Kind::kMesh: return "mesh";
  }
  return "?";
}

namespace {

bool IsFinite(const Transform& T) { return T.matrix().allFinite(); }

// Sizes a shape needs to be drawn or collided with: all positive and finite.
std::string GeometryProblem(const Geometry& g) {
  auto positive = [](double x) { return std::isfinite(x) && x > 0; };
  switch (g.kind) {
    case Geometry::Kind::kNone: return "has no geometry";
    case Geometry::Kind::kBox:
      if (!(positive(g.box_size_mm.x()) && positive(g.box_size_mm.y()) && positive(g.box_size_mm.z())))
        return "box size must be positive";
      return "";
    case Geometry::Kind::kCylinder:
      if (!positive(g.radius_mm) || !positive(g.length_mm)) return "cylinder radius and length must be positive";
      return "";
    case Geometry::Kind::kSphere:
      if (!positive(g.radius_mm)) return "sphere radius must be positive";
      return "";
    case Geometry::Kind::kMesh:
      if (g.mesh_filename.empty()) return "mesh without a filename";
      if (!g.mesh_mm_per_unit.allFinite() || g.mesh_mm_per_unit.cwiseAbs().minCoeff() == 0) return "mesh scale must be finite and non-zero";
      return "";
  }
  return "";
}

}  // namespace

ErrorContext RobotDescription::Where(const std::string& kind, const std::string& name) const {
  ErrorContext where;
  where.file = source.file;
  where.key = kind + " '" + name + "'";
  const auto& lines = kind == "joint" ? source.joint_lines : source.link_lines;
  if (auto it = lines.find(name); it != lines.end()) where.line = it->second;
  return where;
}

void RobotDescription::Index() {
  link_index_.clear();
  joint_index_.clear();
  parent_joint_of_link_.clear();
  for (size_t i = 0; i < links.size(); ++i) link_index_[links[i].name] = i;
  for (size_t i = 0; i < joints.size(); ++i) {
    joint_index_[joints[i].name] = i;
    parent_joint_of_link_.emplace(joints[i].child_link, i);
  }
}

const std::string& RobotDescription::root_link() const {
  VGRASP_CHECK(!links.empty());
  return links.front().name;
}

const LinkDescription* RobotDescription::FindLink(const std::string& n) const {
  auto it = link_index_.find(n);
  return it == link_index_.end() ? nullptr : &links[it->second];
}

const JointDescription* RobotDescription::FindJoint(const std::string& n) const {
  auto it = joint_index_.find(n);
  return it == joint_index_.end() ? nullptr : &joints[it->second];
}

const JointDescription* RobotDescription::ParentJoint(const std::string& link) const {
  auto it = parent_joint_of_link_.find(link);
  return it == parent_joint_of_link_.end() ? nullptr : &joints[it->second];
}

std::vector<const JointDescription*> RobotDescription::ChildJoints(const std::string& link) const {
  std::vector<const JointDescription*> out;
  for (const auto& j : joints)
    if (j.parent_link == link) out.push_back(&j);
  return out;
}

std::optional<std::vector<const JointDescription*>> RobotDescription::PathDown(
    const std::string& ancestor, const std::string& descendant) const {
  if (!FindLink(ancestor) || !FindLink(descendant)) return std::nullopt;
  std::vector<const JointDescription*> up;
  std::string link = descendant;
  while (link != ancestor) {
    const JointDescription* j = ParentJoint(link);
    if (!j) return std::nullopt;
    up.push_back(j);
    link = j->parent_link;
  }
  std::reverse(up.begin(), up.end());
  return up;
}

std::string RobotDescription::CommonAncestor(const std::string& a, const std::string& b) const {
  std::set<std::string> above_a;
  for (std::string l = a;;) {
    above_a.insert(l);
    const JointDescription* j = ParentJoint(l);
    if (!j) break;
    l = j->parent_link;
  }
  for (std::string l = b;;) {
    if (above_a.count(l)) return l;
    const JointDescription* j = ParentJoint(l);
    if (!j) break;
    l = j->parent_link;
  }
  return root_link();
}

Mimic RobotDescription::ResolveMimic(const JointDescription& joint) const {
  Mimic m{joint.name, 1.0, 0.0};
  const JointDescription* j = &joint;
  // Validate() has ruled out cycles and missing masters; the bound guards a
  // description that skipped it.
  for (size_t hops = 0; j->mimic && hops <= joints.size(); ++hops) {
    const JointDescription* master = FindJoint(j->mimic->master_joint);
    VGRASP_CHECK(master != nullptr);
    // q_j = a·q_master + b, and q_joint = m.multiplier·q_j + m.offset.
    m.offset += m.multiplier * j->mimic->offset;
    m.multiplier *= j->mimic->multiplier;
    m.master_joint = master->name;
    j = master;
  }
  return m;
}

void RobotDescription::Validate() {
  ProblemList problems;
  std::map<std::string, int> link_count, joint_count;
  for (const auto& l : links) ++link_count[l.name];
  for (const auto& j : joints) ++joint_count[j.name];
  for (const auto& [n, c] : link_count)
    if (c > 1) problems.Add("link name used " + std::to_string(c) + " times", Where("link", n));
  for (const auto& [n, c] : joint_count)
    if (c > 1) problems.Add("joint name used " + std::to_string(c) + " times", Where("joint", n));
  if (links.empty()) problems.Add("the robot has no links", {.file = source.file});

  std::map<std::string, std::string> parent_joint_of;  // child link → joint
  for (auto& j : joints) {
    const ErrorContext at = Where("joint", j.name);
    if (!link_count.count(j.parent_link)) problems.Add("parent link '" + j.parent_link + "' does not exist", at);
    if (!link_count.count(j.child_link)) problems.Add("child link '" + j.child_link + "' does not exist", at);
    if (j.parent_link == j.child_link) problems.Add("joint connects link '" + j.child_link + "' to itself", at);
    auto [it, fresh] = parent_joint_of.emplace(j.child_link, j.name);
    if (!fresh)
      problems.Add("link '" + j.child_link + "' is the child of two joints ('" + it->second + "' and '" + j.name + "')", at);
    if (!IsFinite(j.T_parent_joint)) problems.Add("origin is not finite", at);
    if (j.type != JointType::kFixed && j.type != JointType::kFloating) {
      const double n = j.axis.norm();
      if (!j.axis.allFinite() || n == 0)
        problems.Add("axis must be a non-zero finite vector", at);
      else if (std::abs(n - 1) > 1e-3)
        problems.Add("axis is not a unit vector (norm " + std::to_string(n) + ")", at);
      else if (std::abs(n - 1) > 1e-9)
        warnings.push_back({"axis normalised (its norm was " + std::to_string(n) + ")", at});
      if (n > 0 && std::isfinite(n)) j.axis /= n;
    }
    const JointLimits& L = j.limits;
    if (std::isnan(L.lower) || std::isnan(L.upper) || std::isnan(L.velocity) || std::isnan(L.effort_si))
      problems.Add("limit is not a number", at);
    if (L.lower > L.upper)
      problems.Add("lower limit " + std::to_string(L.lower) + " is above upper limit " + std::to_string(L.upper), at);
    if (L.velocity < 0) problems.Add("velocity limit is negative", at);
    if (L.effort_si < 0) problems.Add("effort limit is negative", at);
    if (j.mimic) {
      const Mimic& m = *j.mimic;
      if (!std::isfinite(m.multiplier) || !std::isfinite(m.offset)) problems.Add("mimic multiplier and offset must be finite", at);
      if (!IsOneDof(j.type)) problems.Add("a " + std::string(JointTypeName(j.type)) + " joint cannot mimic", at);
      if (!joint_count.count(m.master_joint)) {
        problems.Add("mimics joint '" + m.master_joint + "', which does not exist", at);
      } else {
        for (const auto& other : joints)
          if (other.name == m.master_joint && !IsOneDof(other.type))
            problems.Add("mimics joint '" + m.master_joint + "', which is " + JointTypeName(other.type), at);
      }
    }
  }
  // Mimic chains must end at a joint that moves by itself.
  std::map<std::string, std::string> master_of;
  for (const auto& j : joints)
    if (j.mimic) master_of[j.name] = j.mimic->master_joint;
  for (const auto& [start, _] : master_of) {
    std::set<std::string> seen{start};
    for (auto it = master_of.find(start); it != master_of.end(); it = master_of.find(it->second)) {
      if (!seen.insert(it->second).second) {
        problems.Add("mimic joints form a loop through '" + it->second + "'", Where("joint", start));
        break;
      }
    }
  }
  std::vector<std::string> roots;
  for (const auto& l : links) {
    const ErrorContext at = Where("link", l.name);
    if (!parent_joint_of.count(l.name)) roots.push_back(l.name);
    if (l.inertial) {
      if (!(l.inertial->mass_kg >= 0) || !std::isfinite(l.inertial->mass_kg)) problems.Add("mass must be finite and non-negative", at);
      if (!IsFinite(l.inertial->T_link_com) || !l.inertial->inertia_kg_mm2.allFinite()) problems.Add("inertial is not finite", at);
    }
    for (const auto& v : l.visuals) {
      if (std::string p = GeometryProblem(v.geometry); !p.empty()) problems.Add("visual " + p, at);
      if (!IsFinite(v.T_link_shape)) problems.Add("visual origin is not finite", at);
    }
    for (const auto& c : l.collisions) {
      if (std::string p = GeometryProblem(c.geometry); !p.empty()) problems.Add("collision " + p, at);
      if (!IsFinite(c.T_link_shape)) problems.Add("collision origin is not finite", at);
    }
  }
  if (!links.empty() && roots.empty()) problems.Add("no root link: every link is some joint's child (a cycle)", {.file = source.file});
  if (roots.size() > 1) {
    std::string names;
    for (const auto& r : roots) names += (names.empty() ? "'" : ", '") + r + "'";
    problems.Add("several root links (" + names + "): a robot is one tree", Where("link", roots[1]));
  }
  problems.ThrowIfAny(ExitCode::kBadInput);

  // Tree order, depth first from the root; children by joint name. A link not
  // reached is on a cycle detached from the root.
  std::map<std::string, std::vector<size_t>> children;
  for (size_t i = 0; i < joints.size(); ++i) children[joints[i].parent_link].push_back(i);
  for (auto& [_, c] : children)
    std::sort(c.begin(), c.end(), [&](size_t a, size_t b) { return joints[a].name < joints[b].name; });
  std::map<std::string, size_t> link_at;
  for (size_t i = 0; i < links.size(); ++i) link_at[links[i].name] = i;
  std::vector<LinkDescription> ordered_links;
  std::vector<JointDescription> ordered_joints;
  // Iterative, so a long chain cannot exhaust the stack: (link, joint that reached it).
  std::vector<std::pair<std::string, long>> todo{{roots.front(), -1}};
  while (!todo.empty()) {
    const auto [l, via] = todo.back();
    todo.pop_back();
    if (via >= 0) ordered_joints.push_back(joints[via]);
    ordered_links.push_back(links[link_at[l]]);
    const auto& c = children[l];
    for (auto it = c.rbegin(); it != c.rend(); ++it)
      todo.emplace_back(joints[*it].child_link, static_cast<long>(*it));
  }
  if (ordered_links.size() != links.size()) {
    std::set<std::string> reached;
    for (const auto& l : ordered_links) reached.insert(l.name);
    for (const auto& l : links)
      if (!reached.count(l.name))
        problems.Add("link is on a cycle detached from root '" + roots.front() + "'", Where("link", l.name));
    problems.ThrowIfAny(ExitCode::kBadInput);
  }
  links = std::move(ordered_links);
  joints = std::move(ordered_joints);
  Index();
}

}  // namespace vgrasp
