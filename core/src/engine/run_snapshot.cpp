#include "vgrasp/engine/run_snapshot.h"

#include <utility>

namespace vgrasp {

RunSnapshot MakeRunSnapshot(EngineState state, const Telemetry& t, const std::optional<GroundTruth>& truth,
                            const RobotModel& model, const std::optional<Eigen::Vector2d>& mark_size_mm) {
  RunSnapshot snap;
  snap.state = state;
  snap.cycle = t.cycle;
  snap.time_s = t.time_s;
  snap.stage = t.stage;
  snap.time_in_stage_s = t.time_in_stage_s;
  snap.error_norm = t.error_norm;
  snap.T_base = t.frames.frames();
  snap.features = t.features;
  snap.errors = t.errors;
  snap.command = t.command;
  snap.safety_flags = t.safety_flags;
  if (truth) {
    snap.T_world_true = truth->T_world;
    snap.truth_scalars = truth->scalars;
  }
  // The believed mark through the believed head cameras: the operator sees at a
  // glance whether the estimate sits on the red square.
  if (!mark_size_mm || !t.frames.Has("valve")) return snap;
  const double hx = 0.5 * mark_size_mm->x(), hy = 0.5 * mark_size_mm->y();
  for (const char* cam : {"head_left", "head_right"}) {
    const CameraModel* camera = model.camera(cam);
    if (!camera || !t.frames.Has(cam)) continue;
    const Transform T_cam_valve = t.frames.Get(cam, "valve");
    std::vector<Eigen::Vector2d> px;
    for (auto [sx, sy] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}})
      if (auto p = camera->Project(T_cam_valve * Eigen::Vector3d(sx * hx, sy * hy, 0))) px.push_back(*p);
    if (px.size() == 4) snap.reprojected_mark[cam] = px;
  }
  return snap;
}

}  // namespace vgrasp
