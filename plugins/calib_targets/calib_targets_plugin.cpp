// Registration of the calib_targets plugin's components.
#include <memory>

#include "chessboard_detector.h"
#include "vgrasp/plugin/plugin.h"

VGRASP_PLUGIN("calib_targets", "1.0.0", "Calibration-target detectors (chessboard corners, OpenCV)") {
  plugin.Add<vgrasp::FeatureDetector>(
      "chessboard",
      "Inner corners of a chessboard (OpenCV, sub-pixel refined) in Features::grid, in OpenCV's "
      "order or the board frame's",
      vgrasp::calib_targets::ChessboardDetector::Schema(),
      [](const vgrasp::Value& p) { return std::make_unique<vgrasp::calib_targets::ChessboardDetector>(p); });
}
