// The colour segmentation's table-driven membership test (HsvLut in
// plugins/perception/color_segmentation.cpp, compiled in here) gives the
// defining HSV test's answer for EVERY one of the 2^24 BGR colours, for the
// presets, a custom fractional range and extreme thresholds — which is what
// makes the fast masks identical to the exact ones (no tolerance needed).
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "../../plugins/perception/color_segmentation.h"

namespace vgrasp::perception {
namespace {

ColorSpec Spec(double lo, double hi, int sat, int val) {
  ColorSpec c;
  c.hue_lo_deg = lo, c.hue_hi_deg = hi, c.sat_min = sat, c.val_min = val;
  return c;
}

long long Mismatches(const ColorSpec& c, long long* in_count) {
  long long bad = 0, in = 0;
  uint8_t p[3];
  for (int b = 0; b < 256; ++b)
    for (int g = 0; g < 256; ++g)
      for (int r = 0; r < 256; ++r) {
        p[0] = uint8_t(b), p[1] = uint8_t(g), p[2] = uint8_t(r);
        const bool e = InColorExact(c, p);
        in += e;
        bad += e != InColorFast(c, p);
      }
  *in_count = in;
  return bad;
}

TEST(PerceptionColorLut, EqualsExactTestOnAllColours) {
  const ColorSpec specs[] = {
      Spec(340, 20, 90, 50),     // red preset (wraps through 0)
      Spec(80, 160, 90, 50),     // green
      Spec(190, 250, 90, 50),    // blue
      Spec(12.5, 47.3, 37, 201), // custom, non-integer bounds
      Spec(0, 360, 0, 0),        // everything with a defined hue
      Spec(100, 100, 255, 255),  // a single hue, full saturation and value
  };
  for (const ColorSpec& c : specs) {
    long long in = 0;
    EXPECT_EQ(Mismatches(c, &in), 0) << c.hue_lo_deg << "-" << c.hue_hi_deg << " s" << c.sat_min << " v" << c.val_min;
    EXPECT_GT(in, 0);  // the comparison is not vacuous
  }
}

TEST(PerceptionColorLut, MaskEqualsExactOnRandomImage) {
  cv::Mat img(97, 131, CV_8UC3);
  cv::randu(img, cv::Scalar::all(0), cv::Scalar::all(256));
  const ColorSpec c = Spec(340, 20, 90, 50);
  const cv::Mat m = ColorMask(img, c);
  int in = 0;
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u) {
      const bool e = InColorExact(c, img.ptr<uint8_t>(v) + 3 * u);
      in += e;
      ASSERT_EQ(m.at<uint8_t>(v, u), e ? 255 : 0) << u << "," << v;
    }
  EXPECT_GT(in, 0);
}

}  // namespace
}  // namespace vgrasp::perception
