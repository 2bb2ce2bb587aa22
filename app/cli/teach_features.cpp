// See teach_features.h.
#include "teach_features.h"

#include <cmath>

#include "vgrasp/error.h"
#include "vgrasp/plugin/registry.h"

namespace vgrasp::cli {

TeachPerception TeachPerception::ForStage(const StageSpec& precise) {
  TeachPerception p;
  const Value det_params = precise.params.Has("detector_params") ? precise.params.At("detector_params") : Value::Map();
  p.detector = Registry::Default().Create<FeatureDetector>(precise.params.GetString("detector", "color_marks"), det_params);
  // The mark's normal: same components and defaults as precise_align's tilt control.
  const Value quad_params =
      precise.params.Has("quad_detector_params") ? precise.params.At("quad_detector_params") : det_params;
  p.quad_detector =
      Registry::Default().Create<FeatureDetector>(precise.params.GetString("quad_detector", "rect_vertices"), quad_params);
  p.estimator = Registry::Default().Create<PoseEstimator>(
      precise.params.GetString("estimator", "shape_constraint"),
      precise.params.Has("estimator_params") ? precise.params.At("estimator_params") : Value::Map());
  std::vector<double> green_size = {80, 40};
  if (precise.params.Has("green_size_mm")) green_size = precise.params.At("green_size_mm").AsDoubleList();
  if (green_size.size() != 2) precise.params.At("green_size_mm").Fail("green_size_mm: expected [width, height]");
  p.green_width_mm = green_size[0];
  p.green_height_mm = green_size[1];
  return p;
}

Value RecordWristFeatures(RobotBackend& backend, SafetyLayer& safety, const RobotModel& model,
                          const TeachPerception& perception, const std::string& cam, int frames, double dt_s,
                          Observation* obs) {
  // θ is an axis (mod π): average it as the angle of the mean of (cos 2θ, sin 2θ).
  Eigen::Vector4d sum = Eigen::Vector4d::Zero();
  double c2 = 0, s2 = 0;
  int n = 0;
  Eigen::Vector3d normal_sum = Eigen::Vector3d::Zero();
  int n_normals = 0;
  const double t_start = obs->time_s;
  while (n < frames) {
    uint32_t flags = 0;
    backend.Apply(safety.Clamp(Command::Zero(model.arms[0].dof()), *obs, dt_s, &flags));
    backend.Advance(dt_s);
    *obs = backend.Observe();
    if (obs->time_s - t_start > 10) throw Error(ExitCode::kNotFound, "teach: no green mark in the " + cam + " camera at the taught pose");
    auto it = obs->cameras.find(cam);
    if (it == obs->cameras.end() || !it->second.fresh) continue;
    const Features f = perception.detector->Detect(it->second.image, model.camera(cam));
    if (f.blobs.empty()) continue;
    const Blob& b = f.blobs.front();
    sum += Eigen::Vector4d(b.centroid.x(), b.centroid.y(), b.area_px, 0);
    const Features fq = perception.quad_detector->Detect(it->second.image, model.camera(cam));
    const Quad* best = nullptr;
    auto centre = [](const Quad& q) { return Eigen::Vector2d(0.25 * (q.corners[0] + q.corners[1] + q.corners[2] + q.corners[3])); };
    for (const Quad& q : fq.quads)
      if (!best || (centre(q) - b.centroid).norm() < (centre(*best) - b.centroid).norm()) best = &q;
    if (best && (centre(*best) - b.centroid).norm() <= 0.5 * std::sqrt(b.area_px)) {
      RectangleObservation ro;
      ro.width_mm = perception.green_width_mm;
      ro.height_mm = perception.green_height_mm;
      ro.left = model.camera(cam);
      ro.left_quad = *best;
      const PoseEstimate pe = perception.estimator->Estimate(ro);
      if (pe.ok) {
        normal_sum += pe.T_cam_rect.linear().col(2);
        ++n_normals;
      }
    }
    c2 += std::cos(2 * b.angle_rad);
    s2 += std::sin(2 * b.angle_rad);
    ++n;
  }
  sum /= n;
  sum[3] = 0.5 * std::atan2(s2, c2);
  Value fv = Value::Map();
  fv.Set("u", sum[0]);
  fv.Set("v", sum[1]);
  fv.Set("s", sum[2]);
  fv.Set("theta_rad", sum[3]);
  if (n_normals == 0)
    throw Error(ExitCode::kNotFound, "teach: no vertices of the green mark in the " + cam +
                                         " camera at the taught pose (needed for normal_in_cam)");
  const Eigen::Vector3d nm = normal_sum.normalized();
  fv.Set("normal_in_cam", Value::List({Value(nm.x()), Value(nm.y()), Value(nm.z())}));
  return fv;
}

}  // namespace vgrasp::cli
