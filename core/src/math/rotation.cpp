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

Eigen::Matrix3d LeftJacobianSo3(const Eigen::Vector3d& w) {
  const double th = w.norm();
  const Eigen::Matrix3d W = Skew(w);
  double b, c;
  if (th < 1e-6) {
    b = 0.5 - th * th / 24.0;
    c = 1.0 / 6.0 - th * th / 120.0;
  } else {
    b = (1 - std::cos(th)) / (th * th);
    c = (th - std::sin(th)) / (th * th * th);
  }
  return Eigen::Matrix3d::Identity() + b * W + c * W * W;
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
  // R = Rz(α) Ry(β) Rz(γ). From the entries:
  //   R(0,2) = cα sβ, R(1,2) = sα sβ, R(2,2) = cβ;
  //   R(1,0) − R(0,1) = (1 + cβ) sin(α + γ),  R(0,0) + R(1,1) = (1 + cβ) cos(α + γ);
  //   R(1,0) + R(0,1) = (cβ − 1) sin(α − γ),  R(0,0) − R(1,1) = (cβ − 1) cos(α − γ).
  // α + γ (or α − γ) from the 2x2 block stays exact near β = 0 (or π), and α from
  // the last column is only needed to split it, so the result reproduces R to
  // rounding error even a hair away from the singularities.
  const double sb = 0.5 * (std::hypot(R(0, 2), R(1, 2)) + std::hypot(R(2, 0), R(2, 1)));
  const double beta = std::atan2(sb, R(2, 2));
  const bool column_defined = sb > 0;
  double alpha, gamma;
  if (R(2, 2) >= 0) {
    const double sum = std::atan2(R(1, 0) - R(0, 1), R(0, 0) + R(1, 1));
    alpha = column_defined ? std::atan2(R(1, 2), R(0, 2)) : sum;  // β = 0: all in α
    gamma = sum - alpha;
  } else {
    const double diff = std::atan2(-(R(1, 0) + R(0, 1)), -(R(0, 0) - R(1, 1)));
    alpha = column_defined ? std::atan2(R(1, 2), R(0, 2)) : diff;  // β = π: all in α
    gamma = alpha - diff;
  }
  gamma = std::remainder(gamma, 2 * M_PI);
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
