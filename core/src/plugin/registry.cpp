#include "vgrasp/plugin/registry.h"

#include <dlfcn.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <map>
#include <mutex>

#include "elf_symbols.h"

namespace fs = std::filesystem;

namespace vgrasp {

struct Registry::Impl {
  std::vector<std::string> search_paths;
  bool loaded = false;
  std::mutex mutex;
  std::deque<PluginInfo> plugin_store;  // stable addresses for ComponentInfo::plugin
  std::vector<PluginInfo> plugins;
  struct Entry {
    const ComponentDescriptor* descriptor;
    const PluginInfo* plugin;
  };
  std::map<std::pair<std::string, std::string>, Entry> components;
  std::vector<std::string> loaded_files;  // canonical paths
  std::vector<std::string> warnings;
};

Registry::Registry() : impl_(std::make_unique<Impl>()) {}
// Libraries stay loaded for the life of the process: components created from
// them may outlive the registry, and unloading code they point into would crash.
Registry::~Registry() = default;

Registry& Registry::Default() {
  static Registry registry;
  return registry;
}

void Registry::AddSearchPath(const std::string& dir) {
  if (std::find(impl_->search_paths.begin(), impl_->search_paths.end(), dir) ==
      impl_->search_paths.end())
    impl_->search_paths.push_back(dir);
}

std::string ExecutableDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : exe.parent_path().string();
}

std::string ResourceDir() {
  if (const char* env = std::getenv("VGRASP_RESOURCE_DIR")) return env;
  const fs::path exe_dir = ExecutableDir();
  for (const fs::path& candidate : {exe_dir / "../share/vgrasp", exe_dir / "../resources",
                                    fs::path(VGRASP_SOURCE_RESOURCE_DIR)}) {
    std::error_code ec;
    if (fs::is_directory(candidate / "rigs", ec)) return fs::weakly_canonical(candidate).string();
  }
  return VGRASP_SOURCE_RESOURCE_DIR;
}

void Registry::AddDefaultSearchPaths() {
  if (const char* env = std::getenv("VGRASP_PLUGIN_PATH")) {
    std::string paths = env;
    size_t start = 0;
    while (start <= paths.size()) {
      const size_t end = std::min(paths.find(':', start), paths.size());
      const std::string dir = paths.substr(start, end - start);
      // An environment variable is ambient: a relative entry ("." or "") would
      // load code from whatever folder the user happens to be in.
      if (!dir.empty() && fs::path(dir).is_absolute()) AddSearchPath(dir);
      else if (end > start)
        impl_->warnings.push_back("VGRASP_PLUGIN_PATH: ignoring the relative folder '" + dir +
                                  "' (give plugin folders as absolute paths)");
      start = end + 1;
    }
  }
  AddSearchPath((fs::path(ExecutableDir()) / ".." / VGRASP_PLUGIN_RELATIVE_DIR).lexically_normal().string());
}

const std::vector<std::string>& Registry::search_paths() const { return impl_->search_paths; }

const std::vector<std::string>& Registry::warnings() const { return impl_->warnings; }

namespace {

// Loads one file; on success fills `plugin` and returns the descriptor.
const VgraspPluginDescriptor* OpenPlugin(const std::string& path, ProblemList& problems) {
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* err = dlerror();
    problems.Add(std::string("cannot load plugin library: ") + (err ? err : "unknown error"), {path});
    return nullptr;
  }
  using Entry = const VgraspPluginDescriptor* (*)();
  auto entry = reinterpret_cast<Entry>(dlsym(handle, VGRASP_PLUGIN_ENTRY_SYMBOL));
  if (!entry) {
    problems.Add(std::string("not a vgrasp plugin: no '") + VGRASP_PLUGIN_ENTRY_SYMBOL +
                     "' symbol (use the VGRASP_PLUGIN macro)",
                 {path});
    return nullptr;
  }
  const VgraspPluginDescriptor* d = entry();
  if (!d) {
    problems.Add("plugin entry point returned no descriptor", {path});
    return nullptr;
  }
  if (d->abi_version != VGRASP_PLUGIN_ABI_VERSION) {
    problems.Add("plugin ABI version " + std::to_string(d->abi_version) +
                     " does not match this vgrasp's ABI version " +
                     std::to_string(VGRASP_PLUGIN_ABI_VERSION) + "; rebuild the plugin against this SDK",
                 {path});
    return nullptr;
  }
  return d;
}

// Code that anyone on the machine may replace must not run in a robot's process.
bool WorldWritable(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && (st.st_mode & S_IWOTH) != 0;
}

}  // namespace

bool IsPluginFileName(const std::string& file_name) {
  // vgrasp_add_plugin() names a plugin <name>.so, without the "lib" prefix that
  // every ordinary shared library has.
  return file_name.size() > 3 && file_name.compare(file_name.size() - 3, 3, ".so") == 0 &&
         file_name.rfind("lib", 0) != 0 && file_name[0] != '.';
}

