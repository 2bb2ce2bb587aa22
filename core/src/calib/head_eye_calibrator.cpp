// HeadEyeCalibrator::Calibrate: the checks and the finishing every method shares.
#include "vgrasp/calib/head_eye_calibrator.h"

#include "vgrasp/calib/head_eye_diagnostics.h"

namespace vgrasp {

HeadEyeResult HeadEyeCalibrator::Calibrate(const std::vector<HeadEyeSample>& samples,
                                           const HeadEyeOptions& options) const {
  HeadEyeResult result;
  // The registered name ("head_eye_calibrator/refined" -> "refined") unless the method says.
  const std::string& full_name = component_name();
  result.method = full_name.substr(full_name.find('/') + 1);
  const HeadEyeSolvability solvability = CheckHeadEyeSolvable(samples, options);
  if (!solvability.solvable) {
    result.status = CalibrationStatus::kFailed;
    result.message = solvability.reason;
    return result;
  }
  HeadEyeEstimate estimate = DoCalibrate(samples, options);
  result.status = estimate.status;
  result.message = std::move(estimate.message);
  if (!estimate.method.empty()) result.method = std::move(estimate.method);
  result.warnings = std::move(estimate.warnings);
  if (result.status == CalibrationStatus::kFailed) return result;
  result.T_head_cam = estimate.T_head_cam;
  if (estimate.T_base_pattern) result.T_base_pattern = *estimate.T_base_pattern;
  FinishHeadEyeResult(samples, &result, /*keep_base_pattern=*/estimate.T_base_pattern.has_value());
  return result;
}

}  // namespace vgrasp
