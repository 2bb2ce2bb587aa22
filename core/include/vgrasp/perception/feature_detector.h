// vgrasp::FeatureDetector — the `feature_detector` component kind:
// image (+ its camera model, for distortion correction) → blobs / quads.
#pragma once

#include "vgrasp/camera/camera_model.h"
#include "vgrasp/image.h"
#include "vgrasp/perception/features.h"
#include "vgrasp/plugin/component.h"

namespace vgrasp {

class FeatureDetector : public Component {
 public:
  static constexpr const char* kKind = kind::kFeatureDetector;
  ~FeatureDetector() override;
  // `camera` may be null for detectors that do not need the model.
  virtual Features Detect(const Image& image, const CameraModel* camera) const = 0;
};

}  // namespace vgrasp
