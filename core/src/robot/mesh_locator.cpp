#include "vgrasp/robot/mesh_locator.h"

#include <cstdlib>
#include <filesystem>

namespace vgrasp {
namespace {

namespace fs = std::filesystem;

std::optional<std::string> IfFile(const fs::path& p) {
  std::error_code ec;
  if (fs::is_regular_file(p, ec)) return p.lexically_normal().string();
  return std::nullopt;
}

bool StartsWith(const std::string& s, const std::string& prefix) { return s.compare(0, prefix.size(), prefix) == 0; }

}  // namespace

std::optional<std::string> ResolveMeshPath(const std::string& filename, const std::string& urdf_folder,
                                           const std::vector<std::string>& package_path) {
  if (StartsWith(filename, "package://")) {
    const std::string rest = filename.substr(10);
    const size_t slash = rest.find('/');
    if (slash == std::string::npos) return std::nullopt;
    const std::string package = rest.substr(0, slash), inside = rest.substr(slash + 1);
    for (const std::string& folder : package_path) {
      if (folder.empty()) continue;
      if (auto p = IfFile(fs::path(folder) / package / inside)) return p;
      fs::path f = fs::path(folder).lexically_normal();
      if (f.filename().empty()) f = f.parent_path();  // "…/pkg/"
      if (f.filename() == package)
        if (auto p = IfFile(f / inside)) return p;
    }
    return std::nullopt;
  }
  if (StartsWith(filename, "file://")) return IfFile(filename.substr(7));
  const fs::path p(filename);
  if (p.is_absolute()) return IfFile(p);
  return IfFile(fs::path(urdf_folder.empty() ? "." : urdf_folder) / p);
}

std::vector<std::string> PackagePathFromEnvironment() {
  std::vector<std::string> out;
  const char* env = std::getenv("ROS_PACKAGE_PATH");
  if (!env) return out;
  std::string s(env);
  size_t start = 0;
  while (start <= s.size()) {
    const size_t end = std::min(s.find(':', start), s.size());
    if (end > start) out.push_back(s.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

}  // namespace vgrasp
