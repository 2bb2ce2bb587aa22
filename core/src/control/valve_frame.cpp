#include "vgrasp/control/valve_frame.h"

#include <Eigen/Geometry>

namespace vgrasp {

Transform ValveFrameFromRect(const Transform& T_base_rect) {
  const Eigen::Vector3d z = T_base_rect.linear().col(2).normalized();
  const Eigen::Vector3d down(0, 0, -1);
  Eigen::Vector3d y = down - down.dot(z) * z;
  if (y.norm() < 1e-6) y = T_base_rect.linear().col(1);
  y.normalize();
  const Eigen::Vector3d x = y.cross(z).normalized();
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = z;
  return MakeTransform(R, T_base_rect.translation());
}

}  // namespace vgrasp
