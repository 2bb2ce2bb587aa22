// vgrasp::Image — an 8-bit image buffer that crosses plugin boundaries without
// OpenCV in core headers. Pixel (u, v) is column u, row v; (0, 0) is the centre
// of the top-left pixel (OpenCV's convention). Colour images are 3 channels in
// BGR order (OpenCV's), so a plugin can wrap one as a cv::Mat without copying:
//   cv::Mat m(img.height, img.width, CV_8UC(img.channels), img.data());
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

namespace vgrasp {

// A pixel rectangle: columns [x, x + width), rows [y, y + height).
struct ImageRect {
  int x = 0, y = 0, width = 0, height = 0;
  bool empty() const { return width <= 0 || height <= 0; }
  int x2() const { return x + width; }   // one past the last column
  int y2() const { return y + height; }  // one past the last row
  int64_t area() const { return empty() ? 0 : int64_t(width) * height; }
  bool Contains(int u, int v) const { return u >= x && u < x2() && v >= y && v < y2(); }
  bool Contains(const ImageRect& r) const { return r.x >= x && r.y >= y && r.x2() <= x2() && r.y2() <= y2(); }
  ImageRect Intersect(const ImageRect& r) const;
  ImageRect Union(const ImageRect& r) const;  // bounding rectangle (an empty side is ignored)
  ImageRect Grow(int margin) const { return {x - margin, y - margin, width + 2 * margin, height + 2 * margin}; }
  bool operator==(const ImageRect& r) const {
    return x == r.x && y == r.y && width == r.width && height == r.height;
  }
  bool operator!=(const ImageRect& r) const { return !(*this == r); }
};

struct Image {
  int width = 0;
  int height = 0;
  int channels = 0;  // 1 (grey) or 3 (BGR)
  std::shared_ptr<std::vector<uint8_t>> pixels;  // row-major, tightly packed

  Image() = default;
  Image(int w, int h, int c)
      : width(w), height(h), channels(c),
        pixels(std::make_shared<std::vector<uint8_t>>(static_cast<size_t>(w) * h * c, 0)) {}

  bool empty() const { return !pixels || width == 0 || height == 0; }
  uint8_t* data() { return pixels ? pixels->data() : nullptr; }
  const uint8_t* data() const { return pixels ? pixels->data() : nullptr; }
  size_t stride() const { return static_cast<size_t>(width) * channels; }
  uint8_t* row(int v) { return data() + v * stride(); }
  const uint8_t* row(int v) const { return data() + v * stride(); }
  // Deep copy (Image copies share pixels by default, like cv::Mat).
  Image Clone() const;

  // Tracking windows (camera AOI readout): the region that holds real pixels.
  // Empty (the default) = the whole image. Outside it the content is undefined
  // (the simulator leaves it 0); detectors scan only ValidRect().
  ImageRect valid;
  ImageRect ValidRect() const {
    const ImageRect all{0, 0, width, height};
    return valid.empty() ? all : valid.Intersect(all);
  }
  bool windowed() const { return !valid.empty() && !valid.Contains(ImageRect{0, 0, width, height}); }
};

}  // namespace vgrasp
