// Chessboard corners for the subcommands that read calibration images
// (`calibrate camera|stereo`, `calibrate head-eye` on a ViSP image folder,
// `simulate head-eye`): the calib_targets plugin's feature_detector
// `chessboard`, asked for through the registry. Each caller keeps its own
// sub-pixel settings.
#pragma once

#include <memory>
#include <string>

#include "vgrasp/perception/feature_detector.h"

namespace vgrasp::cli {

struct ChessboardSettings {
  int cols = 9, rows = 6;           // inner corners
  int subpix_half_window_px = 5;
  int subpix_max_iterations = 100;
  double subpix_epsilon_px = 1e-4;
  std::string order = "as_found";   // or "dark_first_square" (the board frame's)
};

// feature_detector `chessboard` with these settings (Error(kPlugin) when the
// calib_targets plugin is not installed).
std::unique_ptr<FeatureDetector> CreateChessboardDetector(const ChessboardSettings& settings);

}  // namespace vgrasp::cli
