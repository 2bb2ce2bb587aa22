// vgrasp::PoseEstimator — the `pose_estimator` component kind: a rectangle's
// vertices in one or two cameras → T_cam_rect (pose of the rectangle in the
// LEFT/only camera; mm). Rectangle frame: origin at the centre, x along the
// width, y along the height, z = x × y pointing away from the camera; corner
// order and the symmetric-ambiguity rule: vgrasp/perception/rectangle_pose.h.
//
//   auto est = Registry::Default().Create<PoseEstimator>("shape_ml_stereo");
//   RectangleObservation obs;  obs.width_mm = 100;  obs.height_mm = 100;
//   obs.left = &rig.left();  obs.right = &rig.right();  obs.T_right_left = rig.T_right_left();
//   obs.left_quad = left_features.quads[0];  obs.right_quad = right_features.quads[0];
//   PoseEstimate e = est->Estimate(obs);       // e.ok, e.T_cam_rect, e.flags
//
// Components (plugins/perception): shape_ml_stereo (the stereo default: maximum
// likelihood on both images' edge samples with the detector's edge offset
// estimated), shape_ml (the monocular default: the chapter's closed form refined
// by maximum likelihood, both planar solutions), shape_constraint (chapter §4.2,
// one camera), shape_constraint_stereo (both cameras' chapter estimates fused and
// refined), stereo_triangulation (chapter baseline), ippe (OpenCV). Flags an
// estimate may carry:
//   near_fronto_parallel   the mark's normal is within fronto_parallel_deg of the line of sight
//   symmetry_ambiguous     the symmetric equivalent chosen is within symmetry_margin_deg of another
//   side_assignment_uncertain  (W ≠ H) the other width/height assignment fits almost as well
//   occluded_corner        a detector quad had one corner inferred from its sides
//   monocular_fallback     stereo estimator answered from the left camera only
//   ambiguous              (ippe, shape_ml) the second planar solution fits within ambiguity_px
//   right_estimate_failed, refinement_failed  a stage of the stereo estimator was skipped
#pragma once

#include <Eigen/Core>

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "vgrasp/camera/camera_model.h"
#include "vgrasp/math/rigid_transform.h"
#include "vgrasp/perception/features.h"
#include "vgrasp/plugin/component.h"

namespace vgrasp {

struct RectangleObservation {
  double width_mm = 100, height_mm = 100;
  const CameraModel* left = nullptr;
  std::optional<Quad> left_quad;
  const CameraModel* right = nullptr;     // null for monocular estimators
  std::optional<Quad> right_quad;
  Transform T_right_left = Transform::Identity();
  // Optional: a pose the answer should be near (e.g. the last tracked one). Used
  // only to choose among the rectangle's symmetric equivalents (180° about z;
  // 90° steps for squares); without it the equivalent nearest the camera axes
  // is reported (docs/algorithms.md, "Perception").
  std::optional<Transform> prior_T_cam_rect;
};

struct PoseEstimate {
  bool ok = false;
  std::string message;
  Transform T_cam_rect = Transform::Identity();
  Matrix6d covariance = Matrix6d::Zero();  // [v; ω] tangent, mm² / rad²
  std::vector<double> residuals_px;
  std::optional<Transform> alternative;    // second planar solution, if any
  std::vector<std::string> flags;          // "near_fronto_parallel", "ambiguous", ...
  // The corners actually used, reordered to the canonical order of the reported
  // T_cam_rect (corner i ↔ RectangleCorners()[i]); right empty when monocular.
  std::optional<std::array<Eigen::Vector2d, 4>> left_corners, right_corners;
  double rms_px = 0;                       // RMS of residuals_px
  // shape_ml_stereo: the common offset of the detected edges along their outward
  // normals estimated with the pose (px; > 0 = the detector finds edges outside).
  std::optional<double> edge_offset_px;
};

class PoseEstimator : public Component {
 public:
  static constexpr const char* kKind = kind::kPoseEstimator;
  ~PoseEstimator() override;
  virtual PoseEstimate Estimate(const RectangleObservation& obs) const = 0;
};

}  // namespace vgrasp
