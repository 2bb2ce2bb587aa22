// Ray–primitive intersection kernels: the depth t of a ray (x, y, 1) hitting a
// primitive in the camera frame (+inf for a miss), one ray at a time (HitRect,
// HitDisc, HitSphere, CylinderRays::Depth) and as a nearest-hit update over n
// rays (NearestHits), which the visibility pass runs over a tile row of pixel
// centres and the anti-aliasing over a pixel's sub-samples. The loops are written so the compiler vectorises them (planes)
// or in SSE2 (cylinders), with the same IEEE operations in the same order as
// the scalar forms, so every form gives the same bits.
//
//   NearestHits<CylinderRoots::kDividedByTwoA>(prim, c, n, xs, ys, depth, who);
#pragma once

#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "render/camera_scene.h"

namespace vgrasp::sim::render {

inline float Dot3(const float* a, float x, float y) { return a[0] * x + a[1] * y + a[2]; }

// Hit distance along the ray (x, y, 1) (t in units of z, i.e. the hit's depth), or +inf.
inline float HitRect(const CameraPrimitive& p, float x, float y) {
  const float den = Dot3(p.ez, x, y);
  const float t = p.ez_o / den;
  const float s = t * Dot3(p.ex, x, y) - p.ex_o;
  const float w = t * Dot3(p.ey, x, y) - p.ey_o;
  const bool hit = (t > kNear) & (std::fabs(s) <= p.hx) & (std::fabs(w) <= p.hy);
  return hit ? t : kInf;
}

inline float HitDisc(const CameraPrimitive& p, float x, float y) {
  const float den = Dot3(p.ez, x, y);
  const float t = p.ez_o / den;
  const float s = t * Dot3(p.ex, x, y) - p.ex_o;
  const float w = t * Dot3(p.ey, x, y) - p.ey_o;
  const bool hit = (t > kNear) & (s * s + w * w <= p.r * p.r);
  return hit ? t : kInf;
}

inline float HitSphere(const CameraPrimitive& p, float x, float y) {
  // |t r - c|² = R², r = (x, y, 1).
  const float A = x * x + y * y + 1;
  const float B = -2 * (x * p.o[0] + y * p.o[1] + p.o[2]);
  const float C = p.o[0] * p.o[0] + p.o[1] * p.o[1] + p.o[2] * p.o[2] - p.r * p.r;
  const float disc = B * B - 4 * A * C;
  if (disc < 0) return kInf;
  const float t = (-B - std::sqrt(disc)) / (2 * A);
  return t > kNear ? t : kInf;
}

// The cylinder's roots (-B ± sqrt(disc)) / 2A: the visibility pass multiplies by
// 0.5 / A, the sub-samples divide by 2A. The two differ in the last bit; both
// are kept because renders are pinned byte for byte (tests/sim/test_render_golden.cpp:
// one form for both passes changes 9 of its 110 renders).
enum class CylinderRoots { kTimesHalfInverseA, kDividedByTwoA };

// A cylinder's side surface in its own frame: ray origin O, direction D = R^T (x, y, 1).
struct CylinderRays {
  float ex0, ex1, ex2, ey0, ey1, ey2, ez0, ez1, ez2;
  float Ox, Oy, Oz, C, len;
  explicit CylinderRays(const CameraPrimitive& p)
      : ex0(p.ex[0]), ex1(p.ex[1]), ex2(p.ex[2]), ey0(p.ey[0]), ey1(p.ey[1]), ey2(p.ey[2]),
        ez0(p.ez[0]), ez1(p.ez[1]), ez2(p.ez[2]), Ox(-p.ex_o), Oy(-p.ey_o), Oz(-p.ez_o),
        C(Ox * Ox + Oy * Oy - p.r * p.r), len(p.len) {}

