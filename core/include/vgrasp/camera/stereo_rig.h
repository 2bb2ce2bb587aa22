// vgrasp::StereoRig — two camera models and the transform between them
// (chapter §3.1): T_right_left is the pose of the left camera in the right
// camera, so p_right = T_right_left · p_left (mm). The left camera's optical
// frame is the rig frame (`cam`).
//
//   StereoRig rig = vgrasp::LoadStereoRig("chapter2007");   // or a file path
//   auto px_left  = rig.left().Project(p_left);
//   auto px_right = rig.right().Project(rig.T_right_left() * p_left);
//
// Copying a rig clones both camera models.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "vgrasp/camera/camera_model.h"
#include "vgrasp/math/rigid_transform.h"

namespace vgrasp {

class StereoRig {
 public:
  StereoRig() = default;
  StereoRig(std::unique_ptr<CameraModel> left, std::unique_ptr<CameraModel> right,
            const Transform& T_right_left);
  StereoRig(const StereoRig& other);
  StereoRig& operator=(const StereoRig& other);
  StereoRig(StereoRig&&) noexcept = default;
  StereoRig& operator=(StereoRig&&) noexcept = default;

  bool valid() const { return left_ && right_; }
  const CameraModel& left() const;
  const CameraModel& right() const;
  CameraModel& mutable_left();
  CameraModel& mutable_right();
  // "left" or "right"; anything else is a programmer error (check user input first).
  const CameraModel& camera(const std::string& side) const;

  const Transform& T_right_left() const { return T_right_left_; }
  Transform T_left_right() const { return T_right_left_.inverse(); }
  void set_T_right_left(const Transform& T) { T_right_left_ = T; }

  // Left-camera point (mm) → real pixels in each camera (nullopt behind a camera).
  std::optional<Eigen::Vector2d> ProjectLeft(const Eigen::Vector3d& p_left) const;
  std::optional<Eigen::Vector2d> ProjectRight(const Eigen::Vector3d& p_left) const;

  // Where the rig came from (file path or "embedded:rigs/..."), for messages.
  const std::string& source() const { return source_; }
  void set_source(std::string s) { source_ = std::move(s); }

 private:
  std::unique_ptr<CameraModel> left_, right_;
  Transform T_right_left_ = Transform::Identity();
  std::string source_;
};

}  // namespace vgrasp
