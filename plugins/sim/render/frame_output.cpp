// The frame's 8-bit image (see frame_output.h).
#include "render/frame_output.h"

#include <algorithm>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace vgrasp::sim::render {

void PrepareOutputImage(int W, int H, int C, const ImageRect& win, bool whole, Image* image) {
  const size_t n = static_cast<size_t>(W) * H;
  // The output buffer: reused when it has this frame's shape and nobody else
  // holds it; then only what the previous frame wrote outside the new window is
  // cleared (a buffer is 0 outside its valid region).
  const bool reuse = image->pixels && image->pixels.use_count() == 1 && image->width == W &&
                     image->height == H && image->channels == C && image->pixels->size() == n * C;
  if (!reuse) {
    *image = Image(W, H, C);
  } else {
    const ImageRect prev = image->ValidRect();
    uint8_t* base = image->data();
    for (int v = prev.y; v < prev.y2(); ++v) {
      uint8_t* row = base + static_cast<size_t>(v) * W * C;
      if (v < win.y || v >= win.y2()) {
        std::memset(row + static_cast<size_t>(prev.x) * C, 0, static_cast<size_t>(prev.width) * C);
        continue;
      }
      if (prev.x < win.x)
        std::memset(row + static_cast<size_t>(prev.x) * C, 0, static_cast<size_t>(std::min(win.x, prev.x2()) - prev.x) * C);
      if (prev.x2() > win.x2()) {
        const int from = std::max(win.x2(), prev.x);
        std::memset(row + static_cast<size_t>(from) * C, 0, static_cast<size_t>(prev.x2() - from) * C);
      }
    }
  }
  image->valid = whole ? ImageRect{} : win;
}

void QuantizeFrame(const float* bgr, float gain, float sigma, const float* noise, const ImageRect& win, bool whole,
                   Image* image) {
  const int W = image->width, C = image->channels;
  const size_t n = static_cast<size_t>(W) * image->height;
  uint8_t* out = image->data();
  // Rows of the window (the whole image: one run over every sample).
  const int row_count = whole ? 1 : win.height;
  for (int r = 0; r < row_count; ++r) {
    const size_t p0 = whole ? 0 : static_cast<size_t>(win.y + r) * W + win.x;
    const size_t p1 = whole ? n : p0 + win.width;
    if (C == 3) {
      size_t i = p0 * 3;
      const size_t end = p1 * 3;
#if defined(__SSE2__)
      // 16 values at a time; same arithmetic and clamping as the scalar loop.
      {
        const __m128 vg = _mm_set1_ps(gain), vs = _mm_set1_ps(sigma), vh = _mm_set1_ps(0.5f);
        const __m128 v0 = _mm_setzero_ps(), v255 = _mm_set1_ps(255.f);
        auto q = [&](size_t j) {
          const __m128 val = _mm_add_ps(_mm_add_ps(_mm_mul_ps(vg, _mm_loadu_ps(&bgr[j])),
                                                   _mm_mul_ps(vs, _mm_loadu_ps(noise + j))), vh);
          // std::min(255, std::max(0, val)), NaN -> 0 as in std::max(0.f, NaN).
          return _mm_cvttps_epi32(_mm_min_ps(_mm_max_ps(val, v0), v255));
        };
        for (; i + 16 <= end; i += 16) {
          const __m128i a = _mm_packs_epi32(q(i), q(i + 4)), b = _mm_packs_epi32(q(i + 8), q(i + 12));
          _mm_storeu_si128(reinterpret_cast<__m128i*>(out + i), _mm_packus_epi16(a, b));
        }
      }
#endif
      for (; i < end; ++i)
        out[i] = static_cast<uint8_t>(std::min(255.f, std::max(0.f, gain * bgr[i] + sigma * noise[i] + 0.5f)));
    } else {
      for (size_t p = p0; p < p1; ++p) {
        const float val = gain * (0.114f * bgr[p * 3] + 0.587f * bgr[p * 3 + 1] + 0.299f * bgr[p * 3 + 2]);
        out[p] = static_cast<uint8_t>(std::min(255.f, std::max(0.f, val + sigma * noise[p] + 0.5f)));
      }
    }
  }
}

}  // namespace vgrasp::sim::render
