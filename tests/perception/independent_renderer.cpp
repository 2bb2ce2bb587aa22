// The independent renderer (see the header). Nothing here calls or mirrors
// plugins/sim: geometry goes forward through CameraModel::Project, coverage is
// the exact area of the projected outline per pixel, shading is flat per
// polygon, noise comes from OpenCV's generator.
#include "perception/independent_renderer.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <map>

#include "vgrasp/error.h"
#include "vgrasp/perception/rectangle_pose.h"

namespace vgrasp::testing {
namespace {

// Coverage of one polygon over its bounding box of pixels.
struct CoverageTile {
  int u0 = 0, v0 = 0, width = 0, height = 0;
  std::vector<float> coverage;  // row-major, width × height
};

// Signed-area accumulation. In shifted coordinates X = u + ½, Y = v + ½ pixel
// (u, v) is the cell [u, u+1) × [v, v+1). The winding number at a point is the
// signed count of edges crossing its scanline to its left, so a cell's covered
// area is the sum over edge pieces inside its row of ∫ (u + 1 − clamp(X(Y), u,
// u + 1)) dY: a piece lying inside cell k gives dY·(k + 1 − X̄) to cell k and
// the rest of dY to every cell right of it (X̄ its mean X: exact, X is linear
// along the piece). Storing those as differences, a prefix sum along each row
// gives every cell's area. Exact for the polyline; clipping to the image is
// exact too (a piece left of the image adds its whole dY to column 0).
class Accumulator {
 public:
  Accumulator(int image_w, int image_h, int u0, int v0, int w, int h)
      : W_(image_w), H_(image_h), u0_(u0), v0_(v0), w_(w), h_(h), acc_(static_cast<size_t>(w + 2) * h, 0.0) {}

  void AddSegment(Eigen::Vector2d a, Eigen::Vector2d b) {
    a += Eigen::Vector2d(0.5, 0.5), b += Eigen::Vector2d(0.5, 0.5);
    if (a.y() == b.y()) return;
    const double sign = b.y() > a.y() ? 1 : -1;
    const double y_lo = std::max({std::min(a.y(), b.y()), double(v0_)});
    const double y_hi = std::min({std::max(a.y(), b.y()), double(v0_ + h_), double(H_)});
    if (!(y_lo < y_hi)) return;
    const double dxdy = (b.x() - a.x()) / (b.y() - a.y());
    for (int r = static_cast<int>(std::floor(y_lo)); r < y_hi; ++r) {
      const double ya = std::max(y_lo, double(r)), yb = std::min(y_hi, double(r + 1));
      if (yb <= ya) continue;
      AddRowPiece(r, a.x() + (ya - a.y()) * dxdy, a.x() + (yb - a.y()) * dxdy, sign * (yb - ya));
    }
  }

  CoverageTile Finish(double orientation) const {
    CoverageTile t;
    t.u0 = u0_, t.v0 = v0_, t.width = w_, t.height = h_;
    t.coverage.resize(static_cast<size_t>(w_) * h_);
    for (int r = 0; r < h_; ++r) {
      double sum = 0;
      for (int k = 0; k < w_; ++k) {
        sum += acc_[static_cast<size_t>(r) * (w_ + 2) + k];
        t.coverage[static_cast<size_t>(r) * w_ + k] = static_cast<float>(std::clamp(orientation * sum, 0.0, 1.0));
      }
    }
    return t;
  }

 private:
  // Piece of an edge inside row r from X = xa to X = xb carrying signed height dy;
  // split where it crosses cell boundaries (dy shared in proportion to X length).
  void AddRowPiece(int r, double xa, double xb, double dy) {
    const double lo = std::min(xa, xb), hi = std::max(xa, xb), span = hi - lo;
    if (span < 1e-12) return AddCell(r, 0.5 * (xa + xb), dy);
    double x = lo;
    if (x < 0) {  // the part left of the image, in one piece
      const double stop = std::min(hi, 0.0);
      AddCell(r, -1, dy * (stop - x) / span);
      x = stop;
    }
    const double end = std::min(hi, double(W_));
    while (x < end) {
      const double next = std::min(end, std::floor(x) + 1);
      AddCell(r, 0.5 * (x + next), dy * (next - x) / span);
      x = next;
    }
  }
  void AddCell(int r, double xm, double dy) {
    if (xm >= W_) return;
    double* row = &acc_[static_cast<size_t>(r - v0_) * (w_ + 2)];
    if (xm < 0) {
      row[0] += dy;
      return;
    }
    const int k = static_cast<int>(std::floor(xm));
    const int local = std::max(0, k - u0_);
    if (local >= w_ + 1) return;
    row[local] += dy * (k + 1 - xm);
    row[local + 1] += dy * (xm - k);
  }

