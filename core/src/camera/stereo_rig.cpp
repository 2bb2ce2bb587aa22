#include "vgrasp/camera/stereo_rig.h"

#include "vgrasp/error.h"

namespace vgrasp {

StereoRig::StereoRig(std::unique_ptr<CameraModel> left, std::unique_ptr<CameraModel> right,
                     const Transform& T_right_left)
    : left_(std::move(left)), right_(std::move(right)), T_right_left_(T_right_left) {}

StereoRig::StereoRig(const StereoRig& o)
    : left_(o.left_ ? o.left_->Clone() : nullptr),
      right_(o.right_ ? o.right_->Clone() : nullptr),
      T_right_left_(o.T_right_left_),
      source_(o.source_) {}

StereoRig& StereoRig::operator=(const StereoRig& o) {
  if (this != &o) *this = StereoRig(o);
  return *this;
}

const CameraModel& StereoRig::left() const {
  VGRASP_CHECK(left_);
  return *left_;
}
const CameraModel& StereoRig::right() const {
  VGRASP_CHECK(right_);
  return *right_;
}
CameraModel& StereoRig::mutable_left() {
  VGRASP_CHECK(left_);
  return *left_;
}
CameraModel& StereoRig::mutable_right() {
  VGRASP_CHECK(right_);
  return *right_;
}

const CameraModel& StereoRig::camera(const std::string& side) const {
  VGRASP_CHECK(side == "left" || side == "right");
  return side == "left" ? left() : right();
}

std::optional<Eigen::Vector2d> StereoRig::ProjectLeft(const Eigen::Vector3d& p_left) const {
  return left().Project(p_left);
}

std::optional<Eigen::Vector2d> StereoRig::ProjectRight(const Eigen::Vector3d& p_left) const {
  return right().Project(T_right_left_ * p_left);
}

}  // namespace vgrasp
