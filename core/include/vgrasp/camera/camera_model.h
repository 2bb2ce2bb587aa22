// vgrasp::CameraModel — the `camera_model` component kind: maps points in the
// camera optical frame (x right, y down, z forward; mm) to real (distorted)
// pixels and back. Pixel convention (OpenCV's): integer coordinates are pixel
// centres, (0, 0) is the centre of the top-left pixel, u right, v down.
//
// "Ideal" pixels are the undistorted pinhole pixels of the same intrinsics
// (the chapter's u'', v''); "normalised" coordinates are (x/z, y/z).
//
// Models (plugin camera_models): radial2 (the chapter's eq. 5–6), opencv,
// pinhole; parameters and formats in docs/formats.md, "Cameras and rigs". Every
// model's parameters include the required integers `width` and `height`.
//
//   auto cam = Registry::Default().Create<CameraModel>("radial2", params);
//   std::optional<Eigen::Vector2d> px = cam->Project({10, 20, 900});
//   Eigen::Vector3d ray = cam->Unproject(*px);   // (x/z, y/z, 1)
#pragma once

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

#include "vgrasp/io/value.h"
#include "vgrasp/plugin/component.h"

namespace vgrasp {

class CameraModel : public Component {
 public:
  static constexpr const char* kKind = kind::kCameraModel;
  ~CameraModel() override;

  virtual std::string model_name() const = 0;  // "radial2", "opencv", ...
  virtual int width() const = 0;
  virtual int height() const = 0;

  // Camera-frame point (mm) → real pixel. nullopt when z <= 0 or the
  // distortion cannot be inverted there. (Points outside the image are still
  // projected; use InImage to test.)
  virtual std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& p_cam) const = 0;
  // Same, with ∂pixel/∂p_cam (2x3) and ∂pixel/∂params (2xN, N = num_params()).
  virtual std::optional<Eigen::Vector2d> ProjectWithJacobians(
      const Eigen::Vector3d& p_cam, Eigen::Matrix<double, 2, 3>* d_point,
      Eigen::MatrixXd* d_params) const = 0;

  // Real pixel → normalised ray (x/z, y/z, 1).
  virtual Eigen::Vector3d Unproject(const Eigen::Vector2d& pixel) const = 0;
  // Normalised image point (x/z, y/z) → real pixel.
  virtual Eigen::Vector2d Distort(const Eigen::Vector2d& normalized) const = 0;
  // Real pixel → ideal (undistorted) pixel with the same fx, fy, cx, cy.
  Eigen::Vector2d UndistortPixel(const Eigen::Vector2d& pixel) const;
  // Ideal pixel → real pixel.
  Eigen::Vector2d DistortPixel(const Eigen::Vector2d& ideal_pixel) const;

  // Pinhole part: fx (= kx), fy (= ky), cx (= u0), cy (= v0).
  virtual Eigen::Vector4d intrinsics() const = 0;
  Eigen::Matrix3d K() const;

  // Parameter vector for calibration (order given by param_names()).
  virtual std::vector<std::string> param_names() const = 0;
  virtual Eigen::VectorXd params() const = 0;
  virtual void set_params(const Eigen::VectorXd& p) = 0;
  int num_params() const { return static_cast<int>(param_names().size()); }

  // The camera map of a rig file: {model: ..., <param>: ...}, without the image
  // size (a rig file gives it once in image_size; see camera/rig_file.h).
  virtual Value ToValue() const = 0;
  virtual std::unique_ptr<CameraModel> Clone() const = 0;

  bool InImage(const Eigen::Vector2d& px, double margin = 0) const;
};

}  // namespace vgrasp
