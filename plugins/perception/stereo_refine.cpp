// The Ceres part of `shape_constraint_stereo` (the only file of the plugin that
// includes Ceres): Levenberg–Marquardt on T_left_rect (angle-axis ω, translation
// t) minimising the corner reprojection error in BOTH images. The rectangle size
// is a hard constraint because the corners are those of the fixed-size model;
// the camera models stay fixed and are used through CameraModel only
// (ProjectWithJacobians), the rotation's derivative comes from Jets.
#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Eigenvalues>

#include "side_samples.h"
#include "stereo_refine.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/perception/rectangle_pose.h"

namespace vgrasp::perception {
namespace {

class CornerCost : public ceres::SizedCostFunction<2, 3, 3> {
 public:
  CornerCost(const Eigen::Vector3d& X, const Eigen::Vector2d& observed, const CameraModel* cam,
             const Transform* T_cam_left)
      : X_(X), obs_(observed), cam_(cam), T_(T_cam_left) {}

  bool Evaluate(double const* const* params, double* residuals, double** jacobians) const override {
    using J3 = ceres::Jet<double, 3>;
    const J3 w[3] = {J3(params[0][0], 0), J3(params[0][1], 1), J3(params[0][2], 2)};
    const J3 X[3] = {J3(X_.x()), J3(X_.y()), J3(X_.z())};
    J3 RX[3];
    ceres::AngleAxisRotatePoint(w, X, RX);
    Eigen::Vector3d p(RX[0].a + params[1][0], RX[1].a + params[1][1], RX[2].a + params[1][2]);
    Eigen::Matrix3d dp_dw;
    for (int r = 0; r < 3; ++r) dp_dw.row(r) = RX[r].v.transpose();
    Eigen::Matrix3d dp_dt = Eigen::Matrix3d::Identity();
    if (T_) {
      p = *T_ * p;
      dp_dw = T_->linear() * dp_dw;
      dp_dt = T_->linear();
    }
    Eigen::Matrix<double, 2, 3> dpx;
    Eigen::MatrixXd dparams;
    const auto px = cam_->ProjectWithJacobians(p, &dpx, &dparams);
    if (!px) return false;
    residuals[0] = px->x() - obs_.x();
    residuals[1] = px->y() - obs_.y();
    if (jacobians) {
      if (jacobians[0]) {
        Eigen::Map<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>> J(jacobians[0]);
        J = dpx * dp_dw;
      }
      if (jacobians[1]) {
        Eigen::Map<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>> J(jacobians[1]);
        J = dpx * dp_dt;
      }
    }
    return true;
  }

 private:
  Eigen::Vector3d X_;
  Eigen::Vector2d obs_;
  const CameraModel* cam_;
  const Transform* T_;
};

// One side of the model against one image side's edge samples, in ideal pixels.
// The samples enter through their sufficient statistics: for a line n·x = d,
// Σ (n·p_k − d)² = N (n·c − d)² + nᵀ S n (c the mean, S the scatter matrix),
// written as three residuals: √N (n·c − d) and √λ_i (n·e_i) (S = Σ λ_i e_i e_iᵀ).
struct EdgeCost {
  EdgeCost(const Eigen::Vector3d& Xa, const Eigen::Vector3d& Xb, const Eigen::Vector4d& k,
           const Transform* T_cam_left, double sqrt_n, const Eigen::Vector2d& c, const Eigen::Vector2d& g1,
           const Eigen::Vector2d& g2)
      : Xa_(Xa), Xb_(Xb), k_(k), sqrt_n_(sqrt_n), c_(c), g1_(g1), g2_(g2) {
    if (T_cam_left) {
      right_ = true;
      R_ = T_cam_left->linear();
      t_ = T_cam_left->translation();
    }
  }

  template <typename T>
  void Ideal(const T* w, const T* t, const Eigen::Vector3d& X, T* u) const {
    const T Xt[3] = {T(X.x()), T(X.y()), T(X.z())};
    T p[3];
    ceres::AngleAxisRotatePoint(w, Xt, p);
    for (int i = 0; i < 3; ++i) p[i] += t[i];
    if (right_) {
      T q[3];
      for (int i = 0; i < 3; ++i) q[i] = R_(i, 0) * p[0] + R_(i, 1) * p[1] + R_(i, 2) * p[2] + t_(i);
      for (int i = 0; i < 3; ++i) p[i] = q[i];
    }
    u[0] = k_[0] * p[0] / p[2] + k_[2];
    u[1] = k_[1] * p[1] / p[2] + k_[3];
  }

