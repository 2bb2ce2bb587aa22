// vgrasp — the headless runner. Each subcommand lives in its own cmd_*.cpp and
// registers itself; this file builds the command tree, parses, and maps errors
// to the exit codes of docs/cli.md.
#include <iostream>
#include <map>

#include "subcommand.h"
#include "vgrasp/error.h"

namespace {

// What each command group is for, in `vgrasp --help`.
std::string GroupDescription(const std::string& path) {
  static const std::map<std::string, std::string> descriptions = {
      {"calibrate", "Calibrate cameras, stereo rigs and the head-eye transform"},
      {"camera", "Project, unproject, undistort and convert with a camera model"},
      {"measure", "Measure colour marks and rectangle poses in images"},
      {"simulate", "Images and calibration data from the simulator"},
  };
  auto it = descriptions.find(path);
  return it != descriptions.end() ? it->second : path + " commands";
}

CLI::App* FindOrAddGroup(CLI::App& root, const std::vector<std::string>& parts, size_t n,
                         std::map<std::string, CLI::App*>& groups) {
  CLI::App* parent = &root;
  std::string path;
  for (size_t i = 0; i < n; ++i) {
    path += (i ? " " : "") + parts[i];
    auto it = groups.find(path);
    if (it == groups.end()) {
      CLI::App* group = parent->add_subcommand(parts[i], GroupDescription(path));
      group->require_subcommand(1);
      it = groups.emplace(path, group).first;
    }
    parent = it->second;
  }
  return parent;
}

std::vector<std::string> Split(const std::string& path) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (start < path.size()) {
    size_t end = path.find(' ', start);
    if (end == std::string::npos) end = path.size();
    if (end > start) parts.push_back(path.substr(start, end - start));
    start = end + 1;
  }
  return parts;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace vgrasp;
  CLI::App app{"vgrasp — vision-guided approach-to-grasp for humanoid robots (headless runner).\n"
               "Units: millimetres and radians inside; degrees only where a name says so.",
               "vgrasp"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "vgrasp " VGRASP_VERSION);
  cli::Context ctx;
  app.add_option("--plugin-path", ctx.plugin_paths, "Extra folder to search for plugins (repeatable)")
      ->take_all();

  std::map<std::string, CLI::App*> groups;
  std::vector<std::pair<CLI::App*, cli::Action>> actions;
  for (auto& spec : cli::Subcommands()) {
    const auto parts = Split(spec.path);
    CLI::App* parent = FindOrAddGroup(app, parts, parts.size() - 1, groups);
    CLI::App* sub = parent->add_subcommand(parts.back(), spec.description);
    sub->add_option("--plugin-path", ctx.plugin_paths, "Extra folder to search for plugins (repeatable)");
    actions.emplace_back(sub, spec.setup(*sub, ctx));
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : static_cast<int>(ExitCode::kUsage);
  }

  for (auto& [sub, action] : actions) {
    if (!sub->parsed()) continue;
    try {
      return action();
    } catch (const Error& e) {
      std::cerr << "vgrasp: error: " << e.what() << "\n";
      return e.exit_code();
    } catch (const std::exception& e) {
      std::cerr << "vgrasp: internal error: " << e.what() << "\n";
      return static_cast<int>(ExitCode::kInternal);
    }
  }
  std::cerr << "vgrasp: no command given; see vgrasp --help\n";
  return static_cast<int>(ExitCode::kUsage);
}
