// vgrasp::RobotBackend — the `robot_backend` component kind: the one interface
// both the simulator (`sim`) and a real robot bridge implement.
//
// Per control cycle the engine calls Observe(), computes a Command, then Apply()
// and Advance(dt). A simulated backend advances its own simulated clock; a real
// one waits on the wall clock. Ground truth is offered only for scoring and
// display (nothing in the pipeline may read it).
//
// Command timeout (part of the contract): a command holds for at most the
// backend's `command_timeout_s` of its own time after the Apply() that sent it;
// with no newer Apply() by then, every actuator stops (velocities zero, grippers
// stopped where they are) until the next one — a paused, hung or dead engine
// must not leave the robot moving. A backend keeps a CommandTimeout for this.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vgrasp/clock.h"
#include "vgrasp/io/value.h"
#include "vgrasp/plugin/component.h"
#include "vgrasp/robot/observation.h"

namespace vgrasp {

// True world state, simulator only: every frame's true pose in `world` plus
// named scalars (valve_angle_rad, ...).
struct GroundTruth {
  std::map<std::string, Transform> T_world;  // "base", "head", "head_left", "hand_left", "valve", ...
  std::map<std::string, double> scalars;
  std::map<std::string, bool> flags;         // "grasped_left", ...
};

// What the consumers of a camera need from its next frames.
struct CameraHint {
  // Only this region will be read (the tracking window around the last
  // detection): a backend may read out / render just that and mark the frame's
  // Image::valid. nullopt = the whole image.
  std::optional<ImageRect> window;
  // false: nobody looked at this camera in the last cycle; its frames may be skipped.
  bool wanted = true;
  // > 0: at most one frame per this many seconds (a camera watched only for a
  // mark to appear); 0 = the camera's own rate.
  double min_period_s = 0;
  bool operator==(const CameraHint& o) const {
    return window == o.window && wanted == o.wanted && min_period_s == o.min_period_s;
  }
  bool operator!=(const CameraHint& o) const { return !(*this == o); }
};

// The command timeout's bookkeeping: call Applied() in Apply() and Expires(dt)
// as each Advance(dt) begins; while it returns true, drive Command::Stop instead
// of the last command. timeout_s <= 0: never (only for hand-driven tests).
class CommandTimeout {
 public:
  static constexpr double kDefaultS = 0.1;  // ten 100 Hz control cycles
  explicit CommandTimeout(double timeout_s = kDefaultS) : timeout_s_(timeout_s) {}
  void Applied() { since_apply_s_ = 0; }
  bool Expires(double dt_s) {
    // The slack keeps ten 0.01 s steps (summing to 0.0999…) inside a 0.1 s timeout.
    const bool expired = timeout_s_ > 0 && since_apply_s_ >= timeout_s_ - 1e-9;
    since_apply_s_ += dt_s;
    return expired;
  }
  double timeout_s() const { return timeout_s_; }

 private:
  double timeout_s_;
  double since_apply_s_ = 0;
};

class RobotBackend : public Component {
 public:
  static constexpr const char* kKind = kind::kRobotBackend;
  ~RobotBackend() override;

  // Back to the initial state (the scenario's), with a random seed.
  virtual void Reset(uint64_t seed) = 0;
  virtual Observation Observe() = 0;
  // Apply a (already safety-clamped) command for the coming cycle (it expires
  // after the command timeout, see above).
  virtual void Apply(const Command& command) = 0;
  // Let dt_s pass (simulate or wait).
  virtual void Advance(double dt_s) = 0;
  virtual Clock& clock() = 0;

  virtual std::optional<GroundTruth> Truth() const { return std::nullopt; }

  // Hint from the engine: only these cameras are needed from now on (empty = all),
  // so a simulator may skip rendering the others. Default: ignored.
  virtual void SetActiveCameras(const std::vector<std::string>& /*cameras*/) {}

  // Hint from the engine (perception.camera_windows, docs/architecture.md "Tracking
  // windows"): per camera, what its next frames need. Replaces the previous hints;
  // a camera without an entry is delivered whole at its own rate. Default: ignored
  // (a backend that ignores it delivers full frames, which is always correct).
  virtual void SetCameraHints(const std::map<std::string, CameraHint>& /*hints*/) {}
};

}  // namespace vgrasp
