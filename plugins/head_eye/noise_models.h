// Internal to the head_eye plugin: how `refined` models the noise of its
// residuals, re-estimated in each round of "estimate the noise, solve"
// (docs/algorithms.md). A strategy chosen once from the options and the data:
//   IsotropicNoise   σ_r, σ_t from the residuals (noise: mad | vce | fixed)
//   CovarianceNoise  κ·C_i + σ_r²·I_rot + σ_t²·I_t with the samples'
//                    cov_cam_pattern C_i, plus κ_r·G_i A_i G_iᵀ with their
//                    cov_base_head A_i when every sample has one
// Eigen only: the solver hands in the Jacobian (NoiseContext::linearize).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "pattern_pose_residual.h"
#include "refined_options.h"

namespace vgrasp::head_eye {

// What a noise model sees of the current solution X, Y.
struct NoiseContext {
  Transform X, Y;
  std::vector<Residual6> residuals;  // raw, one per sample
  // The Jacobian (6 rows per sample, 12 columns: dX, dY) of the residuals
  // whitened by `whitening`, at the current solution; *e the residuals.
  std::function<Eigen::MatrixXd(const WhiteningOfSample& whitening, std::vector<double>* e)> linearize;
};

class NoiseModel {
 public:
  virtual ~NoiseModel() = default;
  // Round `round` (0 first): re-estimates the noise at the current solution.
  // True when the estimate has converged (the solve that follows is the last).
  virtual bool Update(int round, const NoiseContext& at) = 0;
  virtual Whitening WhiteningOf(int sample) const = 0;
  // The result message: the model, the loss, rounds, iterations, the estimate.
  virtual std::string Summary(int rounds, int iterations) const = 0;
};

// The model the options and the data call for. scale_mm: typical magnitude of
// the camera translations (for noise floors).
std::unique_ptr<NoiseModel> MakeNoiseModel(const std::vector<HeadEyeSample>& samples, const RefinedOptions& options,
                                           double scale_mm);

// Isotropic noise scales: rotation (rad), translation per camera axis (mm).
struct IsotropicSigma {
  double rot = 0;
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
};

// 1.4826·MAD about 0 of the residual components (one σ_t for all axes unless
// per_axis), with floors so noise-free data stay well posed.
IsotropicSigma MadNoise(const std::vector<Residual6>& res, bool per_axis, double scale_mm);

// Marks gross outliers (kept out of variance sums); once out, a sample stays
// out, so a fixed-point iteration cannot cycle through the mask.
class GrossOutlierScreen {
 public:
  explicit GrossOutlierScreen(int samples) : excluded_(samples, false) {}
  // Which samples the variance sums use.
  std::vector<bool> Screen(const std::vector<Residual6>& res);

 private:
  std::vector<bool> excluded_;
};

}  // namespace vgrasp::head_eye
