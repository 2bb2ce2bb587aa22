// Internal to the head_eye plugin: the five classic methods through
// cv::calibrateHandEye (opencv_methods.cpp, the only file with OpenCV).
#pragma once

#include <string>
#include <vector>

#include "vgrasp/calib/head_eye_calibrator.h"

namespace vgrasp::head_eye {

// The OpenCV methods take no parameters; the empty options still reject any key.
struct OpenCvMethodOptions {
  template <class F>
  void Fields(F&) {}
};

struct OpenCvMethod {
  const char* name;  // component name
  int method;        // cv::HandEyeCalibrationMethod value
  const char* description;
};
const std::vector<OpenCvMethod>& OpenCvMethods();

// On solvable samples; method: cv::HandEyeCalibrationMethod value.
HeadEyeEstimate SolveOpenCv(const std::vector<HeadEyeSample>& samples, int method, const std::string& name);

}  // namespace vgrasp::head_eye
