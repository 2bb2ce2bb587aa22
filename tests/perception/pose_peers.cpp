// Peer estimators (see the header). Written against OpenCV, Ceres and Eigen
// directly; nothing here calls the perception plugin.
#include "perception/pose_peers.h"

#include <ceres/ceres.h>
#include <opencv2/calib3d.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <limits>

#include "vgrasp/perception/rectangle_pose.h"

namespace vgrasp::testing {
namespace {

using Corners = std::array<Eigen::Vector2d, 4>;

Corners Shifted(const Corners& c, int s) {
  Corners out;
  for (int i = 0; i < 4; ++i) out[i] = c[(i + s) % 4];
  return out;
}

double ReprojectionSs(const CameraModel& cam, const Transform& T_cam_rect, const std::array<Eigen::Vector3d, 4>& model,
                      const Corners& px) {
  double ss = 0;
  for (int i = 0; i < 4; ++i) {
    const auto p = cam.Project(T_cam_rect * model[i]);
    if (!p) return std::numeric_limits<double>::infinity();
    ss += (*p - px[i]).squaredNorm();
  }
  return ss;
}

struct PnpResult {
  PeerEstimate est;
  Corners left;  // the quad's corners in the chosen correspondence
};

PnpResult PnpLeft(const RectangleObservation& obs, int flag) {
  PnpResult best;
  if (!obs.left || !obs.left_quad) {
    best.est.message = "no left quad";
    return best;
  }
  const CameraModel& cam = *obs.left;
  const auto model = RectangleCorners(obs.width_mm, obs.height_mm);
  std::vector<cv::Point3d> object;
  for (const auto& X : model) object.emplace_back(X.x(), X.y(), X.z());
  const Eigen::Matrix3d K = cam.K();
  const cv::Matx33d Kc(K(0, 0), K(0, 1), K(0, 2), K(1, 0), K(1, 1), K(1, 2), 0, 0, 1);
  double best_ss = std::numeric_limits<double>::infinity();
  for (int s = 0; s < 4; ++s) {
    const Corners real = Shifted(obs.left_quad->corners, s);
    std::vector<cv::Point2d> ideal;
    for (const auto& r : real) {
      const Eigen::Vector2d i = cam.UndistortPixel(r);
      ideal.emplace_back(i.x(), i.y());
    }
    cv::Mat rvec, tvec;
    if (!cv::solvePnP(object, ideal, Kc, cv::noArray(), rvec, tvec, false, flag)) continue;
    cv::Mat R;
    cv::Rodrigues(rvec, R);
    Eigen::Matrix3d Re;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) Re(r, c) = R.at<double>(r, c);
    const Transform T = MakeTransform(Re, {tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2)});
    if (T.translation().z() <= 0) continue;
    const double ss = ReprojectionSs(cam, T, model, real);
    if (ss < best_ss) {
      best_ss = ss;
      best.est.ok = true;
      best.est.T_left_rect = T;
      best.left = real;
    }
  }
  if (!best.est.ok) best.est.message = "solvePnP found no solution in front of the camera";
  return best;
}

// Right quad's corners in the order matching the left correspondence, chosen by
// the projection of the model at the left pose.
Corners MatchRight(const RectangleObservation& obs, const Transform& T_left_rect) {
  const auto model = RectangleCorners(obs.width_mm, obs.height_mm);
  Corners best = obs.right_quad->corners;
  double best_ss = std::numeric_limits<double>::infinity();
  for (int s = 0; s < 4; ++s) {
    const Corners c = Shifted(obs.right_quad->corners, s);
    const double ss = ReprojectionSs(*obs.right, obs.T_right_left * T_left_rect, model, c);
    if (ss < best_ss) best_ss = ss, best = c;
  }
  return best;
}

struct CornerResidual {
  const CameraModel* camera;
  Transform T_cam_left, T0_left_rect;
  Eigen::Vector3d X_rect;
  Eigen::Vector2d observed_px;
  bool operator()(const double* xi, double* r) const {
    Twist t;
    for (int k = 0; k < 6; ++k) t(k) = xi[k];
    const auto p = camera->Project(T_cam_left * T0_left_rect * ExpSe3(t) * X_rect);
    if (!p) return false;
    r[0] = p->x() - observed_px.x();
    r[1] = p->y() - observed_px.y();
    return true;
  }
};

