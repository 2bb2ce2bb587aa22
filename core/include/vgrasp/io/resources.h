// Resources compiled into vgrasp_core (everything under resources/ that is
// YAML), so the default rig and scenario work from any folder, installed or not.
//
//   Value scenario = vgrasp::LoadDocument("valve");   // file path, or embedded name
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "vgrasp/io/value.h"

namespace vgrasp {

// Text of an embedded resource by its path under resources/, e.g. "rigs/chapter2007.yaml".
std::optional<std::string> EmbeddedResource(const std::string& relative_path);
std::vector<std::string> EmbeddedResourceNames();

// Loads `spec`: the embedded resource of exactly that name if there is one
// (unless `spec` is written as a path: absolute, ./ or ../), else the YAML file
// `spec`, else the embedded `<folder>/<spec>` or `<folder>/<spec>.yaml`. Errors
// list the embedded names of that folder.
Value LoadDocument(const std::string& spec, const std::string& folder = "");
// Absolute, or starting with ./ or ../: always a file, never an embedded name.
bool IsExplicitPath(const std::string& spec);

}  // namespace vgrasp
