// Rigid transforms. We use Eigen::Isometry3d directly, with our naming rule:
// T_a_b is the pose of frame b in frame a; it maps p_b to p_a, and chains match
// inner names: T_base_cam = T_base_head * T_head_cam. Translations are in mm.
//
//   Transform T_base_cam = T_base_head * T_head_cam;
//   Eigen::Vector3d p_base = T_base_cam * p_cam;
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>

namespace vgrasp {

using Transform = Eigen::Isometry3d;
// Twist [v; ω]: linear (mm/s) then angular (rad/s) — ViSP's order.
using Twist = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

Transform MakeTransform(const Eigen::Matrix3d& R, const Eigen::Vector3d& p);
// From a 3x4 or 4x4 matrix (bottom row ignored; validate it where data enters).
Transform TransformFromMatrix(const Eigen::MatrixXd& M);

// Pose error between two transforms: rotation angle (rad) and translation (mm)
// of T_a⁻¹ T_b.
struct PoseDifference {
  double rotation_rad = 0;
  double translation_mm = 0;
};
PoseDifference ComparePoses(const Transform& T_a, const Transform& T_b);

// se(3) exponential/logarithm with [v; ω] ordering (for optimisation and servoing).
Transform ExpSe3(const Twist& xi);
Twist LogSe3(const Transform& T);

// Human-readable: "[x y z] mm, axis-angle [.. .. ..] deg".
std::string ToString(const Transform& T);

}  // namespace vgrasp
