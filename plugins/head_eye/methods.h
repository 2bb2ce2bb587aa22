// Internal to the head_eye plugin: the solvers behind the components.
// Units mm, rad. Samples are already in eye-in-hand form.
#pragma once

#include <string>
#include <vector>

#include "vgrasp/calib/head_eye_calibrator.h"
#include "vgrasp/calib/head_eye_diagnostics.h"

namespace vgrasp::head_eye {

// Returns false (and fills result->status/message) when the data cannot be solved.
bool Precheck(const std::vector<HeadEyeSample>& samples, const HeadEyeOptions& options,
              HeadEyeResult* result);

// One motion's rotation axes (unit) and angle; used by shen2007.
struct AxisPair {
  Eigen::Vector3d w_L, w_R;
  double angle = 0;
};

struct Shen2007Params {
  bool refine_zyz = true;   // eq. 21-23 (off: only the orthonormalised linear estimate)
  double min_angle_deg = 0.5;
};
// The chapter's §3.2: eq. 17-20, 21-23, 24-26.
HeadEyeResult SolveShen2007(const std::vector<HeadEyeSample>& samples, const HeadEyeOptions& options,
                            const Shen2007Params& params);
// eq. 24-26: (R_Li − I) p_m = R_m p_Ri − p_Li, least squares.
Eigen::Vector3d SolveTranslationLs(const std::vector<HeadEyeMotion>& motions, const Eigen::Matrix3d& R_m);

// nls.cpp (Ceres): eq. 21-23 — minimise J = Σ‖ω_L − R(α,β,γ) ω_R‖² over Z-Y-Z
// Euler angles from `zyz0`; returns the refined angles.
Eigen::Vector3d RefineZyz(const std::vector<AxisPair>& axes, const Eigen::Vector3d& zyz0, int* iterations);

struct RefinedParams {
  std::string loss = "huber";   // huber | cauchy | none
  double loss_scale = 4.0;      // in units of the estimated noise (whitened)
  int rounds = 0;               // noise rounds at most; 0: vce until σ changes < 0.1 % (≤ 20), mad 3
  int max_iterations = 100;
  bool per_axis_noise = false;
  bool separable = false;       // rotations from rotation residuals first, then translations
  bool base_frame = false;      // residuals on T_base_pattern_i (base axes) instead of T_cam_pattern_i
  std::string noise = "vce";    // vce: variance components with redundancy; mad: 1.4826·MAD of the residuals;
                                // fixed: sigma_rot_deg / sigma_t_mm as given (known measurement noise)
  double sigma_rot_deg = 0.1;
  double sigma_t_mm = 1.0;
  // auto: when every sample carries cov_cam_pattern (and noise is vce), the
  // residual covariance is κ·C_i + σ_r²·I_rot + σ_t²·I_t, the three scales by
  // variance components; ignore: the isotropic model only.
  std::string covariance = "auto";
};
// Joint NLS over T_head_cam and T_base_pattern (nls.cpp).
HeadEyeResult SolveRefined(const std::vector<HeadEyeSample>& samples, const HeadEyeOptions& options,
                           const RefinedParams& params);

// cv::calibrateHandEye (opencv_methods.cpp). method: cv::HandEyeCalibrationMethod value.
HeadEyeResult SolveOpenCv(const std::vector<HeadEyeSample>& samples, int method, const std::string& name);

}  // namespace vgrasp::head_eye
