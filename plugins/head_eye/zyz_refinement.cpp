// shen2007's orthogonalisation (eq. 21, eq. 22, eq. 23): the linear rotation
// estimate refined over Z-Y-Z Euler angles with Ceres (the chapter used a
// quasi-Newton method; the minimiser is the same).
#include <ceres/ceres.h>

#include "ceres_solver_options.h"
#include "shen2007.h"

namespace vgrasp::head_eye {
namespace {

// eq. 21: R = Rot(z, α) · Rot(y, β) · Rot(z, γ).
template <typename T>
Eigen::Matrix<T, 3, 3> ZyzRotation(const T* zyz) {
  using std::cos;
  using std::sin;
  auto rz = [](const T& a) {
    Eigen::Matrix<T, 3, 3> R;
    R << cos(a), -sin(a), T(0), sin(a), cos(a), T(0), T(0), T(0), T(1);
    return R;
  };
  Eigen::Matrix<T, 3, 3> Ry;
  Ry << cos(zyz[1]), T(0), sin(zyz[1]), T(0), T(1), T(0), -sin(zyz[1]), T(0), cos(zyz[1]);
  return rz(zyz[0]) * Ry * rz(zyz[2]);
}

// One term of eq. 22's J: ω_L − R(α, β, γ) ω_R.
struct AxisResidual {
  Eigen::Vector3d w_L, w_R;
  template <typename T>
  bool operator()(const T* zyz, T* r) const {
    const Eigen::Matrix<T, 3, 1> d = w_L.cast<T>() - ZyzRotation(zyz) * w_R.cast<T>();
    r[0] = d[0];
    r[1] = d[1];
    r[2] = d[2];
    return true;
  }
};

}  // namespace

Eigen::Vector3d RefineZyz(const std::vector<AxisPair>& axes, const Eigen::Vector3d& zyz0, int* iterations) {
  Eigen::Vector3d zyz = zyz0;
  ceres::Problem problem;
  for (const auto& a : axes) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<AxisResidual, 3, 3>(new AxisResidual{a.w_L, a.w_R}),
                             nullptr, zyz.data());
  }
  ceres::Solver::Options options;
  TightOptions(&options, 200);
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);  // eq. 23: min J over (α, β, γ)
  if (iterations) *iterations = static_cast<int>(summary.iterations.size());
  return zyz;
}

}  // namespace vgrasp::head_eye
