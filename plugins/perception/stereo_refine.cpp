// The Ceres part of `shape_constraint_stereo` (the only file of the plugin that
// includes Ceres): Levenberg–Marquardt on T_left_rect (angle-axis ω, translation
// t) minimising the corner reprojection error in BOTH images. The rectangle size
// is a hard constraint because the corners are those of the fixed-size model;
// the camera models stay fixed and are used through CameraModel only
// (ProjectWithJacobians), the rotation's derivative comes from Jets.
#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include "components.h"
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

}  // namespace

RefineResult RefineStereo(const RectangleObservation& obs, const Transform& T_init,
                          const std::array<Eigen::Vector2d, 4>& left,
                          const std::array<Eigen::Vector2d, 4>* right, int max_iterations) {
  RefineResult out;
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
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = max_iterations;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.num_threads = 1;
  so.function_tolerance = 1e-12;
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = 1e-12;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  out.iterations = static_cast<int>(summary.iterations.size());
  if (!summary.IsSolutionUsable()) {
    out.message = summary.message;
    return out;
  }
  out.T_left_rect = MakeTransform(RotationFromAxisAngle({w[0], w[1], w[2]}), {t[0], t[1], t[2]});
  out.ok = true;
  return out;
}

}  // namespace vgrasp::perception
