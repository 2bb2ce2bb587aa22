// CameraCalibrator::Calibrate: the checks and the report every method shares.
#include "vgrasp/calib/camera_calibrator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "vgrasp/error.h"
#include "vgrasp/plugin/registry.h"

namespace vgrasp {
namespace {

// Why the problem cannot be posed; empty when it can.
std::string ProblemDefect(const CameraCalibrationProblem& pr) {
  if (!Registry::Default().Find(kind::kCameraModel, pr.model))
    return "unknown camera model '" + pr.model + "' (is the camera_models plugin loaded?)";
  if (pr.width <= 0 || pr.height <= 0) return "the image size is not set";
  if (!pr.right.empty() && pr.right.size() != pr.left.size())
    return "stereo views must be paired: " + std::to_string(pr.left.size()) + " left and " +
           std::to_string(pr.right.size()) + " right views";
  for (const auto* list : {&pr.left, &pr.right})
    for (const auto& v : *list)
      if (v.object_points.size() != v.image_points.size())
        return "view " + v.source + ": object and image point counts differ";
  return "";
}

// Per-view RMS (px) of one camera with the poses of the pattern in it.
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

// The upper middle element (not the mean of the two middles): a view rule
// that compares with an existing view's RMS.
double UpperMedian(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

}  // namespace

std::vector<int> CameraCalibrator::DoFindOutlierViews(const std::vector<double>& per_view_rms_px) const {
  return FindOutlierViews(per_view_rms_px, 3.0, 0.5);
}

std::vector<int> FindOutlierViews(const std::vector<double>& per_view_rms_px, double factor, double min_px) {
  const double med = UpperMedian(per_view_rms_px);
  std::vector<int> out;
  for (size_t i = 0; i < per_view_rms_px.size(); ++i)
    if (per_view_rms_px[i] > factor * med && per_view_rms_px[i] > min_px) out.push_back(static_cast<int>(i));
  return out;
}

CameraCalibrationResult CameraCalibrator::Calibrate(const CameraCalibrationProblem& pr) const {
  const std::string defect = ProblemDefect(pr);
  if (!defect.empty()) {
    CameraCalibrationResult refused;
    refused.message = defect;
    return refused;
  }
  CameraCalibrationResult r = DoCalibrate(pr);
  if (!r.ok) return r;
  const bool stereo = !pr.right.empty();
  VGRASP_CHECK(r.left && (!stereo || r.right) && r.T_cam_pattern.size() == pr.left.size());

  // Report: plain (non-robust) residuals.
  std::vector<Transform> T_right_pattern;
  for (const auto& T : r.T_cam_pattern) T_right_pattern.push_back(r.T_right_left * T);
  double sum_sq = 0;
  int count = 0;
  r.per_view_rms_px = ViewRms(*r.left, pr.left, r.T_cam_pattern, &sum_sq, &count);
  if (stereo) {
    const auto right = ViewRms(*r.right, pr.right, T_right_pattern, &sum_sq, &count);
    r.per_view_rms_px.insert(r.per_view_rms_px.end(), right.begin(), right.end());
  }
  r.rms_px = std::sqrt(sum_sq / std::max(1, count));
  r.outlier_views = DoFindOutlierViews(r.per_view_rms_px);
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s calibration of %s model: RMS %.4f px over %d corners, %d outlier views",
                stereo ? "stereo" : "mono", pr.model.c_str(), r.rms_px, count,
                static_cast<int>(r.outlier_views.size()));
  r.message = buf;
  if (pr.progress) pr.progress("done");
  return r;
}

}  // namespace vgrasp
