// ceres_ba: camera (and stereo rig) calibration from pattern views by bundle
// adjustment. The camera model is whatever camera_model the problem names,
// created through the registry; its analytic Jacobians feed Ceres directly.
//
// Stages: (1) per camera, OpenCV's planar closed form (initCameraMatrix2D) and
// solvePnP give K and the view poses with zero distortion; (2) per camera, a
// bundle adjustment of intrinsics + poses; (3) stereo: T_right_left starts at
// the medoid of the per-view estimates, then one joint adjustment of both
// cameras, the left poses and T_right_left. A robust loss (Huber by default)
// limits the pull of bad corners; per-view RMS flags outlier views.
#include <ceres/ceres.h>
#include <opencv2/calib3d.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "vgrasp/calib/camera_calibrator.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/plugin/options.h"
#include "vgrasp/plugin/plugin.h"
#include "vgrasp/plugin/registry.h"

namespace vgrasp::camera_calibration {
namespace {

// The component's parameters: defaults here, schema and parsing from Fields().
struct Options {
  std::string loss = "huber";
  double loss_scale_px = 1.0;
  int max_iterations = 200;
  bool rational = false;
  bool fix_k3 = false;
  bool tangential = true;
  int min_views = 3;
  int min_points = 6;
  double outlier_factor = 3.0;
  double outlier_min_px = 0.5;
  bool check_gradients = false;

  template <class F>
  void Fields(F& f) {
    f.String("loss", loss, "robust loss on each corner's residual", {"huber", "cauchy", "soft_l1", "none"});
    f.Number("loss_scale_px", loss_scale_px, "residual (px) where the robust loss starts to down-weight",
             Range::Positive());
    f.Integer("max_iterations", max_iterations, "Levenberg-Marquardt iterations per stage", Range::NonNegative());
    f.Bool("rational", rational, "opencv model: also estimate k4, k5, k6");
    f.Bool("fix_k3", fix_k3, "opencv model: keep k3 = 0");
    f.Bool("tangential", tangential, "opencv model: estimate p1, p2");
    f.Integer("min_views", min_views, "refuse with fewer usable views (pairs for stereo)", Range::AtLeast(1));
    f.Integer("min_points", min_points, "a view needs at least this many corners to be used (a homography needs 4)",
              Range::AtLeast(4));
    f.Number("outlier_factor", outlier_factor, "a view is an outlier when its RMS exceeds this times the median",
             Range::Positive());
    f.Number("outlier_min_px", outlier_min_px, "... and exceeds this many pixels", Range::NonNegative());
    f.Bool("check_gradients", check_gradients,
           "debug: verify the analytic Jacobians numerically at every step (slow)");
  }
};

// One observed pattern point. Blocks: camera params (N), pose of the pattern in
// the left camera [ω, t] (6), and for the right camera T_right_left [ω, t] (6).
class ReprojectionCost final : public ceres::CostFunction {
 public:
  ReprojectionCost(std::unique_ptr<CameraModel> cam, const Eigen::Vector3d& X,
                   const Eigen::Vector2d& observed, bool right)
      : cam_(std::move(cam)), X_(X), obs_(observed), right_(right), n_(cam_->num_params()) {
    set_num_residuals(2);
    mutable_parameter_block_sizes()->push_back(n_);
    mutable_parameter_block_sizes()->push_back(6);
    if (right_) mutable_parameter_block_sizes()->push_back(6);
  }

  bool Evaluate(double const* const* params, double* residuals, double** jacobians) const override {
    cam_->set_params(Eigen::Map<const Eigen::VectorXd>(params[0], n_));
    const Eigen::Map<const Eigen::Vector3d> w1(params[1]), t1(params[1] + 3);
    const Eigen::Matrix3d R1 = RotationFromAxisAngle(w1);
    const Eigen::Vector3d RX = R1 * X_;
    const Eigen::Vector3d pL = RX + t1;
    Eigen::Vector3d p = pL;
    Eigen::Matrix3d R2 = Eigen::Matrix3d::Identity();
    if (right_) {
      const Eigen::Map<const Eigen::Vector3d> w2(params[2]), t2(params[2] + 3);
      R2 = RotationFromAxisAngle(w2);
      p = R2 * pL + t2;
    }
    Eigen::Matrix<double, 2, 3> Jp;
    Eigen::MatrixXd Jk;
    const bool want = jacobians != nullptr;
    const auto q = cam_->ProjectWithJacobians(p, want ? &Jp : nullptr, want && jacobians[0] ? &Jk : nullptr);
    if (!q) return false;
    residuals[0] = q->x() - obs_.x();
    residuals[1] = q->y() - obs_.y();
    if (!want) return true;
    if (jacobians[0]) {
      Eigen::Map<Eigen::Matrix<double, 2, Eigen::Dynamic, Eigen::RowMajor>> J0(jacobians[0], 2, n_);
      J0 = Jk;
    }
    if (jacobians[1]) {
      Eigen::Matrix<double, 3, 6> dp;
      dp.leftCols<3>() = -Skew(RX) * LeftJacobianSo3(w1);
      dp.rightCols<3>().setIdentity();
      Eigen::Map<Eigen::Matrix<double, 2, 6, Eigen::RowMajor>> J1(jacobians[1]);
      J1 = Jp * R2 * dp;
    }
    if (right_ && jacobians[2]) {
      const Eigen::Map<const Eigen::Vector3d> w2(params[2]);
      Eigen::Matrix<double, 3, 6> dp;
      dp.leftCols<3>() = -Skew(R2 * pL) * LeftJacobianSo3(w2);
      dp.rightCols<3>().setIdentity();
      Eigen::Map<Eigen::Matrix<double, 2, 6, Eigen::RowMajor>> J2(jacobians[2]);
      J2 = Jp * dp;
    }
    return true;
  }

