// The real stereo chessboard set shipped by Debian's opencv-doc
// (left01.jpg … right14.jpg, 9x6 inner corners; 10 is missing), its corners
// detected once with the same settings as `vgrasp calibrate` (OpenCV's
// stereo_calib sample settings), and OpenCV's own stereo calibration of them.
// Shared by tests/camera/test_calibration.cpp and the stereo benchmark.
#pragma once

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "vgrasp/calib/camera_calibrator.h"

namespace vgrasp::testing {

inline const char* kOpenCvDataDir = "/usr/share/doc/opencv-doc/examples/data";

struct StereoChessboardSet {
  bool available = false;
  std::string why_not;
  cv::Size image_size;
  std::vector<std::string> used;  // stems of the pairs found in both images
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> left, right;
  CameraCalibrationProblem Problem(const std::string& model) const {
    CameraCalibrationProblem p;
    p.model = model;
    p.width = image_size.width;
    p.height = image_size.height;
    for (size_t v = 0; v < object.size(); ++v) {
      PatternView l, r;
      l.source = "left" + used[v];
      r.source = "right" + used[v];
      for (size_t i = 0; i < object[v].size(); ++i) {
        const Eigen::Vector3d X(object[v][i].x, object[v][i].y, object[v][i].z);
        l.object_points.push_back(X);
        r.object_points.push_back(X);
        l.image_points.emplace_back(left[v][i].x, left[v][i].y);
        r.image_points.emplace_back(right[v][i].x, right[v][i].y);
      }
      p.left.push_back(l);
      p.right.push_back(r);
    }
    return p;
  }
};

inline bool DetectChessboard(const std::string& file, cv::Size pattern, std::vector<cv::Point2f>* corners,
                             cv::Size* size) {
  const cv::Mat gray = cv::imread(file, cv::IMREAD_GRAYSCALE);
  if (gray.empty()) return false;
  *size = gray.size();
  if (!cv::findChessboardCorners(gray, pattern, *corners, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE))
    return false;
  cv::cornerSubPix(gray, *corners, cv::Size(11, 11), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 0.01));
  return true;
}

// square_mm: the set's true square size is unknown; 25 mm gives a plausible
// baseline and does not change any pixel RMS.
inline StereoChessboardSet LoadOpenCvStereoSet(double square_mm = 25.0) {
  StereoChessboardSet s;
  if (!std::filesystem::exists(std::string(kOpenCvDataDir) + "/left01.jpg")) {
    s.why_not = std::string(kOpenCvDataDir) + "/left01.jpg absent (install the opencv-doc package)";
    return s;
  }
  const cv::Size pattern(9, 6);
  for (int i = 1; i <= 14; ++i) {
    char stem[8];
    std::snprintf(stem, sizeof stem, "%02d", i);
    const std::string l = std::string(kOpenCvDataDir) + "/left" + stem + ".jpg";
    const std::string r = std::string(kOpenCvDataDir) + "/right" + stem + ".jpg";
    if (!std::filesystem::exists(l) || !std::filesystem::exists(r)) continue;
    std::vector<cv::Point2f> cl, cr;
    if (!DetectChessboard(l, pattern, &cl, &s.image_size) || !DetectChessboard(r, pattern, &cr, &s.image_size)) continue;
    std::vector<cv::Point3f> obj;
    for (int y = 0; y < pattern.height; ++y)
      for (int x = 0; x < pattern.width; ++x) obj.emplace_back(x * square_mm, y * square_mm, 0.f);
    s.object.push_back(obj);
    s.left.push_back(cl);
    s.right.push_back(cr);
    s.used.push_back(stem);
  }
  s.available = s.object.size() >= 3;
  if (!s.available) s.why_not = "fewer than 3 chessboard pairs detected";
  return s;
}

struct CvStereoResult {
  double rms_px = 0;          // what cv::stereoCalibrate returns
  double rms_from_views = 0;  // sqrt(mean of squared per-view errors): the same definition as ours
  cv::Mat K1, D1, K2, D2, R, T;
};

// OpenCV's best effort at the same problem: each camera by calibrateCamera
// (5 coefficients), then stereoCalibrate optimising everything jointly from there.
inline CvStereoResult OpenCvStereoCalibrate(const StereoChessboardSet& s, int max_iterations = 100) {
  CvStereoResult r;
  std::vector<cv::Mat> rv, tv;
  cv::calibrateCamera(s.object, s.left, s.image_size, r.K1, r.D1, rv, tv);
  cv::calibrateCamera(s.object, s.right, s.image_size, r.K2, r.D2, rv, tv);
  cv::Mat E, F, per_view;
  r.rms_px = cv::stereoCalibrate(s.object, s.left, s.right, r.K1, r.D1, r.K2, r.D2, s.image_size, r.R, r.T, E, F,
                                 per_view, cv::CALIB_USE_INTRINSIC_GUESS,
                                 cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, max_iterations, 1e-12));
  double sum = 0;
  for (int i = 0; i < per_view.rows; ++i)
    for (int c = 0; c < per_view.cols; ++c) sum += per_view.at<double>(i, c) * per_view.at<double>(i, c);
  r.rms_from_views = std::sqrt(sum / per_view.total());
  return r;
}

}  // namespace vgrasp::testing
