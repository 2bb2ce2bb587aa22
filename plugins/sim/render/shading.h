// Shading of one frame: Lambertian light (ambient + diffuse · max(0, n·l)) times
// the material's albedo (solid, checker or value noise) plus its emission, in
// linear BGR floats, 0..1 nominal. One planar shader serves the rects and discs
// (one normal, so one Lambert factor per primitive and frame: their colours are
// per-primitive constants and, for noise, a 256-entry colour table per texel
// value), one curved shader the cylinders and spheres; both passes — pixel
// centres and anti-aliasing sub-samples — shade through them.
//
// A hit's region (primitive * 2, + 1 on a checker's second colour; kNoRegion
// for the background) tells the anti-aliasing where a pixel has an edge.
//
//   FrameShading shading(prims, scene, T_world_cam, &scratch);
//   shading.ShadeRun(c, rx, ry, depth, a, e, bgr, region);   // centre rays
//   shading.AddSample(c, x, y, t, acc_bgr);                   // a sub-sample
#pragma once

#include <cstdint>
#include <vector>

#include "render/camera_scene.h"

namespace vgrasp::sim::render {

constexpr int kNoRegion = -1;

// How a noise texel's modulation `mod` enters the colour. The centre pass
// modulates the lit colour, the sub-samples light the modulated albedo (the
// general shading's order); they differ in the last bit, and both are kept
// because renders are pinned byte for byte (tests/sim/test_render_golden.cpp:
// the centre form for the sub-samples too changes 1 of its 110 renders).
enum class NoiseColourForm {
  kLitThenModulated,   // ((albedo · light + emission) − emission) · mod + emission
  kModulatedThenLit,   // albedo · mod · light + emission
};

class FrameShading {
 public:
  // Noise colour tables are kept in the two buffers (reused between frames).
  FrameShading(const std::vector<CameraPrimitive>& prims, const Scene& scene, const Transform& T_world_cam,
               std::vector<float>* centre_tables, std::vector<float>* sample_tables);

  // Centre rays: pixels [a, e) of a tile row, all nearest-hit by candidate c
  // (< 0: none) at depths depth[i] along rays (rx[i], ry[i]); writes bgr[3 i ..]
  // and region[i].
  void ShadeRun(int c, const float* rx, const float* ry, const float* depth, int a, int e, float* bgr,
                int* region);
  // A sub-sample: adds the BGR colour of the hit of candidate c (< 0: none) at
  // depth t along ray (x, y) to acc.
  void AddSample(int c, float x, float y, float t, float* acc);

 private:
  // A rect's or disc's colours, and the plane's axes for texture coordinates.
  struct PlanarShader {
    bool planar = false;
    TextureKind texture = TextureKind::kSolid;
    int region = 0;
    float c1[3] = {0, 0, 0}, c2[3] = {0, 0, 0};  // lit albedo, albedo2 (BGR)
    float light = 0;                             // ambient + diffuse · max(0, n·l)
    float ex[3] = {0, 0, 0}, ey[3] = {0, 0, 0}, ex_o = 0, ey_o = 0;
    float off_u = 0, off_v = 0;                  // rect: from its centre to its corner
    float cell_mm = 1, texels_per_mm = 1;

    // Texture coordinates (mm) of the hit at depth t on ray (x, y).
    float U(float x, float y, float t) const { return t * (ex[0] * x + ex[1] * y + ex[2]) - ex_o + off_u; }
    float V(float x, float y, float t) const { return t * (ey[0] * x + ey[1] * y + ey[2]) - ey_o + off_v; }
    bool CheckerOdd(float u, float v) const;
  };
  // Per primitive and form, built on a frame's first use.
  class NoiseColours {
   public:
    NoiseColours(std::vector<float>* storage, size_t n_prims, NoiseColourForm form);
    const float* Get(int c, const PlanarShader& ps, const Material& m);

   private:
    float* storage_;
    std::vector<uint8_t> ready_;
    NoiseColourForm form_;
  };

  void ShadeCurved(const CameraPrimitive& p, float x, float y, float t, float* bgr, int* region) const;
  void ShadeNoiseRun(const PlanarShader& ps, const float* colours, const float* rx, const float* ry,
                     const float* depth, int a, int e, float* bgr, int* region) const;

  const std::vector<CameraPrimitive>& prims_;
  std::vector<PlanarShader> planar_;
  float light_cam_[3];
  float ambient_, diffuse_;
  float background_[3];  // BGR
  const uint8_t* noise_texture_;
  NoiseColours centre_noise_, sample_noise_;
};

}  // namespace vgrasp::sim::render