 private:
  std::unique_ptr<CameraModel> cam_;  // scratch copy: set_params per evaluation
  Eigen::Vector3d X_;
  Eigen::Vector2d obs_;
  bool right_;
  int n_;
};

using Pose6 = Eigen::Matrix<double, 6, 1>;
Pose6 ToPose6(const Transform& T) {
  Pose6 p;
  p << AxisAngleFromRotation(T.linear()), T.translation();
  return p;
}
Transform FromPose6(const Pose6& p) { return MakeTransform(RotationFromAxisAngle(p.head<3>()), p.tail<3>()); }

// One camera being calibrated.
struct CameraState {
  std::unique_ptr<CameraModel> model;
  Eigen::VectorXd params;
  std::vector<Pose6> poses;  // pattern in this camera, per view
};

std::vector<int> FixedParams(const CameraModel& cam, const Options& o) {
  std::vector<int> fixed;
  const auto names = cam.param_names();
  for (int i = 0; i < static_cast<int>(names.size()); ++i) {
    const std::string& n = names[i];
    if (cam.model_name() != "opencv") continue;
    if (!o.rational && (n == "k4" || n == "k5" || n == "k6")) fixed.push_back(i);
    if (o.fix_k3 && n == "k3") fixed.push_back(i);
    if (!o.tangential && (n == "p1" || n == "p2")) fixed.push_back(i);
  }
  return fixed;
}

ceres::LossFunction* MakeLoss(const Options& o) {
  if (o.loss == "huber") return new ceres::HuberLoss(o.loss_scale_px);
  if (o.loss == "cauchy") return new ceres::CauchyLoss(o.loss_scale_px);
  if (o.loss == "soft_l1") return new ceres::SoftLOneLoss(o.loss_scale_px);
  return nullptr;
}

// Closed-form start for one camera: K from the planar homographies, poses by PnP.
bool InitCamera(const std::string& model, int w, int h, const std::vector<PatternView>& views,
                CameraState* cam, std::string* error) {
  std::vector<std::vector<cv::Point3f>> obj;
  std::vector<std::vector<cv::Point2f>> img;
  for (const auto& v : views) {
    obj.emplace_back();
    img.emplace_back();
    for (size_t i = 0; i < v.object_points.size(); ++i) {
      obj.back().emplace_back(v.object_points[i].x(), v.object_points[i].y(), v.object_points[i].z());
      img.back().emplace_back(v.image_points[i].x(), v.image_points[i].y());
    }
  }
  cv::Mat K;
  try {
    K = cv::initCameraMatrix2D(obj, img, cv::Size(w, h));
  } catch (const cv::Exception& e) {
    *error = std::string("closed-form initialisation failed: ") + e.what();
    return false;
  }
  const double fx = K.at<double>(0, 0), fy = K.at<double>(1, 1);
  if (!(fx > 0 && fy > 0 && std::isfinite(fx) && std::isfinite(fy))) {
    *error = "closed-form initialisation gave no valid focal length (are the views all parallel to the image?)";
    return false;
  }
  const ComponentInfo* info = Registry::Default().Find(kind::kCameraModel, model);
  const bool chapter = info->schema->Find("kx") != nullptr;
  Value p = Value::Map();
  p.Set(chapter ? "kx" : "fx", fx);
  p.Set(chapter ? "ky" : "fy", fy);
  p.Set(chapter ? "u0" : "cx", K.at<double>(0, 2));
  p.Set(chapter ? "v0" : "cy", K.at<double>(1, 2));
  p.Set("width", Value(static_cast<int64_t>(w)));
  p.Set("height", Value(static_cast<int64_t>(h)));
  cam->model = Registry::Default().Create<CameraModel>(model, p);
  cam->params = cam->model->params();
  cam->poses.clear();
  for (size_t i = 0; i < views.size(); ++i) {
    cv::Vec3d rvec, tvec;
    if (!cv::solvePnP(obj[i], img[i], K, cv::noArray(), rvec, tvec)) {
      *error = "cannot find an initial pose for view " + views[i].source;
      return false;
    }
    Pose6 pose;
    pose << rvec[0], rvec[1], rvec[2], tvec[0], tvec[1], tvec[2];
    cam->poses.push_back(pose);
  }
  return true;
}

ceres::Solver::Options SolverOptions(const Options& o) {
  ceres::Solver::Options s;
  s.linear_solver_type = ceres::DENSE_SCHUR;
  s.max_num_iterations = o.max_iterations;
  s.function_tolerance = 1e-14;
  s.gradient_tolerance = 1e-14;
  s.parameter_tolerance = 1e-14;
  s.num_threads = 1;
  s.logging_type = ceres::SILENT;
  if (o.check_gradients) {
    // Compares every analytic Jacobian with Ceres' numeric one at each step.
    // Ceres compares entry by entry relatively: tiny entries (distortion terms
    // near the image centre, ~1e-10) then fail on ~1e-13 of numeric noise, so
    // this is a debugging aid for models without such columns (e.g. pinhole).
    s.check_gradients = true;
    s.gradient_check_relative_precision = 1e-4;
  }
  return s;
}

void AddCamera(ceres::Problem& problem, CameraState& cam, const Options& o) {
  problem.AddParameterBlock(cam.params.data(), static_cast<int>(cam.params.size()));
  const auto fixed = FixedParams(*cam.model, o);
  if (!fixed.empty())
    problem.SetManifold(cam.params.data(), new ceres::SubsetManifold(static_cast<int>(cam.params.size()), fixed));
}

ceres::Solver::Summary AdjustMono(CameraState& cam, const std::vector<PatternView>& views, const Options& o) {
  ceres::Problem problem;
  AddCamera(problem, cam, o);
  ceres::ParameterBlockOrdering* ordering = new ceres::ParameterBlockOrdering;
  for (size_t v = 0; v < views.size(); ++v) {
    for (size_t i = 0; i < views[v].object_points.size(); ++i)
      problem.AddResidualBlock(new ReprojectionCost(cam.model->Clone(), views[v].object_points[i],
                                                    views[v].image_points[i], false),
                               MakeLoss(o), cam.params.data(), cam.poses[v].data());
    ordering->AddElementToGroup(cam.poses[v].data(), 0);
  }
  ordering->AddElementToGroup(cam.params.data(), 1);
  ceres::Solver::Options so = SolverOptions(o);
  so.linear_solver_ordering.reset(ordering);
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  cam.model->set_params(cam.params);
  return summary;
}

// T_right_left from each pair of views; the medoid (robust to a bad view).
Pose6 MedoidRig(const CameraState& left, const CameraState& right) {
  std::vector<Transform> candidates;
  for (size_t v = 0; v < left.poses.size(); ++v)
    candidates.push_back(FromPose6(right.poses[v]) * FromPose6(left.poses[v]).inverse());
  size_t best = 0;
  double best_cost = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < candidates.size(); ++i) {
    double cost = 0;
    for (size_t j = 0; j < candidates.size(); ++j) {
      const auto d = ComparePoses(candidates[i], candidates[j]);
      cost += d.rotation_rad * 1000 + d.translation_mm;
    }
    if (cost < best_cost) best_cost = cost, best = i;
  }
  return ToPose6(candidates[best]);
}

// One joint adjustment of both cameras, the left poses and T_right_left.
ceres::Solver::Summary AdjustStereo(CameraState cams[2], const CameraCalibrationProblem& pr, Pose6* rig,
                                    const Options& o) {
  const std::vector<PatternView>* views[2] = {&pr.left, &pr.right};
  ceres::Problem problem;
  AddCamera(problem, cams[0], o);
  AddCamera(problem, cams[1], o);
  problem.AddParameterBlock(rig->data(), 6);
  auto* ordering = new ceres::ParameterBlockOrdering;
  for (size_t v = 0; v < pr.left.size(); ++v) {
    for (int c = 0; c < 2; ++c) {
      const PatternView& pv = (*views[c])[v];
      for (size_t i = 0; i < pv.object_points.size(); ++i) {
        auto* cost = new ReprojectionCost(cams[c].model->Clone(), pv.object_points[i], pv.image_points[i], c == 1);
        if (c == 0)
          problem.AddResidualBlock(cost, MakeLoss(o), cams[0].params.data(), cams[0].poses[v].data());
        else
          problem.AddResidualBlock(cost, MakeLoss(o), cams[1].params.data(), cams[0].poses[v].data(), rig->data());
      }
    }
    ordering->AddElementToGroup(cams[0].poses[v].data(), 0);
  }
  ordering->AddElementToGroup(cams[0].params.data(), 1);
  ordering->AddElementToGroup(cams[1].params.data(), 1);
  ordering->AddElementToGroup(rig->data(), 1);
  ceres::Solver::Options so = SolverOptions(o);
  so.linear_solver_ordering.reset(ordering);
  ceres::Solver::Summary s;
  ceres::Solve(so, &problem, &s);
  if (s.IsSolutionUsable()) {
    cams[0].model->set_params(cams[0].params);
    cams[1].model->set_params(cams[1].params);
  }
  return s;
}

class CeresBaCalibrator final : public CameraCalibrator {
 public:
  explicit CeresBaCalibrator(const Value& p)
      : o_(OptionsFromValue<Options>(p, "camera_calibrator/ceres_ba")) {}

