// TEST FIXTURES for the perception tests (not product code):
//  - TestPinholeCamera / TestRadial2Camera: tiny CameraModel implementations, so the
//    perception tests do not depend on the camera_models plugin;
//  - RenderMarkScene: a synthetic image of a coloured rectangle mark rendered by
//    ray casting every (4x4 super-sampled) pixel through the camera model onto the
//    mark's plane — exact geometry, including lens distortion — then blur, noise,
//    clutter blobs and an optional occluder drawn with OpenCV.
#pragma once

#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

#include <array>
#include <memory>
#include <random>
#include <vector>

#include "vgrasp/camera/camera_model.h"
#include "vgrasp/image.h"
#include "vgrasp/math/rigid_transform.h"
#include "vgrasp/perception/rectangle_pose.h"

namespace vgrasp::testing {

class TestPinholeCamera : public CameraModel {
 public:
  TestPinholeCamera(double fx, double fy, double cx, double cy, int w, int h)
      : k_(fx, fy, cx, cy), w_(w), h_(h) {}
  std::string model_name() const override { return "test_pinhole"; }
  int width() const override { return w_; }
  int height() const override { return h_; }
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& p) const override {
    if (p.z() <= 0) return std::nullopt;
    return Eigen::Vector2d(k_[0] * p.x() / p.z() + k_[2], k_[1] * p.y() / p.z() + k_[3]);
  }
  std::optional<Eigen::Vector2d> ProjectWithJacobians(const Eigen::Vector3d& p,
                                                      Eigen::Matrix<double, 2, 3>* dp,
                                                      Eigen::MatrixXd* dparams) const override {
    if (p.z() <= 0) return std::nullopt;
    const double iz = 1 / p.z();
    if (dp) *dp << k_[0] * iz, 0, -k_[0] * p.x() * iz * iz, 0, k_[1] * iz, -k_[1] * p.y() * iz * iz;
    if (dparams) dparams->setZero(2, 4);
    return Project(p);
  }
  Eigen::Vector3d Unproject(const Eigen::Vector2d& px) const override {
    return {(px.x() - k_[2]) / k_[0], (px.y() - k_[3]) / k_[1], 1};
  }
  Eigen::Vector2d Distort(const Eigen::Vector2d& n) const override {
    return {k_[0] * n.x() + k_[2], k_[1] * n.y() + k_[3]};
  }
  Eigen::Vector4d intrinsics() const override { return k_; }
  std::vector<std::string> param_names() const override { return {"fx", "fy", "cx", "cy"}; }
  Eigen::VectorXd params() const override { return k_; }
  void set_params(const Eigen::VectorXd& p) override { k_ = p.head<4>(); }
  Value ToValue() const override { return Value::Map(); }
  std::unique_ptr<CameraModel> Clone() const override {
    return std::make_unique<TestPinholeCamera>(*this);
  }

 protected:
  Eigen::Vector4d k_;
  int w_, h_;
};

// The chapter's radial model (eq. 5 correction real → ideal, separate ku, kv).
class TestRadial2Camera : public TestPinholeCamera {
 public:
  TestRadial2Camera(double fx, double fy, double cx, double cy, double ku, double kv, int w, int h)
      : TestPinholeCamera(fx, fy, cx, cy, w, h), ku_(ku), kv_(kv) {}
  std::string model_name() const override { return "test_radial2"; }
  Eigen::Vector2d Correct(const Eigen::Vector2d& real) const {
    const double du = real.x() - k_[2], dv = real.y() - k_[3], r2 = du * du + dv * dv;
    return {k_[2] + du * (1 + ku_ * r2), k_[3] + dv * (1 + kv_ * r2)};
  }
  Eigen::Vector2d DistortIdeal(const Eigen::Vector2d& ideal) const {
    Eigen::Vector2d x = ideal;  // Newton on eq. 5
    for (int it = 0; it < 20; ++it) {
      const double du = x.x() - k_[2], dv = x.y() - k_[3], r2 = du * du + dv * dv;
      const Eigen::Vector2d f = Correct(x) - ideal;
      Eigen::Matrix2d J;
      J << 1 + ku_ * r2 + 2 * ku_ * du * du, 2 * ku_ * du * dv, 2 * kv_ * du * dv,
          1 + kv_ * r2 + 2 * kv_ * dv * dv;
      const Eigen::Vector2d step = J.inverse() * f;
      x -= step;
      if (step.norm() < 1e-12) break;
    }
    return x;
  }
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& p) const override {
    if (p.z() <= 0) return std::nullopt;
    return DistortIdeal({k_[0] * p.x() / p.z() + k_[2], k_[1] * p.y() / p.z() + k_[3]});
  }
  std::optional<Eigen::Vector2d> ProjectWithJacobians(const Eigen::Vector3d& p,
                                                      Eigen::Matrix<double, 2, 3>* dp,
                                                      Eigen::MatrixXd* dparams) const override {
    const auto px = Project(p);
    if (!px) return px;
    if (dp) {
      for (int k = 0; k < 3; ++k) {
        Eigen::Vector3d d = Eigen::Vector3d::Zero();
        d(k) = 1e-4 * std::max(1.0, std::abs(p(k)));
        dp->col(k) = (*Project(p + d) - *Project(p - d)) / (2 * d(k));
      }
    }
    if (dparams) dparams->setZero(2, 6);
    return px;
  }
  Eigen::Vector3d Unproject(const Eigen::Vector2d& px) const override {
    const Eigen::Vector2d i = Correct(px);
    return {(i.x() - k_[2]) / k_[0], (i.y() - k_[3]) / k_[1], 1};
  }
  Eigen::Vector2d Distort(const Eigen::Vector2d& n) const override {
    return DistortIdeal({k_[0] * n.x() + k_[2], k_[1] * n.y() + k_[3]});
  }
  std::unique_ptr<CameraModel> Clone() const override {
    return std::make_unique<TestRadial2Camera>(*this);
  }

 private:
  double ku_, kv_;
};

