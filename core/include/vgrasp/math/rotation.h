// Rotation parametrisations and conversions.
//
// Angles in radians. Axis-angle is a 3-vector ω = θ·axis (θ in [0, π]).
// Quaternions are Eigen's (w, x, y, z by name; files write them as a map).
// Z-Y-Z Euler angles are the chapter's eq. 21: R = Rot(z, α)·Rot(y, β)·Rot(z, γ),
// with β in [0, π]; at the singularities β = 0 or β = π only α ± γ is defined,
// and we put all of it in α (γ = 0).
//
//   Eigen::Matrix3d R = vgrasp::RotationFromZyz({0.1, 0.2, 0.3});
//   Eigen::Vector3d zyz = vgrasp::ZyzFromRotation(R);  // {0.1, 0.2, 0.3}
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vgrasp {

Eigen::Matrix3d RotationFromAxisAngle(const Eigen::Vector3d& omega);
// Robust near θ = 0 and θ = π (where the axis comes from the symmetric part).
Eigen::Vector3d AxisAngleFromRotation(const Eigen::Matrix3d& R);

Eigen::Quaterniond QuaternionFromRotation(const Eigen::Matrix3d& R);  // w >= 0
Eigen::Matrix3d RotationFromQuaternion(const Eigen::Quaterniond& q);  // normalises q

// Z-Y-Z Euler (α, β, γ), eq. 21 of the chapter.
Eigen::Matrix3d RotationFromZyz(const Eigen::Vector3d& alpha_beta_gamma);
Eigen::Vector3d ZyzFromRotation(const Eigen::Matrix3d& R);

Eigen::Matrix3d RotX(double angle);
Eigen::Matrix3d RotY(double angle);
Eigen::Matrix3d RotZ(double angle);

// Nearest rotation matrix in the Frobenius sense (SVD, det = +1).
Eigen::Matrix3d Orthonormalize(const Eigen::Matrix3d& M);
// max |RᵀR − I| entry and |det R − 1|, whichever is larger.
double OrthonormalityError(const Eigen::Matrix3d& R);

// Left Jacobian of SO(3): Exp(ω + δ) ≈ Exp(J_l(ω) δ) Exp(ω); also the V of
// exp([v; ω]) = (Exp(ω), J_l(ω) v). Series near θ = 0.
Eigen::Matrix3d LeftJacobianSo3(const Eigen::Vector3d& omega);

// Skew-symmetric matrix [v]× such that [v]× w = v × w.
Eigen::Matrix3d Skew(const Eigen::Vector3d& v);

// Angle of the rotation R_a⁻¹ R_b, in radians, in [0, π].
double RotationDistance(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b);

double DegFromRad(double rad);
double RadFromDeg(double deg);

}  // namespace vgrasp