  int W_, H_, u0_, v0_, w_, h_;
  std::vector<double> acc_;
};

double ShoelaceArea(const std::vector<Eigen::Vector2d>& p) {
  double a = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const Eigen::Vector2d& q = p[i];
    const Eigen::Vector2d& s = p[(i + 1) % p.size()];
    a += q.x() * s.y() - s.x() * q.y();
  }
  return 0.5 * a;
}

CoverageTile Coverage(const std::vector<Eigen::Vector2d>& poly, int W, int H) {
  double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
  for (const auto& p : poly) {
    umin = std::min(umin, p.x()), umax = std::max(umax, p.x());
    vmin = std::min(vmin, p.y()), vmax = std::max(vmax, p.y());
  }
  const int u0 = std::clamp(static_cast<int>(std::floor(umin + 0.5)), 0, W - 1);
  const int u1 = std::clamp(static_cast<int>(std::floor(umax + 0.5)), 0, W - 1);
  const int v0 = std::clamp(static_cast<int>(std::floor(vmin + 0.5)), 0, H - 1);
  const int v1 = std::clamp(static_cast<int>(std::floor(vmax + 0.5)), 0, H - 1);
  if (umax < -0.5 || vmax < -0.5 || umin >= W - 0.5 || vmin >= H - 0.5) return {};
  Accumulator acc(W, H, u0, v0, u1 - u0 + 1, v1 - v0 + 1);
  for (size_t i = 0; i < poly.size(); ++i) acc.AddSegment(poly[i], poly[(i + 1) % poly.size()]);
  // Positive shoelace area (v down) gives winding −1 inside: see Accumulator.
  return acc.Finish(ShoelaceArea(poly) > 0 ? -1.0 : 1.0);
}

void Subdivide(const CameraModel& cam, const Eigen::Vector3d& A, const Eigen::Vector3d& B, const Eigen::Vector2d& a,
               const Eigen::Vector2d& b, double tol, int depth, std::vector<Eigen::Vector2d>* out) {
  const Eigen::Vector3d M = 0.5 * (A + B);
  const auto m = cam.Project(M);
  VGRASP_CHECK(m.has_value());
  const Eigen::Vector2d chord = b - a;
  const double len = chord.norm();
  // Distance of the projected midpoint from the chord (the sagitta), and a
  // length cap so a curve cannot hide an inflection between two samples.
  const double off = len > 0 ? std::abs(chord.x() * (m->y() - a.y()) - chord.y() * (m->x() - a.x())) / len
                             : (*m - a).norm();
  if (depth < 30 && (off > tol || len > 8)) {
    Subdivide(cam, A, M, a, *m, tol, depth + 1, out);
    Subdivide(cam, M, B, *m, b, tol, depth + 1, out);
  } else {
    out->push_back(a);
  }
}

// A flat-shaded planar polygon of the scene, in the left camera's frame.
struct Layer {
  std::vector<Eigen::Vector3d> polygon;
  Eigen::Vector3d albedo_rgb;
  bool textured = false;  // the board: a smooth albedo modulation (image space)
};

std::vector<Eigen::Vector3d> RectPolygon(const Transform& T_left_rect, double x0, double x1, double y0, double y1,
                                         double z) {
  return {T_left_rect * Eigen::Vector3d(x0, y0, z), T_left_rect * Eigen::Vector3d(x1, y0, z),
          T_left_rect * Eigen::Vector3d(x1, y1, z), T_left_rect * Eigen::Vector3d(x0, y1, z)};
}

std::vector<Layer> SceneLayers(const IndependentScene& s) {
  const double w = s.width_mm, h = s.height_mm, m = std::min(w, h);
  const ImageConditions& c = s.conditions;
  std::vector<Layer> layers;
  // The board 2 mm behind the mark (rect z points away from the camera).
  layers.push_back({RectPolygon(s.T_left_rect, -0.85 * w, 0.85 * w, -0.85 * h, 0.85 * h, 2.0), {0.70, 0.70, 0.65}, true});
  layers.push_back({RectPolygon(s.T_left_rect, -w / 2, w / 2, -h / 2, h / 2, 0.0), {0.78, 0.11, 0.09}, false});
  if (c.second_red_object) {
    Layer disc{{}, {0.78, 0.11, 0.09}, false};
    const Eigen::Vector3d centre(0, h / 2 + 0.45 * m, -0.5);
    for (int k = 0; k < 256; ++k) {
      const double a = 2 * M_PI * k / 256;
      disc.polygon.push_back(s.T_left_rect * (centre + 0.3 * m * Eigen::Vector3d(std::cos(a), std::sin(a), 0)));
    }
    layers.push_back(disc);
  }
  if (c.occluded_side_fraction > 0) {
    const double f = c.occluded_side_fraction;
    layers.push_back({RectPolygon(s.T_left_rect, -f * w / 2, f * w / 2, -h / 2 - 0.12 * h, -h / 2 + 0.12 * h, -1.0),
                      {0.45, 0.45, 0.45}, false});
  }
  return layers;
}

// Light from the upper left, in front of the mark (left-camera frame, y down).
const Eigen::Vector3d kToLight = Eigen::Vector3d(-0.35, -0.5, -1.0).normalized();
constexpr double kAmbient = 0.4, kDiffuse = 0.6;

double FlatShade(const std::vector<Eigen::Vector3d>& poly) {
  Eigen::Vector3d n = (poly[1] - poly[0]).cross(poly[2] - poly[0]).normalized();
  if (n.dot(poly[0]) > 0) n = -n;  // the face towards the camera
  return kAmbient + kDiffuse * std::max(0.0, n.dot(kToLight));
}

// Smooth albedo modulations in image space (not surface-attached: the edges, not
// the texture, are what the tests measure; the texture only gives the detector
// a non-flat background).
double WallTexture(int u, int v) { return 1 + 0.15 * std::sin(0.031 * u + 0.4) * std::cos(0.023 * v) + 0.05 * std::sin(0.17 * u - 0.11 * v); }
// The wall's texture for one image size, computed once (not thread-safe: tests and
// benchmarks render from one thread).
const cv::Mat& WallTextureImage(int W, int H) {
  static std::map<std::pair<int, int>, cv::Mat> cache;
  cv::Mat& m = cache[{W, H}];
  if (m.empty()) {
    m.create(H, W, CV_32F);
    for (int v = 0; v < H; ++v)
      for (int u = 0; u < W; ++u) m.at<float>(v, u) = static_cast<float>(WallTexture(u, v));
  }
  return m;
}
double BoardTexture(int u, int v) { return 1 + 0.06 * std::sin(0.21 * u + 0.13 * v) * std::cos(0.09 * v - 0.05 * u); }

}  // namespace

