// One stereo trial of the perception benchmarks and tests: detect the mark in
// both images of a StereoShot, build the estimators' observation, measure the
// detector's corner error against the ground truth.
#pragma once

#include <optional>
#include <string>

#include "perception/stereo_sources.h"
#include "vgrasp/perception/feature_detector.h"
#include "vgrasp/perception/pose_estimator.h"

namespace vgrasp::testing {

struct StereoDetection {
  std::optional<RectangleObservation> observation;  // empty when a camera found no quad
  std::string message;                              // the detector's status when it refused
  double corner_ss_px2 = 0;                         // Σ over 8 corners of |detected − true|²
};

// Sum of squared corner errors over the best cyclic correspondence.
inline double CornerSquaredError(const Quad& q, const std::array<Eigen::Vector2d, 4>& truth) {
  double best = 1e300;
  for (int s = 0; s < 4; ++s) {
    double e = 0;
    for (int i = 0; i < 4; ++i) e += (q.corners[(i + s) % 4] - truth[i]).squaredNorm();
    best = std::min(best, e);
  }
  return best;
}

inline StereoDetection DetectStereo(const StereoSource& src, const StereoShot& shot, const FeatureDetector& det,
                                    double width_mm, double height_mm) {
  StereoDetection d;
  const Features fl = det.Detect(shot.left, &src.left());
  const Features fr = det.Detect(shot.right, &src.right());
  if (fl.quads.empty() || fr.quads.empty()) {
    d.message = fl.quads.empty() ? "left: " + fl.message : "right: " + fr.message;
    return d;
  }
  RectangleObservation o;
  o.width_mm = width_mm, o.height_mm = height_mm;
  o.left = &src.left(), o.right = &src.right();
  o.T_right_left = src.T_right_left();
  o.left_quad = fl.quads[0], o.right_quad = fr.quads[0];
  d.corner_ss_px2 = CornerSquaredError(fl.quads[0], shot.left_corners_px) +
                    CornerSquaredError(fr.quads[0], shot.right_corners_px);
  d.observation = o;
  return d;
}

}  // namespace vgrasp::testing
