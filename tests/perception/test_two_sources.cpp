// Pose accuracy against ground truth on BOTH image sources (issue 15): the
// simulator's renders and the independent area-coverage renderer
// (stereo_sources.h), for vgrasp's estimators (by registered name) and two peers
// (pose_peers.h). Tolerances are multiples of the Cramér–Rao bound of the corner
// measurement at the detector's measured corner noise, so one table serves both
// sources and every distance; to check a new estimator, add its name and its
// factors to kChecked.
#include <gtest/gtest.h>

#include <map>
#include <random>

#include "perception/pose_peers.h"
#include "perception/stereo_trial.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/math/statistics.h"
#include "vgrasp/perception/rectangle_pose.h"

namespace vgrasp::testing {
namespace {

struct Case {
  double distance_mm, tilt_deg, noise;
};
// Near / fronto-parallel / low noise, middle, far / steep / high noise.
const Case kCases[] = {{600, 0, 2}, {1000, 30, 4}, {1500, 50, 8}};
constexpr int kPoses = 12;

struct Sample {
  Transform truth;
  RectangleObservation obs;
  double bound_rot_deg = 0, bound_mm = 0;            // stereo corner CRB (RMS)
  double left_bound_rot_deg = 0, left_bound_mm = 0;  // left image's 4 corners
};

struct SourceData {
  std::unique_ptr<StereoSource> source;
  std::vector<std::vector<Sample>> cases;  // per kCases entry
  int failures = 0;
};

// Detections of the same poses in both sources, once per test binary.
const std::vector<SourceData>& Data() {
  static const std::vector<SourceData> data = [] {
    std::vector<SourceData> out;
    auto det = PerceptionRegistry().Create<FeatureDetector>("rect_vertices");
    for (auto& src : BothStereoSources(PerceptionRegistry())) {
      SourceData sd;
      sd.source = std::move(src);
      for (size_t c = 0; c < std::size(kCases); ++c) {
        std::mt19937 rng(100 + c);
        std::uniform_real_distribution<double> U(-1, 1);
        ImageConditions cond;
        cond.noise_sigma = kCases[c].noise;
        std::vector<Sample> samples;
        double corner_ss = 0;
        for (int k = 0; k < kPoses; ++k) {
          const double z = kCases[c].distance_mm;
          const Transform T = MarkPose(z, RadFromDeg(kCases[c].tilt_deg), M_PI * U(rng), RadFromDeg(10) * U(rng),
                                       {46 + 0.04 * z * U(rng), 0.04 * z * U(rng)});
          const StereoDetection d =
              DetectStereo(*sd.source, sd.source->Render(T, 100, 100, cond, 700 + k), *det, 100, 100);
          if (!d.observation) {
            ++sd.failures;
            continue;
          }
          corner_ss += d.corner_ss_px2;
          samples.push_back({T, *d.observation});
        }
        const double sigma = std::sqrt(corner_ss / (16.0 * std::max<size_t>(1, samples.size())));
        const Transform T_rl = sd.source->T_right_left();
        for (Sample& s : samples) {
          const Matrix6d C = CornerPoseCovariance(s.truth, 100, 100, sd.source->left(), &sd.source->right(), &T_rl, sigma);
          const Matrix6d L = CornerPoseCovariance(s.truth, 100, 100, sd.source->left(), nullptr, nullptr, sigma);
          s.bound_rot_deg = DegFromRad(std::sqrt(C.block<3, 3>(3, 3).trace()));
          s.bound_mm = std::sqrt(C.block<3, 3>(0, 0).trace());
          s.left_bound_rot_deg = DegFromRad(std::sqrt(L.block<3, 3>(3, 3).trace()));
          s.left_bound_mm = std::sqrt(L.block<3, 3>(0, 0).trace());
        }
        sd.cases.push_back(std::move(samples));
      }
      out.push_back(std::move(sd));
    }
    return out;
  }();
  return data;
}

// Median error over a case's poses ≤ factor × RMS bound of that case, for the
// bound of the measurement the method uses (both images or the left one).
struct Checked {
  const char* name;
  bool stereo_bound;
  double rot_factor, mm_factor;
};

// Factors: the largest median/bound ratio measured over the three cases on
// either source (2026-12-20; in the comments: sim, independent), times ~1.5 for
// the sampling spread of a 12-pose median (±25 % at 1σ for a χ-like error),
// rounded up — so a failure means a real loss of accuracy, not an unlucky draw.
// Translation ratios below 1 are expected: the bound treats the 8 corners as
// independent, but a detector's adjacent corners share a fitted side
// (docs/benchmarks.md, "Perception"). The monocular chapter closed form and the
// triangulation's rotation are far from the bound at 1–1.5 m and 30–50° tilt:
// their factors only guard against getting worse.
const Checked kChecked[] = {
    {"shape_constraint_stereo", true, 1.4, 0.85},  // rot 0.81 / 0.92, mm 0.55 / 0.54
    {"stereo_triangulation", true, 24, 1.6},       // rot 9.3 / 16.1, mm 1.05 / 0.95
    {"ippe", false, 2.5, 1.4},                     // rot 1.67 / 1.37, mm 0.81 / 0.91
    {"shape_constraint", false, 18, 13},           // rot 12.0 / 9.2, mm 8.0 / 8.6
    {"lm_stereo", true, 1.7, 0.95},                // rot 0.98 / 1.10, mm 0.62 / 0.58
    {"cv_ippe_left", false, 2.5, 1.4},             // = ippe (both OpenCV's IPPE on the same corners)
    // A new default: {"<name>", true, <factor>, <factor>}, e.g. 1.2 for the goal.
};

std::optional<Transform> RunByName(const std::string& name, const RectangleObservation& obs) {
  for (Peer p : AllPeers())
    if (name == PeerName(p)) {
      const PeerEstimate e = RunPeer(p, obs);
      return e.ok ? std::optional<Transform>(e.T_left_rect) : std::nullopt;
    }
  static std::map<std::string, std::unique_ptr<PoseEstimator>> cache;
  auto& est = cache[name];
  if (!est) est = PerceptionRegistry().Create<PoseEstimator>(name);
  const PoseEstimate e = est->Estimate(obs);
  return e.ok ? std::optional<Transform>(e.T_cam_rect) : std::nullopt;
}

TEST(TwoSources, EveryPoseOfTheSetIsDetectedOnBothSources) {
  for (const SourceData& sd : Data()) EXPECT_EQ(sd.failures, 0) << sd.source->name();
}

class TwoSourcesAccuracy : public ::testing::TestWithParam<std::tuple<int, Checked>> {};

TEST_P(TwoSourcesAccuracy, MedianErrorWithinAMultipleOfTheCornerBound) {
  const SourceData& sd = Data()[std::get<0>(GetParam())];
  const Checked& chk = std::get<1>(GetParam());
  for (size_t c = 0; c < sd.cases.size(); ++c) {
    std::vector<double> rot, mm, brot, bmm;
    for (const Sample& s : sd.cases[c]) {
      const auto T = RunByName(chk.name, s.obs);
      ASSERT_TRUE(T.has_value()) << chk.name << " failed on " << sd.source->name();
      const PoseDifference d = CompareRectanglePoses(s.truth, *T, 100, 100);
      rot.push_back(DegFromRad(d.rotation_rad));
      mm.push_back(d.translation_mm);
      brot.push_back(chk.stereo_bound ? s.bound_rot_deg : s.left_bound_rot_deg);
      bmm.push_back(chk.stereo_bound ? s.bound_mm : s.left_bound_mm);
    }
    auto rms = [](const std::vector<double>& v) {
      double q = 0;
      for (double x : v) q += x * x;
      return std::sqrt(q / v.size());
    };
    const double r = Median(rot) / rms(brot), t = Median(mm) / rms(bmm);
    std::printf("[ ratio ] %s %s case %zu: rotation %.2f translation %.2f (× bound)\n", sd.source->name(), chk.name, c,
                r, t);
    EXPECT_LE(r, chk.rot_factor) << chk.name << " on " << sd.source->name() << ", case " << c;
    EXPECT_LE(t, chk.mm_factor) << chk.name << " on " << sd.source->name() << ", case " << c;
  }
}

INSTANTIATE_TEST_SUITE_P(BothSources, TwoSourcesAccuracy,
                         ::testing::Combine(::testing::Values(0, 1), ::testing::ValuesIn(kChecked)),
                         [](const auto& info) {
                           return std::string(std::get<0>(info.param) ? "independent_" : "sim_") +
                                  std::get<1>(info.param).name;
                         });

}  // namespace
}  // namespace vgrasp::testing
