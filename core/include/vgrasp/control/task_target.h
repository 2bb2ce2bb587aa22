// vgrasp::TaskTarget — the engine's BELIEVED model of the target (the scenario's
// `task.target`), parsed and validated once at set-up and handed to every stage
// through StageContext::target(). Everything is in the VALVE frame the stages
// build from the red mark: origin at the mark centre, z = the mark normal away
// from the robot, y = down in the mark plane, x = y × z. Units mm.
//
//   task:
//     target:
//       mark_size_mm: [100, 100]
//       pregrasp: {left: {p_mm: [-150, 0, -69], rpy_deg: [0, 0, 90]}, right: ...}
//       axis_point_in_valve_mm: [0, 0, 40]     # optional, default the mark centre
//
// Each member is optional here; a stage that needs one checks it in
// StageController::Prepare (so its absence is a set-up error, not a mid-run one).
#pragma once

#include <Eigen/Core>

#include <array>
#include <optional>

#include "vgrasp/io/value.h"
#include "vgrasp/math/rigid_transform.h"

namespace vgrasp {

struct TaskTarget {
  std::optional<Eigen::Vector2d> mark_size_mm;  // red mark width, height (> 0)
  // Pre-grasp hand poses, indexed by arm (0 = left, 1 = right).
  std::array<std::optional<Transform>, 2> T_valve_pregrasp;
  // A point of the valve's turning axis (default: the mark centre).
  std::optional<Eigen::Vector3d> p_valve_axis;

  // Area of the red mark (mm²), 0 when its size is not given.
  double mark_area_mm2() const { return mark_size_mm ? mark_size_mm->x() * mark_size_mm->y() : 0; }

  // From `task.target` (nullptr or absent: an empty target). Throws
  // Error(kConfig) listing every problem, each naming `task.target.<key>`:
  // unknown keys, wrong types, non-finite or non-positive sizes, bad poses.
  static TaskTarget FromValue(const Value* target);
};

}  // namespace vgrasp
