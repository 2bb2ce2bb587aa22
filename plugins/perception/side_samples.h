// Internal to the perception plugin: a detector's sub-pixel edge samples
// (Quad::side_points, ideal pixels) as the pose fits use them — each side's
// sufficient statistics, and which quad side is which side of the model.
#pragma once

#include <array>
#include <vector>

#include "vgrasp/camera/camera_model.h"
#include "vgrasp/math/rigid_transform.h"
#include "vgrasp/perception/features.h"

namespace vgrasp::perception {

// For a line n·x = d (unit n): Σ_k (n·p_k − d)² = N (n·c − d)² + (n·g1)² + (n·g2)²,
// c the samples' mean, g_i = √λ_i e_i from their scatter matrix Σ (p − c)(p − c)ᵀ.
// So a side of any number of samples costs three residuals in a fit.
struct SideStats {
  double n = 0;
  Eigen::Vector2d c = Eigen::Vector2d::Zero(), g1 = Eigen::Vector2d::Zero(), g2 = Eigen::Vector2d::Zero();
};
SideStats SideStatistics(const std::vector<Eigen::Vector2d>& points);

// For each model side k (corner k → k+1 of RectangleCorners) the quad side whose
// samples lie on its projection under T_cam_rect (ideal px of `cam`); false
// unless a one-to-one match is clear or a side has fewer than 3 samples.
bool AssociateSides(const Quad& q, const CameraModel& cam, const Transform& T_cam_rect, double width_mm,
                    double height_mm, std::array<int, 4>* match);

}  // namespace vgrasp::perception
