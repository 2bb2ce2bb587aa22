// What the pose estimators share: see estimator_common.h.
#include "estimator_common.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "vgrasp/camera/triangulation.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/perception/rectangle_pose.h"

namespace vgrasp::perception {

Corners PositiveOrder(const std::array<Eigen::Vector2d, 4>& c) {
  std::array<Eigen::Vector2d, 4> q = c;
  if (SignedArea(q) < 0) std::swap(q[1], q[3]);
  return q;
}

Corners ShiftCorners(const std::array<Eigen::Vector2d, 4>& c, int s) {
  std::array<Eigen::Vector2d, 4> q;
  for (int i = 0; i < 4; ++i) q[i] = c[(i + s) % 4];
  return q;
}

void AddFlag(PoseEstimate* est, const std::string& f) {
  for (const auto& x : est->flags)
    if (x == f) return;
  est->flags.push_back(f);
}

Eigen::Vector3d TriangulatePixels(const RectangleObservation& obs, const Eigen::Vector2d& px_left,
                                  const Eigen::Vector2d& px_right) {
  const RayMidpoint m =
      TriangulateRayMidpoint(obs.left->Unproject(px_left), obs.right->Unproject(px_right), obs.T_right_left);
  return m.ok ? m.p_left : Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
}

bool CheckObservation(const RectangleObservation& obs, bool stereo, PoseEstimate* est) {
  if (!(obs.width_mm > 0) || !(obs.height_mm > 0)) {
    est->message = "rectangle size must be positive";
    return false;
  }
  if (!obs.left || !obs.left_quad) {
    est->message = "no left camera or no left quadrilateral";
    return false;
  }
  if (stereo && (!obs.right || !obs.right_quad)) {
    est->message = "no right camera or no right quadrilateral";
    return false;
  }
  return true;
}

Corners MatchRightCorners(const RectangleObservation& obs,
                                                 const Transform& T_left_rect) {
  // The right quad's cyclic shift whose corners, triangulated with the left
  // ones, reproject best: pure stereo geometry, so a poor monocular estimate
  // cannot mismatch the corners. T_left_rect only orders the left corners.
  const auto q = PositiveOrder(obs.right_quad->corners);
  const auto model = RectangleCorners(obs.width_mm, obs.height_mm);
  std::array<Eigen::Vector2d, 4> left;
  for (int i = 0; i < 4; ++i) {
    const auto px = obs.left->Project(T_left_rect * model[i]);
    left[i] = px ? *px : Eigen::Vector2d::Zero();
  }
  // Snap the projected left corners to the observed ones (same order).
  const auto lq = PositiveOrder(obs.left_quad->corners);
  for (auto& l : left) {
    int bi = 0;
    for (int j = 1; j < 4; ++j)
      if ((lq[j] - l).squaredNorm() < (lq[bi] - l).squaredNorm()) bi = j;
    l = lq[bi];
  }
  double best = std::numeric_limits<double>::infinity();
  int bs = 0;
  for (int s = 0; s < 4; ++s) {
    double e = 0;
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector2d& r = q[(i + s) % 4];
      const Eigen::Vector3d P = TriangulatePixels(obs, left[i], r);
      const auto pl = obs.left->Project(P);
      const auto pr = obs.right->Project(obs.T_right_left * P);
      e += (pl && pr) ? (*pl - left[i]).squaredNorm() + (*pr - r).squaredNorm() : 1e12;
    }
    if (e < best) best = e, bs = s;
  }
  return ShiftCorners(q, bs);
}

void FinishEstimate(const RectangleObservation& obs, const CommonEstimatorOptions& cp,
                    double symmetry_margin_rad, PoseEstimate* est) {
  const double w = obs.width_mm, h = obs.height_mm;
  est->residuals_px.clear();
  if (est->left_corners) {
    for (double r : CornerResidualsPx(est->T_cam_rect, w, h, *obs.left, *est->left_corners))
      est->residuals_px.push_back(r);
  }
  const bool stereo = est->right_corners && obs.right;
  if (stereo) {
    for (double r : CornerResidualsPx(obs.T_right_left * est->T_cam_rect, w, h, *obs.right, *est->right_corners))
      est->residuals_px.push_back(r);
  }
  double ss = 0;
  for (double r : est->residuals_px) ss += r * r;
  est->rms_px = est->residuals_px.empty() ? 0 : std::sqrt(ss / est->residuals_px.size());
  // The a-posteriori σ: 2 coordinates per residual, 6 pose parameters. With one
  // camera (8 coordinates, 2 degrees of freedom) it is very uncertain, so it is
  // used for stereo estimates only; the fixed pixel_sigma otherwise.
  double sigma = cp.pixel_sigma;
  const int dof = 2 * static_cast<int>(est->residuals_px.size()) - 6;
  if (cp.sigma_from_residuals && stereo && dof > 0 && std::isfinite(ss))
    sigma = std::max(1e-3, std::sqrt(ss / dof));  // (floor: exact corners are not infinitely certain)
  est->covariance = CornerPoseCovariance(est->T_cam_rect, w, h, *obs.left, stereo ? obs.right : nullptr,
                                         stereo ? &obs.T_right_left : nullptr, sigma);
  const Eigen::Vector3d a = est->T_cam_rect.linear().col(2);
  const Eigen::Vector3d p = est->T_cam_rect.translation();
  const double tilt = std::acos(std::clamp(a.dot(p.normalized()), -1.0, 1.0));
  if (tilt < RadFromDeg(cp.fronto_parallel_deg)) AddFlag(est, "near_fronto_parallel");
  if (symmetry_margin_rad < RadFromDeg(cp.symmetry_margin_deg)) AddFlag(est, "symmetry_ambiguous");
  if ((obs.left_quad && obs.left_quad->occluded_corner) || (obs.right_quad && obs.right_quad->occluded_corner))
    AddFlag(est, "occluded_corner");
  est->ok = true;
}

}  // namespace vgrasp::perception