void Registry::LoadFile(const std::string& path) {
  ProblemList problems;
  std::error_code ec;
  const std::string canonical = fs::weakly_canonical(path, ec).string();
  std::lock_guard<std::mutex> lock(impl_->mutex);
  if (std::find(impl_->loaded_files.begin(), impl_->loaded_files.end(), canonical) !=
      impl_->loaded_files.end())
    return;  // the same file reached through two search paths
  const VgraspPluginDescriptor* d = OpenPlugin(path, problems);
  if (d) {
    impl_->loaded_files.push_back(canonical);
    impl_->plugin_store.push_back(
        {d->name ? d->name : "", d->version ? d->version : "", d->description ? d->description : "",
         canonical, d->abi_version});
    const PluginInfo* info = &impl_->plugin_store.back();
    impl_->plugins.push_back(*info);
    if (d->components) {
      for (const ComponentDescriptor& c : *d->components) {
        const auto key = std::make_pair(c.kind, c.name);
        const auto& kinds = AllComponentKinds();
        if (std::find(kinds.begin(), kinds.end(), c.kind) == kinds.end()) {
          problems.Add("component '" + c.name + "' has unknown kind '" + c.kind + "'", {canonical});
          continue;
        }
        auto it = impl_->components.find(key);
        if (it != impl_->components.end()) {
          problems.Add("duplicate component " + c.kind + "/" + c.name + ": provided by both " +
                           it->second.plugin->file + " and " + canonical,
                       {canonical});
          continue;
        }
        impl_->components[key] = {&c, info};
      }
    }
  }
  problems.ThrowIfAny(ExitCode::kPlugin);
}

void Registry::Load() {
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    if (impl_->loaded) return;
    impl_->loaded = true;
  }
  ProblemList problems;
  for (const std::string& dir : impl_->search_paths) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    if (WorldWritable(dir)) {
      problems.Add("plugin folder is writable by every user; refusing to load plugins from it "
                   "(chmod o-w)", {dir});
      continue;
    }
    std::vector<std::string> files;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
      if (entry.path().extension() != ".so") continue;
      if (!IsPluginFileName(entry.path().filename().string())) {
        impl_->warnings.push_back(entry.path().string() +
                                  ": skipped: not named like a vgrasp plugin (<name>.so, no 'lib' prefix)");
        continue;
      }
      files.push_back(entry.path().string());
    }
    std::sort(files.begin(), files.end());  // deterministic duplicate reports
    for (const auto& file : files) {
      if (WorldWritable(file)) {
        problems.Add("plugin file is writable by every user; refusing to load it (chmod o-w)", {file});
        continue;
      }
      // Look before loading: dlopen runs a library's constructors, so a stray
      // library that is not a plugin is skipped without ever being opened.
      std::string why;
      const internal::ElfSymbolCheck elf =
          internal::ElfExportsSymbol(file, VGRASP_PLUGIN_ENTRY_SYMBOL, &why);
      if (elf != internal::ElfSymbolCheck::kExported) {
        impl_->warnings.push_back(file + ": skipped: not a vgrasp plugin (" +
                                  (elf == internal::ElfSymbolCheck::kNotElf
                                       ? why
                                       : std::string("no '") + VGRASP_PLUGIN_ENTRY_SYMBOL + "' symbol") +
                                  ")");
        continue;
      }
      try {
        LoadFile(file);
      } catch (const Error& e) {
        for (const auto& p : e.problems()) problems.Add(p.message, p.where);
      }
    }
  }
  problems.ThrowIfAny(ExitCode::kPlugin);
}

const std::vector<PluginInfo>& Registry::plugins() const { return impl_->plugins; }

std::vector<ComponentInfo> Registry::Components(const std::string& kind) const {
  std::vector<ComponentInfo> out;
  for (const auto& [key, entry] : impl_->components)
    if (kind.empty() || key.first == kind)
      out.push_back({key.first, key.second, entry.descriptor->description, &entry.descriptor->schema,
                     entry.plugin});
  return out;
}

const ComponentInfo* Registry::Find(const std::string& kind, const std::string& name) const {
  thread_local ComponentInfo info;
  auto it = impl_->components.find({kind, name});
  if (it == impl_->components.end()) return nullptr;
  info = {kind, name, it->second.descriptor->description, &it->second.descriptor->schema,
          it->second.plugin};
  return &info;
}

std::unique_ptr<Component> Registry::CreateComponent(const std::string& kind,
                                                     const std::string& name,
                                                     const Value& params) const {
  auto it = impl_->components.find({kind, name});
  if (it == impl_->components.end()) {
    std::string available;
    for (const auto& [key, entry] : impl_->components)
      if (key.first == kind) available += (available.empty() ? "" : ", ") + key.second;
    if (available.empty()) available = "none (is the plugin path right? see `vgrasp plugins`)";
    ErrorContext where = params.where();
    throw Error(ExitCode::kPlugin,
                "unknown " + kind + " '" + name + "'; available: " + available, where);
  }
  const ComponentDescriptor& d = *it->second.descriptor;
  const Value validated = d.schema.Validate(params, kind + "/" + name);
  std::unique_ptr<Component> component;
  try {
    component = d.factory(validated);
  } catch (const Error& e) {
    // Configuration problems found by the factory keep their own code and location.
    std::vector<Problem> problems = e.problems();
    for (auto& p : problems) p.message = kind + "/" + name + ": " + p.message;
    throw Error(e.code(), problems);
  } catch (const std::exception& e) {
    throw Error(ExitCode::kPlugin, kind + "/" + name + " (from " + it->second.plugin->file +
                                       ") failed to create: " + e.what());
  } catch (...) {
    throw Error(ExitCode::kPlugin, kind + "/" + name + " (from " + it->second.plugin->file +
                                       ") failed to create: unknown exception");
  }
  if (!component)
    throw Error(ExitCode::kPlugin, kind + "/" + name + ": factory returned nothing");
  component->component_name_ = kind + "/" + name;
  component->plugin_file_ = it->second.plugin->file;
  return component;
}

void Registry::ThrowWrongInterface(const std::string& kind, const std::string& name) const {
  throw Error(ExitCode::kPlugin, kind + "/" + name +
                                     ": component does not implement the " + kind +
                                     " interface (built against another SDK?)");
}

}  // namespace vgrasp
