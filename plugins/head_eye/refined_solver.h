// Internal to the head_eye plugin: `refined`, the joint nonlinear least
// squares over X = T_head_cam and Y = T_base_pattern (docs/algorithms.md).
// From a start (shen2007's), rounds of two named steps:
//   1. EstimateNoise — the noise model (noise_models.h) re-estimated at X, Y;
//   2. SolveStage    — a robust Ceres solve whitened by it (joint, or
//                      rotations then translations in separable mode);
// until the noise model has converged or the round limit. Units mm, rad.
//
//   RefinedSolver solver(samples, options);
//   HeadEyeEstimate e = solver.Solve(T_head_cam0, T_base_pattern0);
#pragma once

#include <memory>
#include <vector>

#include "noise_models.h"
#include "refined_options.h"

namespace ceres {
class Problem;
}

namespace vgrasp::head_eye {

class RefinedSolver {
 public:
  RefinedSolver(const std::vector<HeadEyeSample>& samples, const RefinedOptions& options);
  ~RefinedSolver();
  HeadEyeEstimate Solve(const Transform& T_head_cam0, const Transform& T_base_pattern0);

 private:
  enum class Stage { kJoint, kRotations, kTranslations };
  bool EstimateNoise(int round);
  void SolveStage(Stage stage);
  // One residual block per sample at the current X, Y (corrections reset to 0).
  void AddResiduals(ceres::Problem* problem, Stage stage, bool with_loss, const WhiteningOfSample& whitening);
  Eigen::MatrixXd Linearize(const WhiteningOfSample& whitening, std::vector<double>* e);

  const std::vector<HeadEyeSample>& samples_;
  RefinedOptions options_;
  std::unique_ptr<NoiseModel> noise_;
  Transform X_ = Transform::Identity(), Y_ = Transform::Identity();
  double dX_[6] = {}, dY_[6] = {};  // local corrections: X = X0 · [Exp(δω), δv], Y likewise
  int iterations_ = 0;
};

}  // namespace vgrasp::head_eye
