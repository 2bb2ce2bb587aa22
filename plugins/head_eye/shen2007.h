// Internal to the head_eye plugin: the chapter's method (§3.2) as functions,
// shared by the shen2007 component, refined's start and the OpenCV methods'
// consistency check. Units mm, rad; samples in eye-in-hand form.
#pragma once

#include <vector>

#include "vgrasp/calib/head_eye_calibrator.h"
#include "vgrasp/calib/head_eye_diagnostics.h"
#include "vgrasp/plugin/options.h"

namespace vgrasp::head_eye {

struct Shen2007Options {
  bool refine_zyz = true;      // eq. 21, eq. 22, eq. 23 (off: only the orthonormalised linear estimate)
  double min_angle_deg = 0.5;  // motions rotating less carry no axis

  template <class F>
  void Fields(F& f) {
    f.Bool("refine_zyz", refine_zyz, "refine the linear rotation over Z-Y-Z Euler angles (eq. 21-23)");
    f.Number("min_angle_deg", min_angle_deg, "motions rotating less than this give no axis (deg)",
             Range::NonNegative());
  }
};

// One motion's rotation axes (unit) and angle.
struct AxisPair {
  Eigen::Vector3d w_L, w_R;
  double angle = 0;
};

// The chapter's §3.2 on solvable samples: axes (eq. 13, eq. 15, eq. 16), linear
// rotation (eq. 17, eq. 18, eq. 19, eq. 20), Z-Y-Z refinement (eq. 21, eq. 22,
// eq. 23), translation (eq. 24, eq. 25, eq. 26).
HeadEyeEstimate SolveShen2007(const std::vector<HeadEyeSample>& samples, const HeadEyeOptions& options,
                              const Shen2007Options& params);

// eq. 24: (R_Li − I) p_m = R_m p_Ri − p_Li for one motion; eq. 25: stacked
// over all motions; eq. 26: solved by least squares.
Eigen::Vector3d SolveTranslationLs(const std::vector<HeadEyeMotion>& motions, const Eigen::Matrix3d& R_m);

// zyz_refinement.cpp (Ceres): minimises eq. 22's J = Σ‖ω_L − R(α,β,γ) ω_R‖²
// over the Z-Y-Z Euler angles of eq. 21 from `zyz0` (eq. 23); returns the
// refined angles.
Eigen::Vector3d RefineZyz(const std::vector<AxisPair>& axes, const Eigen::Vector3d& zyz0, int* iterations);

}  // namespace vgrasp::head_eye
