// Registration of the perception plugin's components.
#include "components.h"
#include "vgrasp/plugin/plugin.h"

VGRASP_PLUGIN("perception", "1.0.0",
              "Colour marks, rectangle vertices and rectangle pose estimators (Shen et al. 2007, §4)") {
  using namespace vgrasp;
  using namespace vgrasp::perception;
  plugin.Add<FeatureDetector>("color_marks",
                              "Colour blobs (HSV thresholds, morphology, connected components): "
                              "centroid, area, principal-axis angle = IBVS features (u, v, s, θ)",
                              ColorMarksSchema(), MakeColorMarks);
  plugin.Add<FeatureDetector>("rect_vertices",
                              "Rectangle mark vertices: colour blob, distortion-corrected boundary, "
                              "Hough sides, sub-pixel side fits, intersections",
                              RectVerticesSchema(), MakeRectVertices);
  plugin.Add<PoseEstimator>("shape_ml_stereo",
                            "The stereo default: maximum likelihood on both images' sub-pixel edge samples, "
                            "rectangle size fixed, the detector's edge offset estimated with the pose",
                            ShapeMlStereoSchema(), MakeShapeMlStereo);
  plugin.Add<PoseEstimator>("shape_ml",
                            "The monocular default: the chapter's closed form refined by maximum likelihood "
                            "(edge samples, else corners), both planar solutions",
                            ShapeMlSchema(), MakeShapeMl);
  plugin.Add<PoseEstimator>("shape_constraint",
                            "Monocular shape-constrained rectangle pose (chapter §4.2, eq. 27-41)",
                            ShapeConstraintSchema(), MakeShapeConstraint);
  plugin.Add<PoseEstimator>("shape_constraint_stereo",
                            "Per-camera shape-constrained poses fused and refined on both images' "
                            "corner and edge reprojection with the rectangle size fixed (Ceres)",
                            ShapeConstraintStereoSchema(), MakeShapeConstraintStereo);
  plugin.Add<PoseEstimator>("stereo_triangulation",
                            "The chapter's baseline: triangulate the four vertices, fit the rectangle",
                            StereoTriangulationSchema(), MakeStereoTriangulation);
  plugin.Add<PoseEstimator>("ippe", "OpenCV solvePnP (SOLVEPNP_IPPE) on one camera, both planar solutions",
                            IppeSchema(), MakeIppe);
}
