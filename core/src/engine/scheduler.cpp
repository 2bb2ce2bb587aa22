#include "vgrasp/engine/scheduler.h"

#include <set>

#include "vgrasp/error.h"

namespace vgrasp {

std::vector<StageSpec> ParseStageSpecs(const Value& stages) {
  ProblemList problems;
  std::vector<StageSpec> specs;
  if (!stages.IsList() || stages.size() == 0) {
    problems.Add("task.stages: expected a non-empty list of stages", stages.where());
    problems.ThrowIfAny(ExitCode::kConfig);
  }
  static const std::set<std::string> kKeys = {"name", "controller", "params", "timeout_s", "fallback",
                                              "max_retries", "unseen_camera_rate_hz"};
  std::set<std::string> names;
  for (size_t i = 0; i < stages.size(); ++i) {
    const Value& s = stages[i];
    ErrorContext where = s.where();
    where.sample = static_cast<int>(i);
    if (!s.IsMap()) {
      problems.Add("stage: expected a map {name, controller, params, timeout_s, fallback}", where);
      continue;
    }
    StageSpec spec;
    for (const auto& [key, child] : s.entries())
      if (!kKeys.count(key))
        problems.Add("unknown stage key '" + key +
                         "' (valid: name, controller, params, timeout_s, fallback, max_retries, unseen_camera_rate_hz)",
                     child.where());
    try {
      spec.name = s.At("name").AsString();
      spec.controller = s.Has("controller") ? s.At("controller").AsString() : spec.name;
      if (const Value* p = s.Find("params")) {
        if (!p->IsMap() && !p->IsNull()) problems.Add("params: expected a map", p->where());
        else if (p->IsMap()) spec.params = *p;
      }
      spec.timeout_s = s.GetDouble("timeout_s", spec.timeout_s);
      spec.fallback = s.GetString("fallback", "");
      spec.max_retries = static_cast<int>(s.GetInt("max_retries", spec.max_retries));
      if (spec.max_retries < 0) problems.Add("max_retries must be >= 0", s.At("max_retries").where());
      if (const Value* r = s.Find("unseen_camera_rate_hz")) {
        if (!r->IsMap()) {
          problems.Add("unseen_camera_rate_hz: expected a map camera -> frames per second", r->where());
        } else {
          for (const auto& [camera, hz] : r->entries()) {
            const double v = hz.AsDouble();
            if (!(v > 0)) problems.Add("unseen_camera_rate_hz." + camera + " must be > 0 (frames per second)", hz.where());
            else spec.unseen_camera_rate_hz[camera] = v;
          }
        }
      }
    } catch (const Error& e) {
      for (const auto& p : e.problems()) problems.Add(p.message, p.where);
      continue;
    }
    if (!names.insert(spec.name).second) problems.Add("duplicate stage name '" + spec.name + "'", where);
    specs.push_back(std::move(spec));
  }
  for (size_t i = 0; i < specs.size(); ++i) {
    if (!specs[i].fallback.empty() && !names.count(specs[i].fallback)) {
      std::string known;
      for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
      ErrorContext where = stages[i].where();
      where.key = "task.stages[" + std::to_string(i) + "].fallback";
      problems.Add("fallback '" + specs[i].fallback + "' is not a stage of this task (stages: " + known + ")", where);
    }
  }
  problems.ThrowIfAny(ExitCode::kConfig);
  return specs;
}

Scheduler::Scheduler(std::vector<StageSpec> stages)
    : stages_(std::move(stages)), retries_(stages_.size(), 0) {
  VGRASP_CHECK(!stages_.empty());
}

int Scheduler::IndexOf(const std::string& name) const {
  for (size_t i = 0; i < stages_.size(); ++i)
    if (stages_[i].name == name) return static_cast<int>(i);
  return -1;
}

void Scheduler::Start(double time_s) {
  history_.clear();
  std::fill(retries_.begin(), retries_.end(), 0);
  finished_ = false;
  EnterIndex(0, time_s);
}

void Scheduler::EnterIndex(int index, double time_s) {
  index_ = index;
  start_s_ = time_s;
  history_.push_back({stages_[index].name, "running", "", time_s, time_s});
}

void Scheduler::Leave(const std::string& outcome, const std::string& reason, double time_s) {
  if (history_.empty()) return;
  history_.back().outcome = outcome;
  history_.back().reason = reason;
  history_.back().end_s = time_s;
}

Scheduler::Transition Scheduler::Update(const StageStatus& status, double time_s) {
  Transition t;
  if (finished_) return t;
  const StageSpec& spec = current();
  if (!history_.empty()) history_.back().end_s = time_s;
  if (status.state == StageState::kRunning) {
    if (spec.timeout_s > 0 && time_s - start_s_ > spec.timeout_s) {
      t = {Decision::kFailed, "timeout",
           "watchdog: stage '" + spec.name + "' exceeded its timeout of " + std::to_string(spec.timeout_s) + " s"};
      Leave(t.outcome, t.reason, time_s);
      finished_ = true;
    }
    return t;
  }
  t.outcome = StageStateName(status.state);
  t.reason = status.reason;
  if (status.state == StageState::kDone) {
    Leave(t.outcome, t.reason, time_s);
    if (index_ + 1 < static_cast<int>(stages_.size())) {
      t.decision = Decision::kNext;
      EnterIndex(index_ + 1, time_s);
    } else {
      t.decision = Decision::kSucceeded;
      finished_ = true;
    }
    return t;
  }
  // kLost / kFailed: fallback with bounded retries.
  const int target = spec.fallback.empty() ? -1 : IndexOf(spec.fallback);
  if (target >= 0 && retries_[index_] < spec.max_retries) {
    ++retries_[index_];
    t.decision = Decision::kFallback;
    t.reason += " → fallback to '" + spec.fallback + "' (retry " + std::to_string(retries_[index_]) + "/" +
                std::to_string(spec.max_retries) + ")";
    Leave(t.outcome, t.reason, time_s);
    EnterIndex(target, time_s);
    return t;
  }
  t.decision = Decision::kFailed;
  if (target >= 0) t.reason += " (no retries left: " + std::to_string(spec.max_retries) + " used)";
  Leave(t.outcome, t.reason, time_s);
  finished_ = true;
  return t;
}

void Scheduler::Stop(const std::string& outcome, const std::string& reason, double time_s) {
  if (finished_) return;
  Leave(outcome, reason, time_s);
  finished_ = true;
}

}  // namespace vgrasp
