// Software renderer: see renderer.h for the pipeline and docs/algorithms.md
// ("Simulator rendering") for the choices.
#include "renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <limits>
#include <random>
#include <atomic>
#include <mutex>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "vgrasp/error.h"

namespace vgrasp::sim {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNear = 1.0f;  // mm: hits closer than this are ignored
constexpr int kNoRegion = -1;

// ---------------------------------------------------------------- scene prep

// A primitive expressed in the camera frame, in floats, ready for ray tests.
struct Prep {
  ShapeKind kind;
  int index;
  const Material* material;
  float o[3];              // shape origin in camera
  float ex[3], ey[3], ez[3];
  float ex_o, ey_o, ez_o;  // axis · origin
  float hx, hy, r, len;
  float bounds[4];         // normalised xmin, xmax, ymin, ymax
  float zmin = 0;          // lower bound of the depth of any of its points (camera z, mm)
  // Footprint's convex hull as half-planes n·q <= d (n_edges = 0: bounds only).
  static constexpr int kMaxEdges = 24;
  int n_edges = 0;
  float edges[3 * kMaxEdges];
};

inline float Dot3(const float* a, float x, float y) { return a[0] * x + a[1] * y + a[2]; }

// Hit distance along the ray (x, y, 1) (t in units of z, i.e. the hit's depth), or +inf.
inline float HitRect(const Prep& p, float x, float y) {
  const float den = Dot3(p.ez, x, y);
  const float t = p.ez_o / den;
  const float s = t * Dot3(p.ex, x, y) - p.ex_o;
  const float w = t * Dot3(p.ey, x, y) - p.ey_o;
  const bool hit = (t > kNear) & (std::fabs(s) <= p.hx) & (std::fabs(w) <= p.hy);
  return hit ? t : kInf;
}

inline float HitDisc(const Prep& p, float x, float y) {
  const float den = Dot3(p.ez, x, y);
  const float t = p.ez_o / den;
  const float s = t * Dot3(p.ex, x, y) - p.ex_o;
  const float w = t * Dot3(p.ey, x, y) - p.ey_o;
  const bool hit = (t > kNear) & (s * s + w * w <= p.r * p.r);
  return hit ? t : kInf;
}

// Cylinder: origin O and direction D in the cylinder's frame; side surface only.
inline float HitCylinder(const Prep& p, float x, float y, bool* inside = nullptr) {
  const float Ox = -p.ex_o, Oy = -p.ey_o, Oz = -p.ez_o;
  const float Dx = Dot3(p.ex, x, y), Dy = Dot3(p.ey, x, y), Dz = Dot3(p.ez, x, y);
  const float A = Dx * Dx + Dy * Dy;
  if (A < 1e-12f) return kInf;
  const float B = 2 * (Ox * Dx + Oy * Dy);
  const float C = Ox * Ox + Oy * Oy - p.r * p.r;
  const float disc = B * B - 4 * A * C;
  if (disc < 0) return kInf;
  const float sq = std::sqrt(disc);
  const float t1 = (-B - sq) / (2 * A);
  const float h1 = Oz + t1 * Dz;
  if (t1 > kNear && h1 >= 0 && h1 <= p.len) {
    if (inside) *inside = false;
    return t1;
  }
  const float t2 = (-B + sq) / (2 * A);
  const float h2 = Oz + t2 * Dz;
  if (t2 > kNear && h2 >= 0 && h2 <= p.len) {
    if (inside) *inside = true;
    return t2;
  }
  return kInf;
}

inline float HitSphere(const Prep& p, float x, float y) {
  // |t r - c|² = R², r = (x, y, 1).
  const float A = x * x + y * y + 1;
  const float B = -2 * (x * p.o[0] + y * p.o[1] + p.o[2]);
  const float C = p.o[0] * p.o[0] + p.o[1] * p.o[1] + p.o[2] * p.o[2] - p.r * p.r;
  const float disc = B * B - 4 * A * C;
  if (disc < 0) return kInf;
  const float t = (-B - std::sqrt(disc)) / (2 * A);
  return t > kNear ? t : kInf;
}

inline float Hit(const Prep& p, float x, float y) {
  switch (p.kind) {
    case ShapeKind::kRect: return HitRect(p, x, y);
    case ShapeKind::kDisc: return HitDisc(p, x, y);
    case ShapeKind::kCylinder: return HitCylinder(p, x, y);
    case ShapeKind::kSphere: return HitSphere(p, x, y);
  }
  return kInf;
}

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
bool SetFootprint(std::vector<Eigen::Vector2d>& pts, Prep& p) {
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
  if (nh < 2 || nh > Prep::kMaxEdges) return true;  // bounds only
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

// Can any ray of the tile (normalised box tb) meet the footprint? Conservative.
inline bool Overlaps(const Prep& p, const float* tb) {
  const float* b = p.bounds;
  if (b[1] < tb[0] || b[0] > tb[1] || b[3] < tb[2] || b[2] > tb[3]) return false;
  for (int i = 0; i < p.n_edges; ++i) {
    const float* e = &p.edges[3 * i];
    // The box corner that minimises n·q.
    const float qx = e[0] > 0 ? tb[0] : tb[1], qy = e[1] > 0 ? tb[2] : tb[3];
    if (e[0] * qx + e[1] * qy > e[2]) return false;
  }
  return true;
}

std::vector<Prep> PrepareScene(const Scene& scene, const Transform& T_world_cam) {
  const Transform T_cam_world = T_world_cam.inverse();
  std::vector<Prep> out;
  out.reserve(scene.primitives().size());
  const auto& prims = scene.primitives();
  std::vector<Eigen::Vector2d> foot;
  // Regular octagon circumscribing the unit circle (edges tangent to it).
  Eigen::Vector2d oct[8];
  for (int k = 0; k < 8; ++k) {
    const double a = (k + 0.5) * M_PI / 4, r = 1.0 / std::cos(M_PI / 8) * (1 + 1e-9);
    oct[k] = Eigen::Vector2d(r * std::cos(a), r * std::sin(a));
  }
  for (size_t i = 0; i < prims.size(); ++i) {
    const Primitive& s = prims[i];
    if (!s.visible) continue;
    const Transform T_cam_shape = T_cam_world * s.T_world_shape;
    const Eigen::Matrix3d R = T_cam_shape.linear();
    const Eigen::Vector3d o = T_cam_shape.translation();
    // Back-face culling: the camera (origin) is behind a one-sided face.
    if (s.one_sided && (s.kind == ShapeKind::kRect || s.kind == ShapeKind::kDisc) && R.col(2).dot(o) >= 0)
      continue;
    Prep p;
    p.kind = s.kind;
    p.index = static_cast<int>(i);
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
    foot.clear();
    double zmin = std::numeric_limits<double>::infinity();
    auto zmin_of = [&](const Eigen::Vector3d* q, int n) {
      for (int k = 0; k < n; ++k) zmin = std::min(zmin, q[k].z());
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
    if (!SetFootprint(foot, p)) continue;
    // Vertices of a convex solid containing the primitive: no point is nearer.
    p.zmin = static_cast<float>(zmin - 1e-3 - 1e-6 * std::fabs(zmin));
    out.push_back(p);
  }
  return out;
}

// ---------------------------------------------------------------- textures, noise

// Tileable value noise in [-1, 1], 1024 x 1024 texels with 64 texels per lattice
// cell (so nearest-texel lookup is smooth), two octaves; fixed, independent of the seed.
constexpr int kNoiseN = 512, kNoisePerCell = 32;
static_assert(kNoiseN == 1 << 9, "the vector noise lookup shifts rows by 9");
// Stored as bytes (256 KB, cache-resident): value = (byte - 127.5) / 127.5.
const std::vector<uint8_t>& NoiseTexture() {
  static const std::vector<uint8_t> tex = [] {
    constexpr int G = kNoiseN / kNoisePerCell;  // lattice cells per side
    std::mt19937_64 rng(20070101);
    std::vector<float> lattice(G * G);
    for (auto& v : lattice) v = static_cast<float>((rng() >> 11) * (1.0 / 9007199254740992.0)) * 2 - 1;
    auto octave = [&](int x, int y, int per_cell) {
      const float fx = x / float(per_cell), fy = y / float(per_cell);
      const int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy);
      const float ax = fx - x0, ay = fy - y0;
      const float sx = ax * ax * (3 - 2 * ax), sy = ay * ay * (3 - 2 * ay);
      auto L = [&](int i, int j) { return lattice[(j % G) * G + (i % G)]; };
      return (1 - sy) * ((1 - sx) * L(x0, y0) + sx * L(x0 + 1, y0)) +
             sy * ((1 - sx) * L(x0, y0 + 1) + sx * L(x0 + 1, y0 + 1));
    };
    std::vector<uint8_t> t(kNoiseN * kNoiseN);
    for (int y = 0; y < kNoiseN; ++y)
      for (int x = 0; x < kNoiseN; ++x) {
        const float v = 0.7f * octave(x, y, kNoisePerCell) +
                        0.3f * octave((x * 5) % kNoiseN, (y * 5) % kNoiseN, kNoisePerCell);
        t[y * kNoiseN + x] = static_cast<uint8_t>(std::lround(std::clamp(v, -1.f, 1.f) * 127.5f + 127.5f));
      }
    return t;
  }();
  return tex;
}

// floor() without a libm call (x86-64 baseline has no SSE4.1 round instruction).
inline int FastFloor(float x) {
  const int i = static_cast<int>(x);
  return i - (x < static_cast<float>(i));
}

inline float NoiseAt(const uint8_t* tex, float u_mm, float v_mm, float cell_mm) {
  const float scale = kNoisePerCell / cell_mm;
  const int i = FastFloor(u_mm * scale) & (kNoiseN - 1);
  const int j = FastFloor(v_mm * scale) & (kNoiseN - 1);
  return tex[j * kNoiseN + i] * (1.f / 127.5f) - 1.f;
}

// Standard normal samples (Box–Muller on mt19937_64, whose output is specified).
const std::vector<float>& GaussianTable() {
  static const std::vector<float> table = [] {
    constexpr size_t N = 1u << 21;  // > one 768x576x3 frame
    std::vector<float> t(N);
    std::mt19937_64 rng(0x5EED5EEDull);
    auto uniform = [&] { return ((rng() >> 11) + 0.5) * (1.0 / 9007199254740992.0); };
    for (size_t i = 0; i < N; i += 2) {
      const double r = std::sqrt(-2 * std::log(uniform())), a = 2 * M_PI * uniform();
      t[i] = static_cast<float>(r * std::cos(a));
      t[i + 1] = static_cast<float>(r * std::sin(a));
    }
    return t;
  }();
  return table;
}

uint64_t SplitMix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// ---------------------------------------------------------------- shading

struct ShadeResult {
  float rgb[3];
  int region;
};

inline ShadeResult Shade(const Prep& p, float x, float y, float t, const float* light_cam,
                         const Light& light, const Eigen::Vector3f& background) {
  ShadeResult out;
  if (!(t < kInf)) {
    out.rgb[0] = background[0];
    out.rgb[1] = background[1];
    out.rgb[2] = background[2];
    out.region = kNoRegion;
    return out;
  }
  const float P[3] = {t * x, t * y, t};
  float n[3] = {0, 0, -1};
  float u = 0, v = 0;  // texture coordinates (mm)
  switch (p.kind) {
    case ShapeKind::kRect:
    case ShapeKind::kDisc: {
      n[0] = p.ez[0], n[1] = p.ez[1], n[2] = p.ez[2];
      const float s = t * Dot3(p.ex, x, y) - p.ex_o;
      const float w = t * Dot3(p.ey, x, y) - p.ey_o;
      u = p.kind == ShapeKind::kRect ? s + p.hx : s;
      v = p.kind == ShapeKind::kRect ? w + p.hy : w;
      break;
    }
    case ShapeKind::kCylinder: {
      const float Lx = t * Dot3(p.ex, x, y) - p.ex_o, Ly = t * Dot3(p.ey, x, y) - p.ey_o;
      const float Lz = t * Dot3(p.ez, x, y) - p.ez_o;
      for (int k = 0; k < 3; ++k) n[k] = (p.ex[k] * Lx + p.ey[k] * Ly) / p.r;
      u = p.material->texture == TextureKind::kSolid ? 0.f : std::atan2(Ly, Lx) * p.r;
      v = Lz;
      break;
    }
    case ShapeKind::kSphere: {
      for (int k = 0; k < 3; ++k) n[k] = (P[k] - p.o[k]) / p.r;
      u = P[0] - p.o[0];
      v = P[1] - p.o[1];
      break;
    }
  }
  // Face the camera (two-sided surfaces; the inside of a tube).
  if (n[0] * x + n[1] * y + n[2] > 0) n[0] = -n[0], n[1] = -n[1], n[2] = -n[2];
  const float lambert = std::max(0.f, n[0] * light_cam[0] + n[1] * light_cam[1] + n[2] * light_cam[2]);
  const Material& m = *p.material;
  const float shade = static_cast<float>(light.ambient) + static_cast<float>(light.diffuse) * lambert;
  out.region = p.index * 2;
  const float* albedo = m.albedo.data();
  float mod = 1.f;
  if (m.texture == TextureKind::kChecker) {
    const int i = FastFloor(u / m.cell_mm);
    const int j = FastFloor(v / m.cell_mm);
    if ((i + j) & 1) {
      albedo = m.albedo2.data();
      out.region += 1;
    }
  } else if (m.texture == TextureKind::kNoise) {
    const float n = NoiseAt(NoiseTexture().data(), u, v, m.cell_mm);
    mod = 1.f + m.noise_amplitude * n;
  }
  for (int k = 0; k < 3; ++k) out.rgb[k] = albedo[k] * mod * shade + m.emission;
  return out;
}

// Rect or disc against NS sub-sample rays: nearest-hit update with HitRect()'s /
// HitDisc()'s tests, a strictly nearer hit wins (the first candidate on ties);
// a fixed count so the loop vectorises.
template <int NS>
inline void HitPlanarSamples(const Prep& q, int c, const float* __restrict xs, const float* __restrict ys,
                             float* __restrict sd, int* __restrict sw) {
  const float ex0 = q.ex[0], ex1 = q.ex[1], ex2 = q.ex[2];
  const float ey0 = q.ey[0], ey1 = q.ey[1], ey2 = q.ey[2];
  const float ez0 = q.ez[0], ez1 = q.ez[1], ez2 = q.ez[2];
  const float ex_o = q.ex_o, ey_o = q.ey_o, ez_o = q.ez_o, hx = q.hx, hy = q.hy, r2 = q.r * q.r;
  if (q.kind == ShapeKind::kRect) {
    for (int k = 0; k < NS; ++k) {
      const float x = xs[k], y = ys[k];
      const float t = ez_o / (ez0 * x + ez1 * y + ez2);
      const float su = t * (ex0 * x + ex1 * y + ex2) - ex_o;
      const float sv = t * (ey0 * x + ey1 * y + ey2) - ey_o;
      const bool closer = (t > kNear) & (std::fabs(su) <= hx) & (std::fabs(sv) <= hy) & (t < sd[k]);
      sd[k] = closer ? t : sd[k];
      sw[k] = closer ? c : sw[k];
    }
  } else {
    for (int k = 0; k < NS; ++k) {
      const float x = xs[k], y = ys[k];
      const float t = ez_o / (ez0 * x + ez1 * y + ez2);
      const float su = t * (ex0 * x + ex1 * y + ex2) - ex_o;
      const float sv = t * (ey0 * x + ey1 * y + ey2) - ey_o;
      const bool closer = (t > kNear) & (su * su + sv * sv <= r2) & (t < sd[k]);
      sd[k] = closer ? t : sd[k];
      sw[k] = closer ? c : sw[k];
    }
  }
}

#if defined(__SSE2__)
// HitCylinder() for four sub-sample rays with the nearest-hit update: the same
// IEEE operations in the same order, lanes selected instead of branches, so
// bit-identical to the scalar Hit() loop.
inline void HitCylinderSamples4(const Prep& q, int c, const float* xs, const float* ys, float* sd, int* sw) {
  const __m128 x = _mm_loadu_ps(xs), y = _mm_loadu_ps(ys);
  auto dot = [&](const float* a) {
    return _mm_add_ps(_mm_add_ps(_mm_mul_ps(_mm_set1_ps(a[0]), x), _mm_mul_ps(_mm_set1_ps(a[1]), y)),
                      _mm_set1_ps(a[2]));
  };
  const float Ox = -q.ex_o, Oy = -q.ey_o, Oz = -q.ez_o;
  const __m128 Dx = dot(q.ex), Dy = dot(q.ey), Dz = dot(q.ez);
  const __m128 A = _mm_add_ps(_mm_mul_ps(Dx, Dx), _mm_mul_ps(Dy, Dy));
  const __m128 B = _mm_mul_ps(_mm_set1_ps(2.f), _mm_add_ps(_mm_mul_ps(_mm_set1_ps(Ox), Dx), _mm_mul_ps(_mm_set1_ps(Oy), Dy)));
  const __m128 C = _mm_set1_ps(Ox * Ox + Oy * Oy - q.r * q.r);
  const __m128 disc = _mm_sub_ps(_mm_mul_ps(B, B), _mm_mul_ps(_mm_mul_ps(_mm_set1_ps(4.f), A), C));
  // !(A < 1e-12) and !(disc < 0): NaNs go on, as in the scalar code.
  const __m128 ok = _mm_and_ps(_mm_cmpnlt_ps(A, _mm_set1_ps(1e-12f)), _mm_cmpnlt_ps(disc, _mm_setzero_ps()));
  if (_mm_movemask_ps(ok) == 0) return;
  auto sel = [](__m128 m, __m128 a, __m128 b) { return _mm_or_ps(_mm_and_ps(m, a), _mm_andnot_ps(m, b)); };
  const __m128 sq = _mm_sqrt_ps(_mm_and_ps(ok, disc));
  const __m128 twoA = sel(ok, _mm_mul_ps(_mm_set1_ps(2.f), A), _mm_set1_ps(1.f));
  const __m128 nB = _mm_xor_ps(B, _mm_set1_ps(-0.f));
  const __m128 t1 = _mm_div_ps(_mm_sub_ps(nB, sq), twoA), t2 = _mm_div_ps(_mm_add_ps(nB, sq), twoA);
  const __m128 vOz = _mm_set1_ps(Oz), vlen = _mm_set1_ps(q.len), vnear = _mm_set1_ps(kNear), z = _mm_setzero_ps();
  const __m128 h1 = _mm_add_ps(vOz, _mm_mul_ps(t1, Dz)), h2 = _mm_add_ps(vOz, _mm_mul_ps(t2, Dz));
  const __m128 v1 = _mm_and_ps(_mm_and_ps(ok, _mm_cmpgt_ps(t1, vnear)), _mm_and_ps(_mm_cmpge_ps(h1, z), _mm_cmple_ps(h1, vlen)));
  const __m128 v2 = _mm_and_ps(_mm_and_ps(ok, _mm_cmpgt_ps(t2, vnear)), _mm_and_ps(_mm_cmpge_ps(h2, z), _mm_cmple_ps(h2, vlen)));
  const __m128 t = sel(v1, t1, sel(v2, t2, _mm_set1_ps(kInf)));
  const __m128 dold = _mm_loadu_ps(sd);
  const __m128 closer = _mm_cmplt_ps(t, dold);
  _mm_storeu_ps(sd, sel(closer, t, dold));
  const __m128i cm = _mm_castps_si128(closer);
  const __m128i wold = _mm_loadu_si128(reinterpret_cast<const __m128i*>(sw));
  _mm_storeu_si128(reinterpret_cast<__m128i*>(sw),
                   _mm_or_si128(_mm_and_si128(cm, _mm_set1_epi32(c)), _mm_andnot_si128(cm, wold)));
}
#endif

// Per-thread scratch buffers, reused between frames (no allocations, no page
// faults per frame), reached through one thread-local lookup per frame.
struct Scratch {
  std::vector<int, NoInitAllocator<int>> region;  // no memset: every pixel of R is written
  std::vector<std::vector<int>> tile_cands;
  std::vector<uint8_t> tile_uniform;
  std::vector<float> noise_lut, noise_lut_aa;
  std::vector<uint8_t> edge;  // all 0 between frames (cleared through edge_list)
  std::vector<uint32_t> edge_list;
  std::vector<float> depth;
  std::vector<int> who;
  RayVector rgb, blur_one;  // float buffers without memset, huge pages
};

Scratch& ThreadScratch() {
  thread_local Scratch scratch;
  return scratch;
}

// Tile-level occlusion: a rect or disc that every ray of the tile (normalised
// box tb: the four corner rays hit it, and it is convex) meets no deeper than
// zc hides every candidate whose nearest possible point is deeper than zc. Those
// can never be the nearest hit (nor tie with it) at any ray or sub-sample of the
// tile, so dropping them changes no pixel.
void CullOccluded(const std::vector<Prep>& preps, const float* tb, std::vector<int>& cand) {
  float zocc = kInf;
  for (int c : cand) {
    const Prep& p = preps[c];
    if (p.kind != ShapeKind::kRect && p.kind != ShapeKind::kDisc) continue;
    float zc = 0;
    for (int k = 0; k < 4 && zc < kInf; ++k) {
      const float x = tb[k & 1], y = tb[2 + (k >> 1)];
      zc = std::max(zc, p.kind == ShapeKind::kRect ? HitRect(p, x, y) : HitDisc(p, x, y));
    }
    zocc = std::min(zocc, zc);
  }
  if (!(zocc < kInf)) return;
  // Margin for float rounding of the per-ray depths (1/t is affine over the box).
  const float lim = zocc * 1.001f + 0.5f;
  size_t k = 0;
  for (int c : cand) {
    const Prep& p = preps[c];
    float zlo = p.zmin;
    if (p.kind == ShapeKind::kRect || p.kind == ShapeKind::kDisc) {
      // The plane's depth over the box: 1/t = (ez·(x, y, 1)) / ez_o is affine,
      // so its largest corner value bounds the nearest hit (none if <= 0).
      float inv = -kInf;
      for (int q = 0; q < 4; ++q) inv = std::max(inv, Dot3(p.ez, tb[q & 1], tb[2 + (q >> 1)]) / p.ez_o);
      zlo = inv > 0 ? std::max(zlo, (1.f / inv) * 0.999f - 0.5f) : kInf;
    }
    if (!(zlo > lim)) cand[k++] = c;
  }
  cand.resize(k);
}

// One noiseless linear-light render (RGB floats, 0..1 nominal) into `rgb`, of
// the pixels in `R` only (a tracking window; the whole image for a full frame).
// Pixels of `rgb` outside R are left as they were.
void RenderLinear(const Scene& scene, const RayTable& table, const Transform& T_world_cam,
                  const RenderOptions& opt, RayVector& rgb, const ImageRect& R) {
  Scratch& scratch = ThreadScratch();
  const int W = table.width, H = table.height;
  static const bool stats = std::getenv("VGRASP_SIM_RENDER_STATS") != nullptr;
  double t_vis = 0, t_shade = 0;
  // Thread CPU time: the build machine is shared, wall time is not meaningful.
  auto now = [] {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return std::chrono::duration<double, std::milli>(ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6);
  };
  const auto t_start = now();
  const std::vector<Prep> preps = PrepareScene(scene, T_world_cam);
  const Eigen::Vector3d l_cam =
      (T_world_cam.linear().transpose() * scene.light.direction_to_light_in_world).normalized();
  const float light_cam[3] = {static_cast<float>(l_cam.x()), static_cast<float>(l_cam.y()),
                              static_cast<float>(l_cam.z())};
  // Every pixel of R is written below, so buffers only grow (scratch reused per
  // thread; cameras of different sizes share it without clearing).
  if (rgb.size() < static_cast<size_t>(W) * H * 3) rgb.resize(static_cast<size_t>(W) * H * 3);
  auto& region = scratch.region;
  if (region.size() < static_cast<size_t>(W) * H) region.resize(static_cast<size_t>(W) * H);
  const size_t n_tiles = static_cast<size_t>(table.tiles_x) * table.tiles_y;
  // Candidate lists per tile; reused between frames (no allocations per frame).
  std::vector<std::vector<int>>& tile_cands = scratch.tile_cands;
  if (tile_cands.size() < n_tiles) tile_cands.resize(n_tiles);
  for (size_t i = 0; i < n_tiles; ++i) tile_cands[i].clear();
  std::vector<uint8_t>& tile_uniform = scratch.tile_uniform;  // every pixel of the tile in one region
  tile_uniform.assign(n_tiles, 0);
  std::vector<float>& depth = scratch.depth;
  std::vector<int>& who = scratch.who;
  depth.resize(RayTable::kTile * RayTable::kTile);
  who.resize(RayTable::kTile * RayTable::kTile);
  // Tiles that meet R; each tile's pixel range is clipped to R.
  const int tx0 = R.x / RayTable::kTile, tx1 = (R.x2() - 1) / RayTable::kTile;
  const int ty0 = R.y / RayTable::kTile, ty1 = (R.y2() - 1) / RayTable::kTile;
  table.PrepareCentres(tx0, ty0, tx1, ty1);  // lazy tables: the rays of these tiles
  const uint8_t* noise_tex = NoiseTexture().data();
  // Planar primitives have one normal: their Lambert factor is per primitive.
  std::vector<float> flat_shade(preps.size(), 0.f);
  // Per primitive: shaded colours (BGR) of the planar fast path.
  struct PlaneShade {
    bool planar = false;
    float c1[3] = {0, 0, 0}, c2[3] = {0, 0, 0};
    float off_u = 0, off_v = 0;
  };
  std::vector<PlaneShade> plane_shade(preps.size());
  for (size_t i = 0; i < preps.size(); ++i) {
    const Prep& p = preps[i];
    if (p.kind != ShapeKind::kRect && p.kind != ShapeKind::kDisc) continue;
    // Facing the camera: the normal points to the camera's side (origin).
    const float sgn = p.ez_o > 0 ? -1.f : 1.f;
    const float nl = sgn * (p.ez[0] * light_cam[0] + p.ez[1] * light_cam[1] + p.ez[2] * light_cam[2]);
    flat_shade[i] = static_cast<float>(scene.light.ambient) + static_cast<float>(scene.light.diffuse) * std::max(0.f, nl);
    const Material& m = *p.material;
    const float fs = flat_shade[i];
    PlaneShade& ps = plane_shade[i];
    ps.planar = true;
    for (int k = 0; k < 3; ++k) {
      ps.c1[k] = m.albedo[2 - k] * fs + m.emission;
      ps.c2[k] = m.albedo2[2 - k] * fs + m.emission;
    }
    ps.off_u = p.kind == ShapeKind::kRect ? p.hx : 0.f;
    ps.off_v = p.kind == ShapeKind::kRect ? p.hy : 0.f;
  }

  // Noise-textured planes: colour per texel value, built on first use this frame.
  std::vector<float>& noise_lut = scratch.noise_lut;
  noise_lut.resize(preps.size() * 256 * 3);
  std::vector<uint8_t> lut_ready(preps.size(), 0);
  auto NoiseLut = [&](int c) {
    float* lut = &noise_lut[static_cast<size_t>(c) * 256 * 3];
    if (!lut_ready[c]) {
      lut_ready[c] = 1;
      const Material& m = *preps[c].material;
      const PlaneShade& ps = plane_shade[c];
      const float em = m.emission, amp = m.noise_amplitude;
      for (int b = 0; b < 256; ++b) {
        const float n = b * (1.f / 127.5f) - 1.f;
        const float mod = 1.f + amp * n;
        for (int k = 0; k < 3; ++k) lut[3 * b + k] = (ps.c1[k] - em) * mod + em;
      }
    }
    return lut;
  };

  for (int ty = ty0; ty <= ty1; ++ty) {
    for (int tx = tx0; tx <= tx1; ++tx) {
      const int tile = ty * table.tiles_x + tx;
      const float* tb = &table.tile_bounds[tile * 4];
      std::vector<int>& cand = tile_cands[tile];
      for (size_t i = 0; i < preps.size(); ++i)
        if (Overlaps(preps[i], tb)) cand.push_back(static_cast<int>(i));
      if (cand.size() > 2) CullOccluded(preps, tb, cand);
      const int u0 = std::max(R.x, tx * RayTable::kTile), v0 = std::max(R.y, ty * RayTable::kTile);
      const int u1 = std::min({W, tx * RayTable::kTile + RayTable::kTile, R.x2()});
      const int v1 = std::min({H, ty * RayTable::kTile + RayTable::kTile, R.y2()});
      const int tw = u1 - u0;
      const auto t_b = stats ? now() : decltype(now())();
      // Visibility: nearest primitive per pixel centre, one primitive at a time
      // over the tile's pixels (a tight loop the compiler can vectorise).
      std::fill(depth.begin(), depth.end(), kInf);
      std::fill(who.begin(), who.end(), -1);
      for (int c : cand) {
        const Prep& p = preps[c];
        // Local copies: no aliasing with the buffers, so the rect loop vectorises.
        const float ex0 = p.ex[0], ex1 = p.ex[1], ex2 = p.ex[2];
        const float ey0 = p.ey[0], ey1 = p.ey[1], ey2 = p.ey[2];
        const float ez0 = p.ez[0], ez1 = p.ez[1], ez2 = p.ez[2];
        const float ex_o = p.ex_o, ey_o = p.ey_o, ez_o = p.ez_o, hx = p.hx, hy = p.hy;
        for (int v = v0; v < v1; ++v) {
          const float* __restrict rx = &table.cx[static_cast<size_t>(v) * W + u0];
          const float* __restrict ry = &table.cy[static_cast<size_t>(v) * W + u0];
          float* __restrict d = &depth[(v - v0) * RayTable::kTile];
          int* __restrict w = &who[(v - v0) * RayTable::kTile];
          switch (p.kind) {
            case ShapeKind::kRect:
              for (int i = 0; i < tw; ++i) {
                const float x = rx[i], y = ry[i];
                const float t = ez_o / (ez0 * x + ez1 * y + ez2);
                const float su = t * (ex0 * x + ex1 * y + ex2) - ex_o;
                const float sv = t * (ey0 * x + ey1 * y + ey2) - ey_o;
                const bool closer = (t > kNear) & (std::fabs(su) <= hx) & (std::fabs(sv) <= hy) & (t < d[i]);
                d[i] = closer ? t : d[i];
                w[i] = closer ? c : w[i];
              }
              break;
            case ShapeKind::kDisc: {
              const float r2 = p.r * p.r;
              for (int i = 0; i < tw; ++i) {
                const float x = rx[i], y = ry[i];
                const float t = ez_o / (ez0 * x + ez1 * y + ez2);
                const float su = t * (ex0 * x + ex1 * y + ex2) - ex_o;
                const float sv = t * (ey0 * x + ey1 * y + ey2) - ey_o;
                const bool closer = (t > kNear) & (su * su + sv * sv <= r2) & (t < d[i]);
                d[i] = closer ? t : d[i];
                w[i] = closer ? c : w[i];
              }
              break;
            }
            case ShapeKind::kCylinder: {
              // Branch-free form of HitCylinder (both roots, selects), so it vectorises.
              const float Ox = -ex_o, Oy = -ey_o, Oz = -ez_o, r2 = p.r * p.r, len = p.len;
              const float C = Ox * Ox + Oy * Oy - r2;
              int i = 0;
#if defined(__SSE2__)
              // GCC leaves the loop below scalar (sqrt and selects): four rays at
              // a time, the same IEEE operations in the same order (bit-identical).
              {
                const __m128 vex0 = _mm_set1_ps(ex0), vex1 = _mm_set1_ps(ex1), vex2 = _mm_set1_ps(ex2);
                const __m128 vey0 = _mm_set1_ps(ey0), vey1 = _mm_set1_ps(ey1), vey2 = _mm_set1_ps(ey2);
                const __m128 vez0 = _mm_set1_ps(ez0), vez1 = _mm_set1_ps(ez1), vez2 = _mm_set1_ps(ez2);
                const __m128 vOx = _mm_set1_ps(Ox), vOy = _mm_set1_ps(Oy), vOz = _mm_set1_ps(Oz);
                const __m128 vC = _mm_set1_ps(C), vlen = _mm_set1_ps(len), vzero = _mm_setzero_ps();
                const __m128 vtwo = _mm_set1_ps(2.f), vfour = _mm_set1_ps(4.f), vhalf = _mm_set1_ps(0.5f);
                const __m128 vone = _mm_set1_ps(1.f), veps = _mm_set1_ps(1e-12f), vnear = _mm_set1_ps(kNear);
                const __m128 vinf = _mm_set1_ps(kInf), vsign = _mm_set1_ps(-0.f);
                const __m128i vc = _mm_set1_epi32(c);
                auto sel = [](__m128 m, __m128 a, __m128 b) { return _mm_or_ps(_mm_and_ps(m, a), _mm_andnot_ps(m, b)); };
                for (; i + 4 <= tw; i += 4) {
                  const __m128 x = _mm_loadu_ps(rx + i), y = _mm_loadu_ps(ry + i);
                  const __m128 Dx = _mm_add_ps(_mm_add_ps(_mm_mul_ps(vex0, x), _mm_mul_ps(vex1, y)), vex2);
                  const __m128 Dy = _mm_add_ps(_mm_add_ps(_mm_mul_ps(vey0, x), _mm_mul_ps(vey1, y)), vey2);
                  const __m128 Dz = _mm_add_ps(_mm_add_ps(_mm_mul_ps(vez0, x), _mm_mul_ps(vez1, y)), vez2);
                  const __m128 A = _mm_add_ps(_mm_mul_ps(Dx, Dx), _mm_mul_ps(Dy, Dy));
                  const __m128 B = _mm_mul_ps(vtwo, _mm_add_ps(_mm_mul_ps(vOx, Dx), _mm_mul_ps(vOy, Dy)));
                  const __m128 disc = _mm_sub_ps(_mm_mul_ps(B, B), _mm_mul_ps(_mm_mul_ps(vfour, A), vC));
                  const __m128 ok = _mm_and_ps(_mm_cmpge_ps(disc, vzero), _mm_cmpgt_ps(A, veps));
                  if (_mm_movemask_ps(ok) == 0) continue;  // no ray of the four meets the tube
                  const __m128 sq = _mm_sqrt_ps(_mm_and_ps(ok, disc));
                  const __m128 inv2a = _mm_div_ps(vhalf, sel(ok, A, vone));
                  const __m128 nB = _mm_xor_ps(B, vsign);
                  const __m128 t1 = _mm_mul_ps(_mm_sub_ps(nB, sq), inv2a);
                  const __m128 t2 = _mm_mul_ps(_mm_add_ps(nB, sq), inv2a);
                  const __m128 h1 = _mm_add_ps(vOz, _mm_mul_ps(t1, Dz));
                  const __m128 h2 = _mm_add_ps(vOz, _mm_mul_ps(t2, Dz));
                  const __m128 v1 = _mm_and_ps(_mm_and_ps(ok, _mm_cmpgt_ps(t1, vnear)),
                                               _mm_and_ps(_mm_cmpge_ps(h1, vzero), _mm_cmple_ps(h1, vlen)));
                  const __m128 v2 = _mm_and_ps(_mm_and_ps(ok, _mm_cmpgt_ps(t2, vnear)),
                                               _mm_and_ps(_mm_cmpge_ps(h2, vzero), _mm_cmple_ps(h2, vlen)));
                  const __m128 t = sel(v1, t1, sel(v2, t2, vinf));
                  const __m128 dold = _mm_loadu_ps(d + i);
                  const __m128 closer = _mm_cmplt_ps(t, dold);
                  _mm_storeu_ps(d + i, sel(closer, t, dold));
                  const __m128i wold = _mm_loadu_si128(reinterpret_cast<const __m128i*>(w + i));
                  const __m128i cm = _mm_castps_si128(closer);
                  _mm_storeu_si128(reinterpret_cast<__m128i*>(w + i),
                                   _mm_or_si128(_mm_and_si128(cm, vc), _mm_andnot_si128(cm, wold)));
                }
              }
#endif
              for (; i < tw; ++i) {
                const float x = rx[i], y = ry[i];
                const float Dx = ex0 * x + ex1 * y + ex2, Dy = ey0 * x + ey1 * y + ey2;
                const float Dz = ez0 * x + ez1 * y + ez2;
                const float A = Dx * Dx + Dy * Dy;
                const float B = 2 * (Ox * Dx + Oy * Dy);
                const float disc = B * B - 4 * A * C;
                const bool ok = (disc >= 0) & (A > 1e-12f);
                const float sq = std::sqrt(ok ? disc : 0.f);
                const float inv2a = 0.5f / (ok ? A : 1.f);
                const float t1 = (-B - sq) * inv2a, t2 = (-B + sq) * inv2a;
                const float h1 = Oz + t1 * Dz, h2 = Oz + t2 * Dz;
                const bool v1 = ok & (t1 > kNear) & (h1 >= 0) & (h1 <= len);
                const bool v2 = ok & (t2 > kNear) & (h2 >= 0) & (h2 <= len);
                const float t = v1 ? t1 : (v2 ? t2 : kInf);
                const bool closer = t < d[i];
                d[i] = closer ? t : d[i];
                w[i] = closer ? c : w[i];
              }
              break;
            }
            default:
              for (int i = 0; i < tw; ++i) {
                const float t = Hit(p, rx[i], ry[i]);
                if (t < d[i]) d[i] = t, w[i] = c;
              }
          }
        }
      }
      const auto t_a = stats ? now() : decltype(now())();
      // Shading in runs of pixels of one primitive along each tile row: planar
      // primitives take a fast path (constant Lambert factor; texture only where
      // the material has one), everything else the general Shade().
      for (int v = v0; v < v1; ++v) {
        const int* wrow = &who[(v - v0) * RayTable::kTile];
        const float* drow = &depth[(v - v0) * RayTable::kTile];
        const size_t row = static_cast<size_t>(v) * W;
        int a = 0;
        while (a < tw) {
          const int c = wrow[a];
          int e = a + 1;
          while (e < tw && wrow[e] == c) ++e;
          const size_t p0 = row + u0;
          if (c < 0) {
            for (int i = a; i < e; ++i) {
              float* out = &rgb[(p0 + i) * 3];
              out[0] = scene.background[2], out[1] = scene.background[1], out[2] = scene.background[0];
              region[p0 + i] = kNoRegion;
            }
            a = e;
            continue;
          }
          const Prep& p = preps[c];
          const Material& m = *p.material;
          const PlaneShade& ps = plane_shade[c];
          if (!ps.planar) {
            for (int i = a; i < e; ++i) {
              const size_t pix = p0 + i;
              const ShadeResult sr = Shade(p, table.cx[pix], table.cy[pix], drow[i], light_cam, scene.light,
                                           scene.background);
              float* out = &rgb[pix * 3];
              out[0] = sr.rgb[2], out[1] = sr.rgb[1], out[2] = sr.rgb[0];
              region[pix] = sr.region;
            }
          } else if (m.texture == TextureKind::kSolid) {
            const int reg = p.index * 2;
            for (int i = a; i < e; ++i) {
              float* out = &rgb[(p0 + i) * 3];
              out[0] = ps.c1[0], out[1] = ps.c1[1], out[2] = ps.c1[2];
              region[p0 + i] = reg;
            }
          } else {
            const float ex0 = p.ex[0], ex1 = p.ex[1], ex2 = p.ex[2];
            const float ey0 = p.ey[0], ey1 = p.ey[1], ey2 = p.ey[2];
            const float ex_o = p.ex_o, ey_o = p.ey_o, off_u = ps.off_u, off_v = ps.off_v;
            const float cell = m.cell_mm;
            const float* __restrict rx = &table.cx[p0];
            const float* __restrict ry = &table.cy[p0];
            if (m.texture == TextureKind::kChecker) {
              for (int i = a; i < e; ++i) {
                const float x = rx[i], y = ry[i], t = drow[i];
                const float su = t * (ex0 * x + ex1 * y + ex2) - ex_o + off_u;
                const float sv = t * (ey0 * x + ey1 * y + ey2) - ey_o + off_v;
                const int ci = FastFloor(su / cell);
                const int cj = FastFloor(sv / cell);
                const bool odd = (ci + cj) & 1;
                const float* cc = odd ? ps.c2 : ps.c1;
                float* out = &rgb[(p0 + i) * 3];
                out[0] = cc[0], out[1] = cc[1], out[2] = cc[2];
                region[p0 + i] = p.index * 2 + (odd ? 1 : 0);
              }
            } else {
              // The shaded colour for each of the 256 texel values (same
              // arithmetic as the per-pixel form, so the same result).
              float* lut = NoiseLut(c);
              const float scale = kNoisePerCell / cell;
              const int reg = p.index * 2;
              int i = a;
#if defined(__SSE2__)
              // Four pixels at a time: the same IEEE operations in the same
              // order as the scalar loop below, so bit-identical results.
              {
                const __m128 vex0 = _mm_set1_ps(ex0), vex1 = _mm_set1_ps(ex1), vex2 = _mm_set1_ps(ex2);
                const __m128 vey0 = _mm_set1_ps(ey0), vey1 = _mm_set1_ps(ey1), vey2 = _mm_set1_ps(ey2);
                const __m128 vexo = _mm_set1_ps(ex_o), veyo = _mm_set1_ps(ey_o);
                const __m128 voffu = _mm_set1_ps(off_u), voffv = _mm_set1_ps(off_v);
                const __m128 vscale = _mm_set1_ps(scale);
                const __m128i vmask = _mm_set1_epi32(kNoiseN - 1);
                auto floor_mask = [&](__m128 f) {
                  const __m128i fi = _mm_cvttps_epi32(f);
                  // FastFloor: minus one where truncation rounded up.
                  const __m128i adj = _mm_castps_si128(_mm_cmplt_ps(f, _mm_cvtepi32_ps(fi)));
                  return _mm_and_si128(_mm_add_epi32(fi, adj), vmask);
                };
                alignas(16) int32_t idx[4];
                for (; i + 4 <= e; i += 4) {
                  const __m128 x = _mm_loadu_ps(rx + i), y = _mm_loadu_ps(ry + i), t = _mm_loadu_ps(drow + i);
                  const __m128 du = _mm_add_ps(_mm_add_ps(_mm_mul_ps(vex0, x), _mm_mul_ps(vex1, y)), vex2);
                  const __m128 dv = _mm_add_ps(_mm_add_ps(_mm_mul_ps(vey0, x), _mm_mul_ps(vey1, y)), vey2);
                  const __m128 su = _mm_add_ps(_mm_sub_ps(_mm_mul_ps(t, du), vexo), voffu);
                  const __m128 sv = _mm_add_ps(_mm_sub_ps(_mm_mul_ps(t, dv), veyo), voffv);
                  const __m128i ti = floor_mask(_mm_mul_ps(su, vscale));
                  const __m128i tj = floor_mask(_mm_mul_ps(sv, vscale));
                  _mm_store_si128(reinterpret_cast<__m128i*>(idx), _mm_add_epi32(_mm_slli_epi32(tj, 9), ti));
                  for (int q = 0; q < 4; ++q) {
                    const float* col = &lut[3 * noise_tex[idx[q]]];
                    float* out = &rgb[(p0 + i + q) * 3];
                    out[0] = col[0];
                    out[1] = col[1];
                    out[2] = col[2];
                    region[p0 + i + q] = reg;
                  }
                }
              }
#endif
              for (; i < e; ++i) {
                const float x = rx[i], y = ry[i], t = drow[i];
                const float su = t * (ex0 * x + ex1 * y + ex2) - ex_o + off_u;
                const float sv = t * (ey0 * x + ey1 * y + ey2) - ey_o + off_v;
                const int ti = FastFloor(su * scale) & (kNoiseN - 1);
                const int tj = FastFloor(sv * scale) & (kNoiseN - 1);
                const float* col = &lut[3 * noise_tex[tj * kNoiseN + ti]];
                float* out = &rgb[(p0 + i) * 3];
                out[0] = col[0];
                out[1] = col[1];
                out[2] = col[2];
                region[p0 + i] = reg;
              }
            }
          }
          a = e;
        }
      }
      {
        const int r0 = region[static_cast<size_t>(v0) * W + u0];
        bool uni = true;
        for (int v = v0; v < v1 && uni; ++v)
          for (int u = u0; u < u1; ++u)
            if (region[static_cast<size_t>(v) * W + u] != r0) {
              uni = false;
              break;
            }
        tile_uniform[tile] = uni;
      }
      if (stats) {
        t_vis += (t_a - t_b).count();
        t_shade += (now() - t_a).count();
      }
    }
  }
  const auto t_tiles = now();
  if (stats) {
    std::fprintf(stderr, "render: prep+tiles %.2f ms (visibility %.2f, shading %.2f)\n",
                 (t_tiles - t_start).count(), t_vis, t_shade);
    size_t total = 0;
    std::vector<int> per_prim(preps.size(), 0);
    for (size_t ti = 0; ti < n_tiles; ++ti) {
      const auto& c = tile_cands[ti];
      total += c.size();
      for (int i : c) per_prim[i]++;
    }
    std::fprintf(stderr, "render: %zu prims, %.2f candidates per tile\n", preps.size(),
                 double(total) / n_tiles);
    for (size_t i = 0; i < preps.size(); ++i)
      if (per_prim[i] > static_cast<int>(n_tiles / 4))
        std::fprintf(stderr, "  %s in %d tiles\n", scene.primitives()[preps[i].index].name.c_str(), per_prim[i]);
  }
  if (!opt.antialias || table.samples <= 1) return;

  // Edge pixels: region differs from the right or lower neighbour; both get
  // re-rendered with the sub-samples (box filter over the pixel).
  // Only pairs inside R are compared (outside it `region` holds older frames).
  std::vector<uint8_t>& edge = scratch.edge;
  std::vector<uint32_t>& edge_list = scratch.edge_list;
  if (edge.size() < static_cast<size_t>(W) * H) edge.resize(static_cast<size_t>(W) * H, 0);
  edge_list.clear();
  uint8_t* __restrict edge_p = edge.data();
  const int* __restrict region_p = region.data();
  const int ru1 = R.x2(), rv1 = R.y2();
  auto mark = [&](size_t p) __attribute__((always_inline)) {
    if (!edge_p[p]) edge_p[p] = 1, edge_list.push_back(static_cast<uint32_t>(p));
  };
  auto check = [&](int u, int v) __attribute__((always_inline)) {  // GCC kept it out of line
    const size_t p = static_cast<size_t>(v) * W + u;
    if (u + 1 < ru1 && region_p[p] != region_p[p + 1]) mark(p), mark(p + 1);
    if (v + 1 < rv1 && region_p[p] != region_p[p + W]) mark(p), mark(p + W);
    if (u + 1 < ru1 && v + 1 < rv1 && region_p[p] != region_p[p + W + 1]) mark(p), mark(p + W + 1);
  };
  for (int ty = ty0; ty <= ty1; ++ty) {
    for (int tx = tx0; tx <= tx1; ++tx) {
      const int u0 = std::max(R.x, tx * RayTable::kTile), v0 = std::max(R.y, ty * RayTable::kTile);
      const int u1 = std::min({W, tx * RayTable::kTile + RayTable::kTile, R.x2()});
      const int v1 = std::min({H, ty * RayTable::kTile + RayTable::kTile, R.y2()});
      if (tile_uniform[ty * table.tiles_x + tx]) {
        // Inside a one-region tile no pair differs: only pairs reaching into
        // the next tiles (last column, last row) need a look.
        for (int v = v0; v < v1; ++v) check(u1 - 1, v);
        for (int u = u0; u < u1 - 1; ++u) check(u, v1 - 1);
      } else {
        for (int v = v0; v < v1; ++v)
          for (int u = u0; u < u1; ++u) check(u, v);
      }
    }
  }
  const int S = table.samples;
  const float inv = 1.f / S;
  // Noise-textured planes in Shade()'s arithmetic: albedo * mod * shade + emission
  // per texel value (the sub-sample path must match Shade() exactly).
  std::vector<float>& noise_lut_aa = scratch.noise_lut_aa;
  noise_lut_aa.resize(preps.size() * 256 * 3);
  std::fill(lut_ready.begin(), lut_ready.end(), 0);
  auto NoiseLutAA = [&](int c) {
    float* lut = &noise_lut_aa[static_cast<size_t>(c) * 256 * 3];
    if (!lut_ready[c]) {
      lut_ready[c] = 1;
      const Material& m = *preps[c].material;
      const float shade = flat_shade[c];
      for (int b = 0; b < 256; ++b) {
        const float n = b * (1.f / 127.5f) - 1.f;
        const float mod = 1.f + m.noise_amplitude * n;
        for (int k = 0; k < 3; ++k) lut[3 * b + k] = m.albedo[k] * mod * shade + m.emission;
      }
    }
    return lut;
  };
  VGRASP_CHECK(S <= 16);  // RayTable::Build allows 1, 4, 8, 16
  if (table.lazy()) {
    // Lazy tables: the sub-sample rays of the tiles with edge pixels.
    int last = -1;
    for (const uint32_t pix : edge_list) {
      const int v = static_cast<int>(pix / W), u = static_cast<int>(pix % W);
      const int tile = (v / RayTable::kTile) * table.tiles_x + u / RayTable::kTile;
      if (tile != last) table.PrepareSamples(tile), last = tile;
    }
  }
  float sd[16];
  int sw[16];
  for (const uint32_t pix : edge_list) {
    const size_t p = pix;
    const int v = static_cast<int>(p / W), u = static_cast<int>(p % W);
    const std::vector<int>& cand = tile_cands[(v / RayTable::kTile) * table.tiles_x + u / RayTable::kTile];
    const float* __restrict xs = &table.sx[table.SampleIndex(u, v)];
    const float* __restrict ys = &table.sy[table.SampleIndex(u, v)];
    // Nearest hit per sub-sample, one candidate at a time over the S samples
    // (first candidate wins ties, as in the visibility pass).
    std::fill(sd, sd + S, kInf);
    std::fill(sw, sw + S, -1);
    for (int c : cand) {
      const Prep& q = preps[c];
      if (q.kind == ShapeKind::kRect || q.kind == ShapeKind::kDisc) {
        switch (S) {
          case 4: HitPlanarSamples<4>(q, c, xs, ys, sd, sw); break;
          case 8: HitPlanarSamples<8>(q, c, xs, ys, sd, sw); break;
          case 16: HitPlanarSamples<16>(q, c, xs, ys, sd, sw); break;
          default:
            for (int k = 0; k < S; ++k) {
              const float t = Hit(q, xs[k], ys[k]);
              if (t < sd[k]) sd[k] = t, sw[k] = c;
            }
        }
      } else {
        int k = 0;
#if defined(__SSE2__)
        if (q.kind == ShapeKind::kCylinder)
          for (; k + 4 <= S; k += 4) HitCylinderSamples4(q, c, xs + k, ys + k, sd + k, sw + k);
#endif
        for (; k < S; ++k) {
          const float t = Hit(q, xs[k], ys[k]);
          if (t < sd[k]) sd[k] = t, sw[k] = c;
        }
      }
    }
    float acc[3] = {0, 0, 0};
    for (int k = 0; k < S; ++k) {
      const int which = sw[k];
      if (which < 0) {
        acc[0] += scene.background[0], acc[1] += scene.background[1], acc[2] += scene.background[2];
        continue;
      }
      const Prep& q = preps[which];
      const PlaneShade& ps = plane_shade[which];
      if (!ps.planar) {
        const ShadeResult sr = Shade(q, xs[k], ys[k], sd[k], light_cam, scene.light, scene.background);
        acc[0] += sr.rgb[0], acc[1] += sr.rgb[1], acc[2] += sr.rgb[2];
        continue;
      }
      // Planar: Shade()'s result from the per-primitive colours (ps.c1/c2 are BGR).
      const Material& m = *q.material;
      if (m.texture == TextureKind::kSolid) {
        acc[0] += ps.c1[2], acc[1] += ps.c1[1], acc[2] += ps.c1[0];
        continue;
      }
      const float x = xs[k], y = ys[k], t = sd[k];
      const float su = t * Dot3(q.ex, x, y) - q.ex_o + ps.off_u;
      const float sv = t * Dot3(q.ey, x, y) - q.ey_o + ps.off_v;
      if (m.texture == TextureKind::kChecker) {
        const bool odd = (FastFloor(su / m.cell_mm) + FastFloor(sv / m.cell_mm)) & 1;
        const float* cc = odd ? ps.c2 : ps.c1;
        acc[0] += cc[2], acc[1] += cc[1], acc[2] += cc[0];
      } else {
        const float scale = kNoisePerCell / m.cell_mm;
        const int ti = FastFloor(su * scale) & (kNoiseN - 1);
        const int tj = FastFloor(sv * scale) & (kNoiseN - 1);
        const float* col = &NoiseLutAA(which)[3 * noise_tex[tj * kNoiseN + ti]];
        acc[0] += col[0], acc[1] += col[1], acc[2] += col[2];
      }
    }
    rgb[p * 3 + 0] = acc[2] * inv;  // buffer is BGR
    rgb[p * 3 + 1] = acc[1] * inv;
    rgb[p * 3 + 2] = acc[0] * inv;
  }
  for (const uint32_t pix : edge_list) edge_p[pix] = 0;  // all 0 again for the next frame
  if (stats) {
    std::fprintf(stderr, "render: anti-aliasing %.2f ms for %zu edge pixels\n",
                 (now() - t_tiles).count(), edge_list.size());
  }
}

}  // namespace

// ---------------------------------------------------------------- ray table

namespace {

// A camera ray through pixel (u, v) as (x/z, y/z); a pixel the model cannot
// unproject looks at nothing (background).
inline void PixelRay(const CameraModel& camera, double u, double v, float* x, float* y) {
  const Eigen::Vector3d r = camera.Unproject({u, v});
  const bool ok = std::isfinite(r.x()) && std::isfinite(r.y()) && std::fabs(r.z() - 1) < 1e-6;
  *x = ok ? static_cast<float>(r.x()) : 1e6f;
  *y = ok ? static_cast<float>(r.y()) : 1e6f;
}

}  // namespace

struct RayTable::Lazy {
  std::unique_ptr<CameraModel> camera;
  std::mutex mutex;
  std::unique_ptr<std::atomic<uint8_t>[]> centres_ready, samples_ready;
};

RayTable RayTable::Layout(const CameraModel& camera, int samples) {
  if (samples != 1 && samples != 4 && samples != 8 && samples != 16)
    throw Error(ExitCode::kConfig, "antialias samples must be 1, 4, 8 or 16 (got " +
                                       std::to_string(samples) + ")");
  RayTable t;
  t.width = camera.width();
  t.height = camera.height();
  t.samples = samples;
  const size_t n = static_cast<size_t>(t.width) * t.height;
  t.cx.resize(n);
  t.cy.resize(n);
  // Sub-sample offsets: every sample in its own row and column (n-rooks), so a
  // near-vertical or near-horizontal edge is resolved to 1/samples of a pixel.
  std::vector<int> perm;
  if (samples == 4) perm = {1, 3, 0, 2};  // rotated grid
  else if (samples == 8) perm = {0, 4, 7, 5, 2, 6, 1, 3};
  else if (samples == 16) for (int k = 0; k < 16; ++k) perm.push_back((k * 5) % 16);
  else perm = {0};
  for (int k = 0; k < samples; ++k) {
    t.sub_offsets.push_back(static_cast<float>((k + 0.5) / samples - 0.5));
    t.sub_offsets.push_back(static_cast<float>((perm[k] + 0.5) / samples - 0.5));
  }
  t.tiles_x = (t.width + kTile - 1) / kTile;
  t.tiles_y = (t.height + kTile - 1) / kTile;
  const size_t n_tile_px = static_cast<size_t>(t.tiles_x) * t.tiles_y * kTile * kTile;
  t.sx.resize(n_tile_px * samples);  // tile-major, see SampleIndex
  t.sy.resize(n_tile_px * samples);
  t.tile_bounds.assign(static_cast<size_t>(t.tiles_x) * t.tiles_y * 4, 0.f);
  return t;
}

// Writes through const: a lazy table is shared as const, its rays are filled in
// on first use under Lazy::mutex (the element storage is not a const object).
void RayTable::ComputeCentres(const CameraModel& camera, int tile, bool exact_bounds) const {
  const int tx = tile % tiles_x, ty = tile / tiles_x;
  float* ccx = const_cast<float*>(cx.data());
  float* ccy = const_cast<float*>(cy.data());
  float b[4] = {kInf, -kInf, kInf, -kInf};
  auto grow = [&](float x, float y) {
    b[0] = std::min(b[0], x), b[1] = std::max(b[1], x);
    b[2] = std::min(b[2], y), b[3] = std::max(b[3], y);
  };
  const int u0 = tx * kTile, v0 = ty * kTile;
  const int u1 = std::min(width, u0 + kTile), v1 = std::min(height, v0 + kTile);
  float spacing = 0;  // largest ray step between neighbouring pixel centres
  for (int v = v0; v < v1; ++v)
    for (int u = u0; u < u1; ++u) {
      const size_t p = static_cast<size_t>(v) * width + u;
      PixelRay(camera, u, v, &ccx[p], &ccy[p]);
      grow(ccx[p], ccy[p]);
      if (u > u0) spacing = std::max({spacing, std::fabs(ccx[p] - ccx[p - 1]), std::fabs(ccy[p] - ccy[p - 1])});
      if (v > v0) spacing = std::max({spacing, std::fabs(ccx[p] - ccx[p - width]), std::fabs(ccy[p] - ccy[p - width])});
    }
  if (!exact_bounds) {
    // Sub-samples lie within half a pixel of their centre: widen by a whole
    // spacing (a conservative superset of the exact bounds).
    const float m = spacing + 1e-6f;
    b[0] -= m, b[1] += m, b[2] -= m, b[3] += m;
  }
  float* tb = const_cast<float*>(&tile_bounds[static_cast<size_t>(tile) * 4]);
  if (exact_bounds) {
    ComputeSamples(camera, tile);  // from the centres just computed
    for (int v = v0; v < v1; ++v)
      for (int u = u0; u < u1; ++u) {
        const size_t q = SampleIndex(u, v);
        for (int k = 0; k < samples; ++k) grow(sx[q + k], sy[q + k]);
      }
  }
  std::copy(b, b + 4, tb);
}

// Sub-sample rays from the tile's (exact) centre rays: bilinear in the 2x2
// centres around the sample (extrapolated by < 0.5 px at the tile's border, so
// a tile needs only its own centres). The ray map is smooth on a pixel's scale:
// the error is about |d2ray/dpixel2| / 8 px^2: measured <= 1.5e-3 px for the
// strongest lens of tests/sim (test InterpolatedSubSampleRaysMatchTheModel),
// far below the anti-aliasing's 1/4 px sample spacing; it saves the model's
// (iterative) Unproject for 4-16 rays per pixel. Pixels next to a ray the model cannot unproject, and tiles one
// pixel wide or high, use the exact rays.
void RayTable::ComputeSamples(const CameraModel& camera, int tile) const {
  const int tx = tile % tiles_x, ty = tile / tiles_x;
  float* csx = const_cast<float*>(sx.data());
  float* csy = const_cast<float*>(sy.data());
  const int u0 = tx * kTile, v0 = ty * kTile;
  const int u1 = std::min(width, u0 + kTile), v1 = std::min(height, v0 + kTile);
  bool interpolate = u1 - u0 >= 2 && v1 - v0 >= 2;
  for (int v = v0; v < v1 && interpolate; ++v)
    for (int u = u0; u < u1; ++u) {
      const size_t p = static_cast<size_t>(v) * width + u;
      if (!(std::fabs(cx[p]) < 1e5f && std::fabs(cy[p]) < 1e5f)) interpolate = false;
    }
  if (!interpolate) {
    for (int v = v0; v < v1; ++v)
      for (int u = u0; u < u1; ++u) {
        const size_t q = SampleIndex(u, v);
        for (int k = 0; k < samples; ++k)
          PixelRay(camera, u + sub_offsets[2 * k], v + sub_offsets[2 * k + 1], &csx[q + k], &csy[q + k]);
      }
    return;
  }
  // Per sample k and pixel position class (first, inner, last column or row):
  // the 2x2 cell's offset from the pixel and the weight of its far side.
  struct Axis {
    int off[3];
    double f[3];
  };
  std::vector<Axis> ax(samples), ay(samples);
  for (int k = 0; k < samples; ++k) {
    for (int a = 0; a < 2; ++a) {
      const double d = sub_offsets[2 * k + a];
      Axis& A = a == 0 ? ax[k] : ay[k];
      const int inner = d < 0 ? -1 : 0;
      A.off[1] = inner, A.f[1] = d - inner;
      A.off[0] = 0, A.f[0] = d;       // first column/row: the cell to the right/below
      A.off[2] = -1, A.f[2] = d + 1;  // last: the cell to the left/above
    }
  }
  for (int v = v0; v < v1; ++v) {
    const int cy_class = v == v0 ? 0 : (v == v1 - 1 ? 2 : 1);
    for (int u = u0; u < u1; ++u) {
      const int cx_class = u == u0 ? 0 : (u == u1 - 1 ? 2 : 1);
      const size_t p = static_cast<size_t>(v) * width + u;
      const size_t q = SampleIndex(u, v);
      for (int k = 0; k < samples; ++k) {
        // At the tile's border the cell stays inside the tile (f extrapolates
        // by at most half a pixel).
        const int ox = ax[k].off[cx_class], oy = ay[k].off[cy_class];
        const double fx = ax[k].f[cx_class], fy = ay[k].f[cy_class];
        const size_t c = p + static_cast<std::ptrdiff_t>(oy) * width + ox;
        const double w00 = (1 - fx) * (1 - fy), w10 = fx * (1 - fy), w01 = (1 - fx) * fy, w11 = fx * fy;
        csx[q + k] = static_cast<float>(w00 * cx[c] + w10 * cx[c + 1] + w01 * cx[c + width] + w11 * cx[c + width + 1]);
        csy[q + k] = static_cast<float>(w00 * cy[c] + w10 * cy[c + 1] + w01 * cy[c + width] + w11 * cy[c + width + 1]);
      }
    }
  }
}

RayTable RayTable::Build(const CameraModel& camera, int samples) {
  RayTable t = Layout(camera, samples);
  const int n_tiles = t.tiles_x * t.tiles_y;
  // Sub-samples are interpolated from the centres; ComputeCentres(exact) does both.
  for (int tile = 0; tile < n_tiles; ++tile) t.ComputeCentres(camera, tile, /*exact_bounds=*/true);
  return t;
}

std::shared_ptr<const RayTable> RayTable::BuildLazy(const CameraModel& camera, int samples) {
  auto t = std::make_shared<RayTable>(Layout(camera, samples));
  const size_t n_tiles = static_cast<size_t>(t->tiles_x) * t->tiles_y;
  t->lazy_ = std::make_shared<Lazy>();
  t->lazy_->camera = camera.Clone();
  t->lazy_->centres_ready.reset(new std::atomic<uint8_t>[n_tiles]);
  t->lazy_->samples_ready.reset(new std::atomic<uint8_t>[n_tiles]);
  for (size_t i = 0; i < n_tiles; ++i) {
    t->lazy_->centres_ready[i].store(0, std::memory_order_relaxed);
    t->lazy_->samples_ready[i].store(0, std::memory_order_relaxed);
  }
  return t;
}

void RayTable::PrepareCentres(int tx0, int ty0, int tx1, int ty1) const {
  if (!lazy_) return;
  for (int ty = ty0; ty <= ty1; ++ty)
    for (int tx = tx0; tx <= tx1; ++tx) {
      const int tile = ty * tiles_x + tx;
      if (lazy_->centres_ready[tile].load(std::memory_order_acquire)) continue;
      std::lock_guard<std::mutex> lock(lazy_->mutex);
      if (lazy_->centres_ready[tile].load(std::memory_order_relaxed)) continue;
      ComputeCentres(*lazy_->camera, tile, /*exact_bounds=*/false);
      lazy_->centres_ready[tile].store(1, std::memory_order_release);
    }
}

void RayTable::PrepareSamples(int tile) const {
  if (!lazy_ || lazy_->samples_ready[tile].load(std::memory_order_acquire)) return;
  std::lock_guard<std::mutex> lock(lazy_->mutex);
  if (lazy_->samples_ready[tile].load(std::memory_order_relaxed)) return;
  if (!lazy_->centres_ready[tile].load(std::memory_order_relaxed)) {  // samples interpolate the centres
    ComputeCentres(*lazy_->camera, tile, /*exact_bounds=*/false);
    lazy_->centres_ready[tile].store(1, std::memory_order_release);
  }
  ComputeSamples(*lazy_->camera, tile);
  lazy_->samples_ready[tile].store(1, std::memory_order_release);
}

// ---------------------------------------------------------------- frame

Image Render(const Scene& scene, const RayTable& table, const Transform& T_world_cam,
             const RenderOptions& opt, const Transform* T_world_cam_end) {
  Image img;
  RenderInto(scene, table, T_world_cam, opt, &img, T_world_cam_end);
  return img;
}

void RenderInto(const Scene& scene, const RayTable& table, const Transform& T_world_cam,
                const RenderOptions& opt, Image* image, const Transform* T_world_cam_end) {
  VGRASP_CHECK(!table.empty());
  VGRASP_CHECK(image != nullptr);
  const int W = table.width, H = table.height;
  const ImageRect all{0, 0, W, H};
  // The window to deliver; rendering covers it plus a one-pixel ring, so the
  // anti-aliasing edge test sees the same neighbours as in a whole frame.
  ImageRect win = opt.window.empty() ? all : opt.window.Intersect(all);
  if (win.empty()) win = all;  // a window off the image: deliver the whole frame
  const bool whole = win == all;
  const ImageRect R = whole ? all : win.Grow(1).Intersect(all);
  Scratch& scratch = ThreadScratch();
  RayVector& rgb = scratch.rgb;  // reused: no page faults per frame
  const int steps = (T_world_cam_end && opt.blur_steps > 1) ? opt.blur_steps : 1;
  if (steps == 1) {
    RenderLinear(scene, table, T_world_cam, opt, rgb, R);
  } else {
    RayVector& one = scratch.blur_one;
    const Eigen::Quaterniond q0(T_world_cam.linear()), q1(T_world_cam_end->linear());
    if (rgb.size() < static_cast<size_t>(W) * H * 3) rgb.resize(static_cast<size_t>(W) * H * 3);
    for (int s = 0; s < steps; ++s) {
      const double a = steps == 1 ? 0 : static_cast<double>(s) / (steps - 1);
      Transform T = Transform::Identity();
      T.linear() = q0.slerp(a, q1).toRotationMatrix();
      T.translation() = (1 - a) * T_world_cam.translation() + a * T_world_cam_end->translation();
      RenderLinear(scene, table, T, opt, one, R);
      for (int v = R.y; v < R.y2(); ++v) {
        const size_t i0 = (static_cast<size_t>(v) * W + R.x) * 3, i1 = (static_cast<size_t>(v) * W + R.x2()) * 3;
        if (s == 0) std::fill(rgb.begin() + i0, rgb.begin() + i1, 0.f);
        for (size_t i = i0; i < i1; ++i) rgb[i] += one[i] / steps;
      }
    }
  }
  const int C = opt.grayscale ? 1 : 3;
  const size_t n = static_cast<size_t>(W) * H;
  // The output buffer: reused when it has this frame's shape and nobody else
  // holds it; then only what the previous frame wrote outside the new window is
  // cleared (a buffer is 0 outside its valid region).
  const bool reuse = image->pixels && image->pixels.use_count() == 1 && image->width == W &&
                     image->height == H && image->channels == C && image->pixels->size() == n * C;
  if (!reuse) {
    *image = Image(W, H, C);
  } else {
    const ImageRect prev = image->ValidRect();
    uint8_t* base = image->data();
    for (int v = prev.y; v < prev.y2(); ++v) {
      uint8_t* row = base + static_cast<size_t>(v) * W * C;
      if (v < win.y || v >= win.y2()) {
        std::memset(row + static_cast<size_t>(prev.x) * C, 0, static_cast<size_t>(prev.width) * C);
        continue;
      }
      if (prev.x < win.x)
        std::memset(row + static_cast<size_t>(prev.x) * C, 0, static_cast<size_t>(std::min(win.x, prev.x2()) - prev.x) * C);
      if (prev.x2() > win.x2()) {
        const int from = std::max(win.x2(), prev.x);
        std::memset(row + static_cast<size_t>(from) * C, 0, static_cast<size_t>(prev.x2() - from) * C);
      }
    }
  }
  image->valid = whole ? ImageRect{} : win;
  uint8_t* out = image->data();
  const float gain = static_cast<float>(255.0 * opt.exposure);
  const std::vector<float>& gauss = GaussianTable();
  const size_t samples = n * C;
  // A contiguous slice of the Gaussian table per frame, chosen by seed and frame
  // (pixel p, channel k uses noise[p * C + k], windowed or not).
  const size_t span = gauss.size() > samples ? gauss.size() - samples : 1;
  const float* noise = gauss.data() +
      SplitMix64(opt.seed * 0x9E3779B97F4A7C15ull ^ SplitMix64(opt.frame_index)) % span;
  const float sigma = opt.noise_sigma > 0 ? static_cast<float>(opt.noise_sigma) : 0.f;
  // Rows of the window (the whole image: one run over every sample).
  const int row_count = whole ? 1 : win.height;
  for (int r = 0; r < row_count; ++r) {
    const size_t p0 = whole ? 0 : static_cast<size_t>(win.y + r) * W + win.x;
    const size_t p1 = whole ? n : p0 + win.width;
    if (C == 3) {
      size_t i = p0 * 3;
      const size_t end = p1 * 3;
#if defined(__SSE2__)
      // 16 values at a time; same arithmetic and clamping as the scalar loop.
      {
        const __m128 vg = _mm_set1_ps(gain), vs = _mm_set1_ps(sigma), vh = _mm_set1_ps(0.5f);
        const __m128 v0 = _mm_setzero_ps(), v255 = _mm_set1_ps(255.f);
        auto q = [&](size_t j) {
          const __m128 val = _mm_add_ps(_mm_add_ps(_mm_mul_ps(vg, _mm_loadu_ps(&rgb[j])),
                                                   _mm_mul_ps(vs, _mm_loadu_ps(noise + j))), vh);
          // std::min(255, std::max(0, val)), NaN -> 0 as in std::max(0.f, NaN).
          return _mm_cvttps_epi32(_mm_min_ps(_mm_max_ps(val, v0), v255));
        };
        for (; i + 16 <= end; i += 16) {
          const __m128i a = _mm_packs_epi32(q(i), q(i + 4)), b = _mm_packs_epi32(q(i + 8), q(i + 12));
          _mm_storeu_si128(reinterpret_cast<__m128i*>(out + i), _mm_packus_epi16(a, b));
        }
      }
#endif
      for (; i < end; ++i)
        out[i] = static_cast<uint8_t>(std::min(255.f, std::max(0.f, gain * rgb[i] + sigma * noise[i] + 0.5f)));
    } else {
      for (size_t p = p0; p < p1; ++p) {
        const float val = gain * (0.114f * rgb[p * 3] + 0.587f * rgb[p * 3 + 1] + 0.299f * rgb[p * 3 + 2]);
        out[p] = static_cast<uint8_t>(std::min(255.f, std::max(0.f, val + sigma * noise[p] + 0.5f)));
      }
    }
  }
}

// ---------------------------------------------------------------- scene building

int Scene::AddRect(const std::string& name, const Transform& T, double hx, double hy, const Material& m) {
  Primitive p;
  p.name = name;
  p.kind = ShapeKind::kRect;
  p.T_world_shape = T;
  p.half_x = hx;
  p.half_y = hy;
  p.material = m;
  prims_.push_back(p);
  return static_cast<int>(prims_.size()) - 1;
}

int Scene::AddDisc(const std::string& name, const Transform& T, double radius, const Material& m) {
  Primitive p;
  p.name = name;
  p.kind = ShapeKind::kDisc;
  p.T_world_shape = T;
  p.radius = radius;
  p.material = m;
  prims_.push_back(p);
  return static_cast<int>(prims_.size()) - 1;
}

int Scene::AddCylinder(const std::string& name, const Transform& T, double radius, double length,
                       const Material& m, bool caps) {
  Primitive p;
  p.name = name;
  p.kind = ShapeKind::kCylinder;
  p.T_world_shape = T;
  p.radius = radius;
  p.length = length;
  p.material = m;
  prims_.push_back(p);
  const int index = static_cast<int>(prims_.size()) - 1;
  if (caps) {
    // Outward normals: cap0 looks along -z, cap1 along +z.
    Transform T0 = T;
    T0.linear() = T.linear() * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
    prims_[AddDisc(name + "/cap0", T0, radius, m)].one_sided = true;
    Transform T1 = T;
    T1.translation() = T * Eigen::Vector3d(0, 0, length);
    prims_[AddDisc(name + "/cap1", T1, radius, m)].one_sided = true;
  }
  return index;
}

int Scene::AddSphere(const std::string& name, const Transform& T, double radius, const Material& m) {
  Primitive p;
  p.name = name;
  p.kind = ShapeKind::kSphere;
  p.T_world_shape = T;
  p.radius = radius;
  p.material = m;
  prims_.push_back(p);
  return static_cast<int>(prims_.size()) - 1;
}

void Scene::AddBox(const std::string& name, const Transform& T, const Eigen::Vector3d& size,
                   const Material& m) {
  const Eigen::Vector3d h = size / 2;
  // Faces with outward z (one-sided, so the hidden half is culled).
  auto face = [&](const char* tag, const Eigen::Matrix3d& R, double offset, double hx, double hy) {
    Transform F = Transform::Identity();
    F.linear() = offset >= 0 ? R : Eigen::Matrix3d(R * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
    F.translation() = R.col(2) * offset;
    prims_[AddRect(name + "/" + tag, T * F, hx, hy, m)].one_sided = true;
  };
  Eigen::Matrix3d Rz = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d Rx;  // face normal +x: columns y, z, x
  Rx << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  Eigen::Matrix3d Ry;  // face normal +y: columns z, x, y
  Ry << 0, 1, 0, 0, 0, 1, 1, 0, 0;
  face("+z", Rz, h.z(), h.x(), h.y());
  face("-z", Rz, -h.z(), h.x(), h.y());
  face("+x", Rx, h.x(), h.y(), h.z());
  face("-x", Rx, -h.x(), h.y(), h.z());
  face("+y", Ry, h.y(), h.z(), h.x());
  face("-y", Ry, -h.y(), h.z(), h.x());
}

int Scene::Find(const std::string& name) const {
  for (size_t i = 0; i < prims_.size(); ++i)
    if (prims_[i].name == name) return static_cast<int>(i);
  return -1;
}

}  // namespace vgrasp::sim
