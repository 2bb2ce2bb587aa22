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
};

}  // namespace vgrasp
