// Pure-math rectangle pose tools (Eigen only, no OpenCV/Ceres), shared by the
// pose_estimator plugins, stage controllers and tests.
//
// Rectangle frame `rect`: origin at the centre, x along the width (2·Xw = width_mm),
// y along the height (2·Yw = height_mm), plane z = 0, z = x × y pointing AWAY from
// the camera. Corner order (the "canonical order" used everywhere in vgrasp):
//
//   corner 0 = (−Xw, −Yw, 0)   corner 1 = (+Xw, −Yw, 0)
//   corner 3 = (−Xw, +Yw, 0)   corner 2 = (+Xw, +Yw, 0)
//
// so side 0→1 runs along +x (a width side), side 1→2 along +y (a height side).
// Because z points away from the camera, the canonical order always has a
// POSITIVE signed area in (u, v) pixel coordinates (v down: on screen it runs
// clockwise: top-left, top-right, bottom-right, bottom-left for a fronto-parallel
// mark with R_cam_rect = I). A detector's Quad uses the same orientation; only the
// starting vertex is unknown to it, and the estimators resolve it (see
// ResolveRectangle): the side assignment (which sides are the width) from the
// shape, and the symmetric ambiguity (180° about z; 90° steps for squares) by the
// rule in CanonicalRectanglePose.
//
//   std::array<Eigen::Vector2d, 4> xn = ...;   // undistorted normalised corners
//   ShapeConstraintSolution s = SolveShapeConstraint(xn, 100, 100);
//   if (s.ok) use(s.T_cam_rect);
#pragma once

#include <Eigen/Core>

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "vgrasp/camera/camera_model.h"
#include "vgrasp/math/rigid_transform.h"

namespace vgrasp {

// The four corners of a width × height rectangle in the rect frame, canonical order.
std::array<Eigen::Vector3d, 4> RectangleCorners(double width_mm, double height_mm);

// Signed area of a polygon in pixel coordinates (positive = canonical orientation).
double SignedArea(const std::array<Eigen::Vector2d, 4>& corners);

struct ShapeConstraintSolution {
  bool ok = false;
  std::string message;                  // why not, when !ok
  Transform T_cam_rect = Transform::Identity();
  bool nz_zero_case = false;            // eq. 33 branch taken (n ⟂ optical axis)
  double rms_normalized = 0;            // corner reprojection RMS, normalised units
};

// The chapter's monocular shape-constrained pose (§4.2, eq. 27–41) from the four
// corners in undistorted NORMALISED coordinates (x/z, y/z), canonical order.
// Exact for exact corners (any pose in front of the camera where the mark is not
// seen edge-on), including n_z = 0 (x axis perpendicular to the optical axis).
ShapeConstraintSolution SolveShapeConstraint(const std::array<Eigen::Vector2d, 4>& normalized,
                                             double width_mm, double height_mm);

// The rotations S (about the rect z axis) that map the rectangle onto itself:
// {I, Rz(π)} for a rectangle, {I, Rz(π/2), Rz(π), Rz(3π/2)} when
// |width − height| <= square_tol_mm. T_cam_rect·S is an equally valid answer.
std::vector<Transform> RectangleSymmetries(double width_mm, double height_mm,
                                           double square_tol_mm = 1e-6);

// The documented choice among the symmetric equivalents T·S: the one whose
// rotation is nearest `prior` (when given; e.g. the last tracked pose) or, without
// a prior, nearest the camera's axes (largest trace of R_cam_rect: x roughly
// right, y roughly down in the image). `margin_rad` (optional out) is how much
// farther the runner-up is (small = the choice is fragile, flag it).
Transform CanonicalRectanglePose(const Transform& T_cam_rect, double width_mm, double height_mm,
                                 const std::optional<Transform>& prior = std::nullopt,
                                 double* margin_rad = nullptr);

// Pose error that ignores the rectangle's symmetry: min over S of the error of
// T_a⁻¹ · T_b·S.
PoseDifference CompareRectanglePoses(const Transform& T_a, const Transform& T_b, double width_mm,
                                     double height_mm);

// Reprojection of the rect corners with `camera` (real pixels) minus `observed`,
// one distance per corner (px). NaN for a corner that does not project.
std::vector<double> CornerResidualsPx(const Transform& T_cam_rect, double width_mm,
                                      double height_mm, const CameraModel& camera,
                                      const std::array<Eigen::Vector2d, 4>& observed);

// Covariance of the pose from corner noise σ (px, isotropic, independent) in one
// or two cameras: σ²(JᵀJ)⁻¹ with J = ∂(pixels)/∂ξ for the RIGHT perturbation
// T_cam_rect · Exp(ξ), ξ = [v; ω] in the rect frame (mm, rad). `T_right_left`
// and `right` may be null for one camera.
Matrix6d CornerPoseCovariance(const Transform& T_cam_rect, double width_mm, double height_mm,
                              const CameraModel& left, const CameraModel* right,
                              const Transform* T_right_left, double sigma_px);

// Best least-squares rigid fit T (no scale) with T·model_i ≈ measured_i
// (Kabsch/Umeyama). Needs ≥ 3 non-collinear points.
Transform FitRigid(const std::vector<Eigen::Vector3d>& model,
                   const std::vector<Eigen::Vector3d>& measured);

// The result of resolving a detector quad (unknown starting vertex) against a
// width × height rectangle with one camera: the corners in canonical order, the
// chapter's pose, and how sure the side assignment is.
struct ResolvedRectangle {
  bool ok = false;
  std::string message;
  std::array<Eigen::Vector2d, 4> corners;  // real pixels, canonical order for T_cam_rect
  Transform T_cam_rect = Transform::Identity();
  std::vector<double> residuals_px;
  double rms_px = 0;
  double side_assignment_ratio = 0;  // rms(wrong assignment)/rms(chosen); large = sure
  bool nz_zero_case = false;
  double symmetry_margin_rad = 0;
};

// Tries the four starting vertices with SolveShapeConstraint, keeps the side
// assignment with the smaller reprojection error, then applies
// CanonicalRectanglePose (prior as there) and reorders the corners to match.
// Corners given in either orientation are accepted (reversed if needed).
ResolvedRectangle ResolveRectangle(const std::array<Eigen::Vector2d, 4>& real_corners,
                                   const CameraModel& camera, double width_mm, double height_mm,
                                   const std::optional<Transform>& prior = std::nullopt);

// Reorders canonical-order `corners` (of pose T) for the pose T·S (S a symmetry):
// the corner that lands at canonical position i after applying S.
std::array<Eigen::Vector2d, 4> ReorderForSymmetry(const std::array<Eigen::Vector2d, 4>& corners,
                                                  const Transform& S, double width_mm,
                                                  double height_mm);

}  // namespace vgrasp
