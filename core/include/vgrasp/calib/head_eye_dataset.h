// Head-eye calibration data sets: our `dataset.yaml` (docs/formats.md) and the
// formats of public sources (ViSP pose-vector YAML, MoveIt Calibration JSON,
// camodocal's OpenCV FileStorage), read into one form, in millimetres.
//
// Samples hold what was measured: the robot's pose of the moving part in the
// base (`T_base_head`; the gripper in eye-to-hand data) and the vision pose of
// the pattern in the camera. EyeInHandForm() turns an eye-to-hand set (camera
// fixed in the base, pattern on the moving part) into the eye-in-hand equations
// every calibrator solves: then X = T_base_cam and "T_base_pattern" is
// T_hand_pattern.
//
//   HeadEyeDataset ds = LoadHeadEyeDataset("dataset.yaml");     // units: mm or m
//   std::vector<HeadEyeSample> s = EyeInHandForm(ds.samples, ds.setup);
//   SaveHeadEyeDataset("out.yaml", ds, /*overwrite=*/false);
#pragma once

#include <map>
#include <string>
#include <vector>

#include "vgrasp/calib/head_eye_calibrator.h"
#include "vgrasp/io/value.h"

namespace vgrasp {

enum class HeadEyeSetup { kEyeInHand, kEyeToHand };
std::string HeadEyeSetupName(HeadEyeSetup s);  // "eye-in-hand" | "eye-to-hand"
// Throws Error(kUsage) naming the valid values.
HeadEyeSetup ParseHeadEyeSetup(const std::string& name);

enum class HeadEyeFormat {
  kAuto,       // by extension/content: .json → moveit, "%YAML:1.0" → camodocal,
               // folder → visp, otherwise vgrasp
  kVgrasp,     // our dataset.yaml
  kVisp,       // folder of pose_fPe_N.yaml (or *rPe_N) + pose_cPo_N.yaml, m/rad θu
  kMoveIt,     // JSON list of [T_world_eef, T_cam_marker], 4x4, m (eye-to-hand)
  kCamodocal,  // OpenCV FileStorage: frameCount, T1_i (base→ee), T2_i (cam→tag), m
};
// "auto", "vgrasp", "visp", "moveit", "camodocal"; throws Error(kUsage).
HeadEyeFormat ParseHeadEyeFormat(const std::string& name);
std::string HeadEyeFormatName(HeadEyeFormat f);

struct HeadEyeDataset {
  HeadEyeSetup setup = HeadEyeSetup::kEyeInHand;
  std::string source_units = "mm";  // units the source file used ("mm" or "m")
  std::string source;               // file or folder read
  std::string format = "vgrasp";
  std::vector<HeadEyeSample> samples;  // millimetres
};

// Reads any supported format. Errors (all listed at once where possible):
//   missing/unknown `units`, missing `samples`, bad matrix shape → Error(kConfig)
//   NaN/Inf, rotation not orthonormal, bad bottom row → Error(kBadInput),
//   naming the sample index and the matrix (T_base_head / T_cam_pattern).
HeadEyeDataset LoadHeadEyeDataset(const std::string& path, HeadEyeFormat format = HeadEyeFormat::kAuto);
// Our format from an already parsed document (`source` names it in errors).
HeadEyeDataset HeadEyeDatasetFromValue(const Value& doc, const std::string& source);

// ViSP pose-vector files in a folder, index N → path: the robot's
// (`*fPe_N.yaml` / `*rPe_N.yaml`) or the camera's (`*cPo_N.yaml`).
std::map<int, std::string> FindVispPoseFiles(const std::string& dir, bool robot);
// Files of `dir` whose name matches `pattern` (ECMAScript regex; group 2 = the
// decimal index), by index. An index of more than 9 digits: Error(kBadInput).
std::map<int, std::string> FindIndexedFiles(const std::string& dir, const std::string& pattern);
// One vpPoseVector file ([tx ty tz θux θuy θuz], m and rad) as a transform in mm.
// Errors name the file (kConfig for shape, kBadInput for NaN/Inf).
Transform ReadVispPoseVector(const std::string& file);

// Our format: `units: mm`, optional `setup`, `samples` with 4x4 rows (mm).
Value HeadEyeDatasetToValue(const HeadEyeDataset& ds);
std::string HeadEyeDatasetToYaml(const HeadEyeDataset& ds);
void SaveHeadEyeDataset(const std::string& path, const HeadEyeDataset& ds, bool overwrite);

// Eye-in-hand: unchanged. Eye-to-hand: T_base_head := T_base_hand⁻¹ (the base
// seen from the hand), T_cam_pattern unchanged; the solved X is then
// T_base_cam and the constant T_base_pattern is T_hand_pattern.
std::vector<HeadEyeSample> EyeInHandForm(const std::vector<HeadEyeSample>& samples, HeadEyeSetup setup);

// Validates a 4x4/3x4 matrix read from a source: finite, orthonormal rotation
// (tolerance 1e-3 on RᵀR − I and det − 1), bottom row [0 0 0 1]. Problems are
// added to `problems` naming `what` ("T_base_head") and `sample`; the result is
// re-orthonormalised. `scale_to_mm` multiplies the translation.
Transform CheckedTransform(const Eigen::MatrixXd& M, const std::string& what, int sample,
                           const ErrorContext& where, double scale_to_mm, ProblemList* problems);

}  // namespace vgrasp
