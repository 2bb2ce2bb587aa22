// See image_mat.h.
#include "image_mat.h"

#include <cstring>

#include "vgrasp/error.h"

namespace vgrasp::cli {

Image ImageFromMat(const cv::Mat& m) {
  VGRASP_CHECK(m.depth() == CV_8U && (m.channels() == 1 || m.channels() == 3));
  Image img(m.cols, m.rows, m.channels());
  for (int r = 0; r < m.rows; ++r) std::memcpy(img.row(r), m.ptr(r), img.stride());
  return img;
}

}  // namespace vgrasp::cli
