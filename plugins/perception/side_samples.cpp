#include "side_samples.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

#include "vgrasp/perception/rectangle_pose.h"

namespace vgrasp::perception {

SideStats SideStatistics(const std::vector<Eigen::Vector2d>& pts) {
  SideStats s;
  s.n = static_cast<double>(pts.size());
  for (const auto& p : pts) s.c += p / s.n;
  Eigen::Matrix2d S = Eigen::Matrix2d::Zero();
  for (const auto& p : pts) S += (p - s.c) * (p - s.c).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(S);
  s.g1 = std::sqrt(std::max(0.0, eig.eigenvalues()(0))) * eig.eigenvectors().col(0);
  s.g2 = std::sqrt(std::max(0.0, eig.eigenvalues()(1))) * eig.eigenvectors().col(1);
  return s;
}

bool AssociateSides(const Quad& q, const CameraModel& cam, const Transform& T_cam_rect, double w, double h,
                    std::array<int, 4>* match) {
  const auto model = RectangleCorners(w, h);
  const Eigen::Vector4d k = cam.intrinsics();
  std::array<Eigen::Vector2d, 4> u;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d p = T_cam_rect * model[i];
    if (p.z() <= 0) return false;
    u[i] = {k[0] * p.x() / p.z() + k[2], k[1] * p.y() / p.z() + k[3]};
  }
  std::array<Eigen::Vector2d, 4> centre;
  for (int j = 0; j < 4; ++j) {
    if (q.side_points[j].size() < 3) return false;
    centre[j].setZero();
    for (const auto& p : q.side_points[j]) centre[j] += p;
    centre[j] /= static_cast<double>(q.side_points[j].size());
  }
  std::array<bool, 4> used{};
  for (int m = 0; m < 4; ++m) {
    const Eigen::Vector2d a = u[m], b = u[(m + 1) % 4];
    const Eigen::Vector2d mid = 0.5 * (a + b);
    int best = -1;
    double bd = 1e300;
    for (int j = 0; j < 4; ++j) {
      const double d = (centre[j] - mid).norm();
      if (d < bd) bd = d, best = j;
    }
    if (used[best] || bd > 0.25 * (b - a).norm() + 3) return false;
    used[best] = true;
    (*match)[m] = best;
  }
  return true;
}

}  // namespace vgrasp::perception