// The chapter's left/right cameras (Table 1) and rig (eq. 47, orthonormalised).
inline std::unique_ptr<CameraModel> ChapterLeft(bool distortion = true) {
  if (!distortion) return std::make_unique<TestPinholeCamera>(1082.3, 1067.8, 324.6, 248.3, 768, 576);
  return std::make_unique<TestRadial2Camera>(1082.3, 1067.8, 324.6, 248.3, 4.2180e-7, 3.6959e-7, 768, 576);
}
inline std::unique_ptr<CameraModel> ChapterRight(bool distortion = true) {
  if (!distortion) return std::make_unique<TestPinholeCamera>(1252.2, 1242.3, 335.0, 292.0, 768, 576);
  return std::make_unique<TestRadial2Camera>(1252.2, 1242.3, 335.0, 292.0, 3.4849e-7, 3.6927e-7, 768, 576);
}
inline Transform ChapterTRightLeft() {
  Eigen::Matrix3d R;
  R << 0.9998, -0.0198, -0.0063, 0.0195, 0.9990, -0.0403, 0.0071, 0.0402, 0.9991;
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return MakeTransform(svd.matrixU() * svd.matrixV().transpose(),
                       Eigen::Vector3d(-93.4482, 1.4111, 125.7946));
}

// A pose looking at the mark from `distance_mm`, tilted by `tilt_rad` about an
// axis in the mark plane at `tilt_axis_rad` from x, rotated `roll_rad` in plane.
inline Transform MarkPose(double distance_mm, double tilt_rad, double tilt_axis_rad = 0,
                          double roll_rad = 0, Eigen::Vector2d offset_mm = {0, 0}) {
  const Eigen::Vector3d axis(std::cos(tilt_axis_rad), std::sin(tilt_axis_rad), 0);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(tilt_rad, axis).toRotationMatrix() *
                            Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return MakeTransform(R, Eigen::Vector3d(offset_mm.x(), offset_mm.y(), distance_mm));
}

struct MarkSpec {
  Transform T_cam_rect = Transform::Identity();
  double width_mm = 100, height_mm = 100;
  cv::Scalar bgr = cv::Scalar(35, 35, 205);  // red
};

struct SceneSpec {
  std::vector<MarkSpec> marks;
  cv::Scalar background = cv::Scalar(150, 150, 140);
  double blur_sigma_px = 0.7;
  double noise_sigma = 2.0;         // grey levels
  bool clutter = true;              // green/blue blobs, a grey bar, a red circle
  bool red_circle = false;          // a same-coloured non-quadrilateral distractor
  std::optional<cv::Point2d> occluder_at;  // grey disc centre (px) covering a corner
  double occluder_radius_px = 12;
  unsigned seed = 1;
};

