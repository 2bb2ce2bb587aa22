#include "subcommand.h"

#include <unistd.h>

#include <cstdio>
#include <iostream>

#include "vgrasp/io/yaml.h"
#include "vgrasp/plugin/registry.h"

namespace vgrasp::cli {

std::vector<SubcommandSpec>& Subcommands() {
  static std::vector<SubcommandSpec> specs;
  return specs;
}

Registrar::Registrar(std::string path, std::string description, Setup setup) {
  Subcommands().push_back({std::move(path), std::move(description), std::move(setup)});
}

void AddJsonFlag(CLI::App& app, Context& ctx) {
  app.add_flag("--json", ctx.json, "Print one JSON object on stdout (for scripts)");
}

void AddForceFlag(CLI::App& app, Context& ctx) {
  app.add_flag("--force", ctx.force, "Overwrite existing output files");
}

void LoadPlugins(const Context& ctx) {
  Registry& registry = Registry::Default();
  for (const auto& p : ctx.plugin_paths) registry.AddSearchPath(p);
  registry.AddDefaultSearchPaths();
  registry.Load();
  for (const std::string& w : registry.warnings()) std::cerr << "warning: " << w << "\n";
}

void PrintJson(const Value& v) {
  std::cout << ToJson(v) << std::endl;
}

std::string FixedText(double x, int precision) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", precision, x);
  return buf;
}

Progress::Progress(std::string label, int total)
    : label_(std::move(label)), total_(total), tty_(isatty(STDERR_FILENO)) {}

void Progress::Step(const std::string& what) {
  ++done_;
  if (tty_) {
    std::fprintf(stderr, "\r%s [%d/%d] %-50.50s", label_.c_str(), done_, total_, what.c_str());
    std::fflush(stderr);
  } else {
    std::fprintf(stderr, "%s [%d/%d] %s\n", label_.c_str(), done_, total_, what.c_str());
  }
}

void Progress::Done(const std::string& what) {
  if (tty_) std::fprintf(stderr, "\r%s done %-50.50s\n", label_.c_str(), what.c_str());
}

}  // namespace vgrasp::cli
