// vgrasp::sim::Scene — what the simulator's software renderer draws: planar
// textured rectangles and discs, cylinders and spheres, one directional light.
// Poses are in `world` (floor frame, z up), lengths in mm. Solids such as boxes
// are built from rectangles (AddBox). The renderer (renderer.h) casts, for every
// pixel, the ray the camera model gives and shades the nearest hit.
//
//   Scene scene;
//   scene.AddRect("mark", T_world_mark, 50, 50, Material::Solid({0.8, 0.1, 0.1}));
//   scene.AddBox("stand", T_world_stand, {200, 200, 1000}, Material::Solid({0.4, 0.4, 0.45}));
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "vgrasp/math/rigid_transform.h"

namespace vgrasp::sim {

enum class TextureKind {
  kSolid,    // albedo everywhere
  kChecker,  // squares of `cell_mm` alternating albedo / albedo2, from the rect's corner
  kNoise,    // albedo modulated by a tileable value-noise texture of scale `cell_mm`
};

struct Material {
  Eigen::Vector3f albedo{0.7f, 0.7f, 0.7f};   // RGB reflectance, 0..1
  Eigen::Vector3f albedo2{0.1f, 0.1f, 0.1f};  // checker's second colour
  TextureKind texture = TextureKind::kSolid;
  float cell_mm = 100;
  float noise_amplitude = 0.25f;   // kNoise: ± fraction of albedo
  float emission = 0;              // added light independent of the sun (0..1)

  static Material Solid(const Eigen::Vector3f& rgb) {
    Material m;
    m.albedo = rgb;
    return m;
  }
  static Material Checker(const Eigen::Vector3f& a, const Eigen::Vector3f& b, float cell_mm) {
    Material m;
    m.albedo = a;
    m.albedo2 = b;
    m.texture = TextureKind::kChecker;
    m.cell_mm = cell_mm;
    return m;
  }
  static Material Noise(const Eigen::Vector3f& rgb, float scale_mm, float amplitude) {
    Material m;
    m.albedo = rgb;
    m.texture = TextureKind::kNoise;
    m.cell_mm = scale_mm;
    m.noise_amplitude = amplitude;
    return m;
  }
};

enum class ShapeKind { kRect, kDisc, kCylinder, kSphere };

// Shape frames: rect and disc lie in their frame's z = 0 plane (rect: |x| <= half_x,
// |y| <= half_y; disc: radius); a cylinder's axis is its frame's z from 0 to
// `length`; a sphere is centred at its frame's origin.
struct Primitive {
  std::string name;
  ShapeKind kind = ShapeKind::kRect;
  Transform T_world_shape = Transform::Identity();
  double half_x = 0, half_y = 0;   // rect (mm)
  double radius = 0, length = 0;   // disc / cylinder / sphere (mm)
  Material material;
  bool visible = true;
  // Rect/disc faces of closed solids: seen only from the side their z axis
  // points to (back faces are culled before ray casting).
  bool one_sided = false;
};

struct Light {
  Eigen::Vector3d direction_to_light_in_world{0.3, -0.2, 1.0};  // normalised on use
  double ambient = 0.35;
  double diffuse = 0.65;
};

class Scene {
 public:
  int AddRect(const std::string& name, const Transform& T_world_rect, double half_x, double half_y,
              const Material& m);
  int AddDisc(const std::string& name, const Transform& T_world_disc, double radius, const Material& m);
  int AddCylinder(const std::string& name, const Transform& T_world_cyl, double radius, double length,
                  const Material& m, bool caps = true);
  int AddSphere(const std::string& name, const Transform& T_world_center, double radius, const Material& m);
  // Six rectangles; T_world_box is the box centre, size_mm its full extents along x, y, z.
  void AddBox(const std::string& name, const Transform& T_world_box, const Eigen::Vector3d& size_mm,
              const Material& m);

  std::vector<Primitive>& primitives() { return prims_; }
  const std::vector<Primitive>& primitives() const { return prims_; }
  Primitive& at(int index) { return prims_[index]; }
  // Index of the first primitive with this name, or -1.
  int Find(const std::string& name) const;

  Light light;
  Eigen::Vector3f background{0.05f, 0.05f, 0.06f};  // where no ray hits anything

 private:
  std::vector<Primitive> prims_;
};

}  // namespace vgrasp::sim
