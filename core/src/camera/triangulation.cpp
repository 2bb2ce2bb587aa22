#include "vgrasp/camera/triangulation.h"

#include <Eigen/Dense>

#include <cmath>

#include "vgrasp/error.h"

namespace vgrasp {

const char* TriangulationMethodName(TriangulationMethod m) {
  switch (m) {
    case TriangulationMethod::kMidpoint: return "midpoint";
    case TriangulationMethod::kDlt: return "dlt";
    case TriangulationMethod::kOptimal: return "optimal";
  }
  return "?";
}

namespace {

// Fills the residuals; false when the point is behind either camera.
bool Residuals(const StereoRig& rig, const Eigen::Vector2d& pl, const Eigen::Vector2d& pr,
               Triangulation* t) {
  const auto ql = rig.ProjectLeft(t->p_left);
  const auto qr = rig.ProjectRight(t->p_left);
  if (!ql || !qr) {
    t->ok = false;
    t->message = "the triangulated point is behind a camera (or outside its lens model)";
    return false;
  }
  t->residual_left_px = *ql - pl;
  t->residual_right_px = *qr - pr;
  t->rms_px = std::sqrt(0.5 * (t->residual_left_px.squaredNorm() + t->residual_right_px.squaredNorm()));
  t->ok = true;
  return true;
}

Triangulation Midpoint(const StereoRig& rig, const Eigen::Vector2d& pl, const Eigen::Vector2d& pr) {
  Triangulation t;
  const RayMidpoint m = TriangulateRayMidpoint(rig.left().Unproject(pl), rig.right().Unproject(pr), rig.T_right_left());
  if (!m.ok) {
    t.message = "the two rays are parallel: the point is at infinity";
    return t;
  }
  if (m.range_left <= 0 || m.range_right <= 0) {
    t.message = "the rays meet behind a camera";
    return t;
  }
  t.p_left = m.p_left;
  Residuals(rig, pl, pr, &t);
  return t;
}

Triangulation Dlt(const StereoRig& rig, const Eigen::Vector2d& pl, const Eigen::Vector2d& pr) {
  Triangulation t;
  const Eigen::Vector3d xl = rig.left().Unproject(pl), xr = rig.right().Unproject(pr);
  Eigen::Matrix<double, 3, 4> Pl = Eigen::Matrix<double, 3, 4>::Zero(), Pr;
  Pl.leftCols<3>().setIdentity();
  Pr = rig.T_right_left().matrix().topRows<3>();
  Eigen::Matrix4d A;
  A.row(0) = xl.x() * Pl.row(2) - Pl.row(0);
  A.row(1) = xl.y() * Pl.row(2) - Pl.row(1);
  A.row(2) = xr.x() * Pr.row(2) - Pr.row(0);
  A.row(3) = xr.y() * Pr.row(2) - Pr.row(1);
  // Scale the homogeneous coordinate so mm translations do not dominate.
  const double scale = std::max(1.0, rig.T_right_left().translation().norm());
  A.col(3) *= scale;
  Eigen::JacobiSVD<Eigen::Matrix4d> svd(A, Eigen::ComputeFullV);
  const Eigen::Vector4d X = svd.matrixV().col(3);
  if (std::abs(X[3]) < 1e-12 * X.head<3>().norm()) {
    t.message = "the point is at infinity (parallel rays)";
    return t;
  }
  t.p_left = X.head<3>() / (X[3] * scale);
  if (t.p_left.z() <= 0 || (rig.T_right_left() * t.p_left).z() <= 0) {
    t.message = "the rays meet behind a camera";
    return t;
  }
  Residuals(rig, pl, pr, &t);
  return t;
}

Triangulation Optimal(const StereoRig& rig, const Eigen::Vector2d& pl, const Eigen::Vector2d& pr) {
  Triangulation t = Dlt(rig, pl, pr);
  if (!t.ok) {
    const Triangulation m = Midpoint(rig, pl, pr);
    if (!m.ok) return t;
    t = m;
  }
  const Eigen::Matrix3d R = rig.T_right_left().linear();
  double cost = t.rms_px * t.rms_px * 2;
  double lambda = 1e-6;
  for (int it = 0; it < 50; ++it) {
    Eigen::Matrix<double, 2, 3> Jl, Jr;
    const auto ql = rig.left().ProjectWithJacobians(t.p_left, &Jl, nullptr);
    const auto qr = rig.right().ProjectWithJacobians(rig.T_right_left() * t.p_left, &Jr, nullptr);
    if (!ql || !qr) break;
    Eigen::Matrix<double, 4, 3> J;
    J.topRows<2>() = Jl;
    J.bottomRows<2>() = Jr * R;
    Eigen::Vector4d r;
    r << *ql - pl, *qr - pr;
    const Eigen::Matrix3d H = J.transpose() * J;
    const Eigen::Vector3d g = J.transpose() * r;
    bool improved = false;
    for (int k = 0; k < 10 && !improved; ++k) {
      Eigen::Matrix3d Hd = H;
      Hd.diagonal() *= 1 + lambda;
      const Eigen::Vector3d step = -Hd.ldlt().solve(g);
      Triangulation trial = t;
      trial.p_left = t.p_left + step;
      if (Residuals(rig, pl, pr, &trial)) {
        const double c = 2 * trial.rms_px * trial.rms_px;
        if (c <= cost) {
          improved = true;
          const bool done = step.norm() < 1e-12 * std::max(1.0, t.p_left.norm()) || cost - c < 1e-20;
          t = trial;
          cost = c;
          lambda = std::max(lambda * 0.1, 1e-12);
          t.iterations = it + 1;
          if (done) return t;
        }
      }
      if (!improved) lambda *= 10;
    }
    if (!improved) break;
  }
  return t;
}

}  // namespace

RayMidpoint TriangulateRayMidpoint(const Eigen::Vector3d& ray_left, const Eigen::Vector3d& ray_right,
                                   const Transform& T_right_left) {
  RayMidpoint m;
  const Transform T_left_right = T_right_left.inverse();
  const Eigen::Vector3d dl = ray_left.normalized();
  const Eigen::Vector3d dr = (T_left_right.linear() * ray_right).normalized();
  const Eigen::Vector3d c = T_left_right.translation();
  // min |s dl − (c + u dr)|²  →  [1 −b; b −1][s; u] = [dl·c; dr·c], b = dl·dr.
  const double b = dl.dot(dr);
  const double det = 1 - b * b;
  if (!(det >= 1e-12)) return m;
  const double e = dl.dot(c), f = dr.dot(c);
  m.range_left = (e - b * f) / det;
  m.range_right = (b * e - f) / det;
  m.p_left = 0.5 * (m.range_left * dl + c + m.range_right * dr);
  m.ok = true;
  return m;
}

Triangulation Triangulate(const StereoRig& rig, const Eigen::Vector2d& px_left,
                          const Eigen::Vector2d& px_right, TriangulationMethod method) {
  switch (method) {
    case TriangulationMethod::kMidpoint: return Midpoint(rig, px_left, px_right);
    case TriangulationMethod::kDlt: return Dlt(rig, px_left, px_right);
    case TriangulationMethod::kOptimal: return Optimal(rig, px_left, px_right);
  }
  return {};
}

std::vector<Triangulation> TriangulateAll(const StereoRig& rig,
                                          const std::vector<Eigen::Vector2d>& px_left,
                                          const std::vector<Eigen::Vector2d>& px_right,
                                          TriangulationMethod method) {
  VGRASP_CHECK(px_left.size() == px_right.size());
  std::vector<Triangulation> out;
  out.reserve(px_left.size());
  for (size_t i = 0; i < px_left.size(); ++i) out.push_back(Triangulate(rig, px_left[i], px_right[i], method));
  return out;
}

}  // namespace vgrasp
