// shen2007: the chapter's head-eye calibration (§3.2), linear parts here; the
// Z-Y-Z refinement (eq. 21, eq. 22, eq. 23) is in zyz_refinement.cpp (Ceres).
#include <Eigen/SVD>

#include <cmath>
#include <cstdio>

#include "shen2007.h"
#include "vgrasp/math/rotation.h"

namespace vgrasp::head_eye {

Eigen::Vector3d SolveTranslationLs(const std::vector<HeadEyeMotion>& motions, const Eigen::Matrix3d& R_m) {
  // eq. 24 per motion, eq. 25 stacked for all motions, eq. 26 least squares.
  Eigen::MatrixXd A(3 * motions.size(), 3);
  Eigen::VectorXd b(3 * motions.size());
  for (size_t k = 0; k < motions.size(); ++k) {
    A.block<3, 3>(3 * k, 0) = motions[k].T_L.rotation() - Eigen::Matrix3d::Identity();
    b.segment<3>(3 * k) = R_m * motions[k].T_R.translation() - motions[k].T_L.translation();
  }
  return A.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(b);  // eq. 26
}

namespace {

// eq. 17: ω_L = R_m ω_R; eq. 18, eq. 19: linear in the 9 entries of R_m
// (column-major vec: R ω = Σ_j ω_j R.col(j)), 3 equations per motion, stacked;
// eq. 20: least squares. Returns the unconstrained 3x3 estimate.
Eigen::Matrix3d LinearRotation(const std::vector<AxisPair>& axes) {
  std::vector<AxisPair> rows = axes;
  // Two motions (or coplanar axes) leave the 9-unknown system rank 6; the
  // cross product of two axes is a third, exact, equation (ω_L1 × ω_L2 =
  // R_m (ω_R1 × ω_R2)). Add it for the most perpendicular pair when needed.
  Eigen::MatrixXd Omega(rows.size(), 3);
  for (size_t k = 0; k < rows.size(); ++k) Omega.row(k) = rows[k].w_R.transpose();
  const Eigen::VectorXd sv = Omega.jacobiSvd().singularValues();
  if (sv.size() < 3 || sv(2) < 1e-3 * sv(0)) {
    size_t best_a = 0, best_b = 1;
    double best = -1;
    for (size_t a = 0; a < axes.size(); ++a)
      for (size_t b = a + 1; b < axes.size(); ++b) {
        const double s = axes[a].w_R.cross(axes[b].w_R).norm();
        if (s > best) best = s, best_a = a, best_b = b;
      }
    if (best > 0) {
      AxisPair c;
      c.w_L = axes[best_a].w_L.cross(axes[best_b].w_L).normalized();
      c.w_R = axes[best_a].w_R.cross(axes[best_b].w_R).normalized();
      rows.push_back(c);
    }
  }
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(3 * rows.size(), 9);
  Eigen::VectorXd b(3 * rows.size());
  for (size_t k = 0; k < rows.size(); ++k) {
    for (int j = 0; j < 3; ++j) A.block<3, 3>(3 * k, 3 * j) = rows[k].w_R(j) * Eigen::Matrix3d::Identity();
    b.segment<3>(3 * k) = rows[k].w_L;
  }
  const Eigen::VectorXd x = A.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(b);  // eq. 20
  return Eigen::Map<const Eigen::Matrix3d>(x.data());
}

}  // namespace

HeadEyeEstimate SolveShen2007(const std::vector<HeadEyeSample>& samples, const HeadEyeOptions& options,
                              const Shen2007Options& params) {
  HeadEyeEstimate result;
  result.method = "shen2007";
  const std::vector<HeadEyeMotion> motions = MakeHeadEyeMotions(samples, options.pairing);  // eq. 11

  // Rotation axes (eq. 13, eq. 15, eq. 16). Motions under min_angle carry no axis.
  std::vector<AxisPair> axes;
  for (const auto& m : motions) {
    const Eigen::Vector3d wL = AxisAngleFromRotation(m.T_L.rotation());
    const Eigen::Vector3d wR = AxisAngleFromRotation(m.T_R.rotation());
    const double angle = 0.5 * (wL.norm() + wR.norm());
    if (DegFromRad(angle) < params.min_angle_deg) continue;
    axes.push_back({wL.normalized(), wR.normalized(), angle});
  }
  // Near θ = π the axis sign is arbitrary, independently on the two sides (the
  // trap that makes some quaternion methods fail on wide motions). Solve first
  // from motions under 150°, then align the sign of every ω_R with R_m0ᵀ ω_L.
  std::vector<AxisPair> safe;
  for (const auto& a : axes)
    if (a.angle < RadFromDeg(150)) safe.push_back(a);
  if (safe.size() < 2) safe = axes;
  Eigen::Matrix3d R_lin = LinearRotation(safe);
  const Eigen::Matrix3d R0 = Orthonormalize(R_lin);
  bool flipped = false;
  for (auto& a : axes)
    if (a.w_L.dot(R0 * a.w_R) < 0) a.w_R = -a.w_R, flipped = true;
  if (flipped || safe.size() != axes.size()) R_lin = LinearRotation(axes);

  Eigen::Matrix3d R_m = Orthonormalize(R_lin);
  int iterations = 0;
  if (params.refine_zyz) {
    const Eigen::Vector3d zyz = RefineZyz(axes, ZyzFromRotation(R_m), &iterations);  // eq. 21, eq. 22, eq. 23
    R_m = RotationFromZyz(zyz);
  }
  const Eigen::Vector3d p_m = SolveTranslationLs(motions, R_m);  // eq. 24, eq. 25, eq. 26
  result.T_head_cam = MakeTransform(R_m, p_m);
  result.status = CalibrationStatus::kOk;
  char buf[160];
  std::snprintf(buf, sizeof buf, "linear LS on %zu rotation axes, Z-Y-Z refinement %s (%d iterations), translation LS",
                axes.size(), params.refine_zyz ? "on" : "off", iterations);
  result.message = buf;
  return result;
}

}  // namespace vgrasp::head_eye
