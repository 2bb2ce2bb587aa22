// vgrasp run [SCENARIO]: the main job. Until the engine (issue 7) lands this
// only reports what it would load — and says so.
#include <iostream>

#include "subcommand.h"
#include "vgrasp/io/resources.h"
#include "vgrasp/io/yaml.h"
#include "vgrasp/plugin/registry.h"

namespace vgrasp::cli {
namespace {

struct RunOptions {
  std::string scenario = "valve";
};

int RunRun(const RunOptions& opts, const Context& ctx) {
  LoadPlugins(ctx);
  const Value scenario = LoadDocument(opts.scenario, "scenarios");
  const Registry& reg = Registry::Default();
  Value out = Value::Map();
  out.Set("implemented", false);
  out.Set("message",
          "the engine is not implemented yet (issue 7): nothing was run; this lists what would be loaded");
  out.Set("scenario", scenario.where().file);
  Value kinds = Value::Map();
  for (const auto& kind : AllComponentKinds()) {
    Value names = Value::List();
    for (const auto& c : reg.Components(kind)) names.Append(Value(c.name));
    kinds.Set(kind, names);
  }
  out.Set("available_components", kinds);
  if (ctx.json) {
    PrintJson(out);
  } else {
    std::cout << "vgrasp run: " << out.At("message").AsString() << "\n"
              << "scenario: " << scenario.where().file << "\n";
    for (const auto& [kind, names] : kinds.entries()) {
      std::cout << "  " << kind << ":";
      for (const auto& n : names.items()) std::cout << " " << n.AsString();
      std::cout << "\n";
    }
  }
  return 0;
}

Action SetupRun(CLI::App& app, Context& ctx) {
  auto opts = std::make_shared<RunOptions>();
  app.add_option("scenario", opts->scenario, "Scenario file or embedded name (default: valve)");
  AddJsonFlag(app, ctx);
  return [opts, &ctx] { return RunRun(*opts, ctx); };
}

}  // namespace

VGRASP_SUBCOMMAND("run", "Run the approach-to-grasp task on a scenario", SetupRun);

}  // namespace vgrasp::cli
