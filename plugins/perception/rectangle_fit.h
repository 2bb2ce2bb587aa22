// Internal to the perception plugin: the maximum-likelihood rectangle pose of
// `shape_ml` and `shape_ml_stereo` — Levenberg–Marquardt (Ceres' TinySolver,
// dense, no allocation per iteration) on T_left_rect, the rectangle's size
// fixed, over one or two views. Measurements are either
//  - the sides' sub-pixel edge samples (ideal px): squared distances of every
//    sample to the projected model side, through each side's sufficient
//    statistics (side_samples.h), optionally with a common offset δ (px) of all
//    detected edges along their outward normals estimated with the pose (a
//    detector's edge bias; with one camera it is indistinguishable from depth,
//    so only stereo fits estimate it); or
//  - the four corners (real px, through the camera models).
#pragma once

#include <array>
#include <vector>

#include "side_samples.h"
#include "vgrasp/camera/camera_model.h"
#include "vgrasp/math/rigid_transform.h"

namespace vgrasp::perception {

// One camera's measurements, model side k (corner k → k+1 of RectangleCorners)
// and corner i in the canonical order of the pose being fitted.
struct FitView {
  const CameraModel* camera = nullptr;
  Transform T_cam_left = Transform::Identity();  // this camera from the left one
  std::array<SideStats, 4> sides;                // for edge fits
  std::array<Eigen::Vector2d, 4> corners;        // for corner fits (real px)
};

enum class FitMeasurement { kEdges, kCorners };

struct RectangleFitResult {
  bool ok = false;
  Transform T_left_rect = Transform::Identity();
  double edge_offset_px = 0;  // δ, > 0 = detected edges lie outside the model's
  double cost = 0;            // sum of squared residuals (px²) at the answer
  int iterations = 0;
};

// Fits from T_init; `views` holds one or two views. estimate_offset needs edges
// and two views (ignored otherwise).
RectangleFitResult FitRectangle(const std::vector<FitView>& views, double width_mm, double height_mm,
                                FitMeasurement measurement, bool estimate_offset, const Transform& T_init,
                                int max_iterations);

// Sum of squared corner reprojection errors (px²) of T_left_rect over the views'
// corners; +inf when a corner does not project.
double CornerCost(const std::vector<FitView>& views, double width_mm, double height_mm,
                  const Transform& T_left_rect);

}  // namespace vgrasp::perception
