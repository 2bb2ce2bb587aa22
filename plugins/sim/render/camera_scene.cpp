// PrepareScene: primitives in the camera frame with their screen footprints.
#include "render/camera_scene.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

namespace vgrasp::sim::render {
namespace {

// Conservative screen footprint of a primitive: the faces of a convex solid that
// contains it, each clipped at z = near and projected to z = 1. The union of the
// projected points spans the footprint's convex hull (the central projection of
// a convex set in front of the camera is convex).
void ClipProject(const Eigen::Vector3d* poly, int n, std::vector<Eigen::Vector2d>& out) {
  const double near = kNear;
  auto put = [&](const Eigen::Vector3d& a) { out.emplace_back(a.x() / a.z(), a.y() / a.z()); };
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d& a = poly[i];
    const Eigen::Vector3d& b = poly[(i + 1) % n];
    if (a.z() >= near) put(a);
    if ((a.z() >= near) != (b.z() >= near)) {
      const double s = (near - a.z()) / (b.z() - a.z());
      Eigen::Vector3d c = a + s * (b - a);
      c.z() = near;
      put(c);
    }
  }
}

double Cross2(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Footprint -> bounds (with a float rounding margin) and, when it has few enough
// vertices, the counter-clockwise convex hull for the per-tile separating-axis test.
bool SetFootprint(std::vector<Eigen::Vector2d>& pts, CameraPrimitive& p) {
  if (pts.empty()) return false;
  float b[4] = {kInf, -kInf, kInf, -kInf};
  for (const auto& a : pts) {
    const float x = static_cast<float>(a.x()), y = static_cast<float>(a.y());
    b[0] = std::min(b[0], x);
    b[1] = std::max(b[1], x);
    b[2] = std::min(b[2], y);
    b[3] = std::max(b[3], y);
  }
  const float m = 1e-5f;
  p.bounds[0] = b[0] - m - 1e-6f * std::fabs(b[0]);
  p.bounds[1] = b[1] + m + 1e-6f * std::fabs(b[1]);
  p.bounds[2] = b[2] - m - 1e-6f * std::fabs(b[2]);
  p.bounds[3] = b[3] + m + 1e-6f * std::fabs(b[3]);
  // Andrew's monotone chain.
  std::sort(pts.begin(), pts.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& c) {
    return a.x() < c.x() || (a.x() == c.x() && a.y() < c.y());
  });
  std::vector<Eigen::Vector2d> h(2 * pts.size());
  int k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && Cross2(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (int i = static_cast<int>(pts.size()) - 2, lo = k + 1; i >= 0; --i) {
    while (k >= lo && Cross2(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  const int nh = k - 1;  // last point repeats the first
  p.n_edges = 0;
  if (nh < 2 || nh > CameraPrimitive::kMaxEdges) return true;  // bounds only
  for (int i = 0; i < nh; ++i) {
    const Eigen::Vector2d& a = h[i];
    const Eigen::Vector2d& c = h[(i + 1) % nh];
    // Outward normal of a counter-clockwise edge; the footprint satisfies n·q <= d.
    Eigen::Vector2d nrm(c.y() - a.y(), a.x() - c.x());
    const double len = nrm.norm();
    if (!(len > 0)) continue;
    nrm /= len;
    float* e = &p.edges[3 * p.n_edges++];
    e[0] = static_cast<float>(nrm.x());
    e[1] = static_cast<float>(nrm.y());
    // Margin (normalised units, ~0.1 px): float rounding of the ray tests.
    e[2] = static_cast<float>(nrm.dot(a) + 2e-4 + 1e-5 * a.norm());
  }
  return true;
}

// Regular octagon circumscribing the unit circle (edges tangent to it).
struct Octagon {
  Eigen::Vector2d v[8];
  Octagon() {
    for (int k = 0; k < 8; ++k) {
      const double a = (k + 0.5) * M_PI / 4, r = 1.0 / std::cos(M_PI / 8) * (1 + 1e-9);
      v[k] = Eigen::Vector2d(r * std::cos(a), r * std::sin(a));
    }
  }
};

// The faces of a convex solid containing primitive `s` (shape frame mapped to
// the camera by T_cam_shape), clipped and projected into `foot`; *zmin is
// lowered to the nearest depth of the solid's vertices.
void Footprint(const Primitive& s, const Transform& T_cam_shape, std::vector<Eigen::Vector2d>& foot,
               double* zmin) {
  static const Octagon octagon;
  const Eigen::Vector2d* oct = octagon.v;
  auto zmin_of = [&](const Eigen::Vector3d* q, int n) {
    for (int k = 0; k < n; ++k) *zmin = std::min(*zmin, q[k].z());
  };
  auto P = [&](double x, double y, double z) { return Eigen::Vector3d(T_cam_shape * Eigen::Vector3d(x, y, z)); };
  switch (s.kind) {
    case ShapeKind::kRect: {
      const Eigen::Vector3d q[4] = {P(-s.half_x, -s.half_y, 0), P(s.half_x, -s.half_y, 0),
                                    P(s.half_x, s.half_y, 0), P(-s.half_x, s.half_y, 0)};
      ClipProject(q, 4, foot);
      zmin_of(q, 4);
      break;
    }
    case ShapeKind::kDisc: {
      Eigen::Vector3d q[8];
      for (int k = 0; k < 8; ++k) q[k] = P(s.radius * oct[k].x(), s.radius * oct[k].y(), 0);
      ClipProject(q, 8, foot);
      zmin_of(q, 8);
      break;
    }
    case ShapeKind::kCylinder: {
      // Octagonal prism around the cylinder: two caps and eight sides.
      Eigen::Vector3d lo[8], hi[8];
      for (int k = 0; k < 8; ++k) {
        lo[k] = P(s.radius * oct[k].x(), s.radius * oct[k].y(), 0);
        hi[k] = P(s.radius * oct[k].x(), s.radius * oct[k].y(), s.length);
      }
      ClipProject(lo, 8, foot);
      zmin_of(lo, 8);
      zmin_of(hi, 8);
      ClipProject(hi, 8, foot);
      for (int k = 0; k < 8; ++k) {
        const Eigen::Vector3d q[4] = {lo[k], lo[(k + 1) % 8], hi[(k + 1) % 8], hi[k]};
        ClipProject(q, 4, foot);
      }
      break;
    }
    case ShapeKind::kSphere: {
      // The bounding cube's six faces.
      const double rr = s.radius;
      const Eigen::Vector3d faces[6][4] = {
          {P(-rr, -rr, -rr), P(rr, -rr, -rr), P(rr, rr, -rr), P(-rr, rr, -rr)},
          {P(-rr, -rr, rr), P(rr, -rr, rr), P(rr, rr, rr), P(-rr, rr, rr)},
          {P(-rr, -rr, -rr), P(rr, -rr, -rr), P(rr, -rr, rr), P(-rr, -rr, rr)},
          {P(-rr, rr, -rr), P(rr, rr, -rr), P(rr, rr, rr), P(-rr, rr, rr)},
          {P(-rr, -rr, -rr), P(-rr, rr, -rr), P(-rr, rr, rr), P(-rr, -rr, rr)},
          {P(rr, -rr, -rr), P(rr, rr, -rr), P(rr, rr, rr), P(rr, -rr, rr)}};
      for (const auto& f : faces) ClipProject(f, 4, foot), zmin_of(f, 4);
      break;
    }
  }
}

// Axes, origin and sizes of `s` in the camera frame, in floats.
CameraPrimitive InCamera(const Primitive& s, int index, const Eigen::Matrix3d& R, const Eigen::Vector3d& o) {
  CameraPrimitive p;
  p.kind = s.kind;
  p.index = index;
  p.material = &s.material;
  for (int k = 0; k < 3; ++k) {
    p.o[k] = static_cast<float>(o[k]);
    p.ex[k] = static_cast<float>(R(k, 0));
    p.ey[k] = static_cast<float>(R(k, 1));
    p.ez[k] = static_cast<float>(R(k, 2));
  }
  p.ex_o = static_cast<float>(R.col(0).dot(o));
  p.ey_o = static_cast<float>(R.col(1).dot(o));
  p.ez_o = static_cast<float>(R.col(2).dot(o));
  p.hx = static_cast<float>(s.half_x);
  p.hy = static_cast<float>(s.half_y);
  p.r = static_cast<float>(s.radius);
  p.len = static_cast<float>(s.length);
  return p;
}

}  // namespace

std::vector<CameraPrimitive> PrepareScene(const Scene& scene, const Transform& T_world_cam) {
  const Transform T_cam_world = T_world_cam.inverse();
  std::vector<CameraPrimitive> out;
  out.reserve(scene.primitives().size());
  const auto& prims = scene.primitives();
  std::vector<Eigen::Vector2d> foot;
  for (size_t i = 0; i < prims.size(); ++i) {
    const Primitive& s = prims[i];
    if (!s.visible) continue;
    const Transform T_cam_shape = T_cam_world * s.T_world_shape;
    const Eigen::Matrix3d R = T_cam_shape.linear();
    const Eigen::Vector3d o = T_cam_shape.translation();
    // Back-face culling: the camera (origin) is behind a one-sided face.
    if (s.one_sided && (s.kind == ShapeKind::kRect || s.kind == ShapeKind::kDisc) && R.col(2).dot(o) >= 0)
      continue;
    CameraPrimitive p = InCamera(s, static_cast<int>(i), R, o);
    foot.clear();
    double zmin = std::numeric_limits<double>::infinity();
    Footprint(s, T_cam_shape, foot, &zmin);
    if (!SetFootprint(foot, p)) continue;
    // Vertices of a convex solid containing the primitive: no point is nearer.
    p.zmin = static_cast<float>(zmin - 1e-3 - 1e-6 * std::fabs(zmin));
    out.push_back(p);
  }
  return out;
}

}  // namespace vgrasp::sim::render
