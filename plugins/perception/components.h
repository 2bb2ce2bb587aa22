// Internal to the perception plugin: factories and schemas of its components,
// so perception_plugin.cpp registers them without seeing OpenCV or Ceres.
#pragma once

#include <memory>

#include "vgrasp/io/value.h"
#include "vgrasp/perception/feature_detector.h"
#include "vgrasp/perception/pose_estimator.h"
#include "vgrasp/plugin/param_schema.h"

namespace vgrasp::perception {

ParamSchema ColorMarksSchema();
std::unique_ptr<FeatureDetector> MakeColorMarks(const Value& params);
ParamSchema RectVerticesSchema();
std::unique_ptr<FeatureDetector> MakeRectVertices(const Value& params);

ParamSchema ShapeConstraintSchema();
std::unique_ptr<PoseEstimator> MakeShapeConstraint(const Value& params);
ParamSchema StereoTriangulationSchema();
std::unique_ptr<PoseEstimator> MakeStereoTriangulation(const Value& params);
ParamSchema ShapeConstraintStereoSchema();
std::unique_ptr<PoseEstimator> MakeShapeConstraintStereo(const Value& params);
ParamSchema IppeSchema();
std::unique_ptr<PoseEstimator> MakeIppe(const Value& params);

// Shared by the estimators (pose_estimators.cpp).
struct CommonEstimatorParams {
  double pixel_sigma = 0.3;        // px, for the covariance
  double fronto_parallel_deg = 5;  // flag below this tilt
  double symmetry_margin_deg = 10; // flag symmetric choices closer than this
  bool sigma_from_residuals = false;  // covariance: a-posteriori σ from the corner residuals
  static void AddTo(ParamSchema& s);
  static CommonEstimatorParams From(const Value& p);
};
// Flags, residuals, covariance and corners for a finished estimate.
void FinishEstimate(const RectangleObservation& obs, const CommonEstimatorParams& cp,
                    double symmetry_margin_rad, PoseEstimate* est);
// Checks common preconditions; returns false with est->message set.
bool CheckObservation(const RectangleObservation& obs, bool stereo, PoseEstimate* est);
// Right-camera corners reordered to correspond to the canonical left corners of
// T_left_rect (chooses the cyclic shift that best reprojects).
std::array<Eigen::Vector2d, 4> MatchRightCorners(const RectangleObservation& obs,
                                                 const Transform& T_left_rect);
// Pose refined by minimising corner reprojection in both images (Ceres);
// stereo_refine.cpp.
struct RefineResult {
  bool ok = false;
  Transform T_left_rect = Transform::Identity();
  int iterations = 0;
  std::string message;
};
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
