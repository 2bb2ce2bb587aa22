// Shared by `vgrasp run`, `vgrasp trials` and `vgrasp teach`: build an engine
// from a scenario, run it with the given subscribers, and turn the outcome into
// the summary object documented in docs/cli.md.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "vgrasp/engine/engine.h"
#include "vgrasp/engine/task_score.h"
#include "vgrasp/io/value.h"

namespace vgrasp::cli {

// Loads a scenario (file or embedded name) and checks it has a task section.
Value LoadScenario(const std::string& spec);

struct TaskRunOptions {
  uint64_t seed = 1;
  bool realtime = false;
  std::string record_dir;   // "" = no recording
  bool force = false;
  bool progress = false;    // one line per stage change on stderr
  bool progress_stdout = false;
  bool abort_on_interrupt = false;  // Ctrl-C aborts the run safely (exit 7)
};

struct TaskRunResult {
  RunSummary summary;
  TaskScore score;
  Value json;               // the summary object
};

TaskRunResult RunTask(const Value& scenario, const TaskRunOptions& options);

// success → 0, failed → kTaskFailed, aborted → kAborted.
int ExitCodeFor(const RunSummary& s);

}  // namespace vgrasp::cli