PeerEstimate LmStereo(const RectangleObservation& obs) {
  const PnpResult start = PnpLeft(obs, cv::SOLVEPNP_IPPE);
  if (!start.est.ok) return start.est;
  if (!obs.right || !obs.right_quad) return {false, Transform::Identity(), "no right quad"};
  const Transform T0 = start.est.T_left_rect;
  const Corners right = MatchRight(obs, T0);
  const auto model = RectangleCorners(obs.width_mm, obs.height_mm);
  double xi[6] = {0, 0, 0, 0, 0, 0};
  ceres::Problem problem;
  for (int side = 0; side < 2; ++side) {
    for (int i = 0; i < 4; ++i) {
      auto* f = new ceres::NumericDiffCostFunction<CornerResidual, ceres::CENTRAL, 2, 6>(new CornerResidual{
          side ? obs.right : obs.left, side ? obs.T_right_left : Transform::Identity(), T0, model[i],
          side ? right[i] : start.left[i]});
      problem.AddResidualBlock(f, nullptr, xi);
    }
  }
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::DENSE_QR;
  o.max_num_iterations = 50;
  o.function_tolerance = 1e-14;
  o.gradient_tolerance = 1e-14;
  o.parameter_tolerance = 1e-12;
  ceres::Solver::Summary summary;
  ceres::Solve(o, &problem, &summary);
  if (!summary.IsSolutionUsable()) return {false, T0, "LM failed: " + summary.message};
  Twist t;
  for (int k = 0; k < 6; ++k) t(k) = xi[k];
  return {true, T0 * ExpSe3(t), ""};
}

PeerEstimate TriangulateUmeyama(const RectangleObservation& obs) {
  if (!obs.left_quad || !obs.right_quad || !obs.right) return {false, Transform::Identity(), "needs both quads"};
  const Eigen::Matrix3d R = obs.T_right_left.linear();
  const Eigen::Vector3d t = obs.T_right_left.translation();
  Eigen::Matrix3d tx;
  tx << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
  const Eigen::Matrix3d E = tx * R;  // x_rightᵀ E x_left = 0
  std::array<Eigen::Vector3d, 4> xl, xr;
  for (int i = 0; i < 4; ++i) {
    xl[i] = obs.left->Unproject(obs.left_quad->corners[i]);
    xr[i] = obs.right->Unproject(obs.right_quad->corners[i]);
  }
  // Right corner i + s ↔ left corner i: the shift with the smallest epipolar error.
  int shift = 0;
  double best = std::numeric_limits<double>::infinity();
  for (int s = 0; s < 4; ++s) {
    double e = 0;
    for (int i = 0; i < 4; ++i) e += std::pow(xr[(i + s) % 4].dot(E * xl[i]), 2);
    if (e < best) best = e, shift = s;
  }
  cv::Mat P1 = cv::Mat::eye(3, 4, CV_64F), P2(3, 4, CV_64F), a(2, 4, CV_64F), b(2, 4, CV_64F), X;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) P2.at<double>(r, c) = R(r, c);
    P2.at<double>(r, 3) = t(r);
  }
  for (int i = 0; i < 4; ++i) {
    a.at<double>(0, i) = xl[i].x(), a.at<double>(1, i) = xl[i].y();
    b.at<double>(0, i) = xr[(i + shift) % 4].x(), b.at<double>(1, i) = xr[(i + shift) % 4].y();
  }
  cv::triangulatePoints(P1, P2, a, b, X);
  Eigen::Matrix<double, 3, 4> measured;
  for (int i = 0; i < 4; ++i)
    for (int r = 0; r < 3; ++r) measured(r, i) = X.at<double>(r, i) / X.at<double>(3, i);
  const auto model = RectangleCorners(obs.width_mm, obs.height_mm);
  PeerEstimate out;
  double best_ss = std::numeric_limits<double>::infinity();
  for (int m = 0; m < 4; ++m) {  // model corner i ↔ measured corner i + m
    Eigen::Matrix<double, 3, 4> src, dst;
    for (int i = 0; i < 4; ++i) src.col(i) = model[i], dst.col(i) = measured.col((i + m) % 4);
    const Eigen::Matrix4d M = Eigen::umeyama(src, dst, false);
    const Transform T = TransformFromMatrix(M);
    double ss = 0;
    for (int i = 0; i < 4; ++i) ss += (T * Eigen::Vector3d(src.col(i)) - dst.col(i)).squaredNorm();
    if (ss < best_ss) best_ss = ss, out.ok = true, out.T_left_rect = T;
  }
  return out;
}

}  // namespace

std::vector<Peer> AllPeers() { return {Peer::kIppeLeft, Peer::kSqpnpLeft, Peer::kLmStereo, Peer::kTriangulateUmeyama}; }

const char* PeerName(Peer p) {
  switch (p) {
    case Peer::kIppeLeft: return "cv_ippe_left";
    case Peer::kSqpnpLeft: return "cv_sqpnp_left";
    case Peer::kLmStereo: return "lm_stereo";
    case Peer::kTriangulateUmeyama: return "triangulate_umeyama";
  }
  return "?";
}

bool PeerIsStereo(Peer p) { return p == Peer::kLmStereo || p == Peer::kTriangulateUmeyama; }

PeerEstimate RunPeer(Peer p, const RectangleObservation& obs) {
  switch (p) {
    case Peer::kIppeLeft: return PnpLeft(obs, cv::SOLVEPNP_IPPE).est;
    case Peer::kSqpnpLeft: return PnpLeft(obs, cv::SOLVEPNP_SQPNP).est;
    case Peer::kLmStereo: return LmStereo(obs);
    case Peer::kTriangulateUmeyama: return TriangulateUmeyama(obs);
  }
  return {};
}

}  // namespace vgrasp::testing
