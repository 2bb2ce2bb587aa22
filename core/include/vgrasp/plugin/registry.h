// vgrasp::Registry — finds plugin libraries, checks them, and creates
// components by (kind, name, parameters).
//
// Search order: each --plugin-path folder given to AddSearchPath, then each folder
// in $VGRASP_PLUGIN_PATH (':'-separated), then the install's plugin folder
// (<exe>/../lib/vgrasp/plugins). Every problem found while loading (a library that
// fails to load, ABI mismatch, duplicate component names) is collected and
// thrown together as one Error(kPlugin).
//
//   Registry& reg = Registry::Default();   // loads on first use
//   auto cam = reg.Create<CameraModel>("radial2", params);
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "vgrasp/error.h"
#include "vgrasp/plugin/plugin.h"

namespace vgrasp {

struct PluginInfo {
  std::string name, version, description, file;
  uint32_t abi_version = 0;
};

struct ComponentInfo {
  std::string kind, name, description;
  const ParamSchema* schema = nullptr;
  const PluginInfo* plugin = nullptr;
};

class Registry {
 public:
  Registry();
  ~Registry();
  Registry(const Registry&) = delete;
  Registry& operator=(const Registry&) = delete;

  // The process-wide registry used by the CLI and the engine.
  static Registry& Default();

  // Search paths are scanned by Load(); call before the first Load().
  void AddSearchPath(const std::string& dir);
  // Default folders: $VGRASP_PLUGIN_PATH and the install folder.
  void AddDefaultSearchPaths();
  const std::vector<std::string>& search_paths() const;

  // Loads every plugin in the search paths (once). Throws Error(kPlugin) listing all
  // problems. A missing folder is not a problem; an unreadable library is, and so
  // is a plugin file or folder that every user may write (refused). A file not
  // named like a plugin (<name>.so, no "lib" prefix) or without the entry symbol
  // (read from its ELF symbol table, before dlopen runs any of its code) is
  // skipped with a warning. Relative folders in $VGRASP_PLUGIN_PATH are ignored
  // with a warning (never the current folder by accident).
  void Load();
  // What was skipped or ignored, one line each (the CLI prints them on stderr).
  const std::vector<std::string>& warnings() const;
  // Load one library file explicitly (also used by tests).
  void LoadFile(const std::string& path);

  const std::vector<PluginInfo>& plugins() const;
  std::vector<ComponentInfo> Components(const std::string& kind = "") const;
  const ComponentInfo* Find(const std::string& kind, const std::string& name) const;

  // Validates params against the schema and calls the factory. Errors:
  // unknown component (lists the available ones of that kind), bad parameters,
  // factory threw (kind, name and message) — all Error(kPlugin or kConfig).
  std::unique_ptr<Component> CreateComponent(const std::string& kind, const std::string& name,
                                             const Value& params = Value::Map()) const;

  template <typename Interface>
  std::unique_ptr<Interface> Create(const std::string& name,
                                    const Value& params = Value::Map()) const {
    std::unique_ptr<Component> c = CreateComponent(Interface::kKind, name, params);
    auto* typed = dynamic_cast<Interface*>(c.get());
    if (!typed) ThrowWrongInterface(Interface::kKind, name);
    c.release();
    return std::unique_ptr<Interface>(typed);
  }

 private:
  [[noreturn]] void ThrowWrongInterface(const std::string& kind, const std::string& name) const;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Whether a file name follows the plugin naming rule: <name>.so, no "lib" prefix.
bool IsPluginFileName(const std::string& file_name);

// Folder holding this process's executable (for locating plugins and resources).
std::string ExecutableDir();
// resources/ of the build tree or share/vgrasp of an install, whichever exists.
std::string ResourceDir();

}  // namespace vgrasp
