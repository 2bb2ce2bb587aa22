// Per-tile candidate lists: the primitives that can meet any ray of a 16x16
// pixel tile (footprint against the tile's ray box, see camera_scene.h), minus
// those hidden behind a plane that covers the whole tile. Conservative: a
// dropped primitive is the nearest hit of no ray of the tile, nor ties with it.
#pragma once

#include <vector>

#include "render/camera_scene.h"

namespace vgrasp::sim::render {

// Appends to *cand the indices (into prims) of the tile's candidates, in
// scene order. tile_box: the tile's normalised ray bounds [xmin, xmax, ymin, ymax].
void CollectCandidates(const std::vector<CameraPrimitive>& prims, const float* tile_box, std::vector<int>* cand);

}  // namespace vgrasp::sim::render
