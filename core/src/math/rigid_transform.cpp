#include "vgrasp/math/rigid_transform.h"

#include <cmath>
#include <cstdio>

#include "vgrasp/error.h"
#include "vgrasp/math/rotation.h"

namespace vgrasp {

Transform MakeTransform(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  Transform T = Transform::Identity();
  T.linear() = R;
  T.translation() = p;
  return T;
}

Transform TransformFromMatrix(const Eigen::MatrixXd& M) {
  VGRASP_CHECK((M.rows() == 3 || M.rows() == 4) && M.cols() == 4);
  return MakeTransform(M.block<3, 3>(0, 0), M.block<3, 1>(0, 3));
}

PoseDifference ComparePoses(const Transform& T_a, const Transform& T_b) {
  const Transform D = T_a.inverse() * T_b;
  return {AxisAngleFromRotation(D.linear()).norm(), D.translation().norm()};
}

Transform ExpSe3(const Twist& xi) {
  const Eigen::Vector3d v = xi.head<3>(), w = xi.tail<3>();
  return MakeTransform(RotationFromAxisAngle(w), LeftJacobianSo3(w) * v);
}

Twist LogSe3(const Transform& T) {
  const Eigen::Vector3d w = AxisAngleFromRotation(T.linear());
  Twist xi;
  xi.head<3>() = LeftJacobianSo3(w).inverse() * T.translation();
  xi.tail<3>() = w;
  return xi;
}

std::string ToString(const Transform& T) {
  const Eigen::Vector3d p = T.translation();
  const Eigen::Vector3d w = AxisAngleFromRotation(T.linear());
  char buf[200];
  std::snprintf(buf, sizeof buf, "[%.3f %.3f %.3f] mm, axis-angle [%.4f %.4f %.4f] deg", p.x(),
                p.y(), p.z(), DegFromRad(w.x()), DegFromRad(w.y()), DegFromRad(w.z()));
  return buf;
}

}  // namespace vgrasp
