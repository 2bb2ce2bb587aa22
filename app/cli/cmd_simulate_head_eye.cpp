// vgrasp simulate head-eye --motions N --out DIR [--seed S] [--scenario S] [--force] [--json]
// A head-eye calibration data set measured from simulated images (issue 4,
// item 5). The scenario's backend (the simulator) moves the head over N+1 poses
// in front of the scenario's chessboard (world.boards[0]) — with the neck, or,
// when the scenario has a robot.head_carrier (scenario `headeye_carrier`), with
// the manipulator that holds the neck, as in the chapter's experiment
// (HeadEyeMotionPlan, head_motion_drive.h); at each pose, with the head still,
// a head_left/head_right pair is measured into a sample (head_eye_capture.h).
// Writes DIR/dataset.yaml (our format, mm) and DIR/truth.yaml (the simulator's
// TRUE T_head_cam and T_base_pattern). Units: mm, rad. docs/cli.md,
// "simulate head-eye".
#include <filesystem>

#include "head_eye_capture.h"
#include "simulated_head_eye_report.h"
#include "sim_cameras.h"
#include "subcommand.h"
#include "vgrasp/calib/head_eye_motion_plan.h"
#include "vgrasp/error.h"
#include "vgrasp/io/resources.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/robot/scenario_backend.h"

namespace vgrasp::cli {
namespace {

namespace fs = std::filesystem;

struct SimulateHeadEyeOptions {
  int motions = 0;
  std::string out;
  int64_t seed = -1;
  std::string scenario = "headeye";
};

int RunSimulateHeadEye(const SimulateHeadEyeOptions& opts, const Context& ctx) {
  if (opts.motions < 2)
    throw Error(ExitCode::kUsage, "--motions must be at least 2 (got " + std::to_string(opts.motions) +
                                      "): a head-eye calibration needs N+1 >= 3 poses");
  if (opts.motions > 200) throw Error(ExitCode::kUsage, "--motions must be at most 200");
  const fs::path dir(opts.out);
  const std::string dataset_path = (dir / "dataset.yaml").string(), truth_path = (dir / "truth.yaml").string();
  if (fs::exists(dir) && !fs::is_directory(dir))
    throw Error(ExitCode::kUsage, "--out must name a folder ('" + opts.out + "' is a file)", {.file = opts.out});
  for (const auto& p : {dataset_path, truth_path})
    if (fs::exists(p) && !ctx.force)
      throw Error(ExitCode::kOutputExists, "refusing to overwrite '" + p + "' (use --force)", {.file = p});

  LoadPlugins(ctx);
  const Value scenario = WithSimCameras(LoadDocument(opts.scenario, "scenarios"), {"head_left", "head_right"});
  const CalibrationBoard board = CalibrationBoard::FromScenario(scenario, opts.scenario);
  const double joint_noise = RadFromDeg(scenario.At("sim").GetDouble("joint_noise_deg", 0.0));
  // What the pipeline believes: neck kinematics and the stereo rig.
  const RobotModel model = RobotModel::FromScenario(scenario);
  const CameraModel* left = model.camera("head_left");
  const CameraModel* right = model.camera("head_right");
  if (!left || !right) throw Error(ExitCode::kConfig, "the scenario's believed robot has no head_left/head_right camera");
  const StereoRig rig(left->Clone(), right->Clone(), model.T_right_left);

  const std::string backend_name = ScenarioBackendName(scenario);
  auto backend = CreateScenarioBackend(scenario);
  const uint64_t seed = opts.seed >= 0 ? static_cast<uint64_t>(opts.seed)
                                       : static_cast<uint64_t>(scenario.GetInt("seed", 1));
  backend->Reset(seed);
  backend->SetActiveCameras({"head_left", "head_right"});
  HeadDriveOptions drive;
  if (const Value* task = scenario.Find("task")) drive.dt_s = task->GetDouble("control_period_s", drive.dt_s);
  else drive.dt_s = 1.0 / scenario.At("sim").GetDouble("control_rate_hz", 100.0);
  drive.neck_speed_rad_s = 1.0;  // below the neck's limits in the shipped scenarios
  drive.tolerance_rad = 1e-6 + 4 * joint_noise;
  drive.arm_dof = model.arms[0].dof();

  const Observation start = backend->Observe();
  const HeadEyeMotionPlan plan(model, rig, board, seed);
  if (plan.carried() && start.carrier_q.size() != model.head_carrier.dof())
    throw Error(ExitCode::kConfig, "the scenario declares a " + std::to_string(model.head_carrier.dof()) +
                                       "-joint robot.head_carrier but backend '" + backend_name + "' reports " +
                                       std::to_string(start.carrier_q.size()) + " carrier joints");
  const int poses = opts.motions + 1;
  const HeadEyeCapturer capturer(*backend, model, rig, board, drive, joint_noise);
  Progress progress("simulate head-eye", poses);
  HeadEyeCaptures c = CaptureAlongPlan(*backend, model, plan, capturer, drive, poses, start.neck_q, &progress);
  if (!c.HaveTruth())
    throw Error(ExitCode::kConfig, "backend '" + backend_name + "' gives no ground truth for the head and board '" +
                                       board.name + "' (truth.yaml needs a simulator)");

  c.dataset.setup = HeadEyeSetup::kEyeInHand;
  c.dataset.format = "vgrasp";
  c.dataset.source = dataset_path;
  fs::create_directories(dir);
  SaveHeadEyeDataset(dataset_path, c.dataset, ctx.force);
  const SimulatedHeadEyeRun run{opts.scenario, opts.out, dataset_path, truth_path, board.name,
                                seed,          opts.motions, plan.carried()};
  WriteHeadEyeTruth(run, c, model.T_head_cam, ctx.force);
  progress.Done("wrote " + dataset_path + " and " + truth_path);
  PrintHeadEyeSummary(run, c, ctx.json);
  return 0;
}

Action SetupSimulateHeadEye(CLI::App& app, Context& ctx) {
  auto opts = std::make_shared<SimulateHeadEyeOptions>();
  app.add_option("--motions", opts->motions, "Number of head motions N (N+1 poses, N >= 2)")->required();
  app.add_option("--out", opts->out, "Output folder (dataset.yaml, truth.yaml)")->required();
  app.add_option("--seed", opts->seed, "Seed for the poses and image noise (default: the scenario's)");
  app.add_option("--scenario", opts->scenario,
                 "Scenario file or embedded name (needs world.boards; with robot.head_carrier, e.g. "
                 "headeye_carrier, the carrier moves the head instead of the neck)")
      ->capture_default_str();
  AddForceFlag(app, ctx);
  AddJsonFlag(app, ctx);
  return [opts, &ctx] { return RunSimulateHeadEye(*opts, ctx); };
}

}  // namespace

VGRASP_SUBCOMMAND("simulate head-eye",
                  "Head-eye data set from simulated stereo images of a chessboard (dataset.yaml + truth.yaml)",
                  SetupSimulateHeadEye);

}  // namespace vgrasp::cli
