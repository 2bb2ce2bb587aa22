// vgrasp teach [--scenario S] --out f_star.yaml: teach-by-showing for the
// precise-alignment stage (chapter §5, eq. 45). In the simulator, the robot is
// "shown" the grasp: base and hands are servoed on GROUND TRUTH to the taught
// pre-grasp poses (task.target.pregrasp, relative to the true valve), then the
// wrist cameras' green-mark features f* = (u, v, s, θ) are recorded, averaged
// over a few frames, together with the mark's plane normal in each wrist camera
// (`normal_in_cam`, for precise_align's tilt control: the quad detector + the
// monocular pose estimator the stage is configured with). This is the one place where truth drives the robot: it plays
// the operator who positions the hand by hand. The pipeline never reads truth.
#include <cmath>
#include <fstream>
#include <iostream>

#include "run_task.h"
#include "subcommand.h"
#include "teach_features.h"
#include "vgrasp/control/task_target.h"
#include "vgrasp/control/valve_frame.h"
#include "vgrasp/engine/frame_tree.h"
#include "vgrasp/engine/safety_layer.h"
#include "vgrasp/io/yaml.h"
#include "vgrasp/math/rotation.h"

namespace vgrasp::cli {
namespace {

struct TeachOptions {
  std::string scenario = "valve";
  std::string out;
  int frames = 5;
  double max_time_s = 120;
  bool verbose = false;
};

const StageSpec* FindStage(const std::vector<StageSpec>& stages, const std::string& controller) {
  for (const auto& s : stages)
    if (s.controller == controller) return &s;
  return nullptr;
}

int RunTeach(const TeachOptions& opts, const Context& ctx) {
  LoadPlugins(ctx);
  Value scenario = LoadScenario(opts.scenario);
  // Teaching needs only the wrist cameras: do not render the head ones.
  if (scenario.Has("sim") && scenario.At("sim").IsMap()) {
    Value sim = scenario.At("sim");
    Value cams = Value::List();
    for (const char* c : {"wrist_left", "wrist_right"}) cams.Append(Value(c));
    sim.Set("cameras", cams);
    scenario.Set("sim", sim);
  }
  if (!ctx.force && std::ifstream(opts.out).good())
    throw Error(ExitCode::kOutputExists, "output exists (use --force to overwrite)", {opts.out});
  Engine::Setup setup = Engine::Setup::FromScenario(scenario, 1);
  RobotBackend& backend = *setup.backend;
  backend.Reset(1);
  if (!backend.Truth())
    throw Error(ExitCode::kConfig, "teach-by-showing needs a backend with ground truth (the simulator): backend '" +
                                       scenario.At("backend").At("name").AsString() + "' has none");
  const Value& task = scenario.At("task");
  const TaskTarget target = TaskTarget::FromValue(task.Find("target"));
  for (int arm : setup.arms)
    if (!target.T_valve_pregrasp[arm])
      throw Error(ExitCode::kConfig, std::string("teach: task.target.pregrasp.") + kArmNames[arm] +
                                         " is needed (the pose to show the hand to)", task.where());
  const StageSpec* coarse = FindStage(setup.stages, "coarse_align");
  const StageSpec* precise = FindStage(setup.stages, "precise_align");
  if (!precise) throw Error(ExitCode::kConfig, "the task has no precise_align stage: nothing to teach", {scenario.where().file});
  const double standoff = coarse ? coarse->params.GetDouble("standoff_mm", 620) : 620;
  const double lateral = coarse ? coarse->params.GetDouble("lateral_offset_mm", 0) : 0;
  const RobotModel& model = setup.model;
  SafetyLayer safety(setup.limits, &model);
  const double dt = setup.control_period_s;

  auto truth_T = [&](const std::string& name) {
    const auto t = backend.Truth();
    auto it = t->T_world.find(name);
    if (it == t->T_world.end()) throw Error(ExitCode::kConfig, "the backend's truth has no frame '" + name + "'");
    return it->second;
  };
  // The true rectangle pose as the pose estimator reports it: z away from the camera.
  const Transform T_world_rect = truth_T("red_mark") * MakeTransform(RotX(M_PI), Eigen::Vector3d::Zero());

  bool base_done = false;
  std::array<bool, 2> arm_done = {false, false};
  double t = 0;
  Observation obs;
  while (true) {
    obs = backend.Observe();
    t = obs.time_s;
    if (t > opts.max_time_s)
      throw Error(ExitCode::kTaskFailed, "teach: could not reach the taught pose within " +
                                             std::to_string(opts.max_time_s) + " s (unreachable pre-grasp pose?)");
    const Transform T_world_base = truth_T("base");
    const Transform T_base_valve = ValveFrameFromRect(T_world_base.inverse() * T_world_rect);
    Command cmd = Command::Zero(model.arms[0].dof());
    // Base: stand `standoff` in front of the mark, facing it (as coarse_align would).
    Eigen::Vector3d n = T_base_valve.linear().col(2);
    n.z() = 0;
    n.normalize();
    const Eigen::Vector3d p_star =
        T_base_valve.translation() - standoff * n + lateral * Eigen::Vector3d(-n.y(), n.x(), 0);
    const double yaw = std::atan2(n.y(), n.x());
    if (!base_done) {
      cmd.base_velocity = Eigen::Vector3d(1.0 * p_star.x(), 1.0 * p_star.y(), 1.5 * yaw);
      if (p_star.head<2>().norm() < 0.5 && std::abs(yaw) < 2e-4) base_done = true;
    } else {
      bool all = true;
      for (int arm : setup.arms) {
        const Transform T_base_hand = T_world_base.inverse() * truth_T(std::string("hand_") + kArmNames[arm]);
        const Transform goal = T_base_valve * *target.T_valve_pregrasp[arm];
        const PoseDifference d = ComparePoses(goal, T_base_hand);
        arm_done[arm] = d.translation_mm < 0.02 && d.rotation_rad < 2e-4;
        all = all && arm_done[arm];
        Twist tw;
        tw << 2.0 * (goal.translation() - T_base_hand.translation()),
            2.0 * (T_base_hand.linear() * AxisAngleFromRotation(T_base_hand.linear().transpose() * goal.linear()));
        cmd.arm_q_dot[arm] = ResolveHandTwist(model.arms[arm], obs.arms[arm].q, tw);
      }
      if (all) break;
    }
    uint32_t flags = 0;
    backend.Apply(safety.Clamp(cmd, obs, dt, &flags));
    backend.Advance(dt);
    if (opts.verbose && std::fmod(t + 1e-9, 1.0) < dt) {
      std::cerr << "t " << t << " base err " << p_star.head<2>().norm() << " mm " << yaw << " rad";
      for (int arm : setup.arms) {
        const Transform T_base_hand = T_world_base.inverse() * truth_T(std::string("hand_") + kArmNames[arm]);
        const Transform goal = T_base_valve * *target.T_valve_pregrasp[arm];
        const PoseDifference d = ComparePoses(goal, T_base_hand);
        std::cerr << " | " << kArmNames[arm] << " " << d.translation_mm << " mm " << DegFromRad(d.rotation_rad)
                  << " deg q " << obs.arms[arm].q.transpose();
      }
      std::cerr << " flags " << flags << "\n";
    }
  }
  // Hold still and record the features on fresh frames.
  const TeachPerception perception = TeachPerception::ForStage(*precise);
  Value f_star = Value::Map();
  Value taught = Value::Map();
  for (int arm : setup.arms) {
    const std::string cam = std::string("wrist_") + kArmNames[arm];
    f_star.Set(kArmNames[arm], RecordWristFeatures(backend, safety, model, perception, cam, opts.frames, dt, &obs));
    t = obs.time_s;
    const Transform T_world_base = truth_T("base");
    const Transform T_base_valve = ValveFrameFromRect(T_world_base.inverse() * T_world_rect);
    taught.Set(kArmNames[arm], TransformToValue(T_base_valve.inverse() * T_world_base.inverse() *
                                                truth_T(std::string("hand_") + kArmNames[arm])));
  }
  Value doc = Value::Map();
  doc.Set("units", "px");
  doc.Set("comment", "f* = (u, v, s, theta) of the green handle marks at the taught pre-grasp poses, and the mark's "
          "unit plane normal in the wrist camera (normal_in_cam) (vgrasp teach)");
  doc.Set("scenario", scenario.where().file);
  doc.Set("f_star", f_star);
  doc.Set("T_valve_hand_taught", taught);
  SaveTextFile(opts.out, ToYaml(doc), ctx.force);
  if (ctx.json) {
    PrintJson(doc);
  } else {
    std::cout << "taught f* (" << opts.frames << " frames each) at t = " << t << " s:\n" << ToYaml(f_star)
              << "written to " << opts.out << " (copy f_star into the scenario's task: section)\n";
  }
  return 0;
}

Action SetupTeach(CLI::App& app, Context& ctx) {
  auto opts = std::make_shared<TeachOptions>();
  app.add_option("--scenario", opts->scenario, "Scenario file or embedded name (default: valve)");
  app.add_option("--out", opts->out, "Output YAML with f* per arm")->required();
  app.add_option("--frames", opts->frames, "Frames averaged per camera")->check(CLI::PositiveNumber);
  app.add_flag("-v,--verbose", opts->verbose, "Print the servo errors every simulated second");
  AddJsonFlag(app, ctx);
  AddForceFlag(app, ctx);
  return [opts, &ctx] { return RunTeach(*opts, ctx); };
}

}  // namespace

VGRASP_SUBCOMMAND("teach", "Teach-by-showing: record the wrist features f* at the taught pre-grasp pose (simulator)",
                  SetupTeach);

}  // namespace vgrasp::cli
