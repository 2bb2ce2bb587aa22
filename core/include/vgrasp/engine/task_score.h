// vgrasp::TaskScorer — scores a run against the simulator's ground truth, for
// summaries, trials and benchmarks ONLY: it subscribes to the event bus and reads
// RobotBackend::Truth() when the precise-alignment stage ends (hand–handle
// alignment per hand) and when the task finishes (valve angle). Nothing in the
// pipeline sees what it reads. With a backend without truth, every score stays unset.
//
// Alignment error of a hand, against the nearest handle (truth frames
// "handle_<j>": origin at the handle's root, z along the handle axis out of the
// valve): mm = distance of the hand origin (between the fingertips) from the
// handle axis; deg = angle between the hand's approach axis z and −z of the
// handle. These are the two quantities a grasp of the handle depends on (the
// position along the handle is set by the force-guided advance). Scalar
// "valve_angle_rad" gives the valve angle.
#pragma once

#include <array>
#include <optional>
#include <string>

#include "vgrasp/engine/event_bus.h"
#include "vgrasp/engine/scheduler.h"
#include "vgrasp/robot/robot_backend.h"

namespace vgrasp {

struct TaskScore {
  std::array<std::optional<double>, 2> alignment_error_mm, alignment_error_deg;  // per hand
  std::optional<double> valve_angle_deg;  // turned since the start (truth)
};

class TaskScorer : public EventSubscriber {
 public:
  // `align_stage`: the stage name after which alignment is scored ("" = the
  // first stage whose controller is precise_align, else the last-but-one stage).
  TaskScorer(const RobotBackend* backend, const std::vector<StageSpec>& stages, std::string align_stage = "");
  void OnEvent(const Event& event) override;
  const TaskScore& score() const { return score_; }
  // Scores the current truth now (alignment and valve angle).
  void ScoreAlignmentNow();

 private:
  const RobotBackend* backend_;
  std::string align_stage_;
  std::optional<double> valve_angle0_;
  TaskScore score_;
};

}  // namespace vgrasp
