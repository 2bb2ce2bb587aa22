// radial2: the chapter's camera model (§3.1, eq. 5–6).
#include <Eigen/LU>

#include <cmath>
#include <limits>

#include "models.h"

namespace vgrasp::camera_models {

ParamSchema Radial2Camera::Schema() {
  ParamSchema s;
  s.Required("kx", ParamType::kNumber, "horizontal focal length (pixels), eq. 6")
      .Required("ky", ParamType::kNumber, "vertical focal length (pixels), eq. 6")
      .Required("u0", ParamType::kNumber, "principal point, column (pixels)")
      .Required("v0", ParamType::kNumber, "principal point, row (pixels)")
      .Number("ku", 0.0,
              "horizontal CORRECTION coefficient of eq. 5 (1/pixel^2; real -> ideal, r at the "
              "real pixel)")
      .Number("kv", 0.0, "vertical CORRECTION coefficient of eq. 5 (1/pixel^2)");
  internal::AddImageSize(s);
  return s;
}

Radial2Camera::Radial2Camera(const Value& p)
    : kx_(internal::ReadFocal(p, "kx")),
      ky_(internal::ReadFocal(p, "ky")),
      u0_(p.At("u0").AsDouble()),
      v0_(p.At("v0").AsDouble()),
      ku_(p.GetDouble("ku", 0)),
      kv_(p.GetDouble("kv", 0)) {
  internal::ReadImageSize(p, &width_, &height_);
}

std::vector<std::string> Radial2Camera::param_names() const {
  return {"kx", "ky", "u0", "v0", "ku", "kv"};
}

Eigen::VectorXd Radial2Camera::params() const {
  Eigen::VectorXd p(6);
  p << kx_, ky_, u0_, v0_, ku_, kv_;
  return p;
}

void Radial2Camera::set_params(const Eigen::VectorXd& p) {
  VGRASP_CHECK(p.size() == 6);
  kx_ = p[0], ky_ = p[1], u0_ = p[2], v0_ = p[3], ku_ = p[4], kv_ = p[5];
}

Value Radial2Camera::ToValue() const {
  Value v = Value::Map();
  v.Set("model", "radial2");
  v.Set("kx", kx_);
  v.Set("ky", ky_);
  v.Set("u0", u0_);
  v.Set("v0", v0_);
  v.Set("ku", ku_);
  v.Set("kv", kv_);
  return v;
}

// eq. 5: u'' − u0 = (u − u0)(1 + ku r²), v'' − v0 = (v − v0)(1 + kv r²), r at (u, v).
Eigen::Vector2d Radial2Camera::Correct(const Eigen::Vector2d& real, Eigen::Matrix2d* J) const {
  const double du = real.x() - u0_, dv = real.y() - v0_;
  const double r2 = du * du + dv * dv;
  if (J) {
    (*J)(0, 0) = 1 + ku_ * r2 + 2 * ku_ * du * du;
    (*J)(0, 1) = 2 * ku_ * du * dv;
    (*J)(1, 0) = 2 * kv_ * du * dv;
    (*J)(1, 1) = 1 + kv_ * r2 + 2 * kv_ * dv * dv;
  }
  return {u0_ + du * (1 + ku_ * r2), v0_ + dv * (1 + kv_ * r2)};
}

// Inverse of eq. 5. With a = u'' − u0, b = v'' − v0 and s = r² at the real
// pixel, the real offsets are a/(1 + ku s) and b/(1 + kv s), so s solves the
// scalar equation f(s) = s − a²/(1 + ku s)² − b²/(1 + kv s)² = 0. For ku, kv ≥ 0
// f is increasing and concave with f(0) ≤ 0 ≤ f(a² + b²): one root, bracketed.
// Negative coefficients fold the map over beyond 1 + 3 k s = 0 (the real radius
// stops growing); we only accept roots inside the monotonic region.
std::optional<Eigen::Vector2d> Radial2Camera::Uncorrect(const Eigen::Vector2d& ideal) const {
  const double a = ideal.x() - u0_, b = ideal.y() - v0_;
  const double a2 = a * a, b2 = b * b;
  if (a2 + b2 == 0) return Eigen::Vector2d(u0_, v0_);
  auto f = [&](double s, double* df) {
    const double cu = 1 + ku_ * s, cv = 1 + kv_ * s;
    if (df) *df = 1 + 2 * ku_ * a2 / (cu * cu * cu) + 2 * kv_ * b2 / (cv * cv * cv);
    return s - a2 / (cu * cu) - b2 / (cv * cv);
  };
  double lo = 0, hi = a2 + b2;
  double s_limit = std::numeric_limits<double>::infinity();
  if (ku_ < 0) s_limit = std::min(s_limit, -1 / (3 * ku_));
  if (kv_ < 0) s_limit = std::min(s_limit, -1 / (3 * kv_));
  if (std::isfinite(s_limit)) {
    // Negative coefficients move the real point outwards: grow the bracket.
    hi = std::min(hi, s_limit);
    while (f(hi, nullptr) < 0 && hi < s_limit) hi = std::min(2 * hi, s_limit);
    if (f(hi, nullptr) < 0) return std::nullopt;
  }
  double s = hi;  // start on the right: for k ≥ 0 Newton then converges monotonically
  for (int it = 0; it < 100; ++it) {
    double df;
    const double fs = f(s, &df);
    if (fs == 0) break;
    if (fs < 0) lo = s; else hi = s;
    double next = s - fs / df;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);  // safeguard: bisect
    const double step = std::abs(next - s);
    s = next;
    if (step <= 1e-15 * std::max(1.0, s)) break;
  }
  const double cu = 1 + ku_ * s, cv = 1 + kv_ * s;
  if (!(cu > 0 && cv > 0)) return std::nullopt;
  return Eigen::Vector2d(u0_ + a / cu, v0_ + b / cv);
}