std::vector<float> PolygonCoverage(const std::vector<Eigen::Vector2d>& polygon, int width, int height) {
  std::vector<float> out(static_cast<size_t>(width) * height, 0.f);
  const CoverageTile t = Coverage(polygon, width, height);
  for (int r = 0; r < t.height; ++r)
    for (int k = 0; k < t.width; ++k)
      out[static_cast<size_t>(t.v0 + r) * width + t.u0 + k] = t.coverage[static_cast<size_t>(r) * t.width + k];
  return out;
}

std::vector<Eigen::Vector2d> ProjectedOutline(const CameraModel& camera, const std::vector<Eigen::Vector3d>& polygon,
                                              double tolerance_px) {
  std::vector<Eigen::Vector2d> out;
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector3d& A = polygon[i];
    const Eigen::Vector3d& B = polygon[(i + 1) % polygon.size()];
    const auto a = camera.Project(A), b = camera.Project(B);
    VGRASP_CHECK(a && b);
    Subdivide(camera, A, B, *a, *b, tolerance_px, 0, &out);
  }
  return out;
}

IndependentStereoSource::IndependentStereoSource(const StereoRig& rig) : rig_(rig) {}

IndependentStereoPair IndependentStereoSource::Render(const IndependentScene& scene) const {
  IndependentStereoPair p;
  p.left = RenderView(rig_.left(), Transform::Identity(), scene, scene.seed);
  p.right = RenderView(rig_.right(), rig_.T_right_left(), scene, scene.seed + 1);
  return p;
}

