// vgrasp run [SCENARIO] [--json] [--record DIR] [--realtime] [--seed S]: runs the
// approach-to-grasp task headless and prints one line per stage change and a
// summary (docs/cli.md). Exit: 0 success, 1 task failed, 7 aborted, 3 config.
#include <cstdio>
#include <iostream>

#include "run_task.h"
#include "subcommand.h"

namespace vgrasp::cli {
namespace {

struct RunOptions {
  std::string scenario = "valve";
  std::string record;
  bool realtime = false;
  uint64_t seed = 1;
};

std::string Num(const Value& v, const char* fmt) {
  if (!v.IsNumber()) return "n/a";
  char b[64];
  std::snprintf(b, sizeof b, fmt, v.AsDouble());
  return b;
}

int RunRun(const RunOptions& opts, const Context& ctx) {
  LoadPlugins(ctx);
  const Value scenario = LoadScenario(opts.scenario);
  TaskRunOptions o;
  o.seed = opts.seed;
  o.realtime = opts.realtime;
  o.record_dir = opts.record;
  o.force = ctx.force;
  o.progress = true;
  o.progress_stdout = !ctx.json;
  o.abort_on_interrupt = true;
  const TaskRunResult r = RunTask(scenario, o);
  if (ctx.json) {
    PrintJson(r.json);
  } else {
    const Value& j = r.json;
    std::cout << "\n" << (r.summary.success ? "SUCCESS" : "NOT DONE") << " (" << j.At("outcome").AsString()
              << "): " << j.At("message").AsString() << "\n";
    std::cout << "  stages (simulated s):\n";
    for (const auto& s : j.At("stages").items())
      std::cout << "    " << s.At("name").AsString() << "  " << s.At("outcome").AsString() << "  "
                << Num(s.At("duration_s"), "%.2f") << " s\n";
    for (const char* arm : {"left", "right"})
      std::cout << "  alignment error " << arm << ": " << Num(j.At("alignment_error_mm").At(arm), "%.2f") << " mm, "
                << Num(j.At("alignment_error_deg").At(arm), "%.2f") << " deg\n";
    std::cout << "  valve turned: " << Num(j.At("valve_angle_deg"), "%.1f") << " deg\n"
              << "  simulated " << Num(j.At("sim_time_s"), "%.1f") << " s in " << Num(j.At("wall_s"), "%.2f")
              << " s wall (" << Num(j.At("realtime_factor"), "%.1f") << "x real time)\n";
  }
  return ExitCodeFor(r.summary);
}

Action SetupRun(CLI::App& app, Context& ctx) {
  auto opts = std::make_shared<RunOptions>();
  app.add_option("scenario", opts->scenario, "Scenario file or embedded name (default: valve)");
  app.add_option("--record", opts->record, "Record events (JSON lines) and frames into this folder");
  app.add_flag("--realtime", opts->realtime, "Pace the simulation to wall time");
  app.add_option("--seed", opts->seed, "Random seed of the backend (noise, randomisation)");
  AddJsonFlag(app, ctx);
  AddForceFlag(app, ctx);
  return [opts, &ctx] { return RunRun(*opts, ctx); };
}

}  // namespace

VGRASP_SUBCOMMAND("run", "Run the approach-to-grasp task on a scenario", SetupRun);

}  // namespace vgrasp::cli
