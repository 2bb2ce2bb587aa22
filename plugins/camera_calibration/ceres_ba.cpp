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
#include <numeric>

#include "vgrasp/calib/camera_calibrator.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/plugin/plugin.h"
#include "vgrasp/plugin/registry.h"

namespace vgrasp::camera_calibration {
namespace {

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

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// Per-view RMS (px) of camera `cam` with poses of the pattern in that camera.
std::vector<double> ViewRms(const CameraModel& cam, const std::vector<PatternView>& views,
                            const std::vector<Transform>& T_cam_pattern, double* sum_sq, int* count) {
  std::vector<double> out;
  for (size_t v = 0; v < views.size(); ++v) {
    double s = 0;
    for (size_t i = 0; i < views[v].object_points.size(); ++i) {
      const auto q = cam.Project(T_cam_pattern[v] * views[v].object_points[i]);
      const double e = q ? (*q - views[v].image_points[i]).squaredNorm() : 1e12;
      s += e;
    }
    *sum_sq += s;
    *count += static_cast<int>(views[v].object_points.size());
    out.push_back(std::sqrt(s / std::max<size_t>(1, views[v].object_points.size())));
  }
  return out;
}

class CeresBaCalibrator final : public CameraCalibrator {
 public:
  static ParamSchema Schema() {
    ParamSchema s;
    s.String("loss", "huber", "robust loss on each corner's residual", {"huber", "cauchy", "soft_l1", "none"})
        .Number("loss_scale_px", 1.0, "residual (px) where the robust loss starts to down-weight")
        .Integer("max_iterations", 200, "Levenberg-Marquardt iterations per stage")
        .Bool("rational", false, "opencv model: also estimate k4, k5, k6")
        .Bool("fix_k3", false, "opencv model: keep k3 = 0")
        .Bool("tangential", true, "opencv model: estimate p1, p2")
        .Integer("min_views", 3, "refuse with fewer usable views (pairs for stereo)")
        .Integer("min_points", 6, "a view needs at least this many corners to be used")
        .Number("outlier_factor", 3.0, "a view is an outlier when its RMS exceeds this times the median")
        .Number("outlier_min_px", 0.5, "... and exceeds this many pixels")
        .Bool("check_gradients", false, "debug: verify the analytic Jacobians numerically at every step (slow)");
    return s;
  }

  explicit CeresBaCalibrator(const Value& p) {
    o_.loss = p.GetString("loss", o_.loss);
    o_.loss_scale_px = p.GetDouble("loss_scale_px", o_.loss_scale_px);
    o_.max_iterations = static_cast<int>(p.GetInt("max_iterations", o_.max_iterations));
    o_.rational = p.GetBool("rational", o_.rational);
    o_.fix_k3 = p.GetBool("fix_k3", o_.fix_k3);
    o_.tangential = p.GetBool("tangential", o_.tangential);
    o_.min_views = static_cast<int>(p.GetInt("min_views", o_.min_views));
    o_.min_points = static_cast<int>(p.GetInt("min_points", o_.min_points));
    o_.outlier_factor = p.GetDouble("outlier_factor", o_.outlier_factor);
    o_.outlier_min_px = p.GetDouble("outlier_min_px", o_.outlier_min_px);
    o_.check_gradients = p.GetBool("check_gradients", o_.check_gradients);
    if (o_.loss_scale_px <= 0) p.At("loss_scale_px").Fail("loss_scale_px must be > 0");
    if (o_.min_views < 1) p.At("min_views").Fail("min_views must be >= 1");
    if (o_.min_points < 4) p.At("min_points").Fail("min_points must be >= 4 (a homography needs 4)");
  }

