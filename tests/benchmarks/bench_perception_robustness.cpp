// Detection robustness (issue 15, item 6), recorded in docs/benchmarks.md: the
// rect_vertices detector + the stereo default estimator on both image sources
// (tests/perception/stereo_sources.h) under lighting ×0.3…×2, colour casts, one
// side partly occluded, 5 px motion blur, a second red object and sensor noise
// up to σ = 12. Per condition: detections, gross errors, median pose error of
// the successes, and the detector's status message when it refuses.
// Run: bench/bench_perception_robustness [--quick] [--stereo-default NAME] [--save DIR]
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <map>
#include <random>
#include <regex>

#include "perception/stereo_trial.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/math/statistics.h"
#include "vgrasp/perception/rectangle_pose.h"

namespace vgrasp {
namespace {

using namespace vgrasp::testing;

struct Condition {
  std::string name;
  ImageConditions c;
};

std::vector<Condition> Conditions() {
  std::vector<Condition> v;
  auto add = [&](const std::string& name, auto&& set) {
    Condition k{name, {}};
    k.c.noise_sigma = 2;
    set(k.c);
    v.push_back(k);
  };
  add("baseline (σ = 2)", [](ImageConditions&) {});
  for (double l : {0.3, 0.5, 0.7, 1.5, 2.0})
    add("lighting ×" + std::to_string(l).substr(0, 3), [l](ImageConditions& c) { c.lighting = l; });
  add("warm cast (R×1.25, G×1, B×0.7)", [](ImageConditions& c) { c.cast_rgb = {1.25, 1.0, 0.7}; });
  add("cool cast (R×0.75, G×1, B×1.3)", [](ImageConditions& c) { c.cast_rgb = {0.75, 1.0, 1.3}; });
  add("green cast (R×0.8, G×1.25, B×0.8)", [](ImageConditions& c) { c.cast_rgb = {0.8, 1.25, 0.8}; });
  for (double f : {0.1, 0.2, 0.3})
    add("side 0 occluded " + std::to_string(int(100 * f)) + " %", [f](ImageConditions& c) { c.occluded_side_fraction = f; });
  add("motion blur 5 px", [](ImageConditions& c) { c.motion_blur_px = 5; });
  add("second red object (disc)", [](ImageConditions& c) { c.second_red_object = true; });
  for (double s : {4.0, 8.0, 12.0})
    add("noise σ = " + std::to_string(int(s)), [s](ImageConditions& c) { c.noise_sigma = s; });
  return v;
}

// The status message without what varies from image to image (blob positions,
// areas, numbers), so equal reasons are counted together.
std::string ReasonPattern(const std::string& m) {
  static const std::regex blob(R"(blob at \(\d+, \d+\), \d+ px: )");
  static const std::regex number(R"(-?\d+(\.\d+)?(e-?\d+)?)");
  return std::regex_replace(std::regex_replace(m, blob, ""), number, "#");
}

// --save DIR: the first pose's left image per source and condition, for a look.
void SaveLeft(const std::string& dir, const StereoSource& src, size_t condition, const StereoShot& shot) {
  const cv::Mat m(shot.left.height, shot.left.width, CV_8UC3, const_cast<uint8_t*>(shot.left.data()));
  cv::imwrite(dir + "/" + src.name() + "_" + std::to_string(condition) + ".png", m);
}

void Run(bool quick, const std::string& stereo_default, const std::string& save_dir) {
  Registry& reg = PerceptionRegistry();
  const auto sources = BothStereoSources(reg);
  auto det = reg.Create<FeatureDetector>("rect_vertices");
  auto est = reg.Create<PoseEstimator>(stereo_default);
  const int n = quick ? 8 : 40;
  std::printf("## Detection robustness: %d poses per condition (100×100 mm mark, 700–1500 mm, tilt 0–45° about a "
              "random axis, roll ±10°; the same poses for every condition and source); estimator %s\n",
              n, stereo_default.c_str());
  std::printf("detected: both images gave a quad; gross: detected but the pose is off by > 5° or > 20 mm; errors:\n"
              "median over the non-gross successes (° / mm); σc: RMS corner error (px); reason: the detector's status\n"
              "message when it refused (numbers replaced by #), with its count\n\n");
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<Transform> poses;
  for (int k = 0; k < n; ++k)
    poses.push_back(MarkPose(700 + 800 * U(rng), RadFromDeg(45 * U(rng)), 2 * M_PI * U(rng),
                             RadFromDeg(20 * U(rng) - 10), {46 + 40 * (U(rng) - 0.5), 40 * (U(rng) - 0.5)}));
  std::map<std::string, std::string> examples;
  for (const auto& src : sources) {
    std::printf("\n### source: %s\n\n| condition | detected | gross | rot ° | mm | σc px | failure reasons |\n"
                "|---|---|---|---|---|---|---|\n", src->name());
    const std::vector<Condition> conditions = Conditions();
    for (size_t ci = 0; ci < conditions.size(); ++ci) {
      const Condition& cond = conditions[ci];
      int detected = 0, gross = 0;
      double corner_ss = 0;
      std::vector<double> rot, pos;
      std::map<std::string, int> reasons;
      for (int k = 0; k < n; ++k) {
        const StereoShot shot = src->Render(poses[k], 100, 100, cond.c, 3000 + k);
        if (k == 0 && !save_dir.empty()) SaveLeft(save_dir, *src, ci, shot);
        const StereoDetection d = DetectStereo(*src, shot, *det, 100, 100);
        if (!d.observation) {
          const std::string p = ReasonPattern(d.message);
          ++reasons[p];
          examples.emplace(p, d.message);
          continue;
        }
        ++detected;
        const PoseEstimate e = est->Estimate(*d.observation);
        if (!e.ok) {
          ++reasons["estimator: " + e.message];
          continue;
        }
        const PoseDifference diff = CompareRectanglePoses(poses[k], e.T_cam_rect, 100, 100);
        if (DegFromRad(diff.rotation_rad) > 5 || diff.translation_mm > 20) {
          ++gross;
          continue;
        }
        corner_ss += d.corner_ss_px2;
        rot.push_back(DegFromRad(diff.rotation_rad));
        pos.push_back(diff.translation_mm);
      }
      std::string why;
      for (const auto& [r, count] : reasons) why += (why.empty() ? "" : "; ") + r + " (×" + std::to_string(count) + ")";
      std::printf("| %s | %d/%d | %d | %.3f | %.3f | %.3f | %s |\n", cond.name.c_str(), detected, n, gross,
                  Quantile(rot, 0.5), Quantile(pos, 0.5), rot.empty() ? NAN : std::sqrt(corner_ss / (16.0 * rot.size())),
                  why.empty() ? "—" : why.c_str());
      std::fflush(stdout);
    }
  }
  std::printf("\nOne full message per reason:\n");
  for (const auto& [p, m] : examples) std::printf("- `%s`\n", m.c_str());
}

}  // namespace
}  // namespace vgrasp

int main(int argc, char** argv) {
  bool quick = false;
  std::string stereo_default = "shape_constraint_stereo", save_dir;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) quick = true;
    else if (!std::strcmp(argv[i], "--stereo-default") && i + 1 < argc) stereo_default = argv[++i];
    else if (!std::strcmp(argv[i], "--save") && i + 1 < argc) save_dir = argv[++i];
  }
  vgrasp::Run(quick, stereo_default, save_dir);
  return 0;
}
