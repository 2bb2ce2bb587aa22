// How a `vgrasp` subcommand plugs into the CLI: one file per subcommand, each
// registering itself with VGRASP_SUBCOMMAND. Paths may be nested
// ("calibrate head-eye"); missing parent groups are created.
//
//   static vgrasp::cli::Action SetupFoo(CLI::App& app, vgrasp::cli::Context& ctx) {
//     auto opts = std::make_shared<FooOptions>();
//     app.add_option("--data", opts->data, "dataset file")->required();
//     return [opts, &ctx] { return RunFoo(*opts, ctx); };   // returns an exit code
//   }
//   VGRASP_SUBCOMMAND("foo", "Does foo", SetupFoo);
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

#include "vgrasp/io/value.h"

namespace vgrasp::cli {

// Options every subcommand shares (set before the action runs).
struct Context {
  bool json = false;                      // --json: machine-readable stdout
  bool force = false;                     // --force: allow overwriting outputs
  std::vector<std::string> plugin_paths;  // --plugin-path DIR (repeatable)
};

using Action = std::function<int()>;
using Setup = std::function<Action(CLI::App& app, Context& ctx)>;

struct SubcommandSpec {
  std::string path;         // "plugins", "calibrate head-eye"
  std::string description;
  Setup setup;
};

std::vector<SubcommandSpec>& Subcommands();

struct Registrar {
  Registrar(std::string path, std::string description, Setup setup);
};

// Adds --json to a subcommand (bound to ctx.json).
void AddJsonFlag(CLI::App& app, Context& ctx);
// Adds --force to a subcommand (bound to ctx.force).
void AddForceFlag(CLI::App& app, Context& ctx);

// Loads plugins from --plugin-path, $VGRASP_PLUGIN_PATH and the install folder.
void LoadPlugins(const Context& ctx);

// Writes one JSON object as a single line on stdout.
void PrintJson(const Value& v);

// `x` in fixed-point notation with `precision` decimals ("%.*f").
std::string FixedText(double x, int precision);

// Progress on stderr ("[ 3/14] calibrating ..."); silent when stderr is not a
// terminal unless `always` — scripts still see the final line.
class Progress {
 public:
  Progress(std::string label, int total);
  void Step(const std::string& what = "");
  void Done(const std::string& what = "");

 private:
  std::string label_;
  int total_, done_ = 0;
  bool tty_;
};

}  // namespace vgrasp::cli

#define VGRASP_CLI_CONCAT2(a, b) a##b
#define VGRASP_CLI_CONCAT(a, b) VGRASP_CLI_CONCAT2(a, b)
#define VGRASP_SUBCOMMAND(PATH, DESCRIPTION, SETUP) \
  static ::vgrasp::cli::Registrar VGRASP_CLI_CONCAT(vgrasp_subcommand_, __LINE__)(PATH, DESCRIPTION, SETUP)
