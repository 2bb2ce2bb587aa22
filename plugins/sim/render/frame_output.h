// The rendered frame's 8-bit image: the output buffer (reused when possible)
// and the conversion of linear BGR light to bytes: gain (255 · exposure),
// additive Gaussian sensor noise (sensor_noise.h), rounding and clamping, and
// for grayscale the BT.601 luma (0.299 R + 0.587 G + 0.114 B).
#pragma once

#include "vgrasp/image.h"

namespace vgrasp::sim::render {

// Makes *image a W x H x C image valid on `win` (whole: the whole frame),
// reusing its pixel buffer when it has this shape and no other owner; then
// only what the previous frame wrote outside `win` is cleared (a buffer is 0
// outside its valid region). A buffer held elsewhere is never written.
void PrepareOutputImage(int W, int H, int C, const ImageRect& win, bool whole, Image* image);

// Writes the pixels of `win` (all of them when whole): bgr is the linear frame
// (3 floats per pixel), noise[k] the unit Gaussian of the image's k-th byte.
void QuantizeFrame(const float* bgr, float gain, float sigma, const float* noise, const ImageRect& win, bool whole,
                   Image* image);

}  // namespace vgrasp::sim::render
