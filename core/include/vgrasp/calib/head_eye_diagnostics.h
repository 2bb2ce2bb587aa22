// Head-eye data quality and result checks: motion pairs (eq. 11), per-sample
// residuals of T_base_pattern (the chapter's validation), whether the motions
// are rich enough (angles between rotation axes, motion angles, conditioning of
// the stacked systems of eq. 20 and eq. 26), and which samples are outliers.
// Units mm, rad inside; the report fields say deg/mm in their names.
//
//   if (!CheckHeadEyeSolvable(samples, options).solvable) ...;  // hopeless data
//   HeadEyeDiagnostics d = DiagnoseHeadEyeData(samples, options);
//   FinishHeadEyeResult(samples, &result);           // residuals + spread
//   std::vector<int> bad = FindOutlierSamples(result.residuals);
#pragma once

#include <string>
#include <vector>

#include "vgrasp/calib/head_eye_calibrator.h"

namespace vgrasp {

// One motion (eq. 11): T_L = T_h(from)⁻¹ · T_h(to), T_R = T_c(from) · T_c(to)⁻¹,
// so that T_L · T_head_cam = T_head_cam · T_R.
struct HeadEyeMotion {
  int from = 0, to = 0;
  Transform T_L = Transform::Identity();
  Transform T_R = Transform::Identity();
};
std::vector<HeadEyeMotion> MakeHeadEyeMotions(const std::vector<HeadEyeSample>& samples,
                                              MotionPairing pairing);

struct HeadEyeDiagnostics {
  int num_samples = 0;
  int num_motions = 0;
  // Angles between the rotation axes of two motions (undirected, 0..90°).
  double min_axis_angle_deg = 0;   // smallest over all motion pairs
  double max_axis_angle_deg = 0;   // largest: near 0 means all axes parallel
  int min_axis_motions[2] = {-1, -1};
  // Rotation angle of the motions (robot side, T_L).
  double min_motion_angle_deg = 0;
  double max_motion_angle_deg = 0;
  int min_motion_index = -1;
  // 2-norm condition numbers of the stacked linear systems.
  double rotation_condition = 0;     // eq. 20, 3n x 9
  double translation_condition = 0;  // eq. 26, 3n x 3
  // Loud warnings for degenerate-but-solvable data (and notes on weak motions).
  std::vector<std::string> warnings;
  // Axes spread below weak_axes_deg or ill-conditioned: a result, but a poor one.
  bool degenerate = false;
};

// Thresholds used by the checks (documented in docs/algorithms.md).
struct HeadEyeCheckLimits {
  int min_samples = 3;
  double parallel_axes_deg = 1.0;      // max axis angle below this: error
  double weak_axes_deg = 10.0;         // below this: warning
  double tiny_motion_deg = 0.5;        // motions below this carry no axis information
  double small_motion_deg = 5.0;       // warning
  double ill_conditioned = 1e4;        // warning
};

HeadEyeDiagnostics DiagnoseHeadEyeData(const std::vector<HeadEyeSample>& samples,
                                       const HeadEyeOptions& options,
                                       const HeadEyeCheckLimits& limits = {});

// Whether the samples can be solved at all; an expected outcome, not an error
// (a CLI turns it into exit code `degenerate`).
struct [[nodiscard]] HeadEyeSolvability {
  bool solvable = true;
  std::string reason;  // when not solvable: what is wrong and what to change
};

// Not solvable with fewer than `min_samples` samples, when every usable motion
// has (nearly) the same rotation axis, or when no motion rotates at all.
HeadEyeSolvability CheckHeadEyeSolvable(const std::vector<HeadEyeSample>& samples,
                                        const HeadEyeOptions& options,
                                        const HeadEyeCheckLimits& limits = {});

// Chordal mean of the samples' T_base_pattern_i for this T_head_cam (a second
// pass drops samples whose residuals exceed 3x the median, so one bad sample
// does not drag the reference).
Transform MeanBasePattern(const std::vector<HeadEyeSample>& samples, const Transform& T_head_cam);

// Residuals of each sample against T_base_pattern.
std::vector<HeadEyeSampleResidual> HeadEyeResiduals(const std::vector<HeadEyeSample>& samples,
                                                    const Transform& T_head_cam,
                                                    const Transform& T_base_pattern);

// Sets result->T_base_pattern (MeanBasePattern unless keep_base_pattern),
// residuals, rms values and spread_mm. HeadEyeCalibrator::Calibrate calls it
// for every method; call it yourself only for a T_head_cam from elsewhere.
void FinishHeadEyeResult(const std::vector<HeadEyeSample>& samples, HeadEyeResult* result,
                         bool keep_base_pattern = false);

// Samples whose rotation or translation residual is far above the others.
// Each kind separately (so the test is unit-free), three steps: gross outliers
// are set aside with a robust scale (1.4826 · MAD of the components); each sample
// is then tested against the other samples' covariance (leave-one-out, a scaled
// F(3, m − 3) bound at 1 − alpha/n, Bonferroni over the samples; with fewer than
// 6 others a bound valid for any covariance shape); and it must also be 3x the
// median residual and above 0.01 (° or mm), so noise-free data flag nothing.
// Details: head_eye_diagnostics.cpp.
std::vector<int> FindOutlierSamples(const std::vector<HeadEyeSampleResidual>& residuals,
                                    double alpha = 0.01);

// Quantile of the χ² distribution with `dof` degrees of freedom (p in (0, 1)).
double ChiSquareQuantile(double p, int dof);

}  // namespace vgrasp
