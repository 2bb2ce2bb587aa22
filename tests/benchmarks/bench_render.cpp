// Simulator rendering speed: one 768x576 head frame (the chapter's radial2
// camera) and one 640x480 wrist frame (opencv model), with and without
// anti-aliasing, plus the one-off ray-table build. Single thread.
// Results: docs/benchmarks.md, "Simulator rendering".
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "../sim/facing_valve.h"
#include "sim_backend.h"
#include "vgrasp/io/resources.h"
#include "vgrasp/plugin/registry.h"

namespace {

using vgrasp::Value;
using vgrasp::sim::ParseSimScenario;
using vgrasp::sim::SimBackend;

void LoadPlugins() {
  static bool done = [] {
    vgrasp::Registry::Default().AddSearchPath(VGRASP_PLUGIN_DIR);
    vgrasp::Registry::Default().Load();
    return true;
  }();
  (void)done;
}

// The default scenario; `near`: the robot 1.4 m in front of the valve, looking at it.
Value Scenario(bool near, int samples) {
  Value doc = vgrasp::LoadDocument("valve", "scenarios");
  Value sim = doc.At("sim");
  Value render = sim.At("render");
  render.Set("antialias_samples", samples);
  sim.Set("render", render);
  doc.Set("sim", sim);
  if (near) {
    doc = vgrasp::sim::WithRobotFacingValve(doc, 1400);
    Value robot = doc.At("robot");
    robot.Set("neck_q0_deg", Value::List({Value(0.0), Value(-22.0)}));
    doc.Set("robot", robot);
  }
  return doc;
}

// VGRASP_SIM_RENDER_STATS=1: where one frame's time goes (RenderOptions::stats).
void PrintRenderStats(const SimBackend& sim, const std::string& camera) {
  const auto& robot = sim.scenario().robot;
  const vgrasp::CameraModel& model = camera == "head_left"    ? *robot.head_left
                                     : camera == "head_right" ? *robot.head_right
                                                              : *robot.wrist[camera == "wrist_left" ? 0 : 1].camera;
  const auto& rs = sim.scenario().sim.render;
  const auto table = vgrasp::sim::RayTable::BuildLazy(model, rs.antialias_samples);
  vgrasp::sim::RenderOptions opt;
  opt.exposure = rs.exposure;
  opt.noise_sigma = rs.noise_sigma;
  vgrasp::sim::RenderStats stats;
  opt.stats = &stats;
  vgrasp::sim::Render(sim.BuildScene(), *table, sim.T_world_camera(camera), opt);
  std::fprintf(stderr, "%s (first frame: the ray table's tiles are built in it)\n%s", camera.c_str(),
               stats.Summary().c_str());
  stats = vgrasp::sim::RenderStats();
  vgrasp::sim::Render(sim.BuildScene(), *table, sim.T_world_camera(camera), opt);
  std::fprintf(stderr, "%s (second frame)\n%s", camera.c_str(), stats.Summary().c_str());
}

void RenderCamera(benchmark::State& state, const char* camera, bool near, int samples) {
  LoadPlugins();
  SimBackend sim(ParseSimScenario(Scenario(near, samples)), 0);
  sim.RenderCamera(camera);  // builds the ray table once
  if (std::getenv("VGRASP_SIM_RENDER_STATS")) PrintRenderStats(sim, camera);
  for (auto _ : state) {
    vgrasp::Image img = sim.RenderCamera(camera);
    benchmark::DoNotOptimize(img.data());
  }
  state.counters["Mpix/s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * (std::string(camera).rfind("head", 0) == 0 ? 768 * 576 : 640 * 480) / 1e6,
      benchmark::Counter::kIsRate);
}

void BM_HeadLeft_NearValve_AA4(benchmark::State& s) { RenderCamera(s, "head_left", true, 4); }
void BM_HeadLeft_NearValve_AA1(benchmark::State& s) { RenderCamera(s, "head_left", true, 1); }
void BM_HeadLeft_NearValve_AA16(benchmark::State& s) { RenderCamera(s, "head_left", true, 16); }
void BM_HeadLeft_Start_AA4(benchmark::State& s) { RenderCamera(s, "head_left", false, 4); }
void BM_WristLeft_Start_AA4(benchmark::State& s) { RenderCamera(s, "wrist_left", false, 4); }

void BM_RayTableBuild_Radial2_768x576_AA4(benchmark::State& state) {
  LoadPlugins();
  const auto s = ParseSimScenario(Scenario(false, 4));
  for (auto _ : state) {
    auto t = vgrasp::sim::RayTable::Build(*s.robot.head_left, 4);
    benchmark::DoNotOptimize(t.cx.data());
  }
}

BENCHMARK(BM_HeadLeft_NearValve_AA4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HeadLeft_NearValve_AA1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HeadLeft_NearValve_AA16)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HeadLeft_Start_AA4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WristLeft_Start_AA4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RayTableBuild_Radial2_768x576_AA4)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
