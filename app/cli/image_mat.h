// Image files (read with OpenCV in the CLI) as vgrasp::Image, the type that
// crosses plugin boundaries.
#pragma once

#include <opencv2/core.hpp>

#include "vgrasp/image.h"

namespace vgrasp::cli {

// A deep copy of an 8-bit grey or BGR cv::Mat.
Image ImageFromMat(const cv::Mat& m);

}  // namespace vgrasp::cli
