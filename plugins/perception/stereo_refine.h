// Internal to the perception plugin: the Ceres refinements of
// `shape_constraint_stereo` (stereo_refine.cpp).
#pragma once

#include <array>
#include <string>

#include "vgrasp/perception/pose_estimator.h"

namespace vgrasp::perception {

struct RefineResult {
  bool ok = false;
  Transform T_left_rect = Transform::Identity();
  int iterations = 0;
  std::string message;
};
// Pose refined by minimising corner reprojection in both images (Ceres).
RefineResult RefineStereo(const RectangleObservation& obs, const Transform& T_init,
                          const std::array<Eigen::Vector2d, 4>& left,
                          const std::array<Eigen::Vector2d, 4>* right, int max_iterations);
// The same pose refined on the detectors' sub-pixel EDGE samples instead of the
// corners (Quad::side_points of both quads): the sum over both images of the
// squared distances (ideal px) of every side's samples to the projection of the
// fixed-size model's side. Sides are associated to the model by T_init. Fails
// (ok = false) when a quad carries no side points or the association is unclear.
RefineResult RefineStereoEdges(const RectangleObservation& obs, const Transform& T_init, int max_iterations);

}  // namespace vgrasp::perception