std::optional<Eigen::Vector2d> Radial2Camera::Project(const Eigen::Vector3d& p) const {
  if (!(p.z() > 0)) return std::nullopt;
  return Uncorrect({kx_ * p.x() / p.z() + u0_, ky_ * p.y() / p.z() + v0_});  // eq. 6, then inverse eq. 5
}

// Implicit differentiation of Correct(real; θ) = ideal(θ):
//   ∂real = J⁻¹ (∂ideal − ∂Correct|real fixed), J = ∂Correct/∂real.
std::optional<Eigen::Vector2d> Radial2Camera::ProjectWithJacobians(
    const Eigen::Vector3d& p, Eigen::Matrix<double, 2, 3>* d_point,
    Eigen::MatrixXd* d_params) const {
  const auto real = Project(p);
  if (!real) return std::nullopt;
  Eigen::Matrix2d J;
  Correct(*real, &J);
  const Eigen::Matrix2d Jinv = J.inverse();
  const Eigen::Vector2d n(p.x() / p.z(), p.y() / p.z());
  if (d_point) {
    const Eigen::Matrix<double, 2, 3> dn = internal::NormalizeJacobian(p);
    Eigen::Matrix<double, 2, 3> d_ideal;
    d_ideal.row(0) = kx_ * dn.row(0);
    d_ideal.row(1) = ky_ * dn.row(1);
    *d_point = Jinv * d_ideal;
  }
  if (d_params) {
    const double du = real->x() - u0_, dv = real->y() - v0_;
    const double r2 = du * du + dv * dv;
    d_params->resize(2, 6);
    d_params->col(0) = Jinv.col(0) * n.x();     // ∂ideal/∂kx = (x/z, 0)
    d_params->col(1) = Jinv.col(1) * n.y();     // ∂ideal/∂ky = (0, y/z)
    d_params->col(2) = Eigen::Vector2d(1, 0);   // the principal point shifts everything
    d_params->col(3) = Eigen::Vector2d(0, 1);
    d_params->col(4) = -Jinv.col(0) * (du * r2);  // ∂Correct/∂ku = (du r², 0)
    d_params->col(5) = -Jinv.col(1) * (dv * r2);
  }
  return real;
}

Eigen::Vector3d Radial2Camera::Unproject(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d ideal = Correct(pixel);  // eq. 5
  return {(ideal.x() - u0_) / kx_, (ideal.y() - v0_) / ky_, 1.0};  // eq. 6 inverted
}

Eigen::Vector2d Radial2Camera::Distort(const Eigen::Vector2d& n) const {
  const auto real = Uncorrect({kx_ * n.x() + u0_, ky_ * n.y() + v0_});
  if (!real) return Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  return *real;
}

}  // namespace vgrasp::camera_models
