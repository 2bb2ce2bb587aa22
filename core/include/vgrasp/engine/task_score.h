// vgrasp::TaskScorer — scores a run against the simulator's ground truth, for
// summaries, trials and benchmarks ONLY: it subscribes to the event bus and reads
// RobotBackend::Truth() when the precise-alignment stage ends (hand–handle
// alignment per hand) and when the task finishes (valve angle). Nothing in the
// pipeline sees what it reads. With a backend without truth, every score stays unset.
//
// Truth keys used: T_world "hand_<arm>" and "grasp_<arm>" (the pose the hand should
// have to grasp that handle), scalar "valve_angle_rad".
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
