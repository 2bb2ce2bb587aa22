#include "vgrasp/camera/camera_model.h"

namespace vgrasp {

Eigen::Vector2d CameraModel::UndistortPixel(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector4d k = intrinsics();
  const Eigen::Vector3d ray = Unproject(pixel);
  return {k[0] * ray.x() + k[2], k[1] * ray.y() + k[3]};
}

Eigen::Vector2d CameraModel::DistortPixel(const Eigen::Vector2d& ideal) const {
  const Eigen::Vector4d k = intrinsics();
  return Distort({(ideal.x() - k[2]) / k[0], (ideal.y() - k[3]) / k[1]});
}

Eigen::Matrix3d CameraModel::K() const {
  const Eigen::Vector4d k = intrinsics();
  Eigen::Matrix3d K;
  K << k[0], 0, k[2], 0, k[1], k[3], 0, 0, 1;
  return K;
}

bool CameraModel::InImage(const Eigen::Vector2d& px, double margin) const {
  // Pixel centres are integers, so the image spans [-0.5, w - 0.5].
  return px.x() >= -0.5 + margin && px.y() >= -0.5 + margin && px.x() <= width() - 0.5 - margin &&
         px.y() <= height() - 0.5 - margin;
}

}  // namespace vgrasp
