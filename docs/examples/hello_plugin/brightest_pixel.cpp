// A complete third-party vgrasp plugin: a feature detector that reports the
// brightest pixel of an image (or of its first channel) as a one-pixel blob.
#include <vgrasp/perception/feature_detector.h>
#include <vgrasp/plugin/plugin.h>

#include <memory>

namespace {

class BrightestPixel : public vgrasp::FeatureDetector {
 public:
  explicit BrightestPixel(const vgrasp::Value& params)
      : min_level_(static_cast<int>(params.At("min_level").AsInt())) {}

  vgrasp::Features Detect(const vgrasp::Image& image, const vgrasp::CameraModel*) const override {
    vgrasp::Features out;
    int best = -1, best_u = 0, best_v = 0;
    for (int v = 0; v < image.height; ++v)
      for (int u = 0; u < image.width; ++u) {
        const int level = image.row(v)[u * image.channels];
        if (level > best) best = level, best_u = u, best_v = v;
      }
    if (best < min_level_) {
      out.message = "no pixel reaches min_level";
      return out;
    }
    vgrasp::Blob blob;
    blob.centroid = {best_u, best_v};
    blob.area_px = 1;
    out.blobs.push_back(blob);
    return out;
  }

  static vgrasp::ParamSchema Schema() {
    vgrasp::ParamSchema s;
    s.Integer("min_level", 1, "darkest level (0-255) that still counts as a detection");
    return s;
  }

 private:
  int min_level_;
};

}  // namespace

VGRASP_PLUGIN("hello_plugin", "0.1.0", "Example out-of-tree plugin") {
  plugin.Add<vgrasp::FeatureDetector>("brightest_pixel", "the brightest pixel as a blob",
                                      BrightestPixel::Schema(), [](const vgrasp::Value& p) {
                                        return std::make_unique<BrightestPixel>(p);
                                      });
}
