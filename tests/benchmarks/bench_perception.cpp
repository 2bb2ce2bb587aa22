// Perception benchmarks (issue 6), recorded in docs/benchmarks.md:
//  1. accuracy vs distance / tilt / image noise for every pose estimator side by
//     side (median and 90th percentile rotation and translation errors) and the
//     Cramér–Rao bound of the stereo corner model at the detector's measured
//     corner noise;
//  2. the chapter's Table 3: 100 repeated noisy renders of one pose, spread of
//     each estimator's results;
//  3. speed (Google Benchmark): detection + pose for one 768x576 stereo pair, and
//     an OpenCV-only pipeline (inRange + findContours + approxPolyDP + solvePnP).
// Images are TEST-FIXTURE renders (tests/perception/perception_fixtures.h: ray
// cast through the chapter's lens, blur 0.7 px, Gaussian noise, clutter).
// Run: bench/bench_perception [--quick] [--no-accuracy] [benchmark flags]
#include <benchmark/benchmark.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <random>

#include "perception/perception_fixtures.h"
#include "vgrasp/math/statistics.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/perception/feature_detector.h"
#include "vgrasp/perception/pose_estimator.h"
#include "vgrasp/plugin/registry.h"

namespace vgrasp {
namespace {

using namespace vgrasp::testing;

const char* kEstimators[] = {"shape_constraint", "ippe", "stereo_triangulation", "shape_constraint_stereo"};

Registry& Reg() {
  static Registry* r = [] {
    auto* x = new Registry();
    x->LoadFile(std::string(VGRASP_PLUGIN_DIR) + "/perception.so");
    return x;
  }();
  return *r;
}

struct Rig {
  std::unique_ptr<CameraModel> left = ChapterLeft(), right = ChapterRight();
  Transform T_rl = ChapterTRightLeft();
};

struct Pair {
  cv::Mat left, right;
};

Pair RenderPair(const Rig& rig, const Transform& T, double w, double h, double noise, unsigned seed) {
  SceneSpec sl, sr;
  MarkSpec m;
  m.T_cam_rect = T;
  m.width_mm = w;
  m.height_mm = h;
  sl.marks = {m};
  m.T_cam_rect = rig.T_rl * T;
  sr.marks = {m};
  sl.noise_sigma = sr.noise_sigma = noise;
  sl.seed = seed;
  sr.seed = seed + 100000;
  return {RenderMarkScene(*rig.left, sl), RenderMarkScene(*rig.right, sr)};
}

double CornerRms(const Quad& q, const std::array<Eigen::Vector2d, 4>& truth) {
  double best = 1e18;
  for (int s = 0; s < 4; ++s) {
    double e = 0;
    for (int i = 0; i < 4; ++i) e += (q.corners[(i + s) % 4] - truth[i]).squaredNorm();
    best = std::min(best, e);
  }
  return best;  // sum of squares over 4 corners
}

void AccuracyTable(bool quick) {
  Rig rig;
  auto det = Reg().Create<FeatureDetector>("rect_vertices");
  std::vector<std::unique_ptr<PoseEstimator>> est;
  for (const char* n : kEstimators) est.push_back(Reg().Create<PoseEstimator>(n));
  const int trials = quick ? 6 : 20;
  std::printf("\n## Accuracy (%d random poses per row: any tilt axis, roll ±10°, centre within ±4%% of the distance)\n", trials);
  std::printf("rotation error deg: median / p90; translation error mm: median / p90; CRB = RMS bound of the\n"
              "stereo corner model at the measured corner noise σc (px). Failures counted in 'fail'.\n\n");
  std::printf("| size | dist mm | tilt° | noise | σc px | fail |");
  for (const char* n : kEstimators) std::printf(" %s rot | %s mm |", n, n);
  std::printf(" CRB rot | CRB mm | stereo/CRB rot | stereo/CRB mm |\n|");
  for (int i = 0; i < 6 + 2 * 4 + 4; ++i) std::printf("---|");
  std::printf("\n");
  const std::vector<std::pair<double, double>> sizes = {{100, 100}, {140, 100}};
  const std::vector<double> dists = quick ? std::vector<double>{500, 2000} : std::vector<double>{500, 1000, 1500, 2000};
  const std::vector<double> tilts = quick ? std::vector<double>{0, 60} : std::vector<double>{0, 30, 60};
  const std::vector<double> noises = quick ? std::vector<double>{2} : std::vector<double>{2, 8};
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> U(-1, 1);
  for (const auto& [w, h] : sizes)
    for (double dist : dists)
      for (double tilt : tilts)
        for (double noise : noises) {
          std::vector<std::vector<double>> rot(4), pos(4);
          std::vector<double> crb_rot, crb_pos, stereo_rms_r, stereo_rms_p;
          double corner_ss = 0;
          int corner_n = 0, fail = 0;
          std::vector<Transform> truths;
          std::vector<RectangleObservation> observations;
          for (int k = 0; k < trials; ++k) {
            // Centred between the two optical axes (half the 93 mm baseline), so the
            // mark stays inside both images at 0.5 m.
            const Transform T = MarkPose(dist, RadFromDeg(tilt), M_PI * U(rng), RadFromDeg(10) * U(rng),
                                         {46 + 0.04 * dist * U(rng), 0.04 * dist * U(rng)});
            const Pair p = RenderPair(rig, T, w, h, noise, 1000 + k);
            const Features fl = det->Detect(ToImage(p.left), rig.left.get());
            const Features fr = det->Detect(ToImage(p.right), rig.right.get());
            if (fl.quads.empty() || fr.quads.empty()) {
              ++fail;
              continue;
            }
            corner_ss += CornerRms(fl.quads[0], TrueCorners(*rig.left, T, w, h)) +
                         CornerRms(fr.quads[0], TrueCorners(*rig.right, rig.T_rl * T, w, h));
            corner_n += 16;  // 8 corners x 2 coordinates
            RectangleObservation obs;
            obs.width_mm = w;
            obs.height_mm = h;
            obs.left = rig.left.get();
            obs.right = rig.right.get();
            obs.T_right_left = rig.T_rl;
            obs.left_quad = fl.quads[0];
            obs.right_quad = fr.quads[0];
            truths.push_back(T);
            observations.push_back(obs);
          }
          const double sigma_c = corner_n ? std::sqrt(corner_ss / corner_n) : NAN;
          for (size_t k = 0; k < truths.size(); ++k) {
            for (int e = 0; e < 4; ++e) {
              const PoseEstimate r = est[e]->Estimate(observations[k]);
              if (!r.ok) {
                rot[e].push_back(180);
                pos[e].push_back(1e4);
                continue;
              }
              const PoseDifference d = CompareRectanglePoses(truths[k], r.T_cam_rect, w, h);
              rot[e].push_back(DegFromRad(d.rotation_rad));
              pos[e].push_back(d.translation_mm);
            }
            const Matrix6d C = CornerPoseCovariance(truths[k], w, h, *rig.left, rig.right.get(), &rig.T_rl, sigma_c);
            crb_rot.push_back(DegFromRad(std::sqrt(C.block<3, 3>(3, 3).trace())));
            crb_pos.push_back(std::sqrt(C.block<3, 3>(0, 0).trace()));
          }
          auto rms = [](const std::vector<double>& v) {
            double s = 0;
            for (double x : v) s += x * x;
            return v.empty() ? NAN : std::sqrt(s / v.size());
          };
          std::printf("| %gx%g | %g | %g | %g | %.3f | %d |", w, h, dist, tilt, noise, sigma_c, fail);
          for (int e = 0; e < 4; ++e)
            std::printf(" %.3f / %.3f | %.2f / %.2f |", Quantile(rot[e], 0.5), Quantile(rot[e], 0.9),
                        Quantile(pos[e], 0.5), Quantile(pos[e], 0.9));
          const double cr = rms(crb_rot), cp = rms(crb_pos);
          std::printf(" %.3f | %.2f | %.2f | %.2f |\n", cr, cp, rms(rot[3]) / cr, rms(pos[3]) / cp);
          std::fflush(stdout);
        }
}

void Table3(bool quick) {
  Rig rig;
  auto det = Reg().Create<FeatureDetector>("rect_vertices");
  const Transform T = MarkPose(900, RadFromDeg(20), RadFromDeg(30), RadFromDeg(5), {20, -15});
  const int reps = quick ? 20 : 100;
  std::printf("\n## Table 3 style: %d noisy renders (noise 4 grey levels) of one pose, 100x100 mm at 900 mm, tilt 20°\n",
              reps);
  std::printf("std over the repeats of x, y, z (mm) and of the rotation about the rect x, y, z axes (deg);\n"
              "max-min spread of the rotation angle to the mean (deg)\n\n");
  std::printf("| estimator | std x | std y | std z | std rx | std ry | std rz | max rot dev | mean rot err | mean pos err |\n"
              "|---|---|---|---|---|---|---|---|---|---|\n");
  std::vector<RectangleObservation> obs;
  for (int k = 0; k < reps; ++k) {
    const Pair p = RenderPair(rig, T, 100, 100, 4, 5000 + k);
    const Features fl = det->Detect(ToImage(p.left), rig.left.get());
    const Features fr = det->Detect(ToImage(p.right), rig.right.get());
    if (fl.quads.empty() || fr.quads.empty()) continue;
    RectangleObservation o;
    o.left = rig.left.get();
    o.right = rig.right.get();
    o.T_right_left = rig.T_rl;
    o.left_quad = fl.quads[0];
    o.right_quad = fr.quads[0];
    obs.push_back(o);
  }
  for (const char* name : kEstimators) {
    auto est = Reg().Create<PoseEstimator>(name);
    std::vector<Twist> xi;
    double er = 0, ep = 0;
    for (const auto& o : obs) {
      RectangleObservation oo = o;
      oo.prior_T_cam_rect = T;
      const PoseEstimate r = est->Estimate(oo);
      if (!r.ok) continue;
      xi.push_back(LogSe3(T.inverse() * r.T_cam_rect));  // error in the rect frame
      const PoseDifference d = ComparePoses(T, r.T_cam_rect);
      er += DegFromRad(d.rotation_rad);
      ep += d.translation_mm;
    }
    Twist mean = Twist::Zero();
    for (const auto& x : xi) mean += x;
    mean /= static_cast<double>(xi.size());
    Twist var = Twist::Zero();
    double maxdev = 0;
    for (const auto& x : xi) {
      var += (x - mean).cwiseAbs2();
      maxdev = std::max(maxdev, (x.tail<3>() - mean.tail<3>()).norm());
    }
    var /= static_cast<double>(xi.size());
    const Twist sd = var.cwiseSqrt();
    const Eigen::Vector3d tsd = (T.linear() * Eigen::Vector3d(sd(0), sd(1), sd(2))).cwiseAbs();
    (void)tsd;
    std::printf("| %s | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.2f |\n", name, sd(0), sd(1), sd(2),
                DegFromRad(sd(3)), DegFromRad(sd(4)), DegFromRad(sd(5)), DegFromRad(maxdev), er / xi.size(),
                ep / xi.size());
  }
  std::fflush(stdout);
}

// ---- speed ----
struct SpeedFixture {
  Rig rig;
  Image left, right;
  cv::Mat left_mat, right_mat;
  Transform T = MarkPose(900, RadFromDeg(25), RadFromDeg(30), RadFromDeg(5), {20, -10});
  SpeedFixture() {
    const Pair p = RenderPair(rig, T, 100, 100, 2, 77);
    left_mat = p.left;
    right_mat = p.right;
    left = ToImage(p.left);
    right = ToImage(p.right);
  }
};
SpeedFixture& Speed() {
  static SpeedFixture f;
  return f;
}

void BM_DetectStereoPair(benchmark::State& st) {
  auto det = Reg().Create<FeatureDetector>("rect_vertices");
  auto& f = Speed();
  for (auto _ : st) {
    Features a = det->Detect(f.left, f.rig.left.get());
    Features b = det->Detect(f.right, f.rig.right.get());
    benchmark::DoNotOptimize(a);
    benchmark::DoNotOptimize(b);
  }
}
BENCHMARK(BM_DetectStereoPair)->Unit(benchmark::kMicrosecond);

void BM_Estimate(benchmark::State& st, const char* name) {
  auto det = Reg().Create<FeatureDetector>("rect_vertices");
  auto est = Reg().Create<PoseEstimator>(name);
  auto& f = Speed();
  RectangleObservation o;
  o.left = f.rig.left.get();
  o.right = f.rig.right.get();
  o.T_right_left = f.rig.T_rl;
  o.left_quad = det->Detect(f.left, f.rig.left.get()).quads.at(0);
  o.right_quad = det->Detect(f.right, f.rig.right.get()).quads.at(0);
  for (auto _ : st) {
    PoseEstimate e = est->Estimate(o);
    benchmark::DoNotOptimize(e);
  }
}
BENCHMARK_CAPTURE(BM_Estimate, shape_constraint, "shape_constraint")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Estimate, ippe, "ippe")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Estimate, stereo_triangulation, "stereo_triangulation")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Estimate, shape_constraint_stereo, "shape_constraint_stereo")->Unit(benchmark::kMicrosecond);

