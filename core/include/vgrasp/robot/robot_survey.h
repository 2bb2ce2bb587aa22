// vgrasp::SurveyRobot — what `vgrasp robot check` reports about a description: the
// serial chains from a root to each leaf, the limbs (from the last branching link
// to a leaf) and which look like arms, head or cameras, and findings: what the task
// needs and the robot lacks ("arm has 4 joints; the alignment stages need ≥ 6", "no
// camera frame"), limits that look wrong, meshes that cannot be found. Findings are
// advice, not errors (the description is valid); only a caller decides that a
// missing mesh is fatal (--strict).
//
//   RobotSurvey s = SurveyRobot(robot, {.urdf_folder = "robots/h1/urdf"});
//   for (const Finding& f : s.findings) std::cout << f.problem.ToString() << "\n";
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "vgrasp/error.h"
#include "vgrasp/robot/robot_description.h"

namespace vgrasp {

struct SurveyOptions {
  std::string root;                       // chains start here; "" = the robot's root
  std::string urdf_folder;                // relative mesh paths start here
  std::vector<std::string> package_path;  // folders for package:// meshes
  int arm_joints_needed = 6;              // the alignment stages servo a full 6-D pose
};

struct ChainSummary {
  std::string root, tip;
  std::vector<std::string> moving_joints;  // revolute/continuous/prismatic, mimics included
  int dof = 0;                             // independent coordinates (mimics not counted)
};

struct LimbSummary : ChainSummary {
  enum class Role { kOther, kArm, kLeg, kHead, kGripper };
  Role role = Role::kOther;
};
const char* LimbRoleName(LimbSummary::Role role);

struct MeshReference {
  std::string link, filename;
  bool visual = true;                     // else collision
  std::optional<std::string> resolved;    // nullopt: not found
};

struct Finding {
  // "arm", "head", "camera", "limits", "mesh", "parser": what part of the check it is.
  std::string topic;
  Problem problem;
};

struct RobotSurvey {
  std::string root;
  std::vector<ChainSummary> chains;       // root → each leaf of its subtree
  std::vector<LimbSummary> limbs;         // with at least one moving joint
  std::vector<std::string> camera_frames; // links named like cameras
  std::vector<MeshReference> meshes;
  std::vector<Finding> findings;
  int missing_meshes() const;
};

// Throws Error(kBadInput) when options.root is not a link of the robot.
RobotSurvey SurveyRobot(const RobotDescription& robot, const SurveyOptions& options = {});

}  // namespace vgrasp
