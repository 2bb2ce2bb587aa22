// The maximum-likelihood rectangle fit (rectangle_fit.h). Parameters x = [ω, t, δ]:
// T_left_rect = (R_init · Exp(ω), t), ω in rad, t in mm, δ in px. The Jacobian
// comes from Jets on the pose; the corners' lens projection enters through
// CameraModel::ProjectWithJacobians (chain rule), so any camera model works.
#include "rectangle_fit.h"

#include <ceres/jet.h>
#include <ceres/rotation.h>
#include <ceres/tiny_solver.h>

#include <cmath>
#include <limits>

#include "vgrasp/math/rotation.h"
#include "vgrasp/perception/rectangle_pose.h"

namespace vgrasp::perception {
namespace {

using Jet = ceres::Jet<double, 7>;

struct FitProblem {
  const std::vector<FitView>* views;
  std::array<Eigen::Vector3d, 4> model;
  Eigen::Matrix3d R_init;
  FitMeasurement measurement;
  int num_parameters;  // 6, or 7 with the edge offset

  int ResidualsPerView() const { return measurement == FitMeasurement::kEdges ? 12 : 8; }

  // Residuals r[0..R) and, when J is given, their Jacobian (column-major R x P).
  bool Evaluate(const double* x, double* r, double* J, int R) const {
    Jet w[3], Rw[9];
    for (int i = 0; i < 3; ++i) w[i] = Jet(x[i], i);
    ceres::AngleAxisToRotationMatrix(w, Rw);  // column-major
    Jet Rl[3][3], t[3];
    for (int i = 0; i < 3; ++i) {
      t[i] = Jet(x[3 + i], 3 + i);
      for (int j = 0; j < 3; ++j)
        Rl[i][j] = R_init(i, 0) * Rw[3 * j] + R_init(i, 1) * Rw[3 * j + 1] + R_init(i, 2) * Rw[3 * j + 2];
    }
    const Jet delta = num_parameters == 7 ? Jet(x[6], 6) : Jet(0.0);
    int k = 0;
    for (const FitView& v : *views) {
      const Eigen::Matrix3d& Rc = v.T_cam_left.linear();
      const Eigen::Vector3d tc = v.T_cam_left.translation();
      Jet q[4][3];  // the corners in this camera
      for (int c = 0; c < 4; ++c) {
        Jet pl[3];
        for (int i = 0; i < 3; ++i) pl[i] = Rl[i][0] * model[c].x() + Rl[i][1] * model[c].y() + t[i];
        for (int i = 0; i < 3; ++i) q[c][i] = Rc(i, 0) * pl[0] + Rc(i, 1) * pl[1] + Rc(i, 2) * pl[2] + tc(i);
        if (!(q[c][2].a > 0)) return false;
      }
      if (measurement == FitMeasurement::kEdges) {
        const Eigen::Vector4d K = v.camera->intrinsics();
        Jet u[4][2];
        for (int c = 0; c < 4; ++c) {
          u[c][0] = K[0] * q[c][0] / q[c][2] + K[2];
          u[c][1] = K[1] * q[c][1] / q[c][2] + K[3];
        }
        for (int s = 0; s < 4; ++s) {
          const Jet* a = u[s];
          const Jet* b = u[(s + 1) % 4];
          const Jet dx = b[0] - a[0], dy = b[1] - a[1];
          const Jet len = ceres::sqrt(dx * dx + dy * dy);
          const Jet nx = dy / len, ny = -dx / len;  // outward (canonical order: positive area)
          const SideStats& st = v.sides[s];
          const Jet res[3] = {std::sqrt(st.n) * (nx * st.c.x() + ny * st.c.y() - (nx * a[0] + ny * a[1]) - delta),
                              nx * st.g1.x() + ny * st.g1.y(), nx * st.g2.x() + ny * st.g2.y()};
          for (const Jet& e : res) Put(e, k++, r, J, R);
        }
      } else {
        for (int c = 0; c < 4; ++c) {
          const Eigen::Vector3d p(q[c][0].a, q[c][1].a, q[c][2].a);
          Eigen::Matrix<double, 2, 3> Jp;
          const auto px = v.camera->ProjectWithJacobians(p, &Jp, nullptr);
          if (!px) return false;
          for (int i = 0; i < 2; ++i) {
            Jet e((*px)(i) - v.corners[c](i));
            e.v = Jp(i, 0) * q[c][0].v + Jp(i, 1) * q[c][1].v + Jp(i, 2) * q[c][2].v;
            Put(e, k++, r, J, R);
          }
        }
      }
    }
    return true;
  }

