// vgrasp plugins [--json] [--kind K]: what is loaded, from where, with parameter docs.
#include <iostream>

#include "subcommand.h"
#include "vgrasp/io/yaml.h"
#include "vgrasp/plugin/registry.h"

namespace vgrasp::cli {
namespace {

struct PluginsOptions {
  std::string kind;
  bool verbose = false;
  std::string create;   // KIND/NAME to instantiate
  std::string params = "{}";
};

// --create KIND/NAME [--params YAML]: instantiate one component (checks that a
// plugin and its parameters work without running anything else).
int CreateOne(const PluginsOptions& opts, const Context& ctx) {
  const size_t slash = opts.create.find('/');
  if (slash == std::string::npos)
    throw Error(ExitCode::kUsage, "--create expects KIND/NAME, e.g. camera_model/radial2");
  const std::string kind = opts.create.substr(0, slash), name = opts.create.substr(slash + 1);
  const Value params = ParseYaml(opts.params, "--params");
  auto component = Registry::Default().CreateComponent(kind, name, params);
  if (ctx.json) {
    Value out = Value::Map();
    out.Set("created", true);
    out.Set("component", component->component_name());
    out.Set("plugin_file", component->plugin_file());
    PrintJson(out);
  } else {
    std::cout << "created " << component->component_name() << " from " << component->plugin_file() << "\n";
  }
  return 0;
}

int RunPlugins(const PluginsOptions& opts, const Context& ctx) {
  LoadPlugins(ctx);
  if (!opts.create.empty()) return CreateOne(opts, ctx);
  const Registry& reg = Registry::Default();
  if (ctx.json) {
    Value out = Value::Map();
    Value paths = Value::List();
    for (const auto& p : reg.search_paths()) paths.Append(Value(p));
    out.Set("search_paths", paths);
    Value plugins = Value::List();
    for (const auto& p : reg.plugins()) {
      Value pv = Value::Map();
      pv.Set("name", p.name);
      pv.Set("version", p.version);
      pv.Set("description", p.description);
      pv.Set("file", p.file);
      pv.Set("abi_version", static_cast<int64_t>(p.abi_version));
      plugins.Append(pv);
    }
    out.Set("plugins", plugins);
    Value comps = Value::List();
    for (const auto& c : reg.Components(opts.kind)) {
      Value cv = Value::Map();
      cv.Set("kind", c.kind);
      cv.Set("name", c.name);
      cv.Set("description", c.description);
      cv.Set("plugin", c.plugin->name);
      cv.Set("version", c.plugin->version);
      cv.Set("parameters", c.schema->ToValue());
      comps.Append(cv);
    }
    out.Set("components", comps);
    PrintJson(out);
    return 0;
  }
  std::cout << "Plugin search path:\n";
  for (const auto& p : reg.search_paths()) std::cout << "  " << p << "\n";
  std::cout << "\nPlugins (" << reg.plugins().size() << "):\n";
  for (const auto& p : reg.plugins())
    std::cout << "  " << p.name << " " << p.version << " — " << p.description << "\n    " << p.file << "\n";
  for (const auto& kind : AllComponentKinds()) {
    if (!opts.kind.empty() && kind != opts.kind) continue;
    const auto comps = reg.Components(kind);
    std::cout << "\n" << kind << " (" << comps.size() << ")\n";
    for (const auto& c : comps) {
      std::cout << "  " << c.name << "  [" << c.plugin->name << " " << c.plugin->version << "]  "
                << c.description << "\n";
      if (!opts.verbose) continue;
      for (const auto& s : c.schema->specs()) {
        std::cout << "      " << s.name << " (" << ParamTypeName(s.type) << ", "
                  << (s.required ? std::string("required") : "default " + ToJson(s.default_value))
                  << "): " << s.doc << "\n";
      }
    }
  }
  if (!opts.verbose) std::cout << "\n(--verbose lists every parameter with its default and doc)\n";
  return 0;
}

Action SetupPlugins(CLI::App& app, Context& ctx) {
  auto opts = std::make_shared<PluginsOptions>();
  app.add_option("--kind", opts->kind, "Only this component kind")
      ->check(CLI::IsMember(AllComponentKinds()));
  app.add_flag("-v,--verbose", opts->verbose, "Show parameter schemas");
  app.add_option("--create", opts->create, "Create one component KIND/NAME to check it loads");
  app.add_option("--params", opts->params, "Parameters for --create, as YAML (e.g. \"{gain: 2}\")");
  AddJsonFlag(app, ctx);
  return [opts, &ctx] { return RunPlugins(*opts, ctx); };
}

}  // namespace

VGRASP_SUBCOMMAND("plugins", "List plugins, their components and parameters", SetupPlugins);

}  // namespace vgrasp::cli
