// refined: the solver steps (refined_solver.h). Ceres here and in
// zyz_refinement.cpp only.
#include "refined_solver.h"

#include <ceres/ceres.h>

#include <algorithm>

#include "ceres_solver_options.h"
#include "vgrasp/math/rotation.h"

namespace vgrasp::head_eye {
namespace {

// Typical magnitude of the camera translations (for noise floors).
double TypicalTranslationMm(const std::vector<HeadEyeSample>& samples) {
  const int n = static_cast<int>(samples.size());
  double scale_mm = 0;
  for (const auto& s : samples) scale_mm += s.T_cam_pattern.translation().norm() / n;
  return std::max(scale_mm, 1e-12);
}

Transform Corrected(const Transform& T, const double* d) {
  return MakeTransform(T.rotation() * RotationFromAxisAngle(Eigen::Vector3d(d[0], d[1], d[2])),
                       T.translation() + Eigen::Vector3d(d[3], d[4], d[5]));
}

}  // namespace

RefinedSolver::RefinedSolver(const std::vector<HeadEyeSample>& samples, const RefinedOptions& options)
    : samples_(samples),
      options_(options),
      noise_(MakeNoiseModel(samples, options, TypicalTranslationMm(samples))) {}

RefinedSolver::~RefinedSolver() = default;

HeadEyeEstimate RefinedSolver::Solve(const Transform& T_head_cam0, const Transform& T_base_pattern0) {
  // The motion pairing does not enter: the unknowns are tied to the samples
  // directly, so every pair is implicitly used (and no pair is counted twice).
  X_ = T_head_cam0;
  Y_ = T_base_pattern0;
  iterations_ = 0;
  // Variance components are a fixed-point iteration; it stops once σ changes
  // by less than 0.1 % (typically 3-8 rounds; `rounds` is the maximum; 0: 20
  // for vce, 3 else).
  const int max_rounds = options_.rounds > 0 ? options_.rounds : (options_.vce() ? 20 : 3);
  int rounds = 0;
  for (int round = 0; round < max_rounds; ++round) {
    ++rounds;
    const bool converged = EstimateNoise(round);
    if (options_.separable()) {
      SolveStage(Stage::kRotations);
      SolveStage(Stage::kTranslations);
    } else {
      SolveStage(Stage::kJoint);
    }
    if (converged) break;
  }
  HeadEyeEstimate e;
  e.status = CalibrationStatus::kOk;
  e.method = "refined";
  e.T_head_cam = X_;
  e.T_base_pattern = Y_;
  e.message = noise_->Summary(rounds, iterations_);
  return e;
}

bool RefinedSolver::EstimateNoise(int round) {
  NoiseContext at;
  at.X = X_;
  at.Y = Y_;
  at.residuals = SampleResiduals(samples_, X_, Y_, options_.base_frame());
  at.linearize = [this](const WhiteningOfSample& w, std::vector<double>* e) { return Linearize(w, e); };
  return noise_->Update(round, at);
}

void RefinedSolver::AddResiduals(ceres::Problem* problem, Stage stage, bool with_loss,
                                 const WhiteningOfSample& whitening) {
  std::fill(dX_, dX_ + 6, 0.0);
  std::fill(dY_, dY_ + 6, 0.0);
  for (size_t i = 0; i < samples_.size(); ++i) {
    const HeadEyeSample& s = samples_[i];
    const Transform A = s.T_base_head.inverse();
    Whitening w = whitening(static_cast<int>(i));
    if (stage == Stage::kRotations) w.inv_sigma_t.setZero();  // rotation residuals only
    auto* f = new PatternPoseResidual{A.rotation(),
                                      X_.rotation(),
                                      Y_.rotation(),
                                      s.T_cam_pattern.rotation(),
                                      A.translation(),
                                      X_.translation(),
                                      Y_.translation(),
                                      s.T_cam_pattern.translation(),
                                      w,
                                      options_.base_frame()};
    ceres::LossFunction* loss = nullptr;
    const double a = options_.loss_scale;
    if (with_loss && options_.loss == "huber") loss = new ceres::HuberLoss(a);
    else if (with_loss && options_.loss == "cauchy") loss = new ceres::CauchyLoss(a);
    problem->AddResidualBlock(new ceres::AutoDiffCostFunction<PatternPoseResidual, 6, 6, 6>(f), loss, dX_, dY_);
  }
}

Eigen::MatrixXd RefinedSolver::Linearize(const WhiteningOfSample& whitening, std::vector<double>* e) {
  ceres::Problem problem;
  AddResiduals(&problem, Stage::kJoint, /*with_loss=*/false, whitening);
  ceres::Problem::EvaluateOptions eo;
  eo.apply_loss_function = false;
  ceres::CRSMatrix crs;
  problem.Evaluate(eo, nullptr, e, nullptr, &crs);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int r = 0; r < crs.num_rows; ++r)
    for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) J(r, crs.cols[k]) = crs.values[k];
  return J;
}

void RefinedSolver::SolveStage(Stage stage) {
  ceres::Problem problem;
  AddResiduals(&problem, stage, /*with_loss=*/true, [this](int i) { return noise_->WhiteningOf(i); });
  if (stage != Stage::kJoint) {
    // Rotations: translations fixed, and the reverse.
    const std::vector<int> fixed = stage == Stage::kRotations ? std::vector<int>{3, 4, 5} : std::vector<int>{0, 1, 2};
    problem.SetManifold(dX_, new ceres::SubsetManifold(6, fixed));
    problem.SetManifold(dY_, new ceres::SubsetManifold(6, fixed));
  }
  ceres::Solver::Options opts;
  TightOptions(&opts, options_.max_iterations);
  ceres::Solver::Summary summary;
  ceres::Solve(opts, &problem, &summary);
  iterations_ += static_cast<int>(summary.iterations.size());
  X_ = Corrected(X_, dX_);
  Y_ = Corrected(Y_, dY_);
}

}  // namespace vgrasp::head_eye
