// The three camera models of the camera_models plugin. Private to the plugin:
// everyone else reaches them through Registry::Default().Create<CameraModel>().
//
// All share the pinhole part of eq. 6 (fx = kx, fy = ky, cx = u0, cy = v0, no
// skew) and differ in the lens model between normalised and pixel coordinates.
#pragma once

#include <Eigen/Core>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vgrasp/camera/camera_model.h"
#include "vgrasp/plugin/param_schema.h"

namespace vgrasp::camera_models {

// Chapter §3.1: eq. 5 (real → ideal, closed form; ku, kv are the CORRECTION
// coefficients and r is measured at the real pixel, in pixels) and eq. 6.
// Ideal → real inverts eq. 5 by a safeguarded Newton iteration on s = r².
// Parameters (order of params()): kx, ky, u0, v0, ku, kv.
class Radial2Camera final : public CameraModel {
 public:
  static ParamSchema Schema();
  explicit Radial2Camera(const Value& params);

  std::string model_name() const override { return "radial2"; }
  int width() const override { return width_; }
  int height() const override { return height_; }
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& p_cam) const override;
  std::optional<Eigen::Vector2d> ProjectWithJacobians(const Eigen::Vector3d& p_cam,
                                                      Eigen::Matrix<double, 2, 3>* d_point,
                                                      Eigen::MatrixXd* d_params) const override;
  Eigen::Vector3d Unproject(const Eigen::Vector2d& pixel) const override;
  Eigen::Vector2d Distort(const Eigen::Vector2d& normalized) const override;
  Eigen::Vector4d intrinsics() const override { return {kx_, ky_, u0_, v0_}; }
  std::vector<std::string> param_names() const override;
  Eigen::VectorXd params() const override;
  void set_params(const Eigen::VectorXd& p) override;
  Value ToValue() const override;
  std::unique_ptr<CameraModel> Clone() const override {
    return std::make_unique<Radial2Camera>(*this);
  }

  // eq. 5: real pixel → ideal pixel, with ∂ideal/∂real when J is given.
  Eigen::Vector2d Correct(const Eigen::Vector2d& real, Eigen::Matrix2d* J = nullptr) const;
  // Inverse of eq. 5: ideal pixel → real pixel; nullopt where eq. 5 folds over
  // (negative coefficients far from the centre).
  std::optional<Eigen::Vector2d> Uncorrect(const Eigen::Vector2d& ideal) const;

 private:
  double kx_, ky_, u0_, v0_, ku_, kv_;
  int width_, height_;
};

// OpenCV's model (cv::projectPoints without thin-prism/tilt terms):
// x'' = x'·(1 + k1 r² + k2 r⁴ + k3 r⁶)/(1 + k4 r² + k5 r⁴ + k6 r⁶) + 2 p1 x'y' + p2 (r² + 2x'²),
// y'' likewise; u = fx x'' + cx. Unproject inverts it by Newton (2-D).
// Parameters: fx, fy, cx, cy, k1, k2, p1, p2, k3, k4, k5, k6 (OpenCV's order
// after the four intrinsics).
class OpenCvCamera final : public CameraModel {
 public:
  static ParamSchema Schema();
  explicit OpenCvCamera(const Value& params);

  std::string model_name() const override { return "opencv"; }
  int width() const override { return width_; }
  int height() const override { return height_; }
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& p_cam) const override;
  std::optional<Eigen::Vector2d> ProjectWithJacobians(const Eigen::Vector3d& p_cam,
                                                      Eigen::Matrix<double, 2, 3>* d_point,
                                                      Eigen::MatrixXd* d_params) const override;
  Eigen::Vector3d Unproject(const Eigen::Vector2d& pixel) const override;
  Eigen::Vector2d Distort(const Eigen::Vector2d& normalized) const override;
  Eigen::Vector4d intrinsics() const override { return p_.head<4>(); }
  std::vector<std::string> param_names() const override;
  Eigen::VectorXd params() const override { return p_; }
  void set_params(const Eigen::VectorXd& p) override;
  Value ToValue() const override;
  std::unique_ptr<CameraModel> Clone() const override {
    return std::make_unique<OpenCvCamera>(*this);
  }

  // Normalised undistorted (x', y') → normalised distorted (x'', y''), with
  // ∂/∂(x', y') and ∂/∂(k1 k2 p1 p2 k3 k4 k5 k6) when asked.
  Eigen::Vector2d DistortNormalized(const Eigen::Vector2d& xy, Eigen::Matrix2d* d_xy,
                                    Eigen::Matrix<double, 2, 8>* d_coeffs) const;

 private:
  Eigen::Matrix<double, 12, 1> p_;
  int width_, height_;
};

// Plain pinhole (eq. 6 alone). Parameters: fx, fy, cx, cy.
class PinholeCamera final : public CameraModel {
 public:
  static ParamSchema Schema();
  explicit PinholeCamera(const Value& params);

  std::string model_name() const override { return "pinhole"; }
  int width() const override { return width_; }
  int height() const override { return height_; }
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& p_cam) const override;
  std::optional<Eigen::Vector2d> ProjectWithJacobians(const Eigen::Vector3d& p_cam,
                                                      Eigen::Matrix<double, 2, 3>* d_point,
                                                      Eigen::MatrixXd* d_params) const override;
  Eigen::Vector3d Unproject(const Eigen::Vector2d& pixel) const override;
  Eigen::Vector2d Distort(const Eigen::Vector2d& normalized) const override;
  Eigen::Vector4d intrinsics() const override { return k_; }
  std::vector<std::string> param_names() const override;
  Eigen::VectorXd params() const override { return k_; }
  void set_params(const Eigen::VectorXd& p) override;
  Value ToValue() const override;
  std::unique_ptr<CameraModel> Clone() const override {
    return std::make_unique<PinholeCamera>(*this);
  }

 private:
  Eigen::Vector4d k_;
  int width_, height_;
};

// Shared helpers.
namespace internal {
// Adds the required integer `width` and `height` (pixels) to a schema.
void AddImageSize(ParamSchema& s);
// Reads width/height and checks they are positive (Error naming the key).
void ReadImageSize(const Value& params, int* width, int* height);
// Requires a finite focal length > 0 (Error naming the key).
double ReadFocal(const Value& params, const std::string& key);
// ∂(x/z, y/z)/∂(x, y, z).
Eigen::Matrix<double, 2, 3> NormalizeJacobian(const Eigen::Vector3d& p);
}  // namespace internal

}  // namespace vgrasp::camera_models
