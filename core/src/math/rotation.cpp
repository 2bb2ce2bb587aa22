#include "vgrasp/math/rotation.h"

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>

namespace vgrasp {

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

Eigen::Matrix3d RotationFromAxisAngle(const Eigen::Vector3d& omega) {
  const double theta = omega.norm();
  const Eigen::Matrix3d W = Skew(omega);
  // Taylor series below 1e-8 keeps full precision where sin θ / θ loses digits.
  double a, b;
  if (theta < 1e-8) {
    a = 1.0 - theta * theta / 6.0;
    b = 0.5 - theta * theta / 24.0;
  } else {
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / (theta * theta);
  }
  return Eigen::Matrix3d::Identity() + a * W + b * W * W;
}

Eigen::Vector3d AxisAngleFromRotation(const Eigen::Matrix3d& R) {
  // Through the quaternion: stable for all angles including θ ≈ π, where the
  // antisymmetric part vanishes and the classic formula loses the axis.
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d v = q.vec();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v / std::max(q.w(), 1e-300);  // θ ≈ 2·|v|
  const double theta = 2.0 * std::atan2(s, q.w());
  return theta * v / s;
}

Eigen::Quaterniond QuaternionFromRotation(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  return q;
}

Eigen::Matrix3d RotationFromQuaternion(const Eigen::Quaterniond& q) {
  return q.normalized().toRotationMatrix();
}

Eigen::Matrix3d RotX(double t) {
  return Eigen::AngleAxisd(t, Eigen::Vector3d::UnitX()).toRotationMatrix();
}
Eigen::Matrix3d RotY(double t) {
  return Eigen::AngleAxisd(t, Eigen::Vector3d::UnitY()).toRotationMatrix();
}
Eigen::Matrix3d RotZ(double t) {
  return Eigen::AngleAxisd(t, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

Eigen::Matrix3d RotationFromZyz(const Eigen::Vector3d& abg) {
  return RotZ(abg[0]) * RotY(abg[1]) * RotZ(abg[2]);  // eq. 21
}

Eigen::Vector3d ZyzFromRotation(const Eigen::Matrix3d& R) {
  // R = Rz(α) Ry(β) Rz(γ):  R(2,2) = cos β, R(0,2) = cos α sin β, R(1,2) = sin α sin β,
  // R(2,0) = −sin β cos γ, R(2,1) = sin β sin γ.
  const double sb = std::hypot(R(0, 2), R(1, 2));
  const double beta = std::atan2(sb, R(2, 2));
  double alpha, gamma;
  if (sb > 1e-9) {
    alpha = std::atan2(R(1, 2), R(0, 2));
    gamma = std::atan2(R(2, 1), -R(2, 0));
  } else if (R(2, 2) > 0) {
    // β = 0: R = Rz(α + γ); put it all in α.
    alpha = std::atan2(R(1, 0), R(0, 0));
    gamma = 0;
  } else {
    // β = π: R = Rz(α − γ)·diag(−1, 1, −1)·…; R(1,0) = sin(α−γ), R(1,1) = cos(α−γ).
    alpha = std::atan2(R(1, 0), R(1, 1));
    gamma = 0;
  }
  return {alpha, beta, gamma};
}

Eigen::Matrix3d Orthonormalize(const Eigen::Matrix3d& M) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

double OrthonormalityError(const Eigen::Matrix3d& R) {
  const double e = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  return std::max(e, std::abs(R.determinant() - 1.0));
}

double RotationDistance(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) {
  return AxisAngleFromRotation(R_a.transpose() * R_b).norm();
}

double DegFromRad(double rad) { return rad * 180.0 / M_PI; }
double RadFromDeg(double deg) { return deg * M_PI / 180.0; }

}  // namespace vgrasp