IndependentView IndependentStereoSource::RenderView(const CameraModel& camera, const Transform& T_cam_left,
                                                    const IndependentScene& scene, unsigned seed) const {
  const int W = camera.width(), H = camera.height();
  const ImageConditions& c = scene.conditions;
  const Eigen::Vector3d gain = 255.0 * c.lighting * c.cast_rgb;
  // Linear radiance (BGR float), the wall first (shade 0.8).
  const cv::Mat& wall_texture = WallTextureImage(W, H);
  cv::Mat img(H, W, CV_32FC3);
  const Eigen::Vector3d wall = 0.8 * gain.cwiseProduct(Eigen::Vector3d(0.50, 0.50, 0.46));
  const cv::Vec3f wall_bgr(static_cast<float>(wall(2)), static_cast<float>(wall(1)), static_cast<float>(wall(0)));
  for (int v = 0; v < H; ++v) {
    auto* row = img.ptr<cv::Vec3f>(v);
    const float* t = wall_texture.ptr<float>(v);
    for (int u = 0; u < W; ++u) row[u] = wall_bgr * t[u];
  }
  // Painter's order; a pixel crossed by two outlines is blended twice (exact
  // unless two edges share a pixel: only where the occluder crosses a side).
  for (const Layer& layer : SceneLayers(scene)) {
    std::vector<Eigen::Vector3d> in_cam;
    for (const auto& X : layer.polygon) in_cam.push_back(T_cam_left * X);
    const CoverageTile t = Coverage(ProjectedOutline(camera, in_cam), W, H);
    const Eigen::Vector3d radiance = FlatShade(layer.polygon) * gain.cwiseProduct(layer.albedo_rgb);
    for (int r = 0; r < t.height; ++r) {
      auto* row = img.ptr<cv::Vec3f>(t.v0 + r) + t.u0;
      for (int k = 0; k < t.width; ++k) {
        const float a = t.coverage[static_cast<size_t>(r) * t.width + k];
        if (a <= 0) continue;
        const double tex = layer.textured ? BoardTexture(t.u0 + k, t.v0 + r) : 1.0;
        for (int ch = 0; ch < 3; ++ch)
          row[k][2 - ch] = static_cast<float>((1 - a) * row[k][2 - ch] + a * tex * radiance(ch));
      }
    }
  }
  if (c.motion_blur_px > 0) {  // the mean of the image shifted along +u over the exposure
    const int n = static_cast<int>(std::ceil(4 * c.motion_blur_px)) + 1;
    cv::Mat sum = cv::Mat::zeros(H, W, CV_32FC3), shifted;
    for (int i = 0; i < n; ++i) {
      const double s = c.motion_blur_px * (i / double(n - 1) - 0.5);
      const cv::Matx23d M(1, 0, s, 0, 1, 0);
      cv::warpAffine(img, shifted, M, img.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
      sum += shifted;
    }
    img = sum / n;
  }
  if (c.noise_sigma > 0) {
    cv::Mat noise(H, W, CV_32FC3);
    cv::RNG rng(0x9e3779b97f4a7c15ull ^ seed);
    rng.fill(noise, cv::RNG::NORMAL, 0, c.noise_sigma);
    img += noise;
  }
  IndependentView view;
  view.image = Image(W, H, 3);
  cv::Mat out(H, W, CV_8UC3, view.image.data());
  img.convertTo(out, CV_8UC3);  // rounds and saturates
  view.T_cam_rect = T_cam_left * scene.T_left_rect;
  const auto model = RectangleCorners(scene.width_mm, scene.height_mm);
  for (int i = 0; i < 4; ++i) view.corners_px[i] = *camera.Project(view.T_cam_rect * model[i]);
  return view;
}

}  // namespace vgrasp::testing
