// Where things are in a URDF's text, for messages and for bounding the parser:
// the line of each top-level <link>/<joint> by name and the deepest nesting. A
// scan of tags only (comments, CDATA, declarations skipped) — the XML itself is
// parsed by urdfdom.
#pragma once

#include <map>
#include <string>

#include "vgrasp/error.h"

namespace vgrasp::internal {

struct UrdfOutline {
  std::map<std::string, int> link_lines, joint_lines;  // name → 1-based line
  int max_depth = 0;
  int deepest_line = -1;
};

UrdfOutline OutlineUrdf(const std::string& xml);

// The element a urdfdom message names ("joint [elbow]", "link 'a'"), located in
// the file; just the file when it names none we know.
ErrorContext LocateMessage(const std::string& message, const UrdfOutline& outline, const std::string& file);

}  // namespace vgrasp::internal
