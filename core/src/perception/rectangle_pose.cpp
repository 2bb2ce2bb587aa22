// The chapter's shape-constrained rectangle pose (§4.2, eq. 27–41) and the
// helpers every rectangle pose estimator shares. See rectangle_pose.h for the
// frames and the corner order.
#include "vgrasp/perception/rectangle_pose.h"

#include <Eigen/Dense>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>

#include "vgrasp/math/rotation.h"

namespace vgrasp {
namespace {

Eigen::Vector3d Ray(const Eigen::Vector2d& xn) { return {xn.x(), xn.y(), 1.0}; }

// Depths (z1, z0) with z1·r1 − z0·r0 = length·dir, least squares (used to fix
// the sign of an axis: a wrong sign gives negative depths).
Eigen::Vector2d EdgeDepths(const Eigen::Vector3d& r0, const Eigen::Vector3d& r1,
                           const Eigen::Vector3d& dir, double length) {
  Eigen::Matrix<double, 3, 2> A;
  A.col(0) = r1;
  A.col(1) = -r0;
  return A.colPivHouseholderQr().solve(length * dir);
}

}  // namespace

std::array<Eigen::Vector3d, 4> RectangleCorners(double width_mm, double height_mm) {
  const double X = width_mm / 2, Y = height_mm / 2;
  return {Eigen::Vector3d(-X, -Y, 0), Eigen::Vector3d(X, -Y, 0), Eigen::Vector3d(X, Y, 0),
          Eigen::Vector3d(-X, Y, 0)};
}

double SignedArea(const std::array<Eigen::Vector2d, 4>& c) {
  double a = 0;
  for (int i = 0; i < 4; ++i) {
    const auto& p = c[i];
    const auto& q = c[(i + 1) % 4];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return a / 2;
}

ShapeConstraintSolution SolveShapeConstraint(const std::array<Eigen::Vector2d, 4>& xn,
                                             double width_mm, double height_mm) {
  ShapeConstraintSolution out;
  if (!(width_mm > 0) || !(height_mm > 0)) {
    out.message = "rectangle size must be positive";
    return out;
  }
  for (const auto& x : xn) {
    if (!x.allFinite()) {
      out.message = "non-finite corner";
      return out;
    }
  }
  const double Xw = width_mm / 2, Yw = height_mm / 2;
  const std::array<Eigen::Vector3d, 4> r = {Ray(xn[0]), Ray(xn[1]), Ray(xn[2]), Ray(xn[3])};

  // --- x axis n (eq. 27–33). Two points i, j on a line parallel to x give
  // n·(r_i × r_j) = 0 (eq. 30: the coefficients are exactly the components of
  // r_i × r_j). The two x-parallel sides are 0→1 (y = −Yw) and 3→2 (y = +Yw).
  const Eigen::Vector3d m_a = r[0].cross(r[1]);
  const Eigen::Vector3d m_b = r[3].cross(r[2]);
  // Dividing the two equations by n_z leaves a 2x2 system in (n_x/n_z, n_y/n_z)
  // (eq. 31–32); its determinant is (m_a × m_b)_z, so n_z = 0 exactly when it vanishes.
  const Eigen::Vector3d c = m_a.cross(m_b);
  const double c_norm = c.norm();
  if (!(c_norm > 1e-14 * m_a.norm() * m_b.norm())) {
    out.message = "degenerate view: the two width sides are collinear in the image (mark seen edge-on?)";
    return out;
  }
  Eigen::Vector3d n;
  if (std::abs(c.z()) > 1e-12 * c_norm) {
    // eq. 31–32: Cramer's rule on [m_a.x m_a.y; m_b.x m_b.y] (n'x, n'y) = −(m_a.z, m_b.z).
    const double det = m_a.x() * m_b.y() - m_a.y() * m_b.x();
    const double npx = (-m_a.z() * m_b.y() + m_b.z() * m_a.y()) / det;
    const double npy = (-m_a.x() * m_b.z() + m_b.x() * m_a.z()) / det;
    n = Eigen::Vector3d(npx, npy, 1.0).normalized();
  } else {
    // eq. 33: n_z = 0, so eq. 30 reduces to n_x m_x + n_y m_y = 0 and
    // n ∝ (m_y, −m_x, 0). Use the better-conditioned of the two sides.
    const Eigen::Vector3d& m = m_a.head<2>().norm() >= m_b.head<2>().norm() ? m_a : m_b;
    n = Eigen::Vector3d(m.y(), -m.x(), 0.0).normalized();
    out.nz_zero_case = true;
  }
  // Sign: corner 1 = corner 0 + 2Xw·n must have positive depths.
  {
    const Eigen::Vector2d z = EdgeDepths(r[0], r[1], n, 2 * Xw);
    if (z.x() + z.y() < 0) n = -n;
  }

  // --- z axis a (eq. 34–37). Along a y-parallel side x_w is constant, and with
  // n ⟂ a (eq. 36) each such side's back-projected plane (normal r_i × r_j)
  // contains o = a × n. The chapter solves one side with a_z normalised to 1
  // (eq. 37); we use both y-parallel sides (1→2 at x = +Xw, 0→3 at x = −Xw) in
  // least squares over unit o ⟂ n, which is exact for exact data and never
  // divides by a_z or n_x.
  const Eigen::Vector3d m_c = r[1].cross(r[2]).normalized();
  const Eigen::Vector3d m_d = r[0].cross(r[3]).normalized();
  Eigen::Vector3d e1 = n.unitOrthogonal();
  Eigen::Vector3d e2 = n.cross(e1);
  Eigen::Matrix2d Q = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector3d* m : {&m_c, &m_d}) {
    const Eigen::Vector2d g(m->dot(e1), m->dot(e2));
    Q += g * g.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(Q);
  const Eigen::Vector2d phi = eig.eigenvectors().col(0);  // smallest eigenvalue
  Eigen::Vector3d o = (phi.x() * e1 + phi.y() * e2).normalized();
  {
    const Eigen::Vector2d z = EdgeDepths(r[1], r[2], o, 2 * Yw);
    if (z.x() + z.y() < 0) o = -o;
  }
  Eigen::Vector3d a = n.cross(o);  // z = x × y
  o = a.cross(n);                  // o = a × n (exactly orthonormal)

  // --- translation p (eq. 38–41). On a side parallel to x (y_w = Y_k):
  // (o·r)/(a·r) = C1_k/(a·p) with C1_k = Y_k + o·p, i.e. (o − ρ_k a)·p = −Y_k with
  // ρ_k = (o·r)/(a·r) (constant along the side; averaged over its two corners).
  // Likewise on a side parallel to y (x_w = X_k): (n − σ_k a)·p = −X_k.
  Eigen::Matrix<double, 4, 3> A;
  Eigen::Vector4d b;
  auto ratio = [&](const Eigen::Vector3d& axis, int i, int j) {
    return 0.5 * (axis.dot(r[i]) / a.dot(r[i]) + axis.dot(r[j]) / a.dot(r[j]));
  };
  A.row(0) = (o - ratio(o, 0, 1) * a).transpose();  b(0) = Yw;    // y_w = −Yw
  A.row(1) = (o - ratio(o, 3, 2) * a).transpose();  b(1) = -Yw;   // y_w = +Yw
  A.row(2) = (n - ratio(n, 1, 2) * a).transpose();  b(2) = -Xw;   // x_w = +Xw
  A.row(3) = (n - ratio(n, 0, 3) * a).transpose();  b(3) = Xw;    // x_w = −Xw
  const Eigen::Vector3d p = A.colPivHouseholderQr().solve(b);
  if (!p.allFinite() || a.dot(p) <= 0) {
    out.message = a.dot(p) <= 0 ? "corners are not in the canonical (positive-area) order"
                                : "translation is not finite";
    return out;
  }

  Eigen::Matrix3d R;
  R.col(0) = n;
  R.col(1) = o;
  R.col(2) = a;
  out.T_cam_rect = MakeTransform(R, p);
  const auto model = RectangleCorners(width_mm, height_mm);
  double ss = 0;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d P = out.T_cam_rect * model[i];
    if (P.z() <= 0) {
      out.message = "a corner lies behind the camera";
      return out;
    }
    ss += (P.head<2>() / P.z() - xn[i]).squaredNorm();
  }
  out.rms_normalized = std::sqrt(ss / 4);
  out.ok = true;
  return out;
}

std::vector<Transform> RectangleSymmetries(double width_mm, double height_mm, double square_tol_mm) {
  std::vector<Transform> s;
  const bool square = std::abs(width_mm - height_mm) <= square_tol_mm;
  const int steps = square ? 4 : 2;
  for (int k = 0; k < steps; ++k) {
    Transform S = Transform::Identity();
    S.linear() = RotZ(k * 2 * M_PI / steps);
    s.push_back(S);
  }
  return s;
}

Transform CanonicalRectanglePose(const Transform& T, double width_mm, double height_mm,
                                 const std::optional<Transform>& prior, double* margin_rad) {
  const Eigen::Matrix3d R_ref = prior ? Eigen::Matrix3d(prior->linear()) : Eigen::Matrix3d::Identity();
  double best = std::numeric_limits<double>::infinity(), second = best;
  Transform chosen = T;
  for (const Transform& S : RectangleSymmetries(width_mm, height_mm)) {
    const Transform cand = T * S;
    const double d = RotationDistance(R_ref, cand.linear());
    if (d < best) {
      second = best;
      best = d;
      chosen = cand;
    } else if (d < second) {
      second = d;
    }
  }
  if (margin_rad) *margin_rad = second - best;
  return chosen;
}

PoseDifference CompareRectanglePoses(const Transform& T_a, const Transform& T_b, double width_mm,
                                     double height_mm) {
  PoseDifference best{std::numeric_limits<double>::infinity(), 0};
  for (const Transform& S : RectangleSymmetries(width_mm, height_mm)) {
    const PoseDifference d = ComparePoses(T_a, T_b * S);
    if (d.rotation_rad < best.rotation_rad) best = d;
  }
  return best;
}

std::vector<double> CornerResidualsPx(const Transform& T, double width_mm, double height_mm,
                                      const CameraModel& camera,
                                      const std::array<Eigen::Vector2d, 4>& observed) {
  std::vector<double> res(4, std::numeric_limits<double>::quiet_NaN());
  const auto model = RectangleCorners(width_mm, height_mm);
  for (int i = 0; i < 4; ++i) {
    const auto px = camera.Project(T * model[i]);
    if (px) res[i] = (*px - observed[i]).norm();
  }
  return res;
}

Matrix6d CornerPoseCovariance(const Transform& T, double width_mm, double height_mm,
                              const CameraModel& left, const CameraModel* right,
                              const Transform* T_right_left, double sigma_px) {
  const auto model = RectangleCorners(width_mm, height_mm);
  const int ncam = (right && T_right_left) ? 2 : 1;
  // J = ∂(pixels)/∂ξ for T·Exp(ξ): the corner moves by R·(v + ω × X) in the
  // left frame, so ∂p/∂v = R, ∂p/∂ω = −R [X]×; then through each camera.
  const Eigen::Matrix3d R = T.linear();
  Eigen::MatrixXd J(8 * ncam, 6);
  for (int c = 0; c < ncam; ++c) {
    const Eigen::Matrix3d Rc = c == 0 ? Eigen::Matrix3d::Identity() : Eigen::Matrix3d(T_right_left->linear());
    const CameraModel& cam = c == 0 ? left : *right;
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d P_left = T * model[i];
      Eigen::Matrix<double, 2, 3> dpx;
      const auto px = cam.ProjectWithJacobians(c == 0 ? P_left : *T_right_left * P_left, &dpx, nullptr);
      if (!px) return Matrix6d::Constant(std::numeric_limits<double>::infinity());
      Eigen::Matrix3d skew;
      skew << 0, -model[i].z(), model[i].y(), model[i].z(), 0, -model[i].x(), -model[i].y(), model[i].x(), 0;
      J.block<2, 3>(8 * c + 2 * i, 0) = dpx * Rc * R;
      J.block<2, 3>(8 * c + 2 * i, 3) = -dpx * Rc * R * skew;
    }
  }
  const Matrix6d JtJ = J.transpose() * J;
  Eigen::JacobiSVD<Matrix6d> svd(JtJ, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix<double, 6, 1> inv = Eigen::Matrix<double, 6, 1>::Zero();
  const double smax = svd.singularValues()(0);
  for (int i = 0; i < 6; ++i) {
    const double s = svd.singularValues()(i);
    inv(i) = s > 1e-12 * smax ? 1.0 / s : std::numeric_limits<double>::infinity();
  }
  if (!inv.allFinite()) return Matrix6d::Constant(std::numeric_limits<double>::infinity());
  return sigma_px * sigma_px * svd.matrixV() * inv.asDiagonal() * svd.matrixU().transpose();
}

Transform FitRigid(const std::vector<Eigen::Vector3d>& model,
                   const std::vector<Eigen::Vector3d>& measured) {
  VGRASP_CHECK(model.size() == measured.size() && model.size() >= 3);
  Eigen::Vector3d cm = Eigen::Vector3d::Zero(), cs = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < model.size(); ++i) {
    cm += model[i];
    cs += measured[i];
  }
  cm /= model.size();
  cs /= model.size();
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < model.size(); ++i) H += (model[i] - cm) * (measured[i] - cs).transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1 : 1;
  const Eigen::Matrix3d R = svd.matrixV() * D * svd.matrixU().transpose();
  return MakeTransform(R, cs - R * cm);
}

