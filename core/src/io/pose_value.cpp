#include "vgrasp/io/pose_value.h"

#include <cmath>

#include "vgrasp/io/yaml.h"
#include "vgrasp/math/rotation.h"

namespace vgrasp {
namespace {

Eigen::Vector3d Finite3(const Value& v, const std::string& key) {
  if (!v.IsList() || v.size() != 3) v.Fail(key + ": expected 3 numbers");
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) {
    const Value& x = v[static_cast<size_t>(i)];
    if (!x.IsNumber() || !std::isfinite(x.AsDouble())) x.Fail(key + ": expected 3 finite numbers");
    out[i] = x.AsDouble();
  }
  return out;
}

}  // namespace

Transform ReadPose(const Value& v) {
  if (v.IsList()) return ReadTransform(v);
  if (!v.IsMap()) v.Fail("a pose is a 4x4 matrix or {p_mm: [x, y, z], rpy_deg: [roll, pitch, yaw]}");
  for (const auto& [key, child] : v.entries())
    if (key != "p_mm" && key != "rpy_deg") child.Fail("unknown pose key '" + key + "' (valid: p_mm, rpy_deg)");
  const Eigen::Vector3d p = v.Has("p_mm") ? Finite3(v.At("p_mm"), "p_mm") : Eigen::Vector3d::Zero();
  // deg · (π/180) with the factor rounded once, as the simulator's world poses
  // always were (renders of the default scenario stay bit-identical).
  const Eigen::Vector3d rpy =
      v.Has("rpy_deg") ? Eigen::Vector3d(Finite3(v.At("rpy_deg"), "rpy_deg") * (M_PI / 180.0)) : Eigen::Vector3d::Zero();
  return MakeTransform(RotZ(rpy.z()) * RotY(rpy.y()) * RotX(rpy.x()), p);
}

}  // namespace vgrasp
