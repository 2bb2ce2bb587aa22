#include "vgrasp/image.h"

namespace vgrasp {

Image Image::Clone() const {
  Image copy = *this;
  if (pixels) copy.pixels = std::make_shared<std::vector<uint8_t>>(*pixels);
  return copy;
}

}  // namespace vgrasp
