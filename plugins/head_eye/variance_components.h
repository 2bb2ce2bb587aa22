// Variance components for a block-diagonal residual covariance
// Σ_i = Σ_k θ_k Q_ki (Förstner's general form), as `refined` uses them with
// measured covariances: κ·C_i plus isotropic rotation and translation parts.
// Pure linear algebra (Eigen only), so it is tested on its own.
//
//   VarianceComponentProblem p{J, e, Q, use};
//   theta = ForstnerUpdate(p, theta, floor, &share);   // iterate with the solve
#pragma once

#include <Eigen/Core>

#include <vector>

namespace vgrasp::head_eye {

struct VarianceComponentProblem {
  Eigen::MatrixXd J;  // raw (unwhitened) residual Jacobian at the solution; rows = block size × blocks
  Eigen::VectorXd e;  // raw residuals at the solution
  // Q[i][k]: block i's cofactor matrix of component k (all blocks the same size).
  std::vector<std::vector<Eigen::MatrixXd>> Q;
  std::vector<bool> use;  // blocks that enter the sums (gross outliers left out); empty: all
};

// One update θ_k ← θ_k · Σ_i e_iᵀW_iQ_kiW_ie_i / Σ_i tr(P_ii Q_ki), with
// W_i = Σ_i⁻¹ and P_ii = W_i − W_iJ_iN⁻¹J_iᵀW_i the block of the residual
// projector (N = Σ J_iᵀW_iJ_i, pseudo-inverted). Multiplicative: θ stays
// positive (≥ floor), and a component the data do not need shrinks towards 0.
// At a fixed point the estimate is the REML one. share (optional) receives
// each component's share of the total variance, Σ_i tr(θ_k Q_ki W_i) / rows.
Eigen::VectorXd ForstnerUpdate(const VarianceComponentProblem& p, const Eigen::VectorXd& theta,
                               const Eigen::VectorXd& floor, Eigen::VectorXd* share = nullptr);

}  // namespace vgrasp::head_eye
