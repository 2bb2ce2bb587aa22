// Box-filter anti-aliasing of edge pixels: a pixel whose region (primitive,
// checker cell; see shading.h) differs from its right, lower or lower-right
// neighbour is re-rendered, with its neighbour, from the ray table's
// sub-sample rays: nearest hit per sub-sample among the tile's candidates,
// shaded by the same shaders as the pixel centres, averaged.
#pragma once

#include <cstdint>
#include <vector>

#include "render/camera_scene.h"
#include "render/ray_table.h"
#include "render/shading.h"

namespace vgrasp::sim::render {

// Marks (edge[p] = 1; all 0 on entry) and lists the edge pixels of R: only
// pairs inside R are compared (outside it `region` holds older frames). A tile
// flagged in tile_uniform (one region) is only compared with its neighbours.
void FindEdgePixels(const RayTable& table, const ImageRect& R, const int* region, const uint8_t* tile_uniform,
                    uint8_t* edge, std::vector<uint32_t>* edge_list);

// Overwrites each listed pixel of bgr (linear BGR frame) with the mean of its sub-samples.
void ResolveEdgePixels(const RayTable& table, const std::vector<uint32_t>& edge_list,
                       const std::vector<CameraPrimitive>& prims, const std::vector<std::vector<int>>& tile_cands,
                       FrameShading& shading, float* bgr);

}  // namespace vgrasp::sim::render