  // Branch-free: the nearer root on the cylinder's length, else the farther one (inside of a tube).
  template <CylinderRoots F>
  float Depth(float x, float y) const {
    const float Dx = ex0 * x + ex1 * y + ex2, Dy = ey0 * x + ey1 * y + ey2;
    const float Dz = ez0 * x + ez1 * y + ez2;
    const float A = Dx * Dx + Dy * Dy;
    const float B = 2 * (Ox * Dx + Oy * Dy);
    const float disc = B * B - 4 * A * C;
    const bool ok = !(disc < 0) & !(A < 1e-12f);
    const float sq = std::sqrt(ok ? disc : 0.f);
    float t1, t2;
    if (F == CylinderRoots::kTimesHalfInverseA) {
      const float inv2a = 0.5f / (ok ? A : 1.f);
      t1 = (-B - sq) * inv2a, t2 = (-B + sq) * inv2a;
    } else {
      const float two_a = ok ? 2 * A : 1.f;
      t1 = (-B - sq) / two_a, t2 = (-B + sq) / two_a;
    }
    const float h1 = Oz + t1 * Dz, h2 = Oz + t2 * Dz;
    const bool v1 = ok & (t1 > kNear) & (h1 >= 0) & (h1 <= len);
    const bool v2 = ok & (t2 > kNear) & (h2 >= 0) & (h2 <= len);
    return v1 ? t1 : (v2 ? t2 : kInf);
  }

#if defined(__SSE2__)
  // Depth() for four rays with the nearest-hit update of d and w (candidate c).
  template <CylinderRoots F>
  void Nearest4(int c, const float* xs, const float* ys, float* d, int* w) const {
    const __m128 x = _mm_loadu_ps(xs), y = _mm_loadu_ps(ys);
    auto dot = [&](float a0, float a1, float a2) {
      return _mm_add_ps(_mm_add_ps(_mm_mul_ps(_mm_set1_ps(a0), x), _mm_mul_ps(_mm_set1_ps(a1), y)), _mm_set1_ps(a2));
    };
    const __m128 Dx = dot(ex0, ex1, ex2), Dy = dot(ey0, ey1, ey2), Dz = dot(ez0, ez1, ez2);
    const __m128 A = _mm_add_ps(_mm_mul_ps(Dx, Dx), _mm_mul_ps(Dy, Dy));
    const __m128 B = _mm_mul_ps(_mm_set1_ps(2.f),
                                _mm_add_ps(_mm_mul_ps(_mm_set1_ps(Ox), Dx), _mm_mul_ps(_mm_set1_ps(Oy), Dy)));
    const __m128 disc = _mm_sub_ps(_mm_mul_ps(B, B), _mm_mul_ps(_mm_mul_ps(_mm_set1_ps(4.f), A), _mm_set1_ps(C)));
    // !(disc < 0) and !(A < 1e-12), as in Depth().
    const __m128 ok = _mm_and_ps(_mm_cmpnlt_ps(disc, _mm_setzero_ps()), _mm_cmpnlt_ps(A, _mm_set1_ps(1e-12f)));
    if (_mm_movemask_ps(ok) == 0) return;  // no ray of the four meets the tube
    auto sel = [](__m128 m, __m128 a, __m128 b) { return _mm_or_ps(_mm_and_ps(m, a), _mm_andnot_ps(m, b)); };
    const __m128 sq = _mm_sqrt_ps(_mm_and_ps(ok, disc));
    const __m128 nB = _mm_xor_ps(B, _mm_set1_ps(-0.f));
    __m128 t1, t2;
    if (F == CylinderRoots::kTimesHalfInverseA) {
      const __m128 inv2a = _mm_div_ps(_mm_set1_ps(0.5f), sel(ok, A, _mm_set1_ps(1.f)));
      t1 = _mm_mul_ps(_mm_sub_ps(nB, sq), inv2a), t2 = _mm_mul_ps(_mm_add_ps(nB, sq), inv2a);
    } else {
      const __m128 two_a = sel(ok, _mm_mul_ps(_mm_set1_ps(2.f), A), _mm_set1_ps(1.f));
      t1 = _mm_div_ps(_mm_sub_ps(nB, sq), two_a), t2 = _mm_div_ps(_mm_add_ps(nB, sq), two_a);
    }
    const __m128 vOz = _mm_set1_ps(Oz), vlen = _mm_set1_ps(len), vnear = _mm_set1_ps(kNear), z = _mm_setzero_ps();
    const __m128 h1 = _mm_add_ps(vOz, _mm_mul_ps(t1, Dz)), h2 = _mm_add_ps(vOz, _mm_mul_ps(t2, Dz));
    const __m128 v1 = _mm_and_ps(_mm_and_ps(ok, _mm_cmpgt_ps(t1, vnear)), _mm_and_ps(_mm_cmpge_ps(h1, z), _mm_cmple_ps(h1, vlen)));
    const __m128 v2 = _mm_and_ps(_mm_and_ps(ok, _mm_cmpgt_ps(t2, vnear)), _mm_and_ps(_mm_cmpge_ps(h2, z), _mm_cmple_ps(h2, vlen)));
    const __m128 t = sel(v1, t1, sel(v2, t2, _mm_set1_ps(kInf)));
    const __m128 dold = _mm_loadu_ps(d);
    const __m128 closer = _mm_cmplt_ps(t, dold);
    _mm_storeu_ps(d, sel(closer, t, dold));
    const __m128i cm = _mm_castps_si128(closer);
    const __m128i wold = _mm_loadu_si128(reinterpret_cast<const __m128i*>(w));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(w),
                     _mm_or_si128(_mm_and_si128(cm, _mm_set1_epi32(c)), _mm_andnot_si128(cm, wold)));
  }
#endif
};

