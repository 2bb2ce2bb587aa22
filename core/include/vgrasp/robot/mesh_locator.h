// Where a URDF's mesh file is on disk. `package://pkg/path` is looked up under each
// folder of the search path (the folder holding `pkg`, or `pkg` itself, as ROS's
// ROS_PACKAGE_PATH has it); `file://` and absolute paths are taken as they are;
// relative paths are relative to the URDF's folder. A mesh that is not found is an
// expected outcome (nullopt): kinematics never needs it.
//
//   auto stl = ResolveMeshPath("package://h1_description/meshes/pelvis.STL",
//                              "/robots/h1/urdf", PackagePathFromEnvironment());
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace vgrasp {

std::optional<std::string> ResolveMeshPath(const std::string& filename, const std::string& urdf_folder,
                                           const std::vector<std::string>& package_path);
// The folders of $ROS_PACKAGE_PATH (':'-separated), empty when unset.
std::vector<std::string> PackagePathFromEnvironment();

}  // namespace vgrasp