  template <typename T>
  bool operator()(const T* w, const T* t, T* r) const {
    T a[2], b[2];
    Ideal(w, t, Xa_, a);
    Ideal(w, t, Xb_, b);
    const T dx = b[0] - a[0], dy = b[1] - a[1];
    const T len = ceres::sqrt(dx * dx + dy * dy);
    const T nx = -dy / len, ny = dx / len;
    const T d = nx * a[0] + ny * a[1];
    r[0] = T(sqrt_n_) * (nx * c_.x() + ny * c_.y() - d);
    r[1] = nx * g1_.x() + ny * g1_.y();
    r[2] = nx * g2_.x() + ny * g2_.y();
    return true;
  }

  Eigen::Vector3d Xa_, Xb_;
  Eigen::Vector4d k_;
  bool right_ = false;
  Eigen::Matrix3d R_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_ = Eigen::Vector3d::Zero();
  double sqrt_n_;
  Eigen::Vector2d c_, g1_, g2_;
};

// Both refinements: solve for the pose (axis-angle w, translation t, mm) to tight
// tolerances, single-threaded (one small problem per frame).
RefineResult SolvePose(ceres::Problem* problem, const double* w, const double* t, int max_iterations) {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = max_iterations;
  so.logging_type = ceres::SILENT;
  so.num_threads = 1;
  so.function_tolerance = 1e-12;
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = 1e-12;
  ceres::Solver::Summary summary;
  ceres::Solve(so, problem, &summary);
  RefineResult out;
  out.iterations = static_cast<int>(summary.iterations.size());
  if (!summary.IsSolutionUsable()) {
    out.message = summary.message;
    return out;
  }
  out.T_left_rect = MakeTransform(RotationFromAxisAngle({w[0], w[1], w[2]}), {t[0], t[1], t[2]});
  out.ok = true;
  return out;
}

}  // namespace

RefineResult RefineStereoEdges(const RectangleObservation& obs, const Transform& T_init, int max_iterations) {
  RefineResult out;
  if (!obs.left || !obs.right || !obs.left_quad || !obs.right_quad) {
    out.message = "edge refinement needs both quads";
    return out;
  }
  const double w = obs.width_mm, h = obs.height_mm;
  std::array<int, 4> ml, mr;
  if (!AssociateSides(*obs.left_quad, *obs.left, T_init, w, h, &ml) ||
      !AssociateSides(*obs.right_quad, *obs.right, obs.T_right_left * T_init, w, h, &mr)) {
    out.message = "edge samples do not match the model's sides";
    return out;
  }
  const Eigen::Vector3d w0 = AxisAngleFromRotation(T_init.linear());
  double wv[3] = {w0.x(), w0.y(), w0.z()};
  double t[3] = {T_init.translation().x(), T_init.translation().y(), T_init.translation().z()};
  ceres::Problem problem;
  const auto model = RectangleCorners(w, h);
  for (int m = 0; m < 4; ++m) {
    const Eigen::Vector3d& Xa = model[m];
    const Eigen::Vector3d& Xb = model[(m + 1) % 4];
    const SideStats sl = SideStatistics(obs.left_quad->side_points[ml[m]]);
    const SideStats sr = SideStatistics(obs.right_quad->side_points[mr[m]]);
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<EdgeCost, 3, 3, 3>(new EdgeCost(
                                 Xa, Xb, obs.left->intrinsics(), nullptr, std::sqrt(sl.n), sl.c, sl.g1, sl.g2)),
                             nullptr, wv, t);
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<EdgeCost, 3, 3, 3>(new EdgeCost(
            Xa, Xb, obs.right->intrinsics(), &obs.T_right_left, std::sqrt(sr.n), sr.c, sr.g1, sr.g2)),
        nullptr, wv, t);
  }
  return SolvePose(&problem, wv, t, max_iterations);
}

RefineResult RefineStereo(const RectangleObservation& obs, const Transform& T_init,
                          const std::array<Eigen::Vector2d, 4>& left,
                          const std::array<Eigen::Vector2d, 4>* right, int max_iterations) {
  const Eigen::Vector3d w0 = AxisAngleFromRotation(T_init.linear());
  double w[3] = {w0.x(), w0.y(), w0.z()};
  double t[3] = {T_init.translation().x(), T_init.translation().y(), T_init.translation().z()};
  ceres::Problem::Options po;
  ceres::Problem problem(po);
  const auto model = RectangleCorners(obs.width_mm, obs.height_mm);
  for (int i = 0; i < 4; ++i) {
    problem.AddResidualBlock(new CornerCost(model[i], left[i], obs.left, nullptr), nullptr, w, t);
    if (right && obs.right)
      problem.AddResidualBlock(new CornerCost(model[i], (*right)[i], obs.right, &obs.T_right_left), nullptr, w, t);
  }
  return SolvePose(&problem, w, t, max_iterations);
}

}  // namespace vgrasp::perception
