#include "vgrasp/image.h"

#include <algorithm>

namespace vgrasp {

ImageRect ImageRect::Intersect(const ImageRect& r) const {
  const int x0 = std::max(x, r.x), y0 = std::max(y, r.y);
  const int x1 = std::min(x2(), r.x2()), y1 = std::min(y2(), r.y2());
  if (x1 <= x0 || y1 <= y0) return ImageRect{};
  return ImageRect{x0, y0, x1 - x0, y1 - y0};
}

ImageRect ImageRect::Union(const ImageRect& r) const {
  if (r.empty()) return *this;
  if (empty()) return r;
  const int x0 = std::min(x, r.x), y0 = std::min(y, r.y);
  return ImageRect{x0, y0, std::max(x2(), r.x2()) - x0, std::max(y2(), r.y2()) - y0};
}

Image Image::Clone() const {
  Image copy = *this;
  if (pixels) copy.pixels = std::make_shared<std::vector<uint8_t>>(*pixels);
  return copy;
}

}  // namespace vgrasp
