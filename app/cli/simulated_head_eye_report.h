// What `vgrasp simulate head-eye` writes besides dataset.yaml: truth.yaml (the
// simulator's TRUE T_head_cam and T_base_pattern) and the summary on stdout
// (text, or one JSON line with --json): the measured board poses against the
// truth. Units: mm, deg in the summary.
#pragma once

#include <cstdint>
#include <string>

#include "head_eye_capture.h"

namespace vgrasp::cli {

// What a `simulate head-eye` run was and where it wrote.
struct SimulatedHeadEyeRun {
  std::string scenario, out, dataset_path, truth_path, board;
  uint64_t seed = 0;
  int motions = 0;
  bool carried = false;  // moved by the head carrier, not the neck
};

void WriteHeadEyeTruth(const SimulatedHeadEyeRun& run, const HeadEyeCaptures& captures,
                       const Transform& believed_T_head_cam, bool force);

void PrintHeadEyeSummary(const SimulatedHeadEyeRun& run, const HeadEyeCaptures& captures, bool json);

}  // namespace vgrasp::cli