  CameraCalibrationResult Calibrate(const CameraCalibrationProblem& pr) const override {
    CameraCalibrationResult r;
    auto progress = [&](const std::string& m) {
      if (pr.progress) pr.progress(m);
    };
    const bool stereo = !pr.right.empty();
    if (!Registry::Default().Find(kind::kCameraModel, pr.model)) {
      r.message = "unknown camera model '" + pr.model + "' (is the camera_models plugin loaded?)";
      return r;
    }
    if (pr.width <= 0 || pr.height <= 0) {
      r.message = "the image size is not set";
      return r;
    }
    if (stereo && pr.right.size() != pr.left.size()) {
      r.message = "stereo views must be paired: " + std::to_string(pr.left.size()) + " left and " +
                  std::to_string(pr.right.size()) + " right views";
      return r;
    }
    for (const auto* list : {&pr.left, &pr.right})
      for (const auto& v : *list) {
        if (v.object_points.size() != v.image_points.size()) {
          r.message = "view " + v.source + ": object and image point counts differ";
          return r;
        }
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
      // T_right_left from each pair; start at the medoid (robust to a bad view).
      std::vector<Transform> candidates;
      for (size_t v = 0; v < pr.left.size(); ++v)
        candidates.push_back(FromPose6(cams[1].poses[v]) * FromPose6(cams[0].poses[v]).inverse());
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
      rig = ToPose6(candidates[best]);
      progress("joint bundle adjustment of the stereo rig");
      ceres::Problem problem;
      AddCamera(problem, cams[0], o_);
      AddCamera(problem, cams[1], o_);
      problem.AddParameterBlock(rig.data(), 6);
      auto* ordering = new ceres::ParameterBlockOrdering;
      for (size_t v = 0; v < pr.left.size(); ++v) {
        for (int c = 0; c < 2; ++c) {
          const PatternView& pv = (*views[c])[v];
          for (size_t i = 0; i < pv.object_points.size(); ++i) {
            auto* cost = new ReprojectionCost(cams[c].model->Clone(), pv.object_points[i], pv.image_points[i], c == 1);
            if (c == 0)
              problem.AddResidualBlock(cost, MakeLoss(o_), cams[0].params.data(), cams[0].poses[v].data());
            else
              problem.AddResidualBlock(cost, MakeLoss(o_), cams[1].params.data(), cams[0].poses[v].data(), rig.data());
          }
        }
        ordering->AddElementToGroup(cams[0].poses[v].data(), 0);
      }
      ordering->AddElementToGroup(cams[0].params.data(), 1);
      ordering->AddElementToGroup(cams[1].params.data(), 1);
      ordering->AddElementToGroup(rig.data(), 1);
      ceres::Solver::Options so = SolverOptions(o_);
      so.linear_solver_ordering.reset(ordering);
      ceres::Solver::Summary s;
      ceres::Solve(so, &problem, &s);
      iterations += static_cast<int>(s.iterations.size());
      if (!s.IsSolutionUsable()) {
        r.message = "the joint bundle adjustment failed: " + s.message;
        return r;
      }
      cams[0].model->set_params(cams[0].params);
      cams[1].model->set_params(cams[1].params);
    }

    // Report: plain (non-robust) residuals.
    const Transform T_right_left = FromPose6(rig);
    std::vector<Transform> T_left_pattern, T_right_pattern;
    for (const auto& p : cams[0].poses) {
      T_left_pattern.push_back(FromPose6(p));
      T_right_pattern.push_back(T_right_left * T_left_pattern.back());
    }
    double sum_sq = 0;
    int count = 0;
    r.per_view_rms_px = ViewRms(*cams[0].model, pr.left, T_left_pattern, &sum_sq, &count);
    if (stereo) {
      const auto right = ViewRms(*cams[1].model, pr.right, T_right_pattern, &sum_sq, &count);
      r.per_view_rms_px.insert(r.per_view_rms_px.end(), right.begin(), right.end());
    }
    r.rms_px = std::sqrt(sum_sq / std::max(1, count));
    const double med = Median(r.per_view_rms_px);
    for (size_t i = 0; i < r.per_view_rms_px.size(); ++i)
      if (r.per_view_rms_px[i] > o_.outlier_factor * med && r.per_view_rms_px[i] > o_.outlier_min_px)
        r.outlier_views.push_back(static_cast<int>(i));
    r.left = std::move(cams[0].model);
    if (stereo) r.right = std::move(cams[1].model);
    r.T_right_left = T_right_left;
    r.T_cam_pattern = T_left_pattern;
    r.iterations = iterations;
    r.ok = true;
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s calibration of %s model: RMS %.4f px over %d corners, %d outlier views",
                  stereo ? "stereo" : "mono", pr.model.c_str(), r.rms_px, count,
                  static_cast<int>(r.outlier_views.size()));
    r.message = buf;
    progress("done");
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
      CeresBaCalibrator::Schema(),
      [](const vgrasp::Value& p) { return std::make_unique<CeresBaCalibrator>(p); });
}
