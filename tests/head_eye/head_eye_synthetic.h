// Synthetic head-eye data for tests and benchmarks: a head moving in front of
// a fixed pattern ~1 m away (the chapter's geometry), exact T_cam_pattern from
// the true T_head_cam and T_base_pattern, plus optional Gaussian noise.
#pragma once

#include <random>
#include <vector>

#include "vgrasp/calib/head_eye_calibrator.h"
#include "vgrasp/math/rotation.h"

namespace vgrasp::testing {

struct SyntheticHeadEyeOptions {
  int motions = 10;                // samples = motions + 1
  double max_rotation_deg = 40;    // head orientation spread about the mean
  double translation_mm = 150;     // head position spread (std)
  double rot_noise_deg = 0;        // camera pose noise: std per axis of the rotation vector
  double trans_noise_mm = 0;       // camera pose noise: std per axis
  double robot_rot_noise_deg = 0;  // robot pose noise, same form
  double robot_trans_noise_mm = 0;
  unsigned seed = 1;
};

struct SyntheticHeadEye {
  Transform T_head_cam;
  Transform T_base_pattern;
  std::vector<HeadEyeSample> samples;
};

inline Eigen::Vector3d RandomUnit(std::mt19937& rng) {
  std::normal_distribution<double> n(0, 1);
  Eigen::Vector3d v(n(rng), n(rng), n(rng));
  return v.normalized();
}

inline Transform Perturb(const Transform& T, double rot_deg, double trans_mm, std::mt19937& rng) {
  if (rot_deg == 0 && trans_mm == 0) return T;
  std::normal_distribution<double> n(0, 1);
  const Eigen::Vector3d w = RadFromDeg(rot_deg) * Eigen::Vector3d(n(rng), n(rng), n(rng));
  const Eigen::Vector3d d = trans_mm * Eigen::Vector3d(n(rng), n(rng), n(rng));
  return MakeTransform(T.rotation() * RotationFromAxisAngle(w), T.translation() + d);
}

inline SyntheticHeadEye MakeSyntheticHeadEye(const SyntheticHeadEyeOptions& o) {
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> n(0, 1);
  SyntheticHeadEye s;
  // A rig ~100 mm from the head centre, rotated like the chapter's T_m.
  s.T_head_cam = MakeTransform(RotationFromAxisAngle(Eigen::Vector3d(0.6, -1.4, 0.9)), Eigen::Vector3d(55, -98, 26));
  // Pattern about 1.1 m ahead of the base, facing back.
  s.T_base_pattern =
      MakeTransform(RotationFromAxisAngle(Eigen::Vector3d(0.05, 3.0, -0.1)), Eigen::Vector3d(1100, -300, 50));
  const Transform T_base_head_mean =
      MakeTransform(RotationFromAxisAngle(Eigen::Vector3d(0.2, 0.1, 0.3)), Eigen::Vector3d(0, 0, 400));
  for (int i = 0; i <= o.motions; ++i) {
    const double angle = RadFromDeg(o.max_rotation_deg) * (0.3 + 0.7 * u(rng));
    const Eigen::Matrix3d dR = RotationFromAxisAngle(angle * RandomUnit(rng));
    const Eigen::Vector3d dt = o.translation_mm * Eigen::Vector3d(n(rng), n(rng), n(rng));
    HeadEyeSample smp;
    smp.T_base_head = MakeTransform(T_base_head_mean.rotation() * dR, T_base_head_mean.translation() + dt);
    smp.T_cam_pattern = s.T_head_cam.inverse() * smp.T_base_head.inverse() * s.T_base_pattern;
    smp.T_cam_pattern = Perturb(smp.T_cam_pattern, o.rot_noise_deg, o.trans_noise_mm, rng);
    smp.T_base_head = Perturb(smp.T_base_head, o.robot_rot_noise_deg, o.robot_trans_noise_mm, rng);
    s.samples.push_back(smp);
  }
  return s;
}

// Degenerate-but-solvable: six noise-free samples whose head rotations are all
// about z, alternately tipped 0.01 towards x (motion axes a few degrees apart).
inline std::vector<HeadEyeSample> NearlyParallelAxesSamples(const SyntheticHeadEye& base) {
  std::vector<HeadEyeSample> s;
  for (int i = 0; i < 6; ++i) {
    const Eigen::Vector3d axis = (Eigen::Vector3d(0, 0, 1) + 0.01 * (i % 2) * Eigen::Vector3d(1, 0, 0)).normalized();
    HeadEyeSample smp;
    smp.T_base_head = MakeTransform(RotationFromAxisAngle(RadFromDeg(25.0 * i) * axis), Eigen::Vector3d(i * 10, 0, 0));
    smp.T_cam_pattern = base.T_head_cam.inverse() * smp.T_base_head.inverse() * base.T_base_pattern;
    s.push_back(smp);
  }
  return s;
}

}  // namespace vgrasp::testing
