// See chessboard_detector.h.
#include "chessboard_detector.h"

#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace vgrasp::calib_targets {
namespace {

// The grey image of `rect` (a copy: cornerSubPix and the order test read it).
cv::Mat GrayOf(const Image& img, const ImageRect& rect) {
  const cv::Mat m(img.height, img.width, img.channels == 3 ? CV_8UC3 : CV_8UC1, const_cast<uint8_t*>(img.data()));
  const cv::Mat roi = m(cv::Rect(rect.x, rect.y, rect.width, rect.height));
  cv::Mat gray;
  if (img.channels == 3) cv::cvtColor(roi, gray, cv::COLOR_BGR2GRAY);
  else gray = roi.clone();
  return gray;
}

// Mean grey level of the 3 × 3 pixels around p (those inside the image).
double MeanAround(const cv::Mat& gray, const cv::Point2f& p) {
  const int u = static_cast<int>(std::lround(p.x)), v = static_cast<int>(std::lround(p.y));
  double sum = 0;
  int n = 0;
  for (int dv = -1; dv <= 1; ++dv)
    for (int du = -1; du <= 1; ++du) {
      const int x = u + du, y = v + dv;
      if (x < 0 || y < 0 || x >= gray.cols || y >= gray.rows) continue;
      sum += gray.at<uint8_t>(y, x);
      ++n;
    }
  return n ? sum / n : 0;
}

// OpenCV returns the corners row by row, but may start at any outer corner of
// the grid. Reorders them to the board frame's indexing (r * cols + c): the
// square between corners (0,0) and (1,1) is dark, and the board faces the
// camera (board x → y turns clockwise in the image, whose v axis points down).
// False when no reading of the grid satisfies both.
bool BoardFrameOrder(const cv::Mat& gray, int R, int C, std::vector<cv::Point2f>* corners) {
  const std::vector<cv::Point2f> in = *corners;
  for (int flip = 0; flip < 4; ++flip) {
    const bool flip_r = flip & 1, flip_c = flip & 2;
    auto at = [&](int r, int c) { return in[(flip_r ? R - 1 - r : r) * C + (flip_c ? C - 1 - c : c)]; };
    const cv::Point2f dx = at(0, C - 1) - at(0, 0), dy = at(R - 1, 0) - at(0, 0);
    if (dx.x * dy.y - dx.y * dy.x >= 0) continue;  // mirrored: the face would look away
    const cv::Point2f first = (at(0, 0) + at(0, 1) + at(1, 0) + at(1, 1)) * 0.25f;
    const cv::Point2f next = (at(0, 1) + at(0, 2) + at(1, 1) + at(1, 2)) * 0.25f;
    if (MeanAround(gray, first) >= MeanAround(gray, next)) continue;  // first square must be dark
    for (int r = 0; r < R; ++r)
      for (int c = 0; c < C; ++c) (*corners)[r * C + c] = at(r, c);
    return true;
  }
  return false;
}

}  // namespace

ChessboardDetector::ChessboardDetector(const Value& params)
    : options_(OptionsFromValue<ChessboardOptions>(params, "feature_detector/chessboard")) {}

Features ChessboardDetector::Detect(const Image& image, const CameraModel*) const {
  const ChessboardOptions& o = options_;
  Features f;
  f.grid.rows = o.rows;
  f.grid.cols = o.cols;
  const std::string name = "chessboard " + std::to_string(o.cols) + "x" + std::to_string(o.rows);
  if (image.empty() || (image.channels != 1 && image.channels != 3)) {
    f.message = "chessboard needs an 8-bit grey or BGR image";
    return f;
  }
  const ImageRect rect = image.ValidRect();
  const cv::Mat gray = GrayOf(image, rect);
  std::vector<cv::Point2f> corners;
  if (!cv::findChessboardCorners(gray, cv::Size(o.cols, o.rows), corners,
                                 cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE)) {
    f.message = name + " not found";
    return f;
  }
  const int h = o.subpix_half_window_px;
  cv::cornerSubPix(gray, corners, cv::Size(h, h), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, o.subpix_max_iterations,
                                    o.subpix_epsilon_px));
  if (o.order == "dark_first_square" && !BoardFrameOrder(gray, o.rows, o.cols, &corners)) {
    f.message = name + " found, but no reading of it has a dark first square facing the camera";
    return f;
  }
  for (const auto& p : corners) f.grid.corners.emplace_back(p.x + rect.x, p.y + rect.y);
  return f;
}

}  // namespace vgrasp::calib_targets
