#include "vgrasp/io/resources.h"

#include <filesystem>

#include "vgrasp/io/yaml.h"

namespace vgrasp {
namespace internal {
// Generated at build time from resources/ (core/CMakeLists.txt).
struct EmbeddedFile {
  const char* name;
  const char* text;
};
extern const EmbeddedFile kEmbeddedFiles[];
extern const int kEmbeddedFileCount;
}  // namespace internal

std::optional<std::string> EmbeddedResource(const std::string& relative_path) {
  for (int i = 0; i < internal::kEmbeddedFileCount; ++i)
    if (relative_path == internal::kEmbeddedFiles[i].name) return std::string(internal::kEmbeddedFiles[i].text);
  return std::nullopt;
}

std::vector<std::string> EmbeddedResourceNames() {
  std::vector<std::string> names;
  for (int i = 0; i < internal::kEmbeddedFileCount; ++i) names.push_back(internal::kEmbeddedFiles[i].name);
  return names;
}

bool IsExplicitPath(const std::string& spec) {
  return !spec.empty() && (spec[0] == '/' || spec.rfind("./", 0) == 0 || spec.rfind("../", 0) == 0);
}

Value LoadDocument(const std::string& spec, const std::string& folder) {
  std::error_code ec;
  // The exact name of an embedded resource means that resource, whatever lies in
  // the current folder: a stray rigs/chapter2007.yaml must not silently change a
  // run. A file of the same name is reached by writing it as a path (./rigs/...).
  if (!IsExplicitPath(spec))
    if (auto text = EmbeddedResource(spec)) return ParseYaml(*text, "<embedded>/" + spec);
  if (std::filesystem::is_regular_file(spec, ec)) return LoadYamlFile(spec);
  std::vector<std::string> candidates = {spec};
  if (!folder.empty()) {
    candidates.push_back(folder + "/" + spec);
    candidates.push_back(folder + "/" + spec + ".yaml");
  }
  for (const auto& name : candidates)
    if (auto text = EmbeddedResource(name)) return ParseYaml(*text, "<embedded>/" + name);
  std::string known;
  for (const auto& name : EmbeddedResourceNames())
    if (folder.empty() || name.rfind(folder + "/", 0) == 0) known += (known.empty() ? "" : ", ") + name;
  throw Error(ExitCode::kBadInput,
              "no such file, and no embedded resource of that name (embedded: " +
                  (known.empty() ? std::string("none") : known) + ")",
              {spec});
}

}  // namespace vgrasp
