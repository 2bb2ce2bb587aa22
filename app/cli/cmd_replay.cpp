// vgrasp replay DIR [--json] [--telemetry]: prints a recorded session (written by
// `vgrasp run --record DIR`, format in docs/formats.md "Recording"): the header,
// every stage change, the end, and how many telemetry lines and frames it holds.
#include <cstdio>
#include <iostream>

#include "subcommand.h"
#include "vgrasp/engine/recorder.h"
#include "vgrasp/io/yaml.h"

namespace vgrasp::cli {
namespace {

struct ReplayOptions {
  std::string dir;
  bool telemetry = false;
};

int RunReplay(const ReplayOptions& opts, const Context& ctx) {
  const std::vector<Value> lines = ReadRecording(opts.dir);
  int64_t telemetry = 0, frames = 0;
  Value events = Value::List();
  Value finished;
  for (size_t i = 1; i < lines.size(); ++i) {
    const Value& l = lines[i];
    const std::string type = l.GetString("type", "");
    if (type == "telemetry") {
      ++telemetry;
      if (const Value* f = l.Find("frames")) frames += static_cast<int64_t>(f->size());
      if (!opts.telemetry) continue;
    }
    if (type == "finished") finished = l;
    if (type == "state" && !opts.telemetry) continue;
    events.Append(l);
  }
  if (ctx.json) {
    Value out = Value::Map();
    out.Set("header", lines[0]);
    out.Set("events", events);
    out.Set("telemetry_lines", telemetry);
    out.Set("frames", frames);
    out.Set("outcome", finished.IsMap() ? Value(finished.GetString("outcome", "")) : Value());
    PrintJson(out);
    return 0;
  }
  const Value& h = lines[0];
  std::cout << "recording " << opts.dir << " (format " << h.GetString("format", "?") << " v" << h.GetInt("version", 0)
            << ")\n";
  if (h.Has("scenario")) std::cout << "scenario: " << h.At("scenario").AsString() << "\n";
  if (h.Has("seed")) std::cout << "seed: " << h.At("seed").AsInt() << "\n";
  for (const auto& e : events.items()) {
    char t[32];
    std::snprintf(t, sizeof t, "[%8.2f s] ", e.GetDouble("time_s", 0));
    const std::string type = e.GetString("type", "");
    std::cout << t << type;
    if (e.Has("stage")) std::cout << " " << e.At("stage").AsString();
    if (e.Has("outcome")) std::cout << ": " << e.At("outcome").AsString();
    if (e.Has("message")) std::cout << " — " << e.At("message").AsString();
    if (type == "telemetry" && e.Has("telemetry"))
      std::cout << " error_norm " << e.At("telemetry").GetDouble("error_norm", 0);
    std::cout << "\n";
  }
  std::cout << telemetry << " telemetry lines, " << frames << " camera frames\n";
  if (!finished.IsMap()) std::cout << "(the recording ends before the task finished)\n";
  return 0;
}

Action SetupReplay(CLI::App& app, Context& ctx) {
  auto opts = std::make_shared<ReplayOptions>();
  app.add_option("dir", opts->dir, "Recording folder (from vgrasp run --record DIR)")->required();
  app.add_flag("--telemetry", opts->telemetry, "Also print every telemetry line");
  AddJsonFlag(app, ctx);
  return [opts, &ctx] { return RunReplay(*opts, ctx); };
}

}  // namespace

VGRASP_SUBCOMMAND("replay", "Print a recorded session (vgrasp run --record DIR)", SetupReplay);

}  // namespace vgrasp::cli
