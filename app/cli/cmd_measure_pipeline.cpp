#include "cmd_measure_pipeline.h"

#include <chrono>
#include <cmath>
#include <ctime>

#include "cmd_measure_input.h"
#include "vgrasp/error.h"
#include "vgrasp/io/yaml.h"
#include "vgrasp/plugin/registry.h"

namespace vgrasp::cli {
namespace {

using Clock = std::chrono::steady_clock;

double Us(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}

}  // namespace

double ThreadCpuUs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e6 + ts.tv_nsec * 1e-3;
}

RectanglePipeline::RectanglePipeline(const StereoRig& rig, const PipelineOptions& o) : rig_(rig), o_(o) {
  Value dp = Value::Map();
  dp.Set("color", o.color);
  detector_ = Registry::Default().Create<FeatureDetector>("rect_vertices", dp);
  estimator_name_ = !o.estimator.empty() ? o.estimator : (o.stereo ? "shape_ml_stereo" : "shape_ml");
  estimator_ = Registry::Default().Create<PoseEstimator>(estimator_name_);
}

Quad RectanglePipeline::Detect(const Image& img, const CameraModel& cam, const std::string& file) const {
  const Features f = detector_->Detect(img, &cam);
  if (f.quads.empty())
    throw Error(ExitCode::kNotFound, "no " + o_.color + " rectangle mark found: " + f.message, {.file = file});
  if (f.quads.size() > 1 && o_.pick_unique) {
    throw Error(ExitCode::kNotFound,
                std::to_string(f.quads.size()) + " " + o_.color +
                    " rectangle marks found, expected one (--pick largest takes the largest)",
                {.file = file});
  }
  return f.quads[0];
}

PoseEstimate RectanglePipeline::Run(const Image& left, const Image* right, const std::string& left_file,
                                    const std::string& right_file, PipelineTiming* t) const {
  RectangleObservation obs;
  const double cpu0 = ThreadCpuUs();
  const auto t0 = Clock::now();
  obs.left_quad = Detect(left, rig_.left(), left_file);
  if (o_.stereo && right) obs.right_quad = Detect(*right, rig_.right(), right_file);
  t->detect_us = Us(t0, Clock::now());
  const PoseEstimate e = Estimate(obs, left_file, t);
  t->compute_us = t->detect_us + t->estimate_us;
  t->cpu_us = ThreadCpuUs() - cpu0;
  return e;
}

PoseEstimate RectanglePipeline::RunOnQuads(const Quad& left, const std::optional<Quad>& right,
                                           PipelineTiming* t) const {
  RectangleObservation obs;
  obs.left_quad = left;
  if (o_.stereo) obs.right_quad = right;
  const double cpu0 = ThreadCpuUs();
  const PoseEstimate e = Estimate(obs, "", t);
  t->compute_us = t->estimate_us;
  t->cpu_us = ThreadCpuUs() - cpu0;
  return e;
}

PoseEstimate RectanglePipeline::Estimate(RectangleObservation obs, const std::string& file, PipelineTiming* t) const {
  obs.width_mm = o_.width_mm;
  obs.height_mm = o_.height_mm;
  obs.left = &rig_.left();
  obs.T_right_left = rig_.T_right_left();
  if (o_.stereo) obs.right = &rig_.right();
  const auto te = Clock::now();
  PoseEstimate e = estimator_->Estimate(obs);
  t->estimate_us = Us(te, Clock::now());
  if (!e.ok)
    throw Error(ExitCode::kDegenerate, "estimator " + estimator_name_ + " gave no pose: " + e.message, {.file = file});
  return e;
}

Value RectanglePipeline::ToValue(const PoseEstimate& e, const PipelineTiming& t) const {
  Value out = Value::Map();
  out.Set("T_left_rect", TransformToValue(e.T_cam_rect));
  out.Set("estimator", estimator_name_);
  out.Set("size_mm", Value::List({Value(o_.width_mm), Value(o_.height_mm)}));
  Value corners = Value::Map();
  if (e.left_corners) corners.Set("left", CornersValue(*e.left_corners));
  if (e.right_corners) corners.Set("right", CornersValue(*e.right_corners));
  out.Set("corners", corners);
  Value res = Value::List();
  for (double r : e.residuals_px) res.Append(Value(r));
  out.Set("residuals_px", res);
  out.Set("rms_px", e.rms_px);
  Value flags = Value::List();
  for (const auto& f : e.flags) flags.Append(Value(f));
  out.Set("flags", flags);
  Value sd = Value::List();
  for (int i = 0; i < 6; ++i) sd.Append(Value(std::sqrt(std::max(0.0, e.covariance(i, i)))));
  out.Set("stddev_v_mm_w_rad", sd);
  if (e.alternative) out.Set("alternative_T_left_rect", TransformToValue(*e.alternative));
  if (e.edge_offset_px) out.Set("edge_offset_px", *e.edge_offset_px);
  out.Set("detect_us", t.detect_us);
  out.Set("estimate_us", t.estimate_us);
  out.Set("compute_us", t.compute_us);
  return out;
}

}  // namespace vgrasp::cli
