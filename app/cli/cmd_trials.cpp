// vgrasp trials --scenario S --n N --seed S [--jobs J] [--json]: randomized runs
// of the task. Each trial perturbs a copy of the scenario: valve pose, robot start
// pose, image noise, and (optionally) injected head-eye and kinematic calibration
// errors in the BELIEVED model; the truth stays the scenario's. Prints a progress
// bar, the success rate, failures by stage and the error distribution. The
// perturbation itself: trial_perturbation.h.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <system_error>
#include <thread>

#include "run_task.h"
#include "subcommand.h"
#include "trial_perturbation.h"
#include "vgrasp/math/statistics.h"
#include "vgrasp/io/yaml.h"
#include "vgrasp/math/rotation.h"

namespace vgrasp::cli {
namespace {

struct TrialsOptions {
  std::string scenario = "valve";
  int n = 20;
  uint64_t seed = 1;
  int jobs = 1;
  TrialPerturbation perturbation;
};


Value Distribution(const std::vector<double>& v) {
  Value d = Value::Map();
  d.Set("n", static_cast<int64_t>(v.size()));
  if (v.empty()) return d;
  d.Set("median", Quantile(v, 0.5));
  d.Set("p90", Quantile(v, 0.9));
  d.Set("max", *std::max_element(v.begin(), v.end()));
  return d;
}

int RunTrials(const TrialsOptions& opts, const Context& ctx) {
  LoadPlugins(ctx);
  const Value scenario = LoadScenario(opts.scenario);
  std::vector<Value> results(opts.n);
  std::atomic<int> next{0};
  std::mutex mutex;
  Progress progress("trials", opts.n);
  auto worker = [&] {
    while (true) {
      const int i = next++;
      if (i >= opts.n) return;
      const uint64_t seed = opts.seed + static_cast<uint64_t>(i);
      Value what;
      Value r;
      try {
        const Value s = PerturbScenario(scenario, opts.perturbation, seed, &what);
        TaskRunOptions o;
        o.seed = seed;
        r = RunTask(s, o).json;
      } catch (const Error& e) {
        r = Value::Map();
        r.Set("success", false);
        r.Set("outcome", "error");
        r.Set("message", std::string(e.what()));
        r.Set("failed_stage", "setup");
      }
      r.Set("trial", i);
      r.Set("perturbation", what);
      std::lock_guard<std::mutex> lock(mutex);
      results[i] = r;
      progress.Step(std::string(r.At("success").AsBool() ? "ok" : "FAILED") + " trial " + std::to_string(i));
    }
  };
  // No more threads than trials; a thread the system refuses (memory limit) only
  // means fewer workers, never std::terminate with joinable threads.
  std::vector<std::thread> threads;
  const int jobs = std::min(std::max(1, opts.jobs), std::max(1, opts.n));
  for (int j = 0; j < jobs; ++j) {
    try {
      threads.emplace_back(worker);
    } catch (const std::system_error& e) {
      std::cerr << "warning: could start only " << threads.size() << " of " << jobs << " workers (" << e.what() << ")\n";
      break;
    }
  }
  if (threads.empty()) worker();
  for (auto& t : threads) t.join();
  progress.Done();

  int successes = 0;
  Value by_stage = Value::Map();
  std::vector<double> mm, deg, wall, rtf;
  for (const auto& r : results) {
    if (r.At("success").AsBool()) {
      ++successes;
    } else {
      const std::string st = r.GetString("failed_stage", "unknown");
      by_stage.Set(st, by_stage.GetInt(st, 0) + 1);
    }
    for (const char* arm : {"left", "right"}) {
      const Value* a = FindPath(r, {"alignment_error_mm", arm});
      const Value* b = FindPath(r, {"alignment_error_deg", arm});
      if (a && a->IsNumber()) mm.push_back(a->AsDouble());
      if (b && b->IsNumber()) deg.push_back(b->AsDouble());
    }
    if (r.Has("wall_s")) wall.push_back(r.At("wall_s").AsDouble());
    if (r.Has("realtime_factor")) rtf.push_back(r.At("realtime_factor").AsDouble());
  }
  Value out = Value::Map();
  out.Set("n", opts.n);
  out.Set("successes", successes);
  out.Set("success_rate", opts.n ? static_cast<double>(successes) / opts.n : 0.0);
  out.Set("failures_by_stage", by_stage);
  out.Set("alignment_error_mm", Distribution(mm));
  out.Set("alignment_error_deg", Distribution(deg));
  out.Set("wall_s", Distribution(wall));
  out.Set("realtime_factor", Distribution(rtf));
  Value inj = Value::Map();
  inj.Set("head_eye_error_deg", opts.perturbation.head_eye_error_deg);
  inj.Set("head_eye_error_mm", opts.perturbation.head_eye_error_mm);
  inj.Set("joint_offset_error_deg", opts.perturbation.joint_offset_error_deg);
  out.Set("injected", inj);
  if (ctx.json) {
    Value trials = Value::List();
    for (const auto& r : results) {
      Value brief = Value::Map();
      for (const char* k : {"trial", "success", "outcome", "failed_stage", "message", "alignment_error_mm",
                            "alignment_error_deg", "valve_angle_deg", "sim_time_s", "perturbation"})
        if (r.Has(k)) brief.Set(k, r.At(k));
      trials.Append(brief);
    }
    Value full = Value::Map();
    full.Set("trials", trials);
    PrintJson(full);
    PrintJson(out);  // the last line: the summary
  } else {
    std::printf("%d/%d successful (%.1f %%)\n", successes, opts.n, 100.0 * successes / std::max(1, opts.n));
    for (const auto& [stage, count] : by_stage.entries())
      std::printf("  failed in %s: %lld\n", stage.c_str(), static_cast<long long>(count.AsInt()));
    auto line = [](const char* name, const Value& d, const char* unit) {
      if (d.GetInt("n", 0) == 0) {
        std::printf("  %s: n/a\n", name);
        return;
      }
      std::printf("  %s: median %.3f %s, p90 %.3f, max %.3f (n = %lld)\n", name, d.At("median").AsDouble(), unit,
                  d.At("p90").AsDouble(), d.At("max").AsDouble(), static_cast<long long>(d.At("n").AsInt()));
    };
    line("alignment error", out.At("alignment_error_mm"), "mm");
    line("alignment error", out.At("alignment_error_deg"), "deg");
    line("real-time factor", out.At("realtime_factor"), "x");
    for (const auto& r : results)
      if (!r.At("success").AsBool())
        std::printf("  trial %lld: %s\n", static_cast<long long>(r.At("trial").AsInt()), r.GetString("message", "").c_str());
  }
  return 0;
}

Action SetupTrials(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<TrialsOptions>();
  app.add_option("--scenario", o->scenario, "Scenario file or embedded name (default: valve)");
  app.add_option("--n", o->n, "Number of trials")->check(CLI::PositiveNumber);
  app.add_option("--seed", o->seed, "First seed (trial i uses seed + i)");
  app.add_option("--jobs", o->jobs, "Trials run in parallel (1..256; at most --n)")->check(CLI::Range(1, 256));
  app.add_option("--valve-xy-mm", o->perturbation.valve_xy_mm, "Valve position randomisation, ± mm in x and y");
  app.add_option("--valve-yaw-deg", o->perturbation.valve_yaw_deg, "Valve heading randomisation, ± deg");
  app.add_option("--start-xy-mm", o->perturbation.start_xy_mm, "Robot start position randomisation, ± mm");
  app.add_option("--start-yaw-deg", o->perturbation.start_yaw_deg, "Robot start heading randomisation, ± deg");
  app.add_option("--noise-min", o->perturbation.noise_min, "Smallest image noise sigma (8-bit levels)");
  app.add_option("--noise-max", o->perturbation.noise_max, "Largest image noise sigma");
  app.add_option("--head-eye-error-deg", o->perturbation.head_eye_error_deg, "Injected head-eye rotation error (deg, random axis)");
  app.add_option("--head-eye-error-mm", o->perturbation.head_eye_error_mm, "Injected head-eye translation error (mm, random direction)");
  app.add_option("--joint-offset-error-deg", o->perturbation.joint_offset_error_deg,
                 "Injected arm joint-offset error, sigma per joint (deg)");
  AddJsonFlag(app, ctx);
  return [o, &ctx] { return RunTrials(*o, ctx); };
}

}  // namespace

VGRASP_SUBCOMMAND("trials", "Randomized trials of the task: success rate, failures by stage, errors", SetupTrials);

}  // namespace vgrasp::cli
