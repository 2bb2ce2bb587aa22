// vgrasp simulate render --scenario FILE --camera NAME --out PNG [--seed N] [--force] [--json]
// Renders one camera of the scenario's backend (robot_backend `sim` unless the
// scenario names another, with its backend.params) at the scenario's initial
// state and writes it as a PNG.
#include <filesystem>
#include <iostream>

#include <opencv2/imgcodecs.hpp>

#include "sim_cameras.h"
#include "subcommand.h"
#include "vgrasp/io/resources.h"
#include "vgrasp/io/yaml.h"
#include "vgrasp/robot/scenario_backend.h"

namespace vgrasp::cli {
namespace {

struct SimulateRenderOptions {
  std::string scenario = "valve";
  std::string camera;
  std::string out;
  int64_t seed = -1;
};

int RunSimulateRender(const SimulateRenderOptions& opts, const Context& ctx) {
  namespace fs = std::filesystem;
  if (fs::path(opts.out).extension() != ".png")
    throw Error(ExitCode::kUsage, "--out must name a .png file (got '" + opts.out + "')");
  if (fs::exists(opts.out) && !ctx.force)
    throw Error(ExitCode::kOutputExists, "refusing to overwrite '" + opts.out + "' (use --force)",
                {.file = opts.out});
  LoadPlugins(ctx);
  const Value scenario = WithSimCameras(LoadDocument(opts.scenario, "scenarios"), {opts.camera});
  // The scenario's backend with its backend.params (the simulator when it names none).
  const std::string backend_name = ScenarioBackendName(scenario, "sim");
  auto backend = CreateScenarioBackend(scenario, "sim");
  if (opts.seed >= 0) backend->Reset(static_cast<uint64_t>(opts.seed));
  const Observation obs = backend->Observe();
  auto it = obs.cameras.find(opts.camera);
  if (it == obs.cameras.end() || it->second.image.empty())
    throw Error(ExitCode::kTaskFailed, "backend '" + backend_name + "' gave no frame for camera '" + opts.camera + "'");
  const Image& img = it->second.image;
  cv::Mat m(img.height, img.width, img.channels == 3 ? CV_8UC3 : CV_8UC1, const_cast<uint8_t*>(img.data()));
  std::vector<uchar> png;
  if (!cv::imencode(".png", m, png)) throw Error(ExitCode::kInternal, "PNG encoding failed");
  // The one atomic writer (unique temporary, fsync, rename; no fixed `.tmp`).
  SaveTextFile(opts.out, std::string(png.begin(), png.end()), ctx.force);
  if (ctx.json) {
    Value v = Value::Map();
    v.Set("camera", opts.camera);
    v.Set("width", img.width);
    v.Set("height", img.height);
    v.Set("time_s", obs.time_s);
    v.Set("out", opts.out);
    PrintJson(v);
  } else {
    std::cout << "wrote " << opts.out << " (" << opts.camera << ", " << img.width << "x" << img.height
              << ", t = " << obs.time_s << " s)\n";
  }
  return 0;
}

Action SetupSimulateRender(CLI::App& app, Context& ctx) {
  auto opts = std::make_shared<SimulateRenderOptions>();
  app.add_option("--scenario", opts->scenario, "Scenario file or embedded name")->capture_default_str();
  app.add_option("--camera", opts->camera, "Camera to render")
      ->required()
      ->check(CLI::IsMember({"head_left", "head_right", "wrist_left", "wrist_right"}));
  app.add_option("--out", opts->out, "Output PNG")->required();
  app.add_option("--seed", opts->seed, "Noise seed (default: the scenario's)");
  AddForceFlag(app, ctx);
  AddJsonFlag(app, ctx);
  return [opts, &ctx] { return RunSimulateRender(*opts, ctx); };
}

}  // namespace

VGRASP_SUBCOMMAND("simulate render", "Render one simulated camera at the scenario's initial state",
                  SetupSimulateRender);

}  // namespace vgrasp::cli
