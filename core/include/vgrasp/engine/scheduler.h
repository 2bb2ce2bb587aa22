// vgrasp::Scheduler — the chapter's Fig. 6: holds the task's stage sequence (from
// the scenario's `task.stages`, never hard-coded), decides which stage runs, and
// applies fallbacks with bounded retries. It knows nothing about robots; the
// engine feeds it each stage's status and the clock.
//
//   task:
//     stages:
//       - {name: approach, controller: approach, timeout_s: 60, fallback: search, max_retries: 3,
//          params: {stop_distance_mm: 2000}}
//
// Transitions: kDone → next stage (after the last: success). kLost/kFailed →
// the stage's fallback if it has one and retries remain, else the task fails.
// Timeout (watchdog) → the task fails (safely: the engine stops the robot).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "vgrasp/control/stage_controller.h"
#include "vgrasp/io/value.h"

namespace vgrasp {

struct StageSpec {
  std::string name;        // unique within the task
  std::string controller;  // stage_controller component name
  Value params = Value::Map();
  double timeout_s = 120;  // watchdog; <= 0: none
  std::string fallback;    // stage to go back to on kLost/kFailed ("" = none)
  int max_retries = 3;     // fallbacks allowed from this stage per run
  // Tracking windows only (perception.camera_windows): a camera in which this
  // stage's detector currently finds nothing gets at most this many frames per
  // second (a camera watched only for a completion check). Absent: its own rate.
  std::map<std::string, double> unseen_camera_rate_hz;
};

// Parses `task.stages`; throws Error(kConfig) listing every problem (unknown
// fallback names, duplicates, missing keys, an empty list).
std::vector<StageSpec> ParseStageSpecs(const Value& stages);

struct StageRecord {
  std::string name;
  std::string outcome;  // done|failed|lost|timeout|aborted|error|running
  std::string reason;
  double start_s = 0, end_s = 0;
};

class Scheduler {
 public:
  enum class Decision { kStay, kNext, kFallback, kSucceeded, kFailed };
  struct Transition {
    Decision decision = Decision::kStay;
    std::string outcome;  // of the stage left
    std::string reason;
  };

  explicit Scheduler(std::vector<StageSpec> stages);

  const std::vector<StageSpec>& stages() const { return stages_; }
  int current_index() const { return index_; }
  const StageSpec& current() const { return stages_.at(index_); }
  bool finished() const { return finished_; }
  double stage_start_s() const { return start_s_; }

  // Starts the first stage at time t.
  void Start(double time_s);
  // Feeds this cycle's status; moves to the next stage on a decision other than
  // kStay (the engine then calls Enter on the new stage). Watchdog included.
  Transition Update(const StageStatus& status, double time_s);
  // Ends the current stage with `outcome` (abort, plugin error) and finishes.
  void Stop(const std::string& outcome, const std::string& reason, double time_s);

  // One record per stage visit, in order (a stage retried appears twice).
  const std::vector<StageRecord>& history() const { return history_; }
  int retries(int stage_index) const { return retries_.at(stage_index); }

 private:
  int IndexOf(const std::string& name) const;
  void Leave(const std::string& outcome, const std::string& reason, double time_s);
  void EnterIndex(int index, double time_s);
  std::vector<StageSpec> stages_;
  std::vector<int> retries_;
  std::vector<StageRecord> history_;
  int index_ = 0;
  double start_s_ = 0;
  bool finished_ = false;
};

}  // namespace vgrasp
