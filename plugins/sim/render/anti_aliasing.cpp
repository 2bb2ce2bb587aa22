// Anti-aliasing: edge pixels and their sub-sample re-render (see anti_aliasing.h).
#include "render/anti_aliasing.h"

#include <algorithm>

#include "render/hit_kernels.h"
#include "vgrasp/error.h"

namespace vgrasp::sim::render {

void FindEdgePixels(const RayTable& table, const ImageRect& R, const int* __restrict region,
                    const uint8_t* tile_uniform, uint8_t* __restrict edge, std::vector<uint32_t>* edge_list) {
  const int W = table.width;
  const int ru1 = R.x2(), rv1 = R.y2();
  auto mark = [&](size_t p) __attribute__((always_inline)) {
    if (!edge[p]) edge[p] = 1, edge_list->push_back(static_cast<uint32_t>(p));
  };
  auto check = [&](int u, int v) __attribute__((always_inline)) {  // GCC kept it out of line
    const size_t p = static_cast<size_t>(v) * W + u;
    if (u + 1 < ru1 && region[p] != region[p + 1]) mark(p), mark(p + 1);
    if (v + 1 < rv1 && region[p] != region[p + W]) mark(p), mark(p + W);
    if (u + 1 < ru1 && v + 1 < rv1 && region[p] != region[p + W + 1]) mark(p), mark(p + W + 1);
  };
  const int tx0 = R.x / RayTable::kTile, tx1 = (R.x2() - 1) / RayTable::kTile;
  const int ty0 = R.y / RayTable::kTile, ty1 = (R.y2() - 1) / RayTable::kTile;
  for (int ty = ty0; ty <= ty1; ++ty) {
    for (int tx = tx0; tx <= tx1; ++tx) {
      const ImageRect T = table.TileRect(tx, ty, R);
      if (tile_uniform[ty * table.tiles_x + tx]) {
        // Inside a one-region tile no pair differs: only pairs reaching into
        // the next tiles (last column, last row) need a look.
        for (int v = T.y; v < T.y2(); ++v) check(T.x2() - 1, v);
        for (int u = T.x; u < T.x2() - 1; ++u) check(u, T.y2() - 1);
      } else {
        for (int v = T.y; v < T.y2(); ++v)
          for (int u = T.x; u < T.x2(); ++u) check(u, v);
      }
    }
  }
}

namespace {

// S sub-samples per pixel, a compile-time count so the hit loops have a fixed length.
template <int S>
void ResolveEdgePixelsOf(const RayTable& table, const std::vector<uint32_t>& edge_list,
                         const std::vector<CameraPrimitive>& prims, const std::vector<std::vector<int>>& tile_cands,
                         FrameShading& shading, float* bgr) {
  const int W = table.width;
  const float inv = 1.f / S;
  float sd[S];
  int sw[S];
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
    for (int c : cand) NearestHits<CylinderRoots::kDividedByTwoA>(prims[c], c, S, xs, ys, sd, sw);
    float acc[3] = {0, 0, 0};
    for (int k = 0; k < S; ++k) shading.AddSample(sw[k], xs[k], ys[k], sd[k], acc);
    bgr[p * 3 + 0] = acc[0] * inv;
    bgr[p * 3 + 1] = acc[1] * inv;
    bgr[p * 3 + 2] = acc[2] * inv;
  }
}

}  // namespace

void ResolveEdgePixels(const RayTable& table, const std::vector<uint32_t>& edge_list,
                       const std::vector<CameraPrimitive>& prims, const std::vector<std::vector<int>>& tile_cands,
                       FrameShading& shading, float* bgr) {
  if (table.lazy()) {
    // Lazy tables: the sub-sample rays of the tiles with edge pixels.
    int last = -1;
    for (const uint32_t pix : edge_list) {
      const int v = static_cast<int>(pix / table.width), u = static_cast<int>(pix % table.width);
      const int tile = (v / RayTable::kTile) * table.tiles_x + u / RayTable::kTile;
      if (tile != last) table.PrepareSamples(tile), last = tile;
    }
  }
  // RayTable allows 1, 4, 8 or 16 samples; 1 has no anti-aliasing.
  VGRASP_CHECK(table.samples == 4 || table.samples == 8 || table.samples == 16);
  switch (table.samples) {
    case 4: ResolveEdgePixelsOf<4>(table, edge_list, prims, tile_cands, shading, bgr); break;
    case 8: ResolveEdgePixelsOf<8>(table, edge_list, prims, tile_cands, shading, bgr); break;
    default: ResolveEdgePixelsOf<16>(table, edge_list, prims, tile_cands, shading, bgr); break;
  }
}

}  // namespace vgrasp::sim::render
