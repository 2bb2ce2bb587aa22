// Reading a URDF into a RobotDescription. The XML is parsed by urdfdom (Debian's
// liburdfdom); metres become millimetres here and nowhere else. Everything urdfdom
// accepts but a robot cannot be (see RobotDescription::Validate) is rejected too,
// each problem naming the element at fault and its line: Error with exit code 4.
//
//   RobotDescription g1 = ReadUrdfFile("tests/data/urdf/unitree/g1_29dof.urdf");
//   // g1.root_link() == "pelvis"
#pragma once

#include <cstddef>
#include <string>

#include "vgrasp/robot/robot_description.h"

namespace vgrasp {

// Bounds on what is handed to the XML parser: TinyXML recurses per nesting level
// and overflows the stack on a file nested tens of thousands deep.
struct UrdfReadLimits {
  size_t max_bytes = 64u << 20;  // 64 MiB: the largest vendor URDFs are ~1 MiB
  int max_depth = 256;           // URDF nests 5 levels; xacro leftovers a few more
};

RobotDescription ReadUrdfFile(const std::string& path, const UrdfReadLimits& limits = {});
// `source_name` is the file name used in messages.
RobotDescription ReadUrdfString(const std::string& xml, const std::string& source_name,
                                const UrdfReadLimits& limits = {});

// The one metre → millimetre conversion of lengths entering from a URDF.
constexpr double MillimetresFromMetres(double metres) { return metres * 1000.0; }

}  // namespace vgrasp
