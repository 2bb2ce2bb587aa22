// feature_detector `chessboard`: the inner corners of a rows × cols chessboard
// (cv::findChessboardCorners with adaptive threshold and normalisation, then
// cv::cornerSubPix), returned in Features::grid. Pixels are real (distorted)
// pixels; only Image::ValidRect() is searched. Two corner orders:
//   as_found           OpenCV's: row by row, starting at whichever outer corner
//                      it found first (enough for intrinsic calibration);
//   dark_first_square  the board frame's: corner (r, c) ↔ board point
//                      (c·s, r·s, 0), with the square between corners (0,0) and
//                      (1,1) dark and the board facing the camera (the
//                      simulator's boards), so that a pose can be measured.
#pragma once

#include <string>

#include "vgrasp/perception/feature_detector.h"
#include "vgrasp/plugin/options.h"

namespace vgrasp::calib_targets {

struct ChessboardOptions {
  int rows = 6, cols = 9;             // inner corners
  int subpix_half_window_px = 5;      // cornerSubPix search window: (2h + 1)² px
  int subpix_max_iterations = 100;
  double subpix_epsilon_px = 1e-4;    // stop when a corner moves less than this
  std::string order = "as_found";

  template <class F>
  void Fields(F& f) {
    f.Integer("rows", rows, "inner corners along the board's y axis", Range::AtLeast(2));
    f.Integer("cols", cols, "inner corners along the board's x axis", Range::AtLeast(2));
    f.Integer("subpix_half_window_px", subpix_half_window_px,
              "half size of the sub-pixel refinement window (px)", Range::AtLeast(1));
    f.Integer("subpix_max_iterations", subpix_max_iterations, "sub-pixel refinement iterations",
              Range::AtLeast(1));
    f.Number("subpix_epsilon_px", subpix_epsilon_px, "sub-pixel refinement stops below this step (px)",
             Range::Positive());
    f.String("order", order,
             "corner order: as_found (OpenCV's) or dark_first_square (the board frame's, "
             "first square dark, board facing the camera)",
             {"as_found", "dark_first_square"});
  }
};

class ChessboardDetector : public FeatureDetector {
 public:
  explicit ChessboardDetector(const Value& params);
  static ParamSchema Schema() { return SchemaFor<ChessboardOptions>(); }
  Features Detect(const Image& image, const CameraModel* camera) const override;

 private:
  ChessboardOptions options_;
};

}  // namespace vgrasp::calib_targets
