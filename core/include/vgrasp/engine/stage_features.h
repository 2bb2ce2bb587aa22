// vgrasp::CameraFeatures — what a stage saw in one camera on a cycle that read a
// fresh frame: the telemetry the console draws (blob marker, quad outline) and
// the recorder writes. Typed in the pipeline; a Value only at the file edge
// (FeaturesToValue / FeaturesFromValue, the recording's `features` map).
// Pixels are real (distorted) pixels of that camera; 3-D points in its optical
// frame (x right, y down, z forward), mm.
#pragma once

#include <Eigen/Core>

#include <array>
#include <map>
#include <optional>
#include <string>

#include "vgrasp/image.h"
#include "vgrasp/io/value.h"
#include "vgrasp/perception/features.h"

namespace vgrasp {

struct CameraFeatures {
  std::optional<Blob> blob;                            // the largest accepted blob (no bbox in files)
  std::optional<std::array<Eigen::Vector2d, 4>> quad;  // corners of the first quad (px)
  std::string message;                                 // the detector's or the stage's note
  std::optional<ImageRect> window;                     // the tracking window the frame was read in
  // precise_align's tilt control: the mark's filtered plane normal and centre.
  std::optional<Eigen::Vector3d> normal_in_cam;
  std::optional<Eigen::Vector3d> p_mark_in_cam_mm;
  std::string tilt_message;                            // why no normal this frame
};

// Per camera name ("head_left", "wrist_right", ...).
using FeatureReport = std::map<std::string, CameraFeatures>;

// The recording's `features` map: {camera: {blob: {u, v, area_px, angle_rad},
// quad: [[u, v] x4], message, window: [x, y, w, h], normal_in_cam: [3],
// p_mark_in_cam_mm: [3], tilt_message}}, absent members left out. The two are
// inverse (up to the blob's bbox, not recorded).
Value FeaturesToValue(const FeatureReport& report);
FeatureReport FeaturesFromValue(const Value& features);

}  // namespace vgrasp
