// The five classic methods through cv::calibrateHandEye. Convention mapping:
// gripper2base = T_base_head, target2cam = T_cam_pattern, cam2gripper =
// T_head_cam. OpenCV forms the motion pairs itself (every pair i < j in 4.x),
// so HeadEyeOptions::pairing does not apply to these methods.
#include <cstdio>

#include "methods.h"
#include "vgrasp/math/rotation.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>  // after Eigen (methods.h)

namespace vgrasp::head_eye {

HeadEyeResult SolveOpenCv(const std::vector<HeadEyeSample>& samples, int method, const std::string& name) {
  HeadEyeResult result;
  result.method = name;
  if (!Precheck(samples, HeadEyeOptions{}, &result)) return result;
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
  FinishHeadEyeResult(samples, &result);
  result.status = CalibrationStatus::kOk;
  result.message = "cv::calibrateHandEye (OpenCV " CV_VERSION "), all pairs formed by OpenCV";
  // OpenCV <= 4.6's Tsai, Horaud and Daniilidis can return answers 90-180 deg
  // off when motion pairs rotate by more than ~120 deg (no quaternion sign
  // fix). Detect it against the chapter's method on the same data.
  const HeadEyeResult ref = SolveShen2007(samples, HeadEyeOptions{}, Shen2007Params{});
  if (ref.status != CalibrationStatus::kFailed &&
      result.rms_rotation_deg > 3 * ref.rms_rotation_deg + 1.0) {
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  "WARNING: %s (cv::calibrateHandEye, OpenCV %s) is inconsistent with the data: rms residual "
                  "%.2f deg vs %.2f deg for shen2007 (a known OpenCV <= 4.6 failure on motion pairs over ~120 deg); "
                  "do not use it",
                  name.c_str(), CV_VERSION, result.rms_rotation_deg, ref.rms_rotation_deg);
    result.warnings.push_back(buf);
    result.status = CalibrationStatus::kDegenerate;
    result.message += "; inconsistent with the data (see warning)";
  }
  return result;
}

}  // namespace vgrasp::head_eye
