// Rig files (docs/formats.md, "Cameras and rigs"): our YAML format for a
// stereo rig, and the camera maps inside it.
//
//   units: mm
//   image_size: [768, 576]
//   left:  {model: radial2, kx: 1082.3, ky: 1067.8, u0: 324.6, v0: 248.3, ku: 4.2180e-7, kv: 3.6959e-7}
//   right: {model: radial2, ...}
//   T_right_left: [[r11, r12, r13, tx], [r21, r22, r23, ty], [r31, r32, r33, tz], [0, 0, 0, 1]]
//
// A camera map is `model` plus that model's parameters (see `vgrasp plugins
// --kind camera_model -v`); the image size comes from `image_size`. Cameras are
// created through Registry::Default(), so the camera_models plugin (or any
// plugin providing the model) must be loaded. Every problem is reported as an
// Error naming the file, line and key (missing key, wrong type, unknown model,
// rotation not orthonormal within 1e-3).
//
//   StereoRig rig = vgrasp::LoadStereoRig("chapter2007");      // embedded default
//   vgrasp::SaveStereoRig("my_rig.yaml", rig, /*overwrite=*/false);
#pragma once

#include <memory>
#include <string>

#include "vgrasp/camera/camera_model.h"
#include "vgrasp/camera/stereo_rig.h"
#include "vgrasp/io/value.h"

namespace vgrasp {

// Name of the embedded default rig (resources/rigs/chapter2007.yaml).
inline constexpr const char* kDefaultRig = "chapter2007";

// `spec` is a file path or the name of an embedded rig under resources/rigs/.
StereoRig LoadStereoRig(const std::string& spec = kDefaultRig);
StereoRig StereoRigFromValue(const Value& doc);
Value StereoRigToValue(const StereoRig& rig);
// Writes the rig file (with `units: mm`); refuses to overwrite unless asked.
void SaveStereoRig(const std::string& path, const StereoRig& rig, bool overwrite);

// A camera map ({model: ..., params...}) + image size → camera model. Errors are
// located at the map's nodes.
std::unique_ptr<CameraModel> CameraModelFromValue(const Value& camera_map, int width, int height);
// The `image_size: [w, h]` node → (w, h), checked positive integers.
void ReadImageSize(const Value& image_size, int* width, int* height);

}  // namespace vgrasp