// HitRect() / HitDisc() over n rays with the nearest-hit update: a strictly
// nearer hit wins (the first candidate on ties). Local copies of the plane, so
// nothing aliases the buffers and the loop vectorises.
template <class Inside>
[[gnu::always_inline]] inline void NearestPlanarHits(const CameraPrimitive& p, int c, int n, const float* __restrict xs,
                              const float* __restrict ys, float* __restrict d, int* __restrict w, Inside inside) {
  const float ex0 = p.ex[0], ex1 = p.ex[1], ex2 = p.ex[2];
  const float ey0 = p.ey[0], ey1 = p.ey[1], ey2 = p.ey[2];
  const float ez0 = p.ez[0], ez1 = p.ez[1], ez2 = p.ez[2];
  const float ex_o = p.ex_o, ey_o = p.ey_o, ez_o = p.ez_o;
  for (int k = 0; k < n; ++k) {
    const float x = xs[k], y = ys[k];
    const float t = ez_o / (ez0 * x + ez1 * y + ez2);
    const float su = t * (ex0 * x + ex1 * y + ex2) - ex_o;
    const float sv = t * (ey0 * x + ey1 * y + ey2) - ey_o;
    const bool closer = (t > kNear) & inside(su, sv) & (t < d[k]);
    d[k] = closer ? t : d[k];
    w[k] = closer ? c : w[k];
  }
}

struct InsideRect {
  float hx, hy;
  bool operator()(float su, float sv) const { return (std::fabs(su) <= hx) & (std::fabs(sv) <= hy); }
};
struct InsideDisc {
  float r2;
  bool operator()(float su, float sv) const { return su * su + sv * sv <= r2; }
};

// The nearest hit so far over n rays (xs, ys): depth d, candidate w (-1: none);
// candidate c = p replaces it where strictly nearer.
template <CylinderRoots F>
[[gnu::always_inline]] inline void NearestHits(const CameraPrimitive& p, int c, int n, const float* __restrict xs,
                        const float* __restrict ys, float* __restrict d, int* __restrict w) {
  switch (p.kind) {
    case ShapeKind::kRect: NearestPlanarHits(p, c, n, xs, ys, d, w, InsideRect{p.hx, p.hy}); break;
    case ShapeKind::kDisc: NearestPlanarHits(p, c, n, xs, ys, d, w, InsideDisc{p.r * p.r}); break;
    case ShapeKind::kCylinder: {
      const CylinderRays cyl(p);
      int k = 0;
#if defined(__SSE2__)
      // GCC leaves the scalar loop below scalar (sqrt and selects): four rays at a time.
      for (; k + 4 <= n; k += 4) cyl.Nearest4<F>(c, xs + k, ys + k, d + k, w + k);
#endif
      for (; k < n; ++k) {
        const float t = cyl.Depth<F>(xs[k], ys[k]);
        const bool closer = t < d[k];
        d[k] = closer ? t : d[k];
        w[k] = closer ? c : w[k];
      }
      break;
    }
    case ShapeKind::kSphere:
      for (int k = 0; k < n; ++k) {
        const float t = HitSphere(p, xs[k], ys[k]);
        if (t < d[k]) d[k] = t, w[k] = c;
      }
      break;
  }
}

}  // namespace vgrasp::sim::render
