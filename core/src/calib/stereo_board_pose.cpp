// See vgrasp/calib/stereo_board_pose.h.
#include "vgrasp/calib/stereo_board_pose.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "vgrasp/camera/triangulation.h"
#include "vgrasp/error.h"
#include "vgrasp/math/rotation.h"

namespace vgrasp {
namespace {

// Stacked reprojection residuals (left then right, projected − measured) of
// the board at T_left_board, and optionally their Jacobian with respect to a
// LEFT perturbation T ← Exp([δt; δω]) · T. False when a point is behind a camera.
bool Reproject(const StereoRig& rig, const std::vector<Eigen::Vector3d>& points, const Transform& T_left_board,
               const std::vector<Eigen::Vector2d>& px_left, const std::vector<Eigen::Vector2d>& px_right,
               Eigen::VectorXd* r, Eigen::MatrixXd* J) {
  const int n = static_cast<int>(points.size());
  r->resize(4 * n);
  if (J) J->setZero(4 * n, 6);
  const Eigen::Matrix3d R_rl = rig.T_right_left().linear();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p_l = T_left_board * points[i];
    const Eigen::Vector3d p_r = rig.T_right_left() * p_l;
    Eigen::Matrix<double, 2, 3> Jl, Jr;
    const auto ul = rig.left().ProjectWithJacobians(p_l, &Jl, nullptr);
    const auto ur = rig.right().ProjectWithJacobians(p_r, &Jr, nullptr);
    if (!ul || !ur) return false;
    r->segment<2>(2 * i) = *ul - px_left[i];
    r->segment<2>(2 * n + 2 * i) = *ur - px_right[i];
    if (J) {
      Eigen::Matrix<double, 3, 6> dp;  // ∂p_left/∂[δt; δω] = [I, −[p]×]
      dp << Eigen::Matrix3d::Identity(), -Skew(p_l);
      J->block<2, 6>(2 * i, 0) = Jl * dp;
      J->block<2, 6>(2 * n + 2 * i, 0) = Jr * R_rl * dp;
    }
  }
  return true;
}

// Covariance σ̂² (JᵀJ)⁻¹ of the left perturbation [δt; δω], σ̂² from the
// residuals (4n coordinates, 6 unknowns), turned into the sample's coordinates:
// δθ = Rᵀ δω (pattern axes), δt_sample = δt − [t]× δω. Written into *cov
// (assigned, not constructed: Eigen then evaluates the product the same way
// as before this moved here, so data sets stay bit-identical).
void SampleCovariance(const Transform& T, const Eigen::MatrixXd& J, double cost, int n, Matrix6d* cov) {
  const double sigma2 = cost / std::max(1.0, 4.0 * n - 6.0);
  const Matrix6d cov_left = sigma2 * (J.transpose() * J).inverse();
  Matrix6d M = Matrix6d::Zero();
  M.block<3, 3>(0, 3) = T.linear().transpose();
  M.block<3, 3>(3, 0) = Eigen::Matrix3d::Identity();
  M.block<3, 3>(3, 3) = -Skew(T.translation());
  *cov = M * cov_left * M.transpose();
  *cov = 0.5 * (*cov + cov->transpose()).eval();
}

}  // namespace

StereoBoardPose MeasureStereoBoardPose(const StereoRig& rig, const std::vector<Eigen::Vector3d>& points,
                                       const std::vector<Eigen::Vector2d>& px_left,
                                       const std::vector<Eigen::Vector2d>& px_right) {
  VGRASP_CHECK(points.size() == px_left.size() && points.size() == px_right.size() && points.size() >= 3);
  StereoBoardPose out;
  const int n = static_cast<int>(points.size());
  // 1. Optimal triangulation of every corner.
  const std::vector<Triangulation> tri = TriangulateAll(rig, px_left, px_right, TriangulationMethod::kOptimal);
  Eigen::Matrix3Xd src(3, n), dst(3, n);
  for (int i = 0; i < n; ++i) {
    if (!tri[i].ok) {
      out.message = "corner " + std::to_string(i) + " not triangulated: " + tri[i].message;
      return out;
    }
    src.col(i) = points[i];
    dst.col(i) = tri[i].p_left;
  }
  // 2. Rigid fit of the board to the 3-D corners (initial pose).
  Transform T(Eigen::umeyama(src, dst, false));
  T.linear() = Orthonormalize(T.linear());
  // 3. Gauss–Newton (Levenberg–Marquardt damped) on the reprojection error in both images.
  Eigen::VectorXd r;
  Eigen::MatrixXd J;
  if (!Reproject(rig, points, T, px_left, px_right, &r, &J)) {
    out.message = "board behind a camera";
    return out;
  }
  double cost = r.squaredNorm(), lambda = 1e-6;
  for (int it = 0; it < 30; ++it) {
    Matrix6d H = J.transpose() * J;
    const Twist g = J.transpose() * r;
    H.diagonal() *= 1 + lambda;
    const Twist delta = -H.ldlt().solve(g);
    const Transform T_new = ExpSe3(delta) * T;
    Eigen::VectorXd r_new;
    Eigen::MatrixXd J_new;
    if (Reproject(rig, points, T_new, px_left, px_right, &r_new, &J_new) && r_new.squaredNorm() < cost) {
      const bool converged = cost - r_new.squaredNorm() < 1e-12 * (1 + cost);
      T = T_new, r = r_new, J = J_new, cost = r.squaredNorm();
      lambda = std::max(lambda / 10, 1e-12);
      if (converged || delta.norm() < 1e-12) break;
    } else {
      lambda *= 10;
      if (lambda > 1e6) break;
    }
  }
  out.ok = true;
  out.T_cam_pattern = T;
  out.rms_px = std::sqrt(cost / (2.0 * n));  // per image point: |r|² summed over 2n points
  SampleCovariance(T, J, cost, n, &out.cov);
  return out;
}

}  // namespace vgrasp
