// opencv: pinhole + Brown–Conrady with the rational radial term, exactly the
// formula of cv::projectPoints (without the thin-prism and tilt terms).
#include <Eigen/LU>

#include <cmath>
#include <limits>

#include "models.h"

namespace vgrasp::camera_models {

namespace {
const char* const kNames[12] = {"fx", "fy", "cx", "cy", "k1", "k2",
                                "p1", "p2", "k3", "k4", "k5", "k6"};
}

ParamSchema OpenCvCamera::Schema() {
  ParamSchema s;
  s.Required("fx", ParamType::kNumber, "focal length along u (pixels)")
      .Required("fy", ParamType::kNumber, "focal length along v (pixels)")
      .Required("cx", ParamType::kNumber, "principal point, column (pixels)")
      .Required("cy", ParamType::kNumber, "principal point, row (pixels)")
      .Number("k1", 0.0, "radial coefficient of r^2 (numerator)")
      .Number("k2", 0.0, "radial coefficient of r^4 (numerator)")
      .Number("p1", 0.0, "tangential coefficient p1")
      .Number("p2", 0.0, "tangential coefficient p2")
      .Number("k3", 0.0, "radial coefficient of r^6 (numerator)")
      .Number("k4", 0.0, "rational model: coefficient of r^2 (denominator)")
      .Number("k5", 0.0, "rational model: coefficient of r^4 (denominator)")
      .Number("k6", 0.0, "rational model: coefficient of r^6 (denominator)");
  internal::AddImageSize(s);
  return s;
}

OpenCvCamera::OpenCvCamera(const Value& p) {
  p_[0] = internal::ReadFocal(p, "fx");
  p_[1] = internal::ReadFocal(p, "fy");
  p_[2] = p.At("cx").AsDouble();
  p_[3] = p.At("cy").AsDouble();
  for (int i = 4; i < 12; ++i) p_[i] = p.GetDouble(kNames[i], 0);
  internal::ReadImageSize(p, &width_, &height_);
}

std::vector<std::string> OpenCvCamera::param_names() const {
  return std::vector<std::string>(kNames, kNames + 12);
}

void OpenCvCamera::set_params(const Eigen::VectorXd& p) {
  VGRASP_CHECK(p.size() == 12);
  p_ = p;
}

Value OpenCvCamera::ToValue() const {
  Value v = Value::Map();
  v.Set("model", "opencv");
  for (int i = 0; i < 12; ++i) v.Set(kNames[i], p_[i]);
  return v;
}

Eigen::Vector2d OpenCvCamera::DistortNormalized(const Eigen::Vector2d& xy, Eigen::Matrix2d* d_xy,
                                                Eigen::Matrix<double, 2, 8>* d_coeffs) const {
  const double k1 = p_[4], k2 = p_[5], p1 = p_[6], p2 = p_[7], k3 = p_[8], k4 = p_[9],
               k5 = p_[10], k6 = p_[11];
  const double x = xy.x(), y = xy.y();
  const double r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
  const double num = 1 + k1 * r2 + k2 * r4 + k3 * r6;
  const double den = 1 + k4 * r2 + k5 * r4 + k6 * r6;
  const double rad = num / den;
  const double a1 = 2 * x * y, a2 = r2 + 2 * x * x, a3 = r2 + 2 * y * y;
  const Eigen::Vector2d out(x * rad + p1 * a1 + p2 * a2, y * rad + p1 * a3 + p2 * a1);
  if (d_xy) {
    const double dnum = k1 + 2 * k2 * r2 + 3 * k3 * r4;  // ∂/∂r²
    const double dden = k4 + 2 * k5 * r2 + 3 * k6 * r4;
    const double drad = (dnum * den - num * dden) / (den * den);
    (*d_xy)(0, 0) = rad + 2 * x * x * drad + 2 * p1 * y + 6 * p2 * x;
    (*d_xy)(0, 1) = 2 * x * y * drad + 2 * p1 * x + 2 * p2 * y;
    (*d_xy)(1, 0) = 2 * x * y * drad + 2 * p1 * x + 2 * p2 * y;
    (*d_xy)(1, 1) = rad + 2 * y * y * drad + 6 * p1 * y + 2 * p2 * x;
  }
  if (d_coeffs) {
    const double inv = 1 / den, q = num / (den * den);
    // columns: k1 k2 p1 p2 k3 k4 k5 k6
    d_coeffs->col(0) << x * r2 * inv, y * r2 * inv;
    d_coeffs->col(1) << x * r4 * inv, y * r4 * inv;
    d_coeffs->col(2) << a1, a3;
    d_coeffs->col(3) << a2, a1;
    d_coeffs->col(4) << x * r6 * inv, y * r6 * inv;
    d_coeffs->col(5) << -x * r2 * q, -y * r2 * q;
    d_coeffs->col(6) << -x * r4 * q, -y * r4 * q;
    d_coeffs->col(7) << -x * r6 * q, -y * r6 * q;
  }
  return out;
}

Eigen::Vector2d OpenCvCamera::Distort(const Eigen::Vector2d& n) const {
  const Eigen::Vector2d d = DistortNormalized(n, nullptr, nullptr);
  return {p_[0] * d.x() + p_[2], p_[1] * d.y() + p_[3]};
}

std::optional<Eigen::Vector2d> OpenCvCamera::Project(const Eigen::Vector3d& p) const {
  if (!(p.z() > 0)) return std::nullopt;
  return Distort({p.x() / p.z(), p.y() / p.z()});
}

std::optional<Eigen::Vector2d> OpenCvCamera::ProjectWithJacobians(
    const Eigen::Vector3d& p, Eigen::Matrix<double, 2, 3>* d_point,
    Eigen::MatrixXd* d_params) const {
  if (!(p.z() > 0)) return std::nullopt;
  const Eigen::Vector2d n(p.x() / p.z(), p.y() / p.z());
  Eigen::Matrix2d d_xy;
  Eigen::Matrix<double, 2, 8> d_coeffs;
  const Eigen::Vector2d d = DistortNormalized(n, &d_xy, d_params ? &d_coeffs : nullptr);
  const Eigen::Vector2d f(p_[0], p_[1]);
  if (d_point) *d_point = f.asDiagonal() * d_xy * internal::NormalizeJacobian(p);
  if (d_params) {
    d_params->setZero(2, 12);
    (*d_params)(0, 0) = d.x();
    (*d_params)(1, 1) = d.y();
    (*d_params)(0, 2) = 1;
    (*d_params)(1, 3) = 1;
    d_params->block<2, 8>(0, 4) = f.asDiagonal() * d_coeffs;
  }
  return Eigen::Vector2d(f.x() * d.x() + p_[2], f.y() * d.y() + p_[3]);
}

// Newton on the 2-D distortion map, started at the distorted point (where
// OpenCV's fixed-point iteration starts too); a damped step keeps it inside
// the region where the map is invertible for strong distortion.
Eigen::Vector3d OpenCvCamera::Unproject(const Eigen::Vector2d& pixel) const {
  // Newton on distort(x) = target with a backtracking line search. Every accepted
  // trial's residual and Jacobian are reused by the next iteration, so a step costs
  // one model evaluation; the loop stops at the rounding floor (Newton converges
  // quadratically, so that is a handful of steps from the undistorted guess).
  const Eigen::Vector2d target((pixel.x() - p_[2]) / p_[0], (pixel.y() - p_[3]) / p_[1]);
  const double floor = 4e-16 * std::max(1.0, target.norm());
  // Start from one fixed-point step of the inverse (OpenCV's undistortPoints
  // iteration): remove the tangential term, divide by the radial factor at the
  // target. It saves about two Newton steps on typical lenses.
  Eigen::Vector2d x = target;
  {
    const double k1 = p_[4], k2 = p_[5], p1 = p_[6], p2 = p_[7], k3 = p_[8], k4 = p_[9], k5 = p_[10], k6 = p_[11];
    const double r2 = x.squaredNorm(), r4 = r2 * r2, r6 = r4 * r2;
    const double rad = (1 + k1 * r2 + k2 * r4 + k3 * r6) / (1 + k4 * r2 + k5 * r4 + k6 * r6);
    const Eigen::Vector2d tangential(2 * p1 * x.x() * x.y() + p2 * (r2 + 2 * x.x() * x.x()),
                                     p1 * (r2 + 2 * x.y() * x.y()) + 2 * p2 * x.x() * x.y());
    const Eigen::Vector2d guess = (target - tangential) / rad;
    if (rad > 0 && guess.allFinite()) x = guess;
  }
  Eigen::Matrix2d J;
  Eigen::Vector2d r = DistortNormalized(x, &J, nullptr) - target;

  double e = r.norm();
  for (int it = 0; it < 50 && e > floor; ++it) {
    const double det = J(0, 0) * J(1, 1) - J(0, 1) * J(1, 0);
    if (!(std::abs(det) > 0)) break;
    const Eigen::Vector2d step(( J(1, 1) * r.x() - J(0, 1) * r.y()) / det,
                               (-J(1, 0) * r.x() + J(0, 0) * r.y()) / det);
    if (!step.allFinite()) break;
    double t = 1;
    bool improved = false;
    for (int k = 0; k < 30; ++k) {
      const Eigen::Vector2d trial = x - t * step;
      Eigen::Matrix2d J_trial;
      const Eigen::Vector2d r_trial = DistortNormalized(trial, &J_trial, nullptr) - target;
      const double e_trial = r_trial.norm();
      if (e_trial < e) {
        x = trial, r = r_trial, J = J_trial, e = e_trial;
        improved = true;
        break;
      }
      t *= 0.5;
    }
    if (!improved) break;  // at the rounding floor of this pixel
  }
  return {x.x(), x.y(), 1.0};
}

}  // namespace vgrasp::camera_models
