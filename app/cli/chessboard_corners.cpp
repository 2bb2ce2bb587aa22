// See chessboard_corners.h.
#include "chessboard_corners.h"

#include "vgrasp/error.h"
#include "vgrasp/plugin/registry.h"

namespace vgrasp::cli {

std::unique_ptr<FeatureDetector> CreateChessboardDetector(const ChessboardSettings& s) {
  Value params = Value::Map();
  params.Set("cols", s.cols);
  params.Set("rows", s.rows);
  params.Set("subpix_half_window_px", s.subpix_half_window_px);
  params.Set("subpix_max_iterations", s.subpix_max_iterations);
  params.Set("subpix_epsilon_px", s.subpix_epsilon_px);
  params.Set("order", s.order);
  return Registry::Default().Create<FeatureDetector>("chessboard", params);
}

}  // namespace vgrasp::cli
