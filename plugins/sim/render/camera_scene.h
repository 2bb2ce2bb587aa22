// The scene as one frame's rays see it: every visible primitive expressed in
// the camera frame in floats (axes, origin, sizes), with a conservative screen
// footprint (normalised bounds and convex hull) and a lower bound of its depth,
// which the tile culling (tile_culling.h) tests against each tile's rays.
// One-sided faces whose back the camera sees are left out (back-face culling).
// Lengths in mm; a ray is (x, y, 1) in the camera frame, its hit depth t = z.
//
//   std::vector<CameraPrimitive> prims = PrepareScene(scene, T_world_cam);
#pragma once

#include <limits>
#include <vector>

#include "scene.h"

namespace vgrasp::sim::render {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNear = 1.0f;  // mm: hits closer than this are ignored

// A primitive expressed in the camera frame, in floats, ready for ray tests.
struct CameraPrimitive {
  ShapeKind kind;
  int index;               // in Scene::primitives()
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

  bool planar() const { return kind == ShapeKind::kRect || kind == ShapeKind::kDisc; }
};

std::vector<CameraPrimitive> PrepareScene(const Scene& scene, const Transform& T_world_cam);

}  // namespace vgrasp::sim::render
