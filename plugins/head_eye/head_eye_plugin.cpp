// The head_eye plugin: head_eye_calibrator components shen2007 (the chapter),
// refined (our default), and tsai_lenz, park_martin, horaud, andreff,
// daniilidis (OpenCV). Each parses its options once, in the constructor; the
// samples reach DoCalibrate already checked (HeadEyeCalibrator::Calibrate).
// See docs/algorithms.md.
#include "opencv_methods.h"
#include "refined_solver.h"
#include "shen2007.h"
#include "vgrasp/plugin/plugin.h"

namespace vgrasp::head_eye {
namespace {

class Shen2007 final : public HeadEyeCalibrator {
 public:
  explicit Shen2007(const Value& p) : o_(OptionsFromValue<Shen2007Options>(p, "head_eye_calibrator/shen2007")) {}

 private:
  HeadEyeEstimate DoCalibrate(const std::vector<HeadEyeSample>& samples, const HeadEyeOptions& options) const override {
    return SolveShen2007(samples, options, o_);
  }
  Shen2007Options o_;
};

class Refined final : public HeadEyeCalibrator {
 public:
  explicit Refined(const Value& p) : o_(OptionsFromValue<RefinedOptions>(p, "head_eye_calibrator/refined")) {}

 private:
  HeadEyeEstimate DoCalibrate(const std::vector<HeadEyeSample>& samples, const HeadEyeOptions& options) const override {
    HeadEyeEstimate start = SolveShen2007(samples, options, Shen2007Options{});
    if (start.status == CalibrationStatus::kFailed) {
      start.method = "refined";
      return start;
    }
    RefinedSolver solver(samples, o_);
    return solver.Solve(start.T_head_cam, MeanBasePattern(samples, start.T_head_cam));
  }
  RefinedOptions o_;
};

class OpenCv final : public HeadEyeCalibrator {
 public:
  OpenCv(const Value& p, int method, std::string name) : method_(method), name_(std::move(name)) {
    OptionsFromValue<OpenCvMethodOptions>(p, "head_eye_calibrator/" + name_);
  }

 private:
  HeadEyeEstimate DoCalibrate(const std::vector<HeadEyeSample>& samples, const HeadEyeOptions&) const override {
    return SolveOpenCv(samples, method_, name_);
  }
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
                                SchemaFor<RefinedOptions>(), [](const Value& p) { return std::make_unique<Refined>(p); });
  plugin.Add<HeadEyeCalibrator>("shen2007",
                                "the chapter: linear LS on rotation axes, Z-Y-Z refinement, translation LS",
                                SchemaFor<Shen2007Options>(),
                                [](const Value& p) { return std::make_unique<Shen2007>(p); });
  for (const OpenCvMethod& m : OpenCvMethods()) {
    const int method = m.method;
    const std::string name = m.name;
    plugin.Add<HeadEyeCalibrator>(name, m.description, SchemaFor<OpenCvMethodOptions>(),
                                  [method, name](const Value& p) { return std::make_unique<OpenCv>(p, method, name); });
  }
}