std::array<Eigen::Vector2d, 4> ReorderForSymmetry(const std::array<Eigen::Vector2d, 4>& corners,
                                                  const Transform& S, double width_mm,
                                                  double height_mm) {
  const auto model = RectangleCorners(width_mm, height_mm);
  std::array<Eigen::Vector2d, 4> out = corners;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d X = S * model[i];
    int best = 0;
    double bd = std::numeric_limits<double>::infinity();
    for (int j = 0; j < 4; ++j) {
      const double d = (model[j] - X).norm();
      if (d < bd) {
        bd = d;
        best = j;
      }
    }
    out[i] = corners[best];
  }
  return out;
}

ResolvedRectangle ResolveRectangle(const std::array<Eigen::Vector2d, 4>& real_corners,
                                   const CameraModel& camera, double width_mm, double height_mm,
                                   const std::optional<Transform>& prior) {
  ResolvedRectangle out;
  std::array<Eigen::Vector2d, 4> q = real_corners;
  if (SignedArea(q) < 0) std::swap(q[1], q[3]);
  std::array<Eigen::Vector2d, 4> xn;
  for (int i = 0; i < 4; ++i) xn[i] = camera.Unproject(q[i]).head<2>();

  struct Candidate {
    bool ok = false;
    double rms = std::numeric_limits<double>::infinity();
    ShapeConstraintSolution sol;
    std::array<Eigen::Vector2d, 4> corners;
    std::vector<double> res;
  };
  std::array<Candidate, 4> cand;
  std::string last_message = "no solution";
  for (int s = 0; s < 4; ++s) {
    std::array<Eigen::Vector2d, 4> xs, cs;
    for (int i = 0; i < 4; ++i) {
      xs[i] = xn[(i + s) % 4];
      cs[i] = q[(i + s) % 4];
    }
    Candidate& c = cand[s];
    c.sol = SolveShapeConstraint(xs, width_mm, height_mm);
    if (!c.sol.ok) {
      last_message = c.sol.message;
      continue;
    }
    c.res = CornerResidualsPx(c.sol.T_cam_rect, width_mm, height_mm, camera, cs);
    double ss = 0;
    bool finite = true;
    for (double e : c.res) {
      finite = finite && std::isfinite(e);
      ss += e * e;
    }
    if (!finite) continue;
    c.ok = true;
    c.rms = std::sqrt(ss / 4);
    c.corners = cs;
  }
  int best = -1;
  for (int s = 0; s < 4; ++s)
    if (cand[s].ok && (best < 0 || cand[s].rms < cand[best].rms)) best = s;
  if (best < 0) {
    out.message = last_message;
    return out;
  }
  // The other parity is the other side assignment (width along the other side).
  double other = std::numeric_limits<double>::infinity();
  for (int s = 0; s < 4; ++s)
    if (cand[s].ok && (s % 2) != (best % 2)) other = std::min(other, cand[s].rms);
  out.side_assignment_ratio = other / std::max(cand[best].rms, 1e-12);

  const Candidate& c = cand[best];
  double margin = 0;
  const Transform T = CanonicalRectanglePose(c.sol.T_cam_rect, width_mm, height_mm, prior, &margin);
  const Transform S = c.sol.T_cam_rect.inverse() * T;
  out.corners = ReorderForSymmetry(c.corners, S, width_mm, height_mm);
  out.T_cam_rect = T;
  out.residuals_px = CornerResidualsPx(T, width_mm, height_mm, camera, out.corners);
  out.rms_px = c.rms;
  out.nz_zero_case = c.sol.nz_zero_case;
  out.symmetry_margin_rad = margin;
  out.ok = true;
  return out;
}

}  // namespace vgrasp
