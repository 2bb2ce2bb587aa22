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

ParamSchema ShapeMlSchema();
std::unique_ptr<PoseEstimator> MakeShapeMl(const Value& params);
ParamSchema ShapeMlStereoSchema();
std::unique_ptr<PoseEstimator> MakeShapeMlStereo(const Value& params);

}  // namespace vgrasp::perception