  void Put(const Jet& e, int k, double* r, double* J, int R) const {
    r[k] = e.a;
    if (J)
      for (int p = 0; p < num_parameters; ++p) J[p * R + k] = e.v[p];
  }

  Transform PoseAt(const double* x) const {
    return MakeTransform(R_init * RotationFromAxisAngle({x[0], x[1], x[2]}), {x[3], x[4], x[5]});
  }
};

// TinySolver's fixed-size function: a failed evaluation (a corner behind a
// camera) is a huge residual, so the step that led there is rejected.
template <int kResiduals, int kParameters>
struct FitFunction {
  using Scalar = double;
  enum { NUM_RESIDUALS = kResiduals, NUM_PARAMETERS = kParameters };
  const FitProblem* problem;
  bool operator()(const double* x, double* r, double* J) const {
    if (problem->Evaluate(x, r, J, kResiduals)) return true;
    for (int k = 0; k < kResiduals; ++k) r[k] = 1e6;
    if (J)
      for (int k = 0; k < kResiduals * kParameters; ++k) J[k] = 0;
    return true;
  }
};

template <int kResiduals, int kParameters>
RectangleFitResult Solve(const FitProblem& problem, const Transform& T_init, int max_iterations) {
  using Function = FitFunction<kResiduals, kParameters>;
  Function f{&problem};
  typename ceres::TinySolver<Function>::Parameters x;
  x.setZero();
  x.template segment<3>(3) = T_init.translation();
  RectangleFitResult out;
  Eigen::Matrix<double, kResiduals, 1> r0;
  if (!problem.Evaluate(x.data(), r0.data(), nullptr, kResiduals)) return out;  // starts behind a camera
  ceres::TinySolver<Function> solver;
  solver.options.max_num_iterations = max_iterations;
  solver.options.gradient_tolerance = 1e-12;
  solver.options.parameter_tolerance = 1e-12;
  solver.options.function_tolerance = 1e-14;  // absolute (px²)
  solver.Solve(f, &x);
  out.iterations = solver.summary.iterations;
  out.cost = 2 * solver.summary.final_cost;
  out.T_left_rect = problem.PoseAt(x.data());
  out.edge_offset_px = kParameters == 7 ? x[kParameters - 1] : 0.0;
  out.ok = std::isfinite(out.cost) && out.cost < 1e11 && x.allFinite();
  return out;
}

}  // namespace

RectangleFitResult FitRectangle(const std::vector<FitView>& views, double width_mm, double height_mm,
                                FitMeasurement measurement, bool estimate_offset, const Transform& T_init,
                                int max_iterations) {
  VGRASP_CHECK(views.size() == 1 || views.size() == 2);
  const bool stereo = views.size() == 2;
  const bool offset = estimate_offset && stereo && measurement == FitMeasurement::kEdges;
  FitProblem p{&views, RectangleCorners(width_mm, height_mm), T_init.linear(), measurement, offset ? 7 : 6};
  if (measurement == FitMeasurement::kEdges) {
    if (offset) return Solve<24, 7>(p, T_init, max_iterations);
    return stereo ? Solve<24, 6>(p, T_init, max_iterations) : Solve<12, 6>(p, T_init, max_iterations);
  }
  return stereo ? Solve<16, 6>(p, T_init, max_iterations) : Solve<8, 6>(p, T_init, max_iterations);
}

double CornerCost(const std::vector<FitView>& views, double width_mm, double height_mm, const Transform& T) {
  const auto model = RectangleCorners(width_mm, height_mm);
  double c = 0;
  for (const FitView& v : views) {
    for (int i = 0; i < 4; ++i) {
      const auto px = v.camera->Project(v.T_cam_left * (T * model[i]));
      if (!px) return std::numeric_limits<double>::infinity();
      c += (*px - v.corners[i]).squaredNorm();
    }
  }
  return c;
}

}  // namespace vgrasp::perception
