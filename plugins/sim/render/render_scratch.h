// Per-thread scratch buffers of the renderer, reused between frames (no
// allocations, no page faults per frame), reached through one thread-local
// lookup per frame. Buffers only grow: cameras of different sizes share them.
#pragma once

#include <cstdint>
#include <vector>

#include "render/no_init_allocator.h"

namespace vgrasp::sim::render {

struct RenderScratch {
  std::vector<int, NoInitAllocator<int>> region;  // no memset: every pixel of a frame's R is written
  std::vector<std::vector<int>> tile_cands;       // candidate primitives per tile
  std::vector<uint8_t> tile_uniform;              // every pixel of the tile in one region
  std::vector<float> noise_colours, noise_colours_aa;  // FrameShading's tables
  std::vector<uint8_t> edge;                      // all 0 between frames (cleared through edge_list)
  std::vector<uint32_t> edge_list;
  std::vector<float> depth;                       // one tile's nearest hits
  std::vector<int> who;
  RayVector rgb, blur_one;                        // linear BGR frames: no memset, huge pages
};

inline RenderScratch& ThreadScratch() {
  thread_local RenderScratch scratch;
  return scratch;
}

}  // namespace vgrasp::sim::render