void BM_FullPipelineStereoPair(benchmark::State& st) {
  auto det = Reg().Create<FeatureDetector>("rect_vertices");
  auto est = Reg().Create<PoseEstimator>("shape_constraint_stereo");
  auto& f = Speed();
  for (auto _ : st) {
    RectangleObservation o;
    o.left = f.rig.left.get();
    o.right = f.rig.right.get();
    o.T_right_left = f.rig.T_rl;
    Features a = det->Detect(f.left, f.rig.left.get());
    Features b = det->Detect(f.right, f.rig.right.get());
    if (a.quads.empty() || b.quads.empty()) st.SkipWithError("not detected");
    o.left_quad = a.quads[0];
    o.right_quad = b.quads[0];
    PoseEstimate e = est->Estimate(o);
    benchmark::DoNotOptimize(e);
  }
}
BENCHMARK(BM_FullPipelineStereoPair)->Unit(benchmark::kMicrosecond);

// OpenCV-only: HSV inRange on the full frame, findContours, approxPolyDP, and
// solvePnP (IPPE, with the radial lens ignored) per image.
void BM_OpenCvOnlyStereoPair(benchmark::State& st) {
  auto& f = Speed();
  const auto model = RectangleCorners(100, 100);
  std::vector<cv::Point3d> obj;
  for (const auto& X : model) obj.emplace_back(X.x(), X.y(), 0);
  auto one = [&](const cv::Mat& bgr, const CameraModel& cam) {
    cv::Mat hsv, a, b, mask;
    cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
    cv::inRange(hsv, cv::Scalar(170, 90, 50), cv::Scalar(180, 255, 255), a);
    cv::inRange(hsv, cv::Scalar(0, 90, 50), cv::Scalar(10, 255, 255), b);
    cv::bitwise_or(a, b, mask);
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    for (const auto& c : contours) {
      if (cv::contourArea(c) < 150) continue;
      std::vector<cv::Point> poly;
      cv::approxPolyDP(c, poly, 0.02 * cv::arcLength(c, true), true);
      if (poly.size() != 4) continue;
      std::vector<cv::Point2d> img(poly.begin(), poly.end());
      const Eigen::Matrix3d K = cam.K();
      cv::Matx33d Kc(K(0, 0), 0, K(0, 2), 0, K(1, 1), K(1, 2), 0, 0, 1);
      cv::Mat rvec, tvec;
      cv::solvePnP(obj, img, Kc, cv::noArray(), rvec, tvec, false, cv::SOLVEPNP_IPPE);
      return tvec.at<double>(2);
    }
    return 0.0;
  };
  for (auto _ : st) {
    double za = one(f.left_mat, *f.rig.left);
    double zb = one(f.right_mat, *f.rig.right);
    benchmark::DoNotOptimize(za);
    benchmark::DoNotOptimize(zb);
  }
}
BENCHMARK(BM_OpenCvOnlyStereoPair)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace vgrasp

int main(int argc, char** argv) {
  cv::setNumThreads(1);  // single core, as the goal says
  bool quick = false, accuracy = true;
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) quick = true;
    else if (!std::strcmp(argv[i], "--no-accuracy")) accuracy = false;
    else rest.push_back(argv[i]);
  }
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  if (accuracy) {
    vgrasp::Table3(quick);
    vgrasp::AccuracyTable(quick);
  }
  return 0;
}