  std::vector<int> DoFindOutlierViews(const std::vector<double>& per_view_rms_px) const override {
    return FindOutlierViews(per_view_rms_px, o_.outlier_factor, o_.outlier_min_px);
  }

  // Problem already checked by Calibrate (model, image size, pairing, counts).
  CameraCalibrationResult DoCalibrate(const CameraCalibrationProblem& pr) const override {
    CameraCalibrationResult r;
    auto progress = [&](const std::string& m) {
      if (pr.progress) pr.progress(m);
    };
    const bool stereo = !pr.right.empty();
    for (const auto* list : {&pr.left, &pr.right})
      for (const auto& v : *list) {
        if (static_cast<int>(v.object_points.size()) < o_.min_points) {
          r.message = "view " + v.source + " has " + std::to_string(v.object_points.size()) +
                      " points; at least " + std::to_string(o_.min_points) + " are needed";
          return r;
        }
      }
    if (static_cast<int>(pr.left.size()) < o_.min_views) {
      r.message = "too few views: " + std::to_string(pr.left.size()) + (stereo ? " stereo pairs" : " views") +
                  " with the pattern; at least " + std::to_string(o_.min_views) +
                  " are needed (tilt the pattern differently in each)";
      return r;
    }

    CameraState cams[2];
    const std::vector<PatternView>* views[2] = {&pr.left, &pr.right};
    const int n_cams = stereo ? 2 : 1;
    int iterations = 0;
    for (int c = 0; c < n_cams; ++c) {
      std::string error;
      progress(std::string("initialising the ") + (c ? "right" : "left") + " camera");
      if (!InitCamera(pr.model, pr.width, pr.height, *views[c], &cams[c], &error)) {
        r.message = error;
        return r;
      }
      progress(std::string("bundle adjustment of the ") + (c ? "right" : "left") + " camera");
      const auto s = AdjustMono(cams[c], *views[c], o_);
      iterations += static_cast<int>(s.iterations.size());
      if (!s.IsSolutionUsable()) {
        r.message = "the bundle adjustment failed: " + s.message;
        return r;
      }
    }
    Pose6 rig = Pose6::Zero();
    if (stereo) {
      rig = MedoidRig(cams[0], cams[1]);
      progress("joint bundle adjustment of the stereo rig");
      const auto s = AdjustStereo(cams, pr, &rig, o_);
      iterations += static_cast<int>(s.iterations.size());
      if (!s.IsSolutionUsable()) {
        r.message = "the joint bundle adjustment failed: " + s.message;
        return r;
      }
    }

    // Calibrate reports the residuals, outliers and summary from these.
    r.T_right_left = FromPose6(rig);
    for (const auto& p : cams[0].poses) r.T_cam_pattern.push_back(FromPose6(p));
    r.left = std::move(cams[0].model);
    if (stereo) r.right = std::move(cams[1].model);
    r.iterations = iterations;
    r.ok = true;
    return r;
  }

 private:
  Options o_;
};

}  // namespace
}  // namespace vgrasp::camera_calibration

VGRASP_PLUGIN("camera_calibration", "1.0.0",
              "Camera and stereo rig calibration by Ceres bundle adjustment of any camera_model") {
  using vgrasp::camera_calibration::CeresBaCalibrator;
  plugin.Add<vgrasp::CameraCalibrator>(
      "ceres_ba", "bundle adjustment of intrinsics, pattern poses and T_right_left (robust loss)",
      vgrasp::SchemaFor<vgrasp::camera_calibration::Options>(),
      [](const vgrasp::Value& p) { return std::make_unique<CeresBaCalibrator>(p); });
}