inline cv::Mat RenderMarkScene(const CameraModel& cam, const SceneSpec& spec) {
  const int W = cam.width(), H = cam.height();
  cv::Mat img(H, W, CV_8UC3, spec.background);
  // Smooth background texture so edges are not on a flat field.
  for (int v = 0; v < H; ++v) {
    auto* row = img.ptr<cv::Vec3b>(v);
    for (int u = 0; u < W; ++u) {
      const double t = 12 * std::sin(u * 0.021) * std::cos(v * 0.017);
      for (int c = 0; c < 3; ++c) row[u][c] = cv::saturate_cast<uchar>(spec.background[c] + t);
    }
  }
  if (spec.clutter) {
    cv::circle(img, {90, 80}, 28, cv::Scalar(40, 170, 40), cv::FILLED, cv::LINE_AA);   // green
    cv::ellipse(img, {690, 480}, {40, 22}, 30, 0, 360, cv::Scalar(190, 90, 40), cv::FILLED, cv::LINE_AA);
    cv::rectangle(img, {600, 60}, {740, 90}, cv::Scalar(70, 70, 70), cv::FILLED);      // dark bar
  }
  if (spec.red_circle) cv::circle(img, {110, 470}, 35, cv::Scalar(35, 35, 205), cv::FILLED, cv::LINE_AA);
  for (const MarkSpec& m : spec.marks) {
    const auto corners = RectangleCorners(m.width_mm, m.height_mm);
    double umin = 1e9, umax = -1e9, vmin = 1e9, vmax = -1e9;
    for (const auto& X : corners) {
      const auto px = cam.Project(m.T_cam_rect * X);
      if (!px) continue;
      umin = std::min(umin, px->x()); umax = std::max(umax, px->x());
      vmin = std::min(vmin, px->y()); vmax = std::max(vmax, px->y());
    }
    const Transform T_rect_cam = m.T_cam_rect.inverse();
    const int u0 = std::max(0, int(umin) - 3), u1 = std::min(W - 1, int(umax) + 3);
    const int v0 = std::max(0, int(vmin) - 3), v1 = std::min(H - 1, int(vmax) + 3);
    constexpr int kSub = 4;
    for (int v = v0; v <= v1; ++v) {
      for (int u = u0; u <= u1; ++u) {
        int inside = 0;
        for (int sv = 0; sv < kSub; ++sv) {
          for (int su = 0; su < kSub; ++su) {
            const Eigen::Vector2d px(u - 0.5 + (su + 0.5) / kSub, v - 0.5 + (sv + 0.5) / kSub);
            const Eigen::Vector3d ray = cam.Unproject(px);
            // Intersect ray with the mark plane in rect coordinates.
            const Eigen::Vector3d o = T_rect_cam.translation();
            const Eigen::Vector3d d = T_rect_cam.linear() * ray;
            if (std::abs(d.z()) < 1e-12) continue;
            const double s = -o.z() / d.z();
            if (s <= 0) continue;
            const Eigen::Vector3d q = o + s * d;
            if (std::abs(q.x()) <= m.width_mm / 2 && std::abs(q.y()) <= m.height_mm / 2) ++inside;
          }
        }
        if (!inside) continue;
        const double a = double(inside) / (kSub * kSub);
        auto& p = img.at<cv::Vec3b>(v, u);
        for (int c = 0; c < 3; ++c) p[c] = cv::saturate_cast<uchar>(a * m.bgr[c] + (1 - a) * p[c]);
      }
    }
  }
  if (spec.occluder_at) {
    cv::circle(img, cv::Point(int(spec.occluder_at->x), int(spec.occluder_at->y)),
               int(spec.occluder_radius_px), cv::Scalar(120, 125, 130), cv::FILLED, cv::LINE_AA);
  }
  if (spec.blur_sigma_px > 0) cv::GaussianBlur(img, img, cv::Size(0, 0), spec.blur_sigma_px);
  if (spec.noise_sigma > 0) {
    cv::Mat noise(H, W, CV_32FC3);
    cv::theRNG().state = spec.seed * 7919ull + 1;
    cv::randn(noise, 0, spec.noise_sigma);
    cv::Mat f;
    img.convertTo(f, CV_32FC3);
    f += noise;
    f.convertTo(img, CV_8UC3);
  }
  return img;
}

inline Image ToImage(const cv::Mat& m) {
  Image img(m.cols, m.rows, m.channels());
  cv::Mat wrap(m.rows, m.cols, CV_8UC(m.channels()), img.data());
  m.copyTo(wrap);
  return img;
}

// True corners (real pixels, canonical order) of a mark.
inline std::array<Eigen::Vector2d, 4> TrueCorners(const CameraModel& cam, const Transform& T,
                                                  double w, double h) {
  std::array<Eigen::Vector2d, 4> out;
  const auto model = RectangleCorners(w, h);
  for (int i = 0; i < 4; ++i) out[i] = *cam.Project(T * model[i]);
  return out;
}

}  // namespace vgrasp::testing
