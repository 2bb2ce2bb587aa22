// See simulated_head_eye_report.h.
#include "simulated_head_eye_report.h"

#include <algorithm>
#include <cmath>
#include <iostream>

#include "vgrasp/io/yaml.h"
#include "vgrasp/math/rotation.h"

namespace vgrasp::cli {
namespace {

// Measured T_cam_pattern against the truth, over all samples (summary only).
struct BoardPoseErrors {
  double rms_rotation_deg = 0, max_rotation_deg = 0, rms_translation_mm = 0, max_translation_mm = 0;
  double reprojection_rms_px = 0;
};

BoardPoseErrors CompareWithTruth(const HeadEyeCaptures& c) {
  double sum_rot2 = 0, sum_tr2 = 0, max_rot = 0, max_tr = 0, sum_px2 = 0;
  const auto& samples = c.dataset.samples;
  for (size_t k = 0; k < samples.size(); ++k) {
    const PoseDifference d = ComparePoses(c.T_cam_pattern_true[k], samples[k].T_cam_pattern);
    sum_rot2 += d.rotation_rad * d.rotation_rad;
    sum_tr2 += d.translation_mm * d.translation_mm;
    max_rot = std::max(max_rot, d.rotation_rad);
    max_tr = std::max(max_tr, d.translation_mm);
    sum_px2 += c.reprojection_px[k] * c.reprojection_px[k];
  }
  const double n = static_cast<double>(samples.size());
  return {DegFromRad(std::sqrt(sum_rot2 / n)), DegFromRad(max_rot), std::sqrt(sum_tr2 / n), max_tr,
          std::sqrt(sum_px2 / n)};
}

}  // namespace

void WriteHeadEyeTruth(const SimulatedHeadEyeRun& run, const HeadEyeCaptures& c, const Transform& believed_T_head_cam,
                       bool force) {
  Value truth = Value::Map();
  truth.Set("units", "mm");
  truth.Set("scenario", run.scenario);
  truth.Set("seed", static_cast<int64_t>(run.seed));
  truth.Set("motions", run.motions);
  truth.Set("moved_by", run.carried ? "head_carrier" : "neck");
  truth.Set("T_head_cam", TransformToValue(c.T_head_cam_true));
  truth.Set("T_base_pattern", TransformToValue(c.T_base_pattern_true));
  truth.Set("believed_T_head_cam", TransformToValue(believed_T_head_cam));
  const std::string header =
      "# Ground truth for dataset.yaml, written by `vgrasp simulate head-eye`.\n"
      "# T_head_cam: the simulator's TRUE pose of the left head camera (rig frame) in\n"
      "#   the head, from the backend's Truth() (T_world_head^-1 * T_world_head_left),\n"
      "#   i.e. the scenario's robot.T_head_cam.\n"
      "# T_base_pattern: the TRUE pose of the board (world.boards[0], frame at the first\n"
      "#   inner corner) in the robot base, from Truth() (T_world_base^-1 * T_world_board);\n"
      "#   the base does not move. believed_T_head_cam: what the pipeline was told.\n"
      "# Units: mm.\n";
  SaveTextFile(run.truth_path, header + ToYaml(truth), force);
}

void PrintHeadEyeSummary(const SimulatedHeadEyeRun& run, const HeadEyeCaptures& c, bool json) {
  const BoardPoseErrors e = CompareWithTruth(c);
  if (json) {
    Value v = Value::Map();
    v.Set("out", run.out);
    v.Set("dataset", run.dataset_path);
    v.Set("truth", run.truth_path);
    v.Set("scenario", run.scenario);
    v.Set("seed", static_cast<int64_t>(run.seed));
    v.Set("motions", run.motions);
    v.Set("moved_by", run.carried ? "head_carrier" : "neck");
    v.Set("samples", static_cast<int64_t>(c.dataset.samples.size()));
    v.Set("board", run.board);
    v.Set("reprojection_rms_px", e.reprojection_rms_px);
    Value err = Value::Map();  // measured T_cam_pattern vs the truth
    err.Set("rms_rotation_deg", e.rms_rotation_deg);
    err.Set("max_rotation_deg", e.max_rotation_deg);
    err.Set("rms_translation_mm", e.rms_translation_mm);
    err.Set("max_translation_mm", e.max_translation_mm);
    v.Set("T_cam_pattern_error", err);
    v.Set("T_head_cam_true", TransformToValue(c.T_head_cam_true));
    PrintJson(v);
    return;
  }
  std::cout << "wrote " << run.dataset_path << " (" << c.dataset.samples.size() << " samples) and " << run.truth_path << "\n"
            << "board pose error vs truth: rms " << FixedText(e.rms_rotation_deg, 4) << "°, "
            << FixedText(e.rms_translation_mm, 3) << " mm (max " << FixedText(e.max_rotation_deg, 4) << "°, "
            << FixedText(e.max_translation_mm, 3) << " mm); reprojection rms " << FixedText(e.reprojection_rms_px, 3)
            << " px\n"
            << "next: vgrasp calibrate head-eye --data " << run.dataset_path << "\n";
}

}  // namespace vgrasp::cli
