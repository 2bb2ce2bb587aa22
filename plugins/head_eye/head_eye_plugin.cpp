// The head_eye plugin: head_eye_calibrator components shen2007 (the chapter),
// refined (our default), and tsai_lenz, park_martin, horaud, andreff,
// daniilidis (OpenCV). See docs/algorithms.md.
#include <opencv2/calib3d.hpp>

#include "methods.h"
#include "vgrasp/plugin/plugin.h"

namespace vgrasp::head_eye {
namespace {

class Shen2007 : public HeadEyeCalibrator {
 public:
  explicit Shen2007(const Value& p) {
    params_.refine_zyz = p.GetBool("refine_zyz", true);
    params_.min_angle_deg = p.GetDouble("min_angle_deg", 0.5);
  }
  static ParamSchema Schema() {
    ParamSchema s;
    s.Bool("refine_zyz", true, "refine the linear rotation over Z-Y-Z Euler angles (eq. 21-23)")
        .Number("min_angle_deg", 0.5, "motions rotating less than this give no axis (deg)");
    return s;
  }
  HeadEyeResult Calibrate(const std::vector<HeadEyeSample>& samples, const HeadEyeOptions& options) const override {
    return SolveShen2007(samples, options, params_);
  }

 private:
  Shen2007Params params_;
};

class Refined : public HeadEyeCalibrator {
 public:
  explicit Refined(const Value& p) {
    params_.loss = p.GetString("loss", "huber");
    params_.loss_scale = p.GetDouble("loss_scale", 4.0);
    params_.rounds = static_cast<int>(p.GetInt("rounds", 0));
    params_.max_iterations = static_cast<int>(p.GetInt("max_iterations", 100));
    params_.per_axis_noise = p.GetBool("per_axis_noise", false);
    params_.base_frame = p.GetString("residual_frame", "camera") == "base";
    params_.separable = p.GetString("mode", "joint") == "separable";
    params_.noise = p.GetString("noise", "vce");
    params_.sigma_rot_deg = p.GetDouble("sigma_rot_deg", 0.1);
    params_.sigma_t_mm = p.GetDouble("sigma_t_mm", 1.0);
    params_.covariance = p.GetString("covariance", "auto");
  }
  static ParamSchema Schema() {
    ParamSchema s;
    s.String("loss", "huber", "robust loss on each sample's whitened residual", {"huber", "cauchy", "none"})
        .Number("loss_scale", 4.0, "robust loss scale, in units of the estimated noise")
        .Integer("rounds", 0, "noise re-estimation rounds at most; 0: automatic (vce: until σ changes < 0.1 %, at most 20; mad: 3)")
        .Integer("max_iterations", 100, "Levenberg-Marquardt iterations per round")
        .Bool("per_axis_noise", false, "estimate the translation noise per axis (default: one value for all axes)")
        .String("mode", "joint", "joint: rotation and translation together; separable: rotations first",
                {"joint", "separable"})
        .String("noise", "vce",
                "noise scales: vce (variance components: residual sums over each group's redundancy), "
                "mad (1.4826·MAD of the residuals), fixed (sigma_rot_deg, sigma_t_mm as given)",
                {"vce", "mad", "fixed"})
        .Number("sigma_rot_deg", 0.1, "noise: fixed — rotation noise of a camera pose, per axis (deg)")
        .Number("sigma_t_mm", 1.0, "noise: fixed — translation noise of a camera pose, per axis (mm)")
        .String("residual_frame", "camera", "compare each sample's pattern pose in the camera or in the base",
                {"camera", "base"})
        .String("covariance", "auto",
                "auto: when every sample has cov_cam_pattern (and cov_base_head), weigh by them (each scaled, plus "
                "isotropic noise, all by variance components); ignore: never",
                {"auto", "ignore"});
    return s;
  }
  HeadEyeResult Calibrate(const std::vector<HeadEyeSample>& samples, const HeadEyeOptions& options) const override {
    return SolveRefined(samples, options, params_);
  }

 private:
  RefinedParams params_;
};

class OpenCvMethod : public HeadEyeCalibrator {
 public:
  OpenCvMethod(int method, std::string name) : method_(method), name_(std::move(name)) {}
  HeadEyeResult Calibrate(const std::vector<HeadEyeSample>& samples, const HeadEyeOptions&) const override {
    return SolveOpenCv(samples, method_, name_);
  }

 private:
  int method_;
  std::string name_;
};

}  // namespace
}  // namespace vgrasp::head_eye

VGRASP_PLUGIN("head_eye", "1.0.0", "Head-eye (AX = XB) calibration: Shen 2007, joint NLS, OpenCV's five methods") {
  using namespace vgrasp;
  using namespace vgrasp::head_eye;
  plugin.Add<HeadEyeCalibrator>("refined",
                                "default: joint robust NLS over T_head_cam and T_base_pattern, from shen2007",
                                Refined::Schema(), [](const Value& p) { return std::make_unique<Refined>(p); });
  plugin.Add<HeadEyeCalibrator>("shen2007",
                                "the chapter: linear LS on rotation axes, Z-Y-Z refinement, translation LS",
                                Shen2007::Schema(), [](const Value& p) { return std::make_unique<Shen2007>(p); });
  struct Cv {
    const char* name;
    int method;
    const char* desc;
  };
  const Cv cvs[] = {
      {"tsai_lenz", cv::CALIB_HAND_EYE_TSAI, "Tsai & Lenz 1989 (cv::calibrateHandEye)"},
      {"park_martin", cv::CALIB_HAND_EYE_PARK, "Park & Martin 1994 (cv::calibrateHandEye)"},
      {"horaud", cv::CALIB_HAND_EYE_HORAUD, "Horaud & Dornaika 1995 (cv::calibrateHandEye)"},
      {"andreff", cv::CALIB_HAND_EYE_ANDREFF, "Andreff et al. 1999 (cv::calibrateHandEye)"},
      {"daniilidis", cv::CALIB_HAND_EYE_DANIILIDIS, "Daniilidis 1999, dual quaternions (cv::calibrateHandEye)"},
  };
  for (const Cv& c : cvs) {
    const int method = c.method;
    const std::string name = c.name;
    plugin.Add<HeadEyeCalibrator>(name, c.desc, ParamSchema{},
                                  [method, name](const Value&) { return std::make_unique<OpenCvMethod>(method, name); });
  }
}
