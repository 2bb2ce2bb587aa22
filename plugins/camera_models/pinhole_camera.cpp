// pinhole: eq. 6 without distortion.
#include <limits>

#include "models.h"

namespace vgrasp::camera_models {

ParamSchema PinholeCamera::Schema() {
  ParamSchema s;
  s.Required("fx", ParamType::kNumber, "focal length along u (pixels)")
      .Required("fy", ParamType::kNumber, "focal length along v (pixels)")
      .Required("cx", ParamType::kNumber, "principal point, column (pixels)")
      .Required("cy", ParamType::kNumber, "principal point, row (pixels)");
  internal::AddImageSize(s);
  return s;
}

PinholeCamera::PinholeCamera(const Value& p) {
  k_ << internal::ReadFocal(p, "fx"), internal::ReadFocal(p, "fy"), p.At("cx").AsDouble(),
      p.At("cy").AsDouble();
  internal::ReadImageSize(p, &width_, &height_);
}

std::vector<std::string> PinholeCamera::param_names() const { return {"fx", "fy", "cx", "cy"}; }

void PinholeCamera::set_params(const Eigen::VectorXd& p) {
  VGRASP_CHECK(p.size() == 4);
  k_ = p;
}

Value PinholeCamera::ToValue() const {
  Value v = Value::Map();
  v.Set("model", "pinhole");
  v.Set("fx", k_[0]);
  v.Set("fy", k_[1]);
  v.Set("cx", k_[2]);
  v.Set("cy", k_[3]);
  return v;
}

std::optional<Eigen::Vector2d> PinholeCamera::Project(const Eigen::Vector3d& p) const {
  if (!(p.z() > 0)) return std::nullopt;
  return Distort({p.x() / p.z(), p.y() / p.z()});
}

std::optional<Eigen::Vector2d> PinholeCamera::ProjectWithJacobians(
    const Eigen::Vector3d& p, Eigen::Matrix<double, 2, 3>* d_point,
    Eigen::MatrixXd* d_params) const {
  if (!(p.z() > 0)) return std::nullopt;
  const Eigen::Vector2d n(p.x() / p.z(), p.y() / p.z());
  if (d_point) *d_point = k_.head<2>().asDiagonal() * internal::NormalizeJacobian(p);
  if (d_params) {
    d_params->setZero(2, 4);
    (*d_params)(0, 0) = n.x();
    (*d_params)(1, 1) = n.y();
    (*d_params)(0, 2) = 1;
    (*d_params)(1, 3) = 1;
  }
  return Distort(n);
}

Eigen::Vector3d PinholeCamera::Unproject(const Eigen::Vector2d& px) const {
  return {(px.x() - k_[2]) / k_[0], (px.y() - k_[3]) / k_[1], 1.0};
}

Eigen::Vector2d PinholeCamera::Distort(const Eigen::Vector2d& n) const {
  return {k_[0] * n.x() + k_[2], k_[1] * n.y() + k_[3]};
}

}  // namespace vgrasp::camera_models
