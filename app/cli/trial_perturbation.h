// How `vgrasp trials` randomises each trial: a perturbed copy of the scenario —
// valve pose, robot start pose, image noise, and optionally head-eye and arm
// joint-offset errors injected into the BELIEVED model (the truth stays the
// scenario's). Deterministic for a trial seed. Units: mm, deg as named.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "vgrasp/io/value.h"

namespace vgrasp::cli {

struct TrialPerturbation {
  double valve_xy_mm = 300, valve_yaw_deg = 10;   // ± uniform
  double start_xy_mm = 300, start_yaw_deg = 20;   // ± uniform
  double noise_min = 0.5, noise_max = 3.0;        // image noise σ, uniform (8-bit levels)
  double head_eye_error_deg = 0, head_eye_error_mm = 0;  // fixed size, random direction
  double joint_offset_error_deg = 0;              // σ per arm joint
};

// `base` perturbed for the trial with seed `trial_seed`; *what lists what was drawn.
Value PerturbScenario(const Value& base, const TrialPerturbation& perturbation, uint64_t trial_seed, Value* what);

// The node at `path` through nested maps, or nullptr.
const Value* FindPath(const Value& node, const std::vector<std::string>& path);

}  // namespace vgrasp::cli
