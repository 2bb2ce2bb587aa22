// Scene: the primitives the renderer draws (see scene.h).
#include "scene.h"

#include <cmath>

#include <Eigen/Geometry>

namespace vgrasp::sim {

int Scene::AddRect(const std::string& name, const Transform& T, double hx, double hy, const Material& m) {
  Primitive p;
  p.name = name;
  p.kind = ShapeKind::kRect;
  p.T_world_shape = T;
  p.half_x = hx;
  p.half_y = hy;
  p.material = m;
  prims_.push_back(p);
  return static_cast<int>(prims_.size()) - 1;
}

int Scene::AddDisc(const std::string& name, const Transform& T, double radius, const Material& m) {
  Primitive p;
  p.name = name;
  p.kind = ShapeKind::kDisc;
  p.T_world_shape = T;
  p.radius = radius;
  p.material = m;
  prims_.push_back(p);
  return static_cast<int>(prims_.size()) - 1;
}

int Scene::AddCylinder(const std::string& name, const Transform& T, double radius, double length,
                       const Material& m, bool caps) {
  Primitive p;
  p.name = name;
  p.kind = ShapeKind::kCylinder;
  p.T_world_shape = T;
  p.radius = radius;
  p.length = length;
  p.material = m;
  prims_.push_back(p);
  const int index = static_cast<int>(prims_.size()) - 1;
  if (caps) {
    // Outward normals: cap0 looks along -z, cap1 along +z.
    Transform T0 = T;
    T0.linear() = T.linear() * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
    prims_[AddDisc(name + "/cap0", T0, radius, m)].one_sided = true;
    Transform T1 = T;
    T1.translation() = T * Eigen::Vector3d(0, 0, length);
    prims_[AddDisc(name + "/cap1", T1, radius, m)].one_sided = true;
  }
  return index;
}

int Scene::AddSphere(const std::string& name, const Transform& T, double radius, const Material& m) {
  Primitive p;
  p.name = name;
  p.kind = ShapeKind::kSphere;
  p.T_world_shape = T;
  p.radius = radius;
  p.material = m;
  prims_.push_back(p);
  return static_cast<int>(prims_.size()) - 1;
}

void Scene::AddBox(const std::string& name, const Transform& T, const Eigen::Vector3d& size,
                   const Material& m) {
  const Eigen::Vector3d h = size / 2;
  // Faces with outward z (one-sided, so the hidden half is culled).
  auto face = [&](const char* tag, const Eigen::Matrix3d& R, double offset, double hx, double hy) {
    Transform F = Transform::Identity();
    F.linear() = offset >= 0 ? R : Eigen::Matrix3d(R * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
    F.translation() = R.col(2) * offset;
    prims_[AddRect(name + "/" + tag, T * F, hx, hy, m)].one_sided = true;
  };
  Eigen::Matrix3d Rz = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d Rx;  // face normal +x: columns y, z, x
  Rx << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  Eigen::Matrix3d Ry;  // face normal +y: columns z, x, y
  Ry << 0, 1, 0, 0, 0, 1, 1, 0, 0;
  face("+z", Rz, h.z(), h.x(), h.y());
  face("-z", Rz, -h.z(), h.x(), h.y());
  face("+x", Rx, h.x(), h.y(), h.z());
  face("-x", Rx, -h.x(), h.y(), h.z());
  face("+y", Ry, h.y(), h.z(), h.x());
  face("-y", Ry, -h.y(), h.z(), h.x());
}

int Scene::Find(const std::string& name) const {
  for (size_t i = 0; i < prims_.size(); ++i)
    if (prims_[i].name == name) return static_cast<int>(i);
  return -1;
}

}  // namespace vgrasp::sim
