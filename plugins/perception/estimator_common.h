// Internal to the perception plugin: what the pose estimators share — checks of
// the observation, corner orderings, the right quad matched to the left one,
// and the finishing of an estimate (residuals, covariance, flags).
#pragma once

#include <array>
#include <string>

#include "perception_options.h"
#include "vgrasp/perception/pose_estimator.h"

namespace vgrasp::perception {

using Corners = std::array<Eigen::Vector2d, 4>;

// The corners in positive-signed-area order (reversed if needed).
Corners PositiveOrder(const Corners& c);
// corners[(i + s) % 4] at position i.
Corners ShiftCorners(const Corners& c, int s);
void AddFlag(PoseEstimate* est, const std::string& flag);

// The midpoint triangulation (vgrasp/camera/triangulation.h) of a left and a
// right pixel of `obs`'s cameras, in the left frame; NaN for parallel rays.
Eigen::Vector3d TriangulatePixels(const RectangleObservation& obs, const Eigen::Vector2d& px_left,
                                  const Eigen::Vector2d& px_right);

// Checks common preconditions; returns false with est->message set.
bool CheckObservation(const RectangleObservation& obs, bool stereo, PoseEstimate* est);
// Right-camera corners reordered to correspond to the canonical left corners of
// T_left_rect (chooses the cyclic shift that best reprojects).
Corners MatchRightCorners(const RectangleObservation& obs, const Transform& T_left_rect);
// Flags, residuals, covariance and corners for a finished estimate.
void FinishEstimate(const RectangleObservation& obs, const CommonEstimatorOptions& cp,
                    double symmetry_margin_rad, PoseEstimate* est);

}  // namespace vgrasp::perception
