// `vgrasp measure`: reading what the user gives — sizes, corners, images, pair
// lists — with the documented errors (docs/cli.md), and JSON helpers.
#pragma once

#include <opencv2/core.hpp>

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "vgrasp/camera/camera_model.h"
#include "vgrasp/image.h"
#include "vgrasp/io/value.h"
#include "vgrasp/perception/features.h"

namespace vgrasp::cli {

// "WIDTHxHEIGHT" in mm; Error(kUsage) otherwise.
void ParseSize(const std::string& s, double* width_mm, double* height_mm);
// "u,v;u,v;u,v;u,v" (real px) → a quad with its ideal corners; Error(kUsage) naming `option`.
Quad ParseCorners(const std::string& s, const std::string& option, const CameraModel& cam);
// An image file (BGR), checked against the camera's size; Error(kBadInput) naming the file.
cv::Mat ReadImage(const std::string& path, const CameraModel* cam, const std::string& which);
// Error(kBadInput) when the two images are the same file or the same pixels.
void CheckNotIdentical(const cv::Mat& left, const cv::Mat& right, const std::string& left_file,
                       const std::string& right_file);
Image WrapImage(const cv::Mat& bgr);  // a copy
// The --pairs list: "left.png right.png" per line, relative to the list's folder.
std::vector<std::pair<std::string, std::string>> ReadPairs(const std::string& list);
Value CornersValue(const std::array<Eigen::Vector2d, 4>& corners);

}  // namespace vgrasp::cli
