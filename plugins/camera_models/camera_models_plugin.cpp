// The camera_models plugin: registers radial2, opencv and pinhole.
#include <cmath>

#include "models.h"
#include "vgrasp/plugin/plugin.h"

namespace vgrasp::camera_models::internal {

void AddImageSize(ParamSchema& s) {
  s.Required("width", ParamType::kInteger, "image width (pixels); a rig file's image_size[0]")
      .Required("height", ParamType::kInteger, "image height (pixels); a rig file's image_size[1]");
}

void ReadImageSize(const Value& params, int* width, int* height) {
  const Value& w = params.At("width");
  const Value& h = params.At("height");
  if (w.AsInt() <= 0 || w.AsInt() > 1 << 20) w.Fail("image width must be a positive pixel count");
  if (h.AsInt() <= 0 || h.AsInt() > 1 << 20) h.Fail("image height must be a positive pixel count");
  *width = static_cast<int>(w.AsInt());
  *height = static_cast<int>(h.AsInt());
}

double ReadFocal(const Value& params, const std::string& key) {
  const Value& v = params.At(key);
  const double f = v.AsDouble();
  if (!(f > 0)) v.Fail(key + " must be a positive focal length in pixels");
  return f;
}

Eigen::Matrix<double, 2, 3> NormalizeJacobian(const Eigen::Vector3d& p) {
  const double iz = 1 / p.z();
  Eigen::Matrix<double, 2, 3> J;
  J << iz, 0, -p.x() * iz * iz, 0, iz, -p.y() * iz * iz;
  return J;
}

}  // namespace vgrasp::camera_models::internal

VGRASP_PLUGIN("camera_models", "1.0.0",
              "Camera lens models: radial2 (Shen et al. 2007, eq. 4-6), opencv, pinhole") {
  using namespace vgrasp::camera_models;
  plugin.Add<vgrasp::CameraModel>(
      "radial2",
      "pinhole + second-order radial correction with separate u/v coefficients (chapter eq. 5-6)",
      Radial2Camera::Schema(), [](const vgrasp::Value& p) { return std::make_unique<Radial2Camera>(p); });
  plugin.Add<vgrasp::CameraModel>(
      "opencv", "pinhole + Brown-Conrady k1 k2 p1 p2 k3 [k4 k5 k6], as cv::projectPoints",
      OpenCvCamera::Schema(), [](const vgrasp::Value& p) { return std::make_unique<OpenCvCamera>(p); });
  plugin.Add<vgrasp::CameraModel>(
      "pinhole", "pinhole without distortion (eq. 6)", PinholeCamera::Schema(),
      [](const vgrasp::Value& p) { return std::make_unique<PinholeCamera>(p); });
}
