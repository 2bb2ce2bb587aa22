#include "vgrasp/engine/telemetry.h"

#include <Eigen/Geometry>

#include "vgrasp/control/stage_controller.h"
#include "vgrasp/io/yaml.h"

namespace vgrasp {

const char* EventTypeName(EventType type) {
  switch (type) {
    case EventType::kStateChanged: return "state";
    case EventType::kStageEntered: return "stage_entered";
    case EventType::kStageLeft: return "stage_left";
    case EventType::kTelemetry: return "telemetry";
    case EventType::kLog: return "log";
    case EventType::kFinished: return "finished";
  }
  return "?";
}

const char* StageStateName(StageState s) {
  switch (s) {
    case StageState::kRunning: return "running";
    case StageState::kDone: return "done";
    case StageState::kFailed: return "failed";
    case StageState::kLost: return "lost";
  }
  return "?";
}

namespace {
Value Vec(const Eigen::VectorXd& v) {
  Value l = Value::List();
  for (int i = 0; i < v.size(); ++i) l.Append(Value(v[i]));
  return l;
}
const char* GripperName(GripperCommand g) {
  switch (g) {
    case GripperCommand::kHold: return "hold";
    case GripperCommand::kOpen: return "open";
    case GripperCommand::kClose: return "close";
    case GripperCommand::kStop: return "stop";
  }
  return "?";
}
}  // namespace

Value CommandToValue(const Command& c) {
  Value v = Value::Map();
  v.Set("base_velocity", Vec(c.base_velocity));
  v.Set("neck_q_dot", Vec(c.neck_q_dot));
  Value arms = Value::List();
  for (const auto& q : c.arm_q_dot) arms.Append(Vec(q));
  v.Set("arm_q_dot", arms);
  Value g = Value::List();
  for (auto gc : c.gripper) g.Append(Value(GripperName(gc)));
  v.Set("gripper", g);
  return v;
}

Value TelemetryToValue(const Telemetry& t) {
  Value v = Value::Map();
  v.Set("cycle", static_cast<int64_t>(t.cycle));
  v.Set("time_s", t.time_s);
  v.Set("stage", t.stage);
  v.Set("time_in_stage_s", t.time_in_stage_s);
  v.Set("error_norm", t.error_norm);
  Value frames = Value::Map();
  for (const auto& [name, T] : t.frames.frames()) {
    Value f = Value::Map();
    f.Set("p_mm", Vec(T.translation()));
    const Eigen::Quaterniond q(T.rotation());
    Value qv = Value::Map();
    qv.Set("w", q.w());
    qv.Set("x", q.x());
    qv.Set("y", q.y());
    qv.Set("z", q.z());
    f.Set("q", qv);
    frames.Set(name, f);
  }
  v.Set("T_base", frames);
  v.Set("features", FeaturesToValue(t.features));
  v.Set("errors", t.errors);
  v.Set("command", CommandToValue(t.command));
  v.Set("safety_flags", static_cast<int64_t>(t.safety_flags));
  return v;
}

}  // namespace vgrasp
