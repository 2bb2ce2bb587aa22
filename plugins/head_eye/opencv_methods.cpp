// The five classic methods through cv::calibrateHandEye. Convention mapping:
// gripper2base = T_base_head, target2cam = T_cam_pattern, cam2gripper =
// T_head_cam. OpenCV forms the motion pairs itself (every pair i < j in 4.x),
// so HeadEyeOptions::pairing does not apply to these methods.
#include <cstdio>

#include "opencv_methods.h"
#include "shen2007.h"
#include "vgrasp/calib/head_eye_diagnostics.h"
#include "vgrasp/math/rotation.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>  // after Eigen (opencv_methods.h)

namespace vgrasp::head_eye {
namespace {

// The rms rotation residual of T_base_pattern_i that Calibrate will report.
double RmsRotationDeg(const std::vector<HeadEyeSample>& samples, const Transform& T_head_cam) {
  HeadEyeResult r;
  r.T_head_cam = T_head_cam;
  FinishHeadEyeResult(samples, &r);
  return r.rms_rotation_deg;
}

}  // namespace

const std::vector<OpenCvMethod>& OpenCvMethods() {
  static const std::vector<OpenCvMethod> methods = {
      {"tsai_lenz", cv::CALIB_HAND_EYE_TSAI, "Tsai & Lenz 1989 (cv::calibrateHandEye)"},
      {"park_martin", cv::CALIB_HAND_EYE_PARK, "Park & Martin 1994 (cv::calibrateHandEye)"},
      {"horaud", cv::CALIB_HAND_EYE_HORAUD, "Horaud & Dornaika 1995 (cv::calibrateHandEye)"},
      {"andreff", cv::CALIB_HAND_EYE_ANDREFF, "Andreff et al. 1999 (cv::calibrateHandEye)"},
      {"daniilidis", cv::CALIB_HAND_EYE_DANIILIDIS, "Daniilidis 1999, dual quaternions (cv::calibrateHandEye)"},
  };
  return methods;
}

HeadEyeEstimate SolveOpenCv(const std::vector<HeadEyeSample>& samples, int method, const std::string& name) {
  HeadEyeEstimate result;
  result.method = name;
  std::vector<cv::Mat> R_g2b, t_g2b, R_t2c, t_t2c;
  // Fresh cv::Mat per entry: eigen2cv writes into an existing buffer, and the
  // vectors would otherwise all share one.
  auto mat = [](const auto& eigen) {
    cv::Mat m;
    cv::eigen2cv(eigen, m);
    return m;
  };
  for (const auto& s : samples) {
    R_g2b.push_back(mat(Eigen::Matrix3d(s.T_base_head.rotation())));
    t_g2b.push_back(mat(Eigen::Vector3d(s.T_base_head.translation())));
    R_t2c.push_back(mat(Eigen::Matrix3d(s.T_cam_pattern.rotation())));
    t_t2c.push_back(mat(Eigen::Vector3d(s.T_cam_pattern.translation())));
  }
  cv::Mat R_c2g, t_c2g;
  try {
    cv::calibrateHandEye(R_g2b, t_g2b, R_t2c, t_t2c, R_c2g, t_c2g,
                         static_cast<cv::HandEyeCalibrationMethod>(method));
  } catch (const cv::Exception& e) {
    result.status = CalibrationStatus::kFailed;
    result.message = std::string("cv::calibrateHandEye failed: ") + e.what();
    return result;
  }
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  cv::cv2eigen(R_c2g, R);
  cv::cv2eigen(t_c2g, t);
  if (!R.allFinite() || !t.allFinite()) {
    result.status = CalibrationStatus::kFailed;
    result.message = "cv::calibrateHandEye returned NaN";
    return result;
  }
  result.T_head_cam = MakeTransform(Orthonormalize(R), t);
  result.status = CalibrationStatus::kOk;
  result.message = "cv::calibrateHandEye (OpenCV " CV_VERSION "), all pairs formed by OpenCV";
  // OpenCV <= 4.6's Tsai, Horaud and Daniilidis can return answers 90-180 deg
  // off when motion pairs rotate by more than ~120 deg (no quaternion sign
  // fix). Detect it against the chapter's method on the same data.
  const HeadEyeEstimate ref = SolveShen2007(samples, HeadEyeOptions{}, Shen2007Options{});
  const double rms_deg = RmsRotationDeg(samples, result.T_head_cam);
  const double ref_rms_deg = RmsRotationDeg(samples, ref.T_head_cam);
  if (ref.status != CalibrationStatus::kFailed && rms_deg > 3 * ref_rms_deg + 1.0) {
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  "WARNING: %s (cv::calibrateHandEye, OpenCV %s) is inconsistent with the data: rms residual "
                  "%.2f deg vs %.2f deg for shen2007 (a known OpenCV <= 4.6 failure on motion pairs over ~120 deg); "
                  "do not use it",
                  name.c_str(), CV_VERSION, rms_deg, ref_rms_deg);
    result.warnings.push_back(buf);
    result.status = CalibrationStatus::kDegenerate;
    result.message += "; inconsistent with the data (see warning)";
  }
  return result;
}

}  // namespace vgrasp::head_eye
