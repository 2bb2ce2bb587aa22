// Internal to the perception plugin: colour thresholds from parameters and a
// coarse-to-fine segmentation (a subsampled pass finds candidate regions; only
// those are converted to HSV at full resolution — that is what keeps a
// 768x576 frame well under a millisecond).
#pragma once

#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "perception_options.h"

namespace vgrasp::perception {

struct ColorSpec {
  double hue_lo_deg = 340, hue_hi_deg = 20;  // wraps through 0 when lo > hi
  int sat_min = 90, val_min = 50;
  std::string name = "red";
  // RGB direction of the hue, for a smooth "how much of this colour" image.
  double HueCentreDeg() const;

  static ColorSpec From(const ColorOptions& options);
};

// Membership of one BGR pixel: the defining HSV test (OpenCV's 8-bit S and V,
// hue in degrees), and the table-driven one the masks use (same answer for
// every colour; tests/perception/test_color_lut.cpp checks all 2^24).
bool InColorExact(const ColorSpec& c, const uint8_t* bgr);
bool InColorFast(const ColorSpec& c, const uint8_t* bgr);
// Builds (once per process and colour parameter set, ~35 ms) the table behind
// InColorFast and the masks, so the first frame does not pay for it.
void PrepareColor(const ColorSpec& c);
// 0/255 mask of pixels of the colour.
cv::Mat ColorMask(const cv::Mat& bgr, const ColorSpec& c);
// The same into *mask (reallocated only when its size or type differ).
void ColorMask(const cv::Mat& bgr, const ColorSpec& c, cv::Mat* mask);
// Float image: projection of (R, G, B) on the hue's chroma direction (high inside).
cv::Mat ColorScore(const cv::Mat& bgr, const ColorSpec& c);
void ColorScore(const cv::Mat& bgr, const ColorSpec& c, cv::Mat* out);
// A rows x cols matrix over a per-thread buffer that grows but is never freed
// (no allocation or page faults per frame). Valid until the next call with the
// same slot on this thread; contents undefined.
enum ScratchSlot { kScratchFineMask, kScratchFineLabels, kScratchScore, kScratchSlots };
cv::Mat ScratchMat(int slot, int rows, int cols, int type);
// Candidate regions (full-resolution rectangles, padded, merged) from a pass over
// every `step`-th pixel. Regions smaller than min_area_px/4 are dropped.
// `valid` (tracking window, Image::ValidRect(); empty = the whole image): only
// pixels inside it are read and regions are clipped to it. The sampling grid
// stays the whole image's (every step-th row/column from 0), so a mark inside
// the window gives exactly the regions of a whole-image pass.
std::vector<cv::Rect> CoarseRegions(const cv::Mat& bgr, const ColorSpec& c, int step,
                                    double min_area_px, int pad_px, const cv::Rect& valid = cv::Rect());

struct ColorBlob {
  cv::Rect bbox;            // full-image coordinates
  cv::Mat mask;             // CV_8U 0/255, bbox-sized, this component only
  double area_px = 0;
  cv::Point2d centroid;     // full-image px
  double angle_rad = 0;     // principal axis, (−π/2, π/2], from +u towards +v
};
// Connected components of the colour inside `roi` (after an opening with a
// (2·morph_px+1)² kernel), area ≥ min_area_px.
std::vector<ColorBlob> FineComponents(const cv::Mat& bgr, const cv::Rect& roi, const ColorSpec& c,
                                      int morph_px, double min_area_px);

}  // namespace vgrasp::perception
