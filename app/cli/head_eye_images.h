// Chessboard poses measured from images, for head-eye data sets that ship
// images instead of camera poses (ViSP's data-eye-in-hand: *image-N.png,
// *camera.xml, chessboard-data.txt, *rPe_N.yaml). Used by `calibrate head-eye`
// and `convert`. OpenCV (solvePnP, image files) lives here, in the CLI, not in core.
#pragma once

#include <string>

#include "vgrasp/calib/head_eye_dataset.h"

namespace vgrasp::cli {

// True when `dir` holds robot poses and images but no camera poses.
bool IsVispImageFolder(const std::string& dir);
// Detects the chessboard in every image (feature_detector `chessboard`: OpenCV's
// corners, sub-pixel refined), estimates its pose with the folder's pinhole intrinsics
// (cv::solvePnP, iterative), pairs it with the robot pose of the same index.
// Throws Error(kNotFound) naming an image where the board is not found.
HeadEyeDataset LoadVispImageFolder(const std::string& dir);

}  // namespace vgrasp::cli
