// vgrasp::sim::Renderer — CPU ray casting through a camera model.
//
// For each output pixel the ray is the camera model's own Unproject of that
// (real, distorted) pixel, so every model's distortion is reproduced exactly:
// for radial2 that is the closed-form eq. 5 ideal pixel. Rays are computed once
// per camera into a RayTable (pixel centres plus N anti-aliasing sub-samples
// per pixel, and the bounds of 16x16-pixel tiles in normalised coordinates);
// the sub-sample rays are bilinear in the tile's exact centre rays (error
// <= 1.5e-3 px even for the tests' strong lenses, see RayTable::ComputeSamples).
// A frame is then: per tile, the primitives whose projected footprint (convex
// hull of a conservative solid, clipped at the near plane) can meet its rays;
// a visibility pass (nearest hit per pixel centre); Lambertian shading; pixels
// whose hit region (primitive, checker cell) differs from a neighbour's are
// re-rendered with the N sub-samples (box-filter anti-aliasing); then exposure
// and sensor noise (deterministic for a seed and frame index).
//
//   RayTable table = RayTable::Build(camera);             // once per camera model
//   Image img = Render(scene, table, T_world_cam, options);
#pragma once

#include <cstdint>
#include <cstdlib>
#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "scene.h"
#include "vgrasp/camera/camera_model.h"
#include "vgrasp/image.h"

namespace vgrasp::sim {

// std::allocator that leaves elements uninitialised (no memset, and pages a
// lazy ray table never needs are never touched). Blocks of 2 MB and more are
// 2 MB aligned and marked for transparent huge pages where the kernel offers
// them (madvise mode): a ray table's first touch then costs a few faults, not
// one per 4 KB page (page faults are expensive on virtual machines).
template <typename T>
struct NoInitAllocator : std::allocator<T> {
  static constexpr size_t kHuge = size_t(1) << 21;
  template <typename U>
  struct rebind {
    using other = NoInitAllocator<U>;
  };
  NoInitAllocator() = default;
  template <typename U>
  NoInitAllocator(const NoInitAllocator<U>&) {}
  T* allocate(size_t n) {
    const size_t bytes = n * sizeof(T);
    if (bytes < kHuge) return std::allocator<T>::allocate(n);
    void* p = std::aligned_alloc(kHuge, (bytes + kHuge - 1) / kHuge * kHuge);
    if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    madvise(p, (bytes + kHuge - 1) / kHuge * kHuge, MADV_HUGEPAGE);  // a hint; failure is harmless
#endif
    return static_cast<T*>(p);
  }
  void deallocate(T* p, size_t n) {
    if (n * sizeof(T) < kHuge) std::allocator<T>::deallocate(p, n);
    else std::free(p);
  }
  template <typename U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible<U>::value) {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... A>
  void construct(U* p, A&&... a) {
    ::new (static_cast<void*>(p)) U(std::forward<A>(a)...);
  }
};
using RayVector = std::vector<float, NoInitAllocator<float>>;

class RayTable {
 public:
  static constexpr int kTile = 16;
  // samples: anti-aliasing sub-samples per edge pixel, 4 (rotated grid), 8 or 16 (n-rooks).
  static RayTable Build(const CameraModel& camera, int samples = 4);
  // The same rays, computed per 16x16 tile the first time a frame needs them
  // (centre rays of the tiles a frame covers; sub-sample rays only of tiles with
  // anti-aliased edge pixels): a tracking window costs only its own tiles, and a
  // whole frame only the sub-samples of its edge tiles. Thread-safe (the render
  // calls Prepare*). Keeps a clone of the camera. Images are bit-identical to
  // Build()'s (tile bounds are widened by a ray spacing, which only adds
  // primitives that hit no ray of the tile to its candidate list).
  static std::shared_ptr<const RayTable> BuildLazy(const CameraModel& camera, int samples = 4);
  // Make the centre rays and bounds of every tile meeting R (pixels) valid.
  void PrepareCentres(int tx0, int ty0, int tx1, int ty1) const;
  // Make the sub-sample rays of tile `tile` valid.
  void PrepareSamples(int tile) const;
  bool lazy() const { return lazy_ != nullptr; }

  int width = 0, height = 0, samples = 0;
  int tiles_x = 0, tiles_y = 0;
  // Pixel-centre rays (x/z, y/z), structure of arrays, row-major.
  RayVector cx, cy;
  // Sub-sample rays, tile-major (a tile's samples are one contiguous block, so
  // a lazy table touches one page per edge tile, not one per tile row): pixel
  // (u, v), sample k at index SampleIndex(u, v) + k.
  RayVector sx, sy;
  size_t SampleIndex(int u, int v) const {
    const size_t tile = static_cast<size_t>(v / kTile) * tiles_x + u / kTile;
    return ((tile * kTile + v % kTile) * kTile + u % kTile) * samples;
  }
  std::vector<float> sub_offsets;  // 2 * samples pixel offsets (du, dv)
  // Per tile: normalised-coordinate bounds [xmin, xmax, ymin, ymax].
  std::vector<float> tile_bounds;
  bool empty() const { return width == 0; }

 private:
  struct Lazy;
  static RayTable Layout(const CameraModel& camera, int samples);
  void ComputeCentres(const CameraModel& camera, int tile, bool exact_bounds) const;
  void ComputeSamples(const CameraModel& camera, int tile) const;
  std::shared_ptr<Lazy> lazy_;
};

struct RenderOptions {
  double exposure = 1.0;         // multiplies all light
  double noise_sigma = 0;        // Gaussian sensor noise, 8-bit levels
  uint64_t seed = 1;
  uint64_t frame_index = 0;      // with seed, selects the noise pattern
  bool antialias = true;
  bool grayscale = false;        // 1-channel output
  // Motion blur: average of `blur_steps` renders from T_world_cam to T_world_cam_end.
  int blur_steps = 1;
  // Tracking window: render only these pixels (empty = the whole image). The
  // result marks it as Image::valid and is 0 outside; inside, every pixel equals
  // the whole frame's (same rays, anti-aliasing and noise).
  ImageRect window;
};

// T_world_cam_end: the camera pose at the end of the exposure (motion blur only).
Image Render(const Scene& scene, const RayTable& table, const Transform& T_world_cam,
             const RenderOptions& options, const Transform* T_world_cam_end = nullptr);
// The same into `image`, reusing its pixel buffer when it has the frame's size
// and channels and no other owner (no allocation; only what the previous frame
// wrote outside the new window is cleared). A buffer handed out and still held
// elsewhere is never written: a new one is allocated.
void RenderInto(const Scene& scene, const RayTable& table, const Transform& T_world_cam,
                const RenderOptions& options, Image* image, const Transform* T_world_cam_end = nullptr);

}  // namespace vgrasp::sim
