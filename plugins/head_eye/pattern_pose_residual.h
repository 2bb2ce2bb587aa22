// Internal to the head_eye plugin: the residual of one sample of `refined` —
// the pattern pose predicted from X = T_head_cam and Y = T_base_pattern
// against the measured one — as a Ceres functor over local corrections of X
// and Y, and in plain doubles for noise estimation. Units mm, rad.
#pragma once

#include <ceres/rotation.h>

#include <Eigen/Core>

#include <functional>
#include <optional>
#include <vector>

#include "vgrasp/calib/head_eye_calibrator.h"

namespace vgrasp::head_eye {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

// A sample's raw residual: rotation vector (rad) and translation (mm), in the
// camera axes (or the base axes, residual_frame: base).
struct Residual6 {
  Eigen::Vector3d rot;
  Eigen::Vector3d t;
};

// Camera frame: the predicted pattern pose X⁻¹ · T_base_head⁻¹ · Y against the
// measured T_cam_pattern (what PatternPoseResidual computes at zero corrections).
Residual6 PatternInCameraResidual(const Transform& T_base_head, const Transform& T_cam_pattern, const Transform& X,
                                  const Transform& Y);
// Every sample's raw residual at X, Y; base_frame: T_base_pattern_i against Y.
std::vector<Residual6> SampleResiduals(const std::vector<HeadEyeSample>& samples, const Transform& X,
                                       const Transform& Y, bool base_frame);

// How a sample's residual is whitened: divided by σ (rotation in rad, then
// translation per axis in mm), or, with a full covariance L Lᵀ (camera frame
// only), multiplied by L⁻¹.
struct Whitening {
  double inv_sigma_rot = 1;
  Eigen::Vector3d inv_sigma_t = Eigen::Vector3d::Ones();
  std::optional<Matrix6d> L_inv;
};
using WhiteningOfSample = std::function<Whitening(int sample)>;

// The Ceres functor of sample i (6 residuals over dX, dY: [δω; δv] each, with
// X = X0 · [Exp(δω_X), δv_X], Y likewise).
struct PatternPoseResidual {
  Eigen::Matrix3d R_A, R_X0, R_Y0, R_meas;  // A = T_base_head⁻¹
  Eigen::Vector3d t_A, t_X0, t_Y0, t_meas;
  Whitening whitening;
  bool base_frame;  // residual of T_base_pattern_i vs Y (base axes) instead of T_cam_pattern_i

  template <typename T>
  bool operator()(const T* dX, const T* dY, T* r) const {
    using M3 = Eigen::Matrix<T, 3, 3>;
    using V3 = Eigen::Matrix<T, 3, 1>;
    M3 dRX, dRY;
    ceres::AngleAxisToRotationMatrix(dX, dRX.data());  // column-major, as Eigen
    ceres::AngleAxisToRotationMatrix(dY, dRY.data());
    const M3 R_X = R_X0.cast<T>() * dRX;
    const M3 R_Y = R_Y0.cast<T>() * dRY;
    const V3 t_X = t_X0.cast<T>() + V3(dX[3], dX[4], dX[5]);
    const V3 t_Y = t_Y0.cast<T>() + V3(dY[3], dY[4], dY[5]);
    const double inv_sigma_rot = whitening.inv_sigma_rot;
    const Eigen::Vector3d& inv_sigma_t = whitening.inv_sigma_t;
    if (base_frame) {
      // T_base_head · X · T_cam_pattern_i against Y; T_base_head = A⁻¹ (eq. 8).
      const M3 R_B = R_A.transpose().cast<T>();
      const V3 t_B = -(R_A.transpose() * t_A).cast<T>();
      const M3 R_E = R_B * R_X * R_meas.cast<T>();
      const V3 t_E = R_B * (R_X * t_meas.cast<T>() + t_X) + t_B;
      const M3 R_err = R_Y.transpose() * R_E;
      T w[3];
      ceres::RotationMatrixToAngleAxis(R_err.data(), w);
      for (int k = 0; k < 3; ++k) r[k] = w[k] * T(inv_sigma_rot);
      const V3 dt = t_E - t_Y;
      for (int k = 0; k < 3; ++k) r[3 + k] = dt[k] * T(inv_sigma_t[k]);
      return true;
    }
    const M3 R_pred = R_X.transpose() * R_A.cast<T>() * R_Y;
    const V3 t_pred = R_X.transpose() * (R_A.cast<T>() * t_Y + t_A.cast<T>() - t_X);
    const M3 R_err = R_meas.transpose().cast<T>() * R_pred;
    T w[3];
    ceres::RotationMatrixToAngleAxis(R_err.data(), w);
    const V3 dt = t_pred - t_meas.cast<T>();
    if (whitening.L_inv) {
      Eigen::Matrix<T, 6, 1> raw;
      raw << w[0], w[1], w[2], dt[0], dt[1], dt[2];
      const Eigen::Matrix<T, 6, 1> white = whitening.L_inv->cast<T>() * raw;
      for (int k = 0; k < 6; ++k) r[k] = white[k];
      return true;
    }
    for (int k = 0; k < 3; ++k) r[k] = w[k] * T(inv_sigma_rot);
    for (int k = 0; k < 3; ++k) r[3 + k] = dt[k] * T(inv_sigma_t[k]);
    return true;
  }
};

}  // namespace vgrasp::head_eye
