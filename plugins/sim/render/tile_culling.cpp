// Tile culling: footprint tests and tile-level occlusion (see tile_culling.h).
#include "render/tile_culling.h"

#include <algorithm>

#include "render/hit_kernels.h"

namespace vgrasp::sim::render {
namespace {

// Can any ray of the tile (normalised box tb) meet the footprint? Conservative.
inline bool Overlaps(const CameraPrimitive& p, const float* tb) {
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

// Tile-level occlusion: a rect or disc that every ray of the tile (normalised
// box tb: the four corner rays hit it, and it is convex) meets no deeper than
// zc hides every candidate whose nearest possible point is deeper than zc. Those
// can never be the nearest hit (nor tie with it) at any ray or sub-sample of the
// tile, so dropping them changes no pixel.
void CullOccluded(const std::vector<CameraPrimitive>& preps, const float* tb, std::vector<int>& cand) {
  float zocc = kInf;
  for (int c : cand) {
    const CameraPrimitive& p = preps[c];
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
    const CameraPrimitive& p = preps[c];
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

}  // namespace

void CollectCandidates(const std::vector<CameraPrimitive>& prims, const float* tile_box, std::vector<int>* cand) {
  for (size_t i = 0; i < prims.size(); ++i)
    if (Overlaps(prims[i], tile_box)) cand->push_back(static_cast<int>(i));
  if (cand->size() > 2) CullOccluded(prims, tile_box, *cand);
}

}  // namespace vgrasp::sim::render
