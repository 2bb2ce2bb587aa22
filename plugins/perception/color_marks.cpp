// feature_detector `color_marks`: colour blobs and their IBVS features
// f = (u, v, s, θ) (chapter eq. 45): centroid (px), pixel area, principal-axis
// angle from the second central moments, θ = ½·atan2(2μ11, μ20 − μ02) in
// (−π/2, π/2], measured from +u towards +v (clockwise on screen).
#include <opencv2/core.hpp>

#include <algorithm>

#include "color_segmentation.h"
#include "components.h"

namespace vgrasp::perception {
namespace {

class ColorMarks : public FeatureDetector {
 public:
  explicit ColorMarks(const ColorMarksOptions& o)
      : color_(ColorSpec::From(o.color)),
        min_area_px_(o.min_area_px),
        morph_px_(o.morph_px),
        step_(o.coarse_step),
        max_blobs_(o.max_blobs) {
    PrepareColor(color_);  // the colour table, built once per process (not on the first frame)
  }

  Features Detect(const Image& image, const CameraModel*) const override {
    Features f;
    if (image.empty() || image.channels != 3) {
      f.message = "color_marks needs a 3-channel (BGR) image";
      return f;
    }
    const cv::Mat bgr(image.height, image.width, CV_8UC3, const_cast<uint8_t*>(image.data()));
    // Only the frame's valid region (a tracking window) is scanned.
    const ImageRect w = image.ValidRect();
    const cv::Rect valid(w.x, w.y, w.width, w.height);
    for (const cv::Rect& roi : CoarseRegions(bgr, color_, step_, min_area_px_, 2 * step_ + 2, valid)) {
      for (const ColorBlob& c : FineComponents(bgr, roi, color_, morph_px_, min_area_px_)) {
        Blob b;
        b.centroid = {c.centroid.x, c.centroid.y};
        b.area_px = c.area_px;
        b.angle_rad = c.angle_rad;
        b.bbox = {c.bbox.x, c.bbox.y, c.bbox.width, c.bbox.height};
        f.blobs.push_back(b);
      }
    }
    std::sort(f.blobs.begin(), f.blobs.end(),
              [](const Blob& a, const Blob& b) { return a.area_px > b.area_px; });
    if (static_cast<int>(f.blobs.size()) > max_blobs_) f.blobs.resize(max_blobs_);
    if (f.blobs.empty())
      f.message = "no " + color_.name + " region of at least " + std::to_string(int(min_area_px_)) + " px";
    return f;
  }

 private:
  ColorSpec color_;
  double min_area_px_;
  int morph_px_, step_, max_blobs_;
};

}  // namespace

ParamSchema ColorMarksSchema() { return SchemaFor<ColorMarksOptions>(); }

std::unique_ptr<FeatureDetector> MakeColorMarks(const Value& params) {
  return std::make_unique<ColorMarks>(OptionsFromValue<ColorMarksOptions>(params, "feature_detector/color_marks"));
}

}  // namespace vgrasp::perception
