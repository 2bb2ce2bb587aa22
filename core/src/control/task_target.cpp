#include "vgrasp/control/task_target.h"

#include <cmath>
#include <functional>

#include "vgrasp/error.h"
#include "vgrasp/io/pose_value.h"

namespace vgrasp {
namespace {

// Collects an Error's problems under `key` instead of stopping at the first.
void Try(ProblemList& problems, const Value& at, const std::string& key, const std::function<void()>& read) {
  try {
    read();
  } catch (const Error& e) {
    for (const Problem& p : e.problems()) {
      ErrorContext where = p.where.file.empty() ? at.where() : p.where;
      where.key = key;
      problems.Add("task.target." + key + ": " + p.message, where);
    }
  }
}

Eigen::VectorXd FiniteNumbers(const Value& v, int n, bool positive) {
  if (!v.IsList() || static_cast<int>(v.size()) != n) v.Fail("expected " + std::to_string(n) + " numbers");
  Eigen::VectorXd out(n);
  for (int i = 0; i < n; ++i) {
    const Value& x = v[static_cast<size_t>(i)];
    if (!x.IsNumber() || !std::isfinite(x.AsDouble())) x.Fail("expected finite numbers");
    if (positive && !(x.AsDouble() > 0)) x.Fail("must be > 0");
    out[i] = x.AsDouble();
  }
  return out;
}

}  // namespace

TaskTarget TaskTarget::FromValue(const Value* target) {
  TaskTarget t;
  if (!target || target->IsNull()) return t;
  if (!target->IsMap()) target->Fail("task.target: expected a map (keys: mark_size_mm, pregrasp, axis_point_in_valve_mm)");
  ProblemList problems;
  for (const auto& [key, v] : target->entries()) {
    if (key == "mark_size_mm") {
      Try(problems, v, key, [&, &v = v] { t.mark_size_mm = Eigen::Vector2d(FiniteNumbers(v, 2, true)); });
    } else if (key == "axis_point_in_valve_mm") {
      Try(problems, v, key, [&, &v = v] { t.p_valve_axis = Eigen::Vector3d(FiniteNumbers(v, 3, false)); });
    } else if (key == "pregrasp") {
      if (!v.IsMap()) {
        problems.Add("task.target.pregrasp: expected a map {left: pose, right: pose}", v.where());
        continue;
      }
      for (const auto& [arm, pose] : v.entries()) {
        const int index = arm == "left" ? 0 : arm == "right" ? 1 : -1;
        if (index < 0) {
          problems.Add("task.target.pregrasp: unknown arm '" + arm + "' (valid: left, right)", pose.where());
          continue;
        }
        Try(problems, pose, "pregrasp." + arm, [&, &pose = pose] { t.T_valve_pregrasp[index] = ReadPose(pose); });
      }
    } else {
      problems.Add("task.target: unknown key '" + key + "' (valid: mark_size_mm, pregrasp, axis_point_in_valve_mm)",
                   v.where());
    }
  }
  problems.ThrowIfAny(ExitCode::kConfig);
  return t;
}

}  // namespace vgrasp
