// FrameShading: the planar and curved shaders of one frame (see shading.h).
#include "render/shading.h"

#include <algorithm>
#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <Eigen/Core>

#include "render/hit_kernels.h"
#include "render/value_noise.h"

namespace vgrasp::sim::render {

FrameShading::NoiseColours::NoiseColours(std::vector<float>* storage, size_t n_prims, NoiseColourForm form)
    : ready_(n_prims, 0), form_(form) {
  storage->resize(n_prims * 256 * 3);
  storage_ = storage->data();
}

const float* FrameShading::NoiseColours::Get(int c, const PlanarShader& ps, const Material& m) {
  float* lut = &storage_[static_cast<size_t>(c) * 256 * 3];
  if (ready_[c]) return lut;
  ready_[c] = 1;
  const float em = m.emission, amp = m.noise_amplitude;
  for (int b = 0; b < 256; ++b) {
    const float mod = 1.f + amp * TexelValue(static_cast<uint8_t>(b));
    for (int k = 0; k < 3; ++k)
      lut[3 * b + k] = form_ == NoiseColourForm::kLitThenModulated ? (ps.c1[k] - em) * mod + em
                                                                    : m.albedo[2 - k] * mod * ps.light + em;
  }
  return lut;
}

bool FrameShading::PlanarShader::CheckerOdd(float u, float v) const {
  return (FastFloor(u / cell_mm) + FastFloor(v / cell_mm)) & 1;
}

FrameShading::FrameShading(const std::vector<CameraPrimitive>& prims, const Scene& scene,
                           const Transform& T_world_cam, std::vector<float>* centre_tables,
                           std::vector<float>* sample_tables)
    : prims_(prims),
      planar_(prims.size()),
      ambient_(static_cast<float>(scene.light.ambient)),
      diffuse_(static_cast<float>(scene.light.diffuse)),
      noise_texture_(NoiseTexture().data()),
      centre_noise_(centre_tables, prims.size(), NoiseColourForm::kLitThenModulated),
      sample_noise_(sample_tables, prims.size(), NoiseColourForm::kModulatedThenLit) {
  const Eigen::Vector3d l_cam =
      (T_world_cam.linear().transpose() * scene.light.direction_to_light_in_world).normalized();
  for (int k = 0; k < 3; ++k) {
    light_cam_[k] = static_cast<float>(l_cam[k]);
    background_[k] = scene.background[2 - k];
  }
  for (size_t i = 0; i < prims.size(); ++i) {
    const CameraPrimitive& p = prims[i];
    if (!p.planar()) continue;
    // Facing the camera: the normal points to the camera's side (origin).
    const float sgn = p.ez_o > 0 ? -1.f : 1.f;
    const float nl = sgn * (p.ez[0] * light_cam_[0] + p.ez[1] * light_cam_[1] + p.ez[2] * light_cam_[2]);
    const Material& m = *p.material;
    PlanarShader& ps = planar_[i];
    ps.planar = true;
    ps.texture = m.texture;
    ps.region = p.index * 2;
    ps.light = ambient_ + diffuse_ * std::max(0.f, nl);
    for (int k = 0; k < 3; ++k) {
      ps.c1[k] = m.albedo[2 - k] * ps.light + m.emission;
      ps.c2[k] = m.albedo2[2 - k] * ps.light + m.emission;
      ps.ex[k] = p.ex[k];
      ps.ey[k] = p.ey[k];
    }
    ps.ex_o = p.ex_o;
    ps.ey_o = p.ey_o;
    ps.off_u = p.kind == ShapeKind::kRect ? p.hx : 0.f;
    ps.off_v = p.kind == ShapeKind::kRect ? p.hy : 0.f;
    ps.cell_mm = m.cell_mm;
    ps.texels_per_mm = kNoisePerCell / m.cell_mm;
  }
}

// Cylinders and spheres: normal and texture coordinates per hit.
void FrameShading::ShadeCurved(const CameraPrimitive& p, float x, float y, float t, float* bgr, int* region) const {
  const float P[3] = {t * x, t * y, t};
  float n[3] = {0, 0, -1};
  float u = 0, v = 0;  // texture coordinates (mm)
  if (p.kind == ShapeKind::kCylinder) {
    const float Lx = t * Dot3(p.ex, x, y) - p.ex_o, Ly = t * Dot3(p.ey, x, y) - p.ey_o;
    const float Lz = t * Dot3(p.ez, x, y) - p.ez_o;
    for (int k = 0; k < 3; ++k) n[k] = (p.ex[k] * Lx + p.ey[k] * Ly) / p.r;
    u = p.material->texture == TextureKind::kSolid ? 0.f : std::atan2(Ly, Lx) * p.r;
    v = Lz;
  } else {  // sphere
    for (int k = 0; k < 3; ++k) n[k] = (P[k] - p.o[k]) / p.r;
    u = P[0] - p.o[0];
    v = P[1] - p.o[1];
  }
  // Face the camera (the inside of a tube).
  if (n[0] * x + n[1] * y + n[2] > 0) n[0] = -n[0], n[1] = -n[1], n[2] = -n[2];
  const float lambert = std::max(0.f, n[0] * light_cam_[0] + n[1] * light_cam_[1] + n[2] * light_cam_[2]);
  const Material& m = *p.material;
  const float shade = ambient_ + diffuse_ * lambert;
  *region = p.index * 2;
  const float* albedo = m.albedo.data();
  float mod = 1.f;
  if (m.texture == TextureKind::kChecker) {
    if ((FastFloor(u / m.cell_mm) + FastFloor(v / m.cell_mm)) & 1) {
      albedo = m.albedo2.data();
      *region += 1;
    }
  } else if (m.texture == TextureKind::kNoise) {
    mod = 1.f + m.noise_amplitude * TexelValue(noise_texture_[TexelIndex(u, v, kNoisePerCell / m.cell_mm)]);
  }
  for (int k = 0; k < 3; ++k) bgr[2 - k] = albedo[k] * mod * shade + m.emission;
}

void FrameShading::ShadeRun(int c, const float* __restrict rx, const float* __restrict ry,
                            const float* __restrict depth, int a, int e, float* __restrict bgr,
                            int* __restrict region) {
  if (c < 0) {
    for (int i = a; i < e; ++i) {
      float* out = &bgr[3 * i];
      out[0] = background_[0], out[1] = background_[1], out[2] = background_[2];
      region[i] = kNoRegion;
    }
    return;
  }
  const CameraPrimitive& p = prims_[c];
  const PlanarShader& ps = planar_[c];
  if (!ps.planar) {
    for (int i = a; i < e; ++i) ShadeCurved(p, rx[i], ry[i], depth[i], &bgr[3 * i], &region[i]);
  } else if (ps.texture == TextureKind::kSolid) {
    for (int i = a; i < e; ++i) {
      float* out = &bgr[3 * i];
      out[0] = ps.c1[0], out[1] = ps.c1[1], out[2] = ps.c1[2];
      region[i] = ps.region;
    }
  } else if (ps.texture == TextureKind::kChecker) {
    for (int i = a; i < e; ++i) {
      const float x = rx[i], y = ry[i], t = depth[i];
      const bool odd = ps.CheckerOdd(ps.U(x, y, t), ps.V(x, y, t));
      const float* cc = odd ? ps.c2 : ps.c1;
      float* out = &bgr[3 * i];
      out[0] = cc[0], out[1] = cc[1], out[2] = cc[2];
      region[i] = ps.region + (odd ? 1 : 0);
    }
  } else {
    ShadeNoiseRun(ps, centre_noise_.Get(c, ps, *p.material), rx, ry, depth, a, e, bgr, region);
  }
}

// Noise-textured plane: colour from the table by texel value.
void FrameShading::ShadeNoiseRun(const PlanarShader& ps, const float* colours, const float* __restrict rx,
                                 const float* __restrict ry, const float* __restrict depth, int a, int e,
                                 float* __restrict bgr, int* __restrict region) const {
  const uint8_t* tex = noise_texture_;
  int i = a;
#if defined(__SSE2__)
  // Four pixels at a time: PlanarShader::U/V and TexelIndex in the same IEEE
  // operations and order, so bit-identical to the scalar loop below.
  {
    const __m128 vex0 = _mm_set1_ps(ps.ex[0]), vex1 = _mm_set1_ps(ps.ex[1]), vex2 = _mm_set1_ps(ps.ex[2]);
    const __m128 vey0 = _mm_set1_ps(ps.ey[0]), vey1 = _mm_set1_ps(ps.ey[1]), vey2 = _mm_set1_ps(ps.ey[2]);
    const __m128 vexo = _mm_set1_ps(ps.ex_o), veyo = _mm_set1_ps(ps.ey_o);
    const __m128 voffu = _mm_set1_ps(ps.off_u), voffv = _mm_set1_ps(ps.off_v);
    const __m128 vscale = _mm_set1_ps(ps.texels_per_mm);
    const __m128i vmask = _mm_set1_epi32(kNoiseN - 1);
    auto floor_mask = [&](__m128 f) {
      const __m128i fi = _mm_cvttps_epi32(f);
      // FastFloor: minus one where truncation rounded up.
      const __m128i adj = _mm_castps_si128(_mm_cmplt_ps(f, _mm_cvtepi32_ps(fi)));
      return _mm_and_si128(_mm_add_epi32(fi, adj), vmask);
    };
    alignas(16) int32_t idx[4];
    for (; i + 4 <= e; i += 4) {
      const __m128 x = _mm_loadu_ps(rx + i), y = _mm_loadu_ps(ry + i), t = _mm_loadu_ps(depth + i);
      const __m128 du = _mm_add_ps(_mm_add_ps(_mm_mul_ps(vex0, x), _mm_mul_ps(vex1, y)), vex2);
      const __m128 dv = _mm_add_ps(_mm_add_ps(_mm_mul_ps(vey0, x), _mm_mul_ps(vey1, y)), vey2);
      const __m128 su = _mm_add_ps(_mm_sub_ps(_mm_mul_ps(t, du), vexo), voffu);
      const __m128 sv = _mm_add_ps(_mm_sub_ps(_mm_mul_ps(t, dv), veyo), voffv);
      const __m128i ti = floor_mask(_mm_mul_ps(su, vscale));
      const __m128i tj = floor_mask(_mm_mul_ps(sv, vscale));
      _mm_store_si128(reinterpret_cast<__m128i*>(idx), _mm_add_epi32(_mm_slli_epi32(tj, 9), ti));
      for (int q = 0; q < 4; ++q) {
        const float* col = &colours[3 * tex[idx[q]]];
        float* out = &bgr[3 * (i + q)];
        out[0] = col[0], out[1] = col[1], out[2] = col[2];
        region[i + q] = ps.region;
      }
    }
  }
#endif
  for (; i < e; ++i) {
    const float x = rx[i], y = ry[i], t = depth[i];
    const float* col = &colours[3 * tex[TexelIndex(ps.U(x, y, t), ps.V(x, y, t), ps.texels_per_mm)]];
    float* out = &bgr[3 * i];
    out[0] = col[0], out[1] = col[1], out[2] = col[2];
    region[i] = ps.region;
  }
}

void FrameShading::AddSample(int c, float x, float y, float t, float* acc) {
  const float* col = background_;
  float curved[3];
  if (c >= 0) {
    const PlanarShader& ps = planar_[c];
    if (!ps.planar) {
      int region;
      ShadeCurved(prims_[c], x, y, t, curved, &region);
      col = curved;
    } else if (ps.texture == TextureKind::kSolid) {
      col = ps.c1;
    } else if (ps.texture == TextureKind::kChecker) {
      col = ps.CheckerOdd(ps.U(x, y, t), ps.V(x, y, t)) ? ps.c2 : ps.c1;
    } else {
      const float* colours = sample_noise_.Get(c, ps, *prims_[c].material);
      col = &colours[3 * noise_texture_[TexelIndex(ps.U(x, y, t), ps.V(x, y, t), ps.texels_per_mm)]];
    }
  }
  acc[0] += col[0], acc[1] += col[1], acc[2] += col[2];
}

}  // namespace vgrasp::sim::render
