// Camera and rig files of other tools, and conversion between lens models.
//
// Formats (docs/formats.md, "Cameras and rigs"):
// - kOpenCv: OpenCV FileStorage YAML — `camera_matrix`, `distortion_coefficients`
//   (4, 5 or 8 coefficients; 12/14 accepted when the extra terms are 0),
//   `image_width`, `image_height`; for a stereo rig `M1 D1 M2 D2 R T` as written
//   by OpenCV's stereo_calib sample (R, T map left to right: T_right_left).
// - kRos: ROS camera_info YAML (camera_calibration_parsers): `camera_matrix`,
//   `distortion_model` plumb_bob | rational_polynomial, `distortion_coefficients`.
//   One camera per file.
// - kKalibr: Kalibr camchain YAML — `cam0`, `cam1` with `intrinsics`
//   [fu, fv, pu, pv], `distortion_model` radtan | none, `distortion_coeffs`,
//   `resolution`, and `cam1.T_cn_cnm1` (= T_right_left; Kalibr writes metres,
//   we convert to mm).
// - kVgrasp: our rig file (rig_file.h), or a one-camera file
//   {units: mm, image_size: [w, h], camera: {model: ..., ...}}.
// These formats carry OpenCV's lens model; a radial2 camera is exported by first
// fitting an opencv model to it over the image (FitCameraModel), which reports
// the largest pixel disagreement — export functions refuse radial2 and say so.
//
//   StereoRig rig = vgrasp::ImportStereoRig("camchain.yaml");   // format detected
//   CameraFit fit = vgrasp::FitCameraModel(rig.left(), "opencv");
//   std::string text = vgrasp::ExportCamera(*fit.model, CameraFileFormat::kRos, "left");
#pragma once

#include <memory>
#include <string>

#include "vgrasp/camera/camera_model.h"
#include "vgrasp/camera/stereo_rig.h"
#include "vgrasp/io/value.h"

namespace vgrasp {

enum class CameraFileFormat { kAuto, kVgrasp, kOpenCv, kRos, kKalibr };
const char* CameraFileFormatName(CameraFileFormat f);  // "vgrasp", "opencv", "ros", "kalibr"
// "vgrasp" | "opencv" | "ros" | "kalibr" | "auto"; Error(kUsage) otherwise.
CameraFileFormat ParseCameraFileFormat(const std::string& name);
// Which format a parsed document is in (kAuto when none matches).
CameraFileFormat DetectCameraFileFormat(const Value& doc);

// One camera. `which` selects a camera in multi-camera files: "left"/"right"
// for vgrasp and OpenCV stereo files, "cam0"/"cam1" (or left/right) for Kalibr.
// Errors name the file, line and key.
std::unique_ptr<CameraModel> ImportCamera(const std::string& path, const std::string& which = "left",
                                          CameraFileFormat format = CameraFileFormat::kAuto);
std::unique_ptr<CameraModel> CameraFromDocument(const Value& doc, const std::string& which = "left",
                                                CameraFileFormat format = CameraFileFormat::kAuto);
// A stereo rig from a vgrasp rig file, a Kalibr camchain or an OpenCV stereo file.
StereoRig ImportStereoRig(const std::string& path, CameraFileFormat format = CameraFileFormat::kAuto);
StereoRig StereoRigFromDocument(const Value& doc, CameraFileFormat format = CameraFileFormat::kAuto);

// Text of a file in `format` (opencv, ros; kalibr gives a one-camera camchain).
std::string ExportCamera(const CameraModel& camera, CameraFileFormat format,
                         const std::string& camera_name = "camera");
// Text of a stereo file in `format` (vgrasp, opencv, kalibr).
std::string ExportStereoRig(const StereoRig& rig, CameraFileFormat format);

// Fitting one lens model to another over the image.
struct CameraFitOptions {
  int grid_u = 40, grid_v = 30;    // fit samples, spread over the whole image incl. borders
  int check_step_px = 4;           // disagreement measured on this pixel grid (+ corners)
  bool rational = false;           // opencv target: also fit k4, k5, k6
  bool fix_k3 = false;             // opencv target: keep k3 = 0 (Kalibr's radtan has no k3)
  int max_iterations = 100;
};
struct CameraFit {
  bool ok = false;
  std::string message;
  std::unique_ptr<CameraModel> model;   // the fitted camera (same image size)
  double max_px = 0;                    // largest |fitted(ray) − source pixel| over the image
  double rms_px = 0;
  int iterations = 0;
};
// Fits a `target_model` camera (created through the registry) so that it maps
// every ray of `source` to the same real pixel; initialised from the source's
// pinhole part and zero distortion.
CameraFit FitCameraModel(const CameraModel& source, const std::string& target_model,
                         const CameraFitOptions& options = {});

}  // namespace vgrasp
