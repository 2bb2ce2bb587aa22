// Internal to the head_eye plugin: the parameters of `refined`, declared once
// (defaults here; the schema and the parsing come from Fields()).
#pragma once

#include <string>

#include "vgrasp/plugin/options.h"

namespace vgrasp::head_eye {

struct RefinedOptions {
  std::string loss = "huber";   // huber | cauchy | none
  double loss_scale = 4.0;      // in units of the estimated noise (whitened)
  int rounds = 0;               // noise rounds at most; 0: vce until σ changes < 0.1 % (≤ 20), mad 3
  int max_iterations = 100;
  bool per_axis_noise = false;
  std::string mode = "joint";   // separable: rotations from rotation residuals first, then translations
  std::string noise = "vce";    // vce: variance components with redundancy; mad: 1.4826·MAD of the residuals;
                                // fixed: sigma_rot_deg / sigma_t_mm as given (known measurement noise)
  double sigma_rot_deg = 0.1;
  double sigma_t_mm = 1.0;
  std::string residual_frame = "camera";  // base: residuals on T_base_pattern_i (base axes)
  // auto: when every sample carries cov_cam_pattern (and noise is vce), the
  // residual covariance is κ·C_i + σ_r²·I_rot + σ_t²·I_t, the three scales by
  // variance components; ignore: the isotropic model only.
  std::string covariance = "auto";

  bool separable() const { return mode == "separable"; }
  bool base_frame() const { return residual_frame == "base"; }
  bool vce() const { return noise == "vce"; }

  template <class F>
  void Fields(F& f) {
    f.String("loss", loss, "robust loss on each sample's whitened residual", {"huber", "cauchy", "none"});
    f.Number("loss_scale", loss_scale, "robust loss scale, in units of the estimated noise", Range::Positive());
    f.Integer("rounds", rounds,
              "noise re-estimation rounds at most; 0: automatic (vce: until σ changes < 0.1 %, at most 20; mad: 3)",
              Range::NonNegative());
    f.Integer("max_iterations", max_iterations, "Levenberg-Marquardt iterations per round", Range::NonNegative());
    f.Bool("per_axis_noise", per_axis_noise,
           "estimate the translation noise per axis (default: one value for all axes)");
    f.String("mode", mode, "joint: rotation and translation together; separable: rotations first",
             {"joint", "separable"});
    f.String("noise", noise,
             "noise scales: vce (variance components: residual sums over each group's redundancy), "
             "mad (1.4826·MAD of the residuals), fixed (sigma_rot_deg, sigma_t_mm as given)",
             {"vce", "mad", "fixed"});
    f.Number("sigma_rot_deg", sigma_rot_deg, "noise: fixed — rotation noise of a camera pose, per axis (deg)",
             Range::Positive());
    f.Number("sigma_t_mm", sigma_t_mm, "noise: fixed — translation noise of a camera pose, per axis (mm)",
             Range::Positive());
    f.String("residual_frame", residual_frame,
             "compare each sample's pattern pose in the camera or in the base", {"camera", "base"});
    f.String("covariance", covariance,
             "auto: when every sample has cov_cam_pattern (and cov_base_head), weigh by them (each scaled, plus "
             "isotropic noise, all by variance components); ignore: never",
             {"auto", "ignore"});
  }
};

}  // namespace vgrasp::head_eye
