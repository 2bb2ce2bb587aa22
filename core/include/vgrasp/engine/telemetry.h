// Telemetry and events the engine publishes (see event_bus.h). One Telemetry per
// control cycle: every believed frame, what the stage saw (features), its errors,
// the intent it asked for and the command actually sent after the safety layer.
// Units mm, rad, s. Features are typed (stage_features.h); the stage's errors are
// a free-form Value so a new stage can report new quantities without changing
// this header.
#pragma once

#include <cstdint>
#include <string>

#include "vgrasp/engine/frame_tree.h"
#include "vgrasp/engine/stage_features.h"
#include "vgrasp/io/value.h"
#include "vgrasp/robot/observation.h"

namespace vgrasp {

// Which safety limits bit in this cycle (bit set, OR-ed).
enum SafetyFlag : uint32_t {
  kClampVelocity = 1u << 0,
  kClampAcceleration = 1u << 1,
  kClampJointLimit = 1u << 2,
  kClampWorkspace = 1u << 3,
  kSafetyAbort = 1u << 4,
  kNonFiniteCommand = 1u << 5,
  kNonFiniteObservation = 1u << 6,  // a joint reading was NaN/Inf: that chain held still
};

struct Telemetry {
  int64_t cycle = 0;
  double time_s = 0;          // backend clock
  std::string stage;          // current stage name ("" when none)
  double time_in_stage_s = 0;
  double error_norm = 0;      // the stage's own error measure
  FrameTree frames;           // believed frames
  FeatureReport features;         // per camera read this cycle
  Value errors = Value::Map();    // e.g. {e_x_mm: .., e_y_mm: ..}
  Command command;            // after the safety layer
  uint32_t safety_flags = 0;
};

enum class EventType {
  kStateChanged,   // engine state (message = new state name)
  kStageEntered,   // stage, message = why
  kStageLeft,      // stage, outcome (done|failed|lost|timeout|aborted|error), message = reason
  kTelemetry,      // telemetry (+ observation)
  kLog,            // message
  kFinished,       // outcome (success|failed|aborted), message
};
const char* EventTypeName(EventType type);

struct Event {
  EventType type = EventType::kLog;
  double time_s = 0;
  std::string stage;
  std::string outcome;
  std::string message;
  // Valid only during the subscriber call (copy what you keep).
  const Telemetry* telemetry = nullptr;
  const Observation* observation = nullptr;
};

// Telemetry as a Value (for JSON lines). Frames as {p_mm: [3], q_wxyz: {w,x,y,z}}.
Value TelemetryToValue(const Telemetry& t);
Value CommandToValue(const Command& c);

}  // namespace vgrasp
