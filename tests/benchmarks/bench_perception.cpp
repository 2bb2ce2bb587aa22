// Perception benchmarks (issue 6), recorded in docs/benchmarks.md:
//  1. accuracy vs distance / tilt / image noise for every pose estimator side by
//     side (median and 90th percentile rotation and translation errors) and the
//     Cramér–Rao bound of the stereo corner model at the detector's measured
//     corner noise;
//  2. the chapter's Table 3: 100 repeated noisy renders of one pose, spread of
//     each estimator's results;
//  3. speed (Google Benchmark): detection + pose for one 768x576 stereo pair, and
//     an OpenCV-only pipeline (inRange + findContours + approxPolyDP + solvePnP).
// Images are SIMULATOR renders (plugins/sim renderer: ray cast through the
// chapter's radial2 cameras, 16-sample box-filter anti-aliasing at edges,
// Lambertian shading, Gaussian sensor noise): a red mark stuck on a textured grey
// board, a textured wall behind, green / blue / grey clutter. The cameras are the
// camera_models plugin's radial2 with the chapter's Table 1 values and eq. 47 rig.
// Run: bench/bench_perception [--quick] [--no-accuracy] [benchmark flags]
#include <benchmark/benchmark.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <random>

#include "perception/sim_stereo.h"
#include "vgrasp/math/statistics.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/perception/feature_detector.h"
#include "vgrasp/perception/pose_estimator.h"
#include "vgrasp/plugin/registry.h"

namespace vgrasp {
namespace {

using namespace vgrasp::testing;

// Estimators compared; BENCH_ESTIMATORS="a;b:key=value,key=value" replaces the list
// (variants with parameters). The last one is the default whose ratio to the
// bound is reported (shape_ml_stereo).
std::vector<std::string> EstimatorSpecs() {
  std::vector<std::string> v = {"shape_constraint", "ippe", "stereo_triangulation", "shape_constraint_stereo",
                                "shape_ml", "shape_ml_stereo"};
  if (const char* e = std::getenv("BENCH_ESTIMATORS")) {
    v.clear();
    std::string s = e;
    for (size_t a = 0; a <= s.size();) {
      const size_t b = std::min(s.find(';', a), s.size());
      if (b > a) v.push_back(s.substr(a, b - a));
      a = b + 1;
    }
  }
  return v;
}
const std::vector<std::string> kEstimators = EstimatorSpecs();
const int kNumEstimators = static_cast<int>(kEstimators.size());
const int kDefaultStereo = kNumEstimators - 1;

std::unique_ptr<PoseEstimator> MakeEstimator(const std::string& spec);

Registry& Reg() { return PerceptionRegistry(); }

// "name:key=value,key=value" (numbers, true/false).
std::unique_ptr<PoseEstimator> MakeEstimator(const std::string& spec) {
  const size_t c = spec.find(':');
  Value p = Value::Map();
  if (c != std::string::npos) {
    std::string rest = spec.substr(c + 1);
    for (size_t a = 0; a < rest.size();) {
      const size_t b = std::min(rest.find(',', a), rest.size());
      const std::string kv = rest.substr(a, b - a);
      const size_t eq = kv.find('=');
      const std::string k = kv.substr(0, eq), v = kv.substr(eq + 1);
      if (v == "true" || v == "false") p.Set(k, v == "true");
      else p.Set(k, std::atof(v.c_str()));
      a = b + 1;
    }
  }
  return Reg().Create<PoseEstimator>(spec.substr(0, c), p);
}

using Rig = SimRig;
using Pair = SimPair;

Rig& TheRig() {
  static Rig r(Reg());
  return r;
}

Pair RenderPair(const Rig& rig, const Transform& T, double w, double h, double noise, unsigned seed) {
  return RenderSimPair(rig, T, w, h, noise, seed);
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
  const Rig& rig = TheRig();
  Value dp = Value::Map();
  if (std::getenv("BENCH_EDGE_WINDOW")) dp.Set("edge_window_px", std::atof(std::getenv("BENCH_EDGE_WINDOW")));
  auto det = Reg().Create<FeatureDetector>("rect_vertices", dp);
  std::vector<std::unique_ptr<PoseEstimator>> est;
  for (const auto& n : kEstimators) est.push_back(MakeEstimator(n));
  const int trials = quick ? 6 : 50;
  std::printf("\n## Accuracy (%d random poses per row: any tilt axis, roll ±10°, centre within ±4%% of the distance)\n", trials);
  std::printf("rotation error deg: median / p90; translation error mm: median / p90; CRB = RMS bound of the\n"
              "stereo corner model at the measured corner noise σc (px). Failures counted in 'fail'.\n\n");
  std::printf("| size | dist mm | tilt° | noise | σc px | bias px | fail |");
  for (const auto& n : kEstimators) std::printf(" %s rot | %s mm |", n.c_str(), n.c_str());
  std::printf(" CRB rot | CRB mm | stereo/CRB rot | stereo/CRB mm |\n|");
  for (int i = 0; i < 7 + 2 * kNumEstimators + 4; ++i) std::printf("---|");
  std::printf("\n");
  const std::vector<std::pair<double, double>> sizes = {{100, 100}, {140, 100}};
  const std::vector<double> dists = quick ? std::vector<double>{500, 2000} : std::vector<double>{500, 1000, 1500, 2000};
  const std::vector<double> tilts = quick ? std::vector<double>{0, 60} : std::vector<double>{0, 30, 60};
  const std::vector<double> noises = std::vector<double>{2, 8};
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> U(-1, 1);
  for (const auto& [w, h] : sizes)
    for (double dist : dists)
      for (double tilt : tilts)
        for (double noise : noises) {
          std::vector<std::vector<double>> rot(kNumEstimators), pos(kNumEstimators);
          std::vector<double> crb_rot, crb_pos, stereo_rms_r, stereo_rms_p;
          double corner_ss = 0, outward = 0;
          int corner_n = 0, fail = 0;
          std::vector<Transform> truths;
          std::vector<RectangleObservation> observations;
          for (int k = 0; k < trials; ++k) {
            // Centred between the two optical axes (half the 93 mm baseline), so the
            // mark stays inside both images at 0.5 m.
            const Transform T = MarkPose(dist, RadFromDeg(tilt), M_PI * U(rng), RadFromDeg(10) * U(rng),
                                         {46 + 0.04 * dist * U(rng), 0.04 * dist * U(rng)});
            const Pair p = RenderPair(rig, T, w, h, noise, 1000 + k);
            const Features fl = det->Detect(p.left_img, rig.left.get());
            const Features fr = det->Detect(p.right_img, rig.right.get());
            if (std::getenv("BENCH_CORNERS")) {  // bit-exact dump: identity checks of speed work
              for (const Features* f : {&fl, &fr}) {
                for (const Blob& b : f->blobs)
                  std::printf("blob %.17g %.17g %.17g %.17g\n", b.centroid.x(), b.centroid.y(), b.area_px, b.angle_rad);
                for (const Quad& q : f->quads)
                  for (const auto& c : q.corners) std::printf("corner %.17g %.17g\n", c.x(), c.y());
                std::printf("message %s\n", f->message.c_str());
              }
            }
            if (fl.quads.empty() || fr.quads.empty()) {
              ++fail;
              continue;
            }
            corner_ss += CornerRms(fl.quads[0], TrueCorners(*rig.left, T, w, h)) +
                         CornerRms(fr.quads[0], TrueCorners(*rig.right, rig.T_rl * T, w, h));
            corner_n += 16;  // 8 corners x 2 coordinates
            outward += OutwardOffset(fl.quads[0], TrueCorners(*rig.left, T, w, h)) +
                       OutwardOffset(fr.quads[0], TrueCorners(*rig.right, rig.T_rl * T, w, h));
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
            for (int e = 0; e < kNumEstimators; ++e) {
              const PoseEstimate r = est[e]->Estimate(observations[k]);
              if (!r.ok) {
                rot[e].push_back(180);
                pos[e].push_back(1e4);
                continue;
              }
              const PoseDifference d = CompareRectanglePoses(truths[k], r.T_cam_rect, w, h);
              rot[e].push_back(DegFromRad(d.rotation_rad));
              pos[e].push_back(d.translation_mm);
              if (e == kDefaultStereo && std::getenv("BENCH_DUMP")) {
                Value pv = Value::Map();
                pv.Set("refine_edges", false);
                static auto corner_only = Reg().Create<PoseEstimator>("shape_constraint_stereo", pv);
                const PoseEstimate rc = corner_only->Estimate(observations[k]);
                const PoseDifference dc = CompareRectanglePoses(truths[k], rc.T_cam_rect, w, h);
                const Matrix6d C1 = CornerPoseCovariance(truths[k], w, h, *rig.left, rig.right.get(), &rig.T_rl, sigma_c);
                std::printf("   trial %zu: edges %.3f deg %.3f mm | corners %.3f deg %.3f mm | crb %.3f deg | flags",
                            k, DegFromRad(d.rotation_rad), d.translation_mm, DegFromRad(dc.rotation_rad),
                            dc.translation_mm, DegFromRad(std::sqrt(C1.block<3, 3>(3, 3).trace())));
                for (const auto& f : r.flags) std::printf(" %s", f.c_str());
                std::printf(" | edge rms %.3f %.3f | corner err", observations[k].left_quad->edge_rms_px, observations[k].right_quad->edge_rms_px);
                const auto tl = TrueCorners(*rig.left, truths[k], w, h);
                const auto tr = TrueCorners(*rig.right, rig.T_rl * truths[k], w, h);
                for (int side = 0; side < 2; ++side) {
                  const Quad& q = side ? *observations[k].right_quad : *observations[k].left_quad;
                  const auto& t = side ? tr : tl;
                  for (int i = 0; i < 4; ++i) {
                    double dm = 1e9;
                    for (int j = 0; j < 4; ++j) dm = std::min(dm, (q.corners[i] - t[j]).norm());
                    std::printf(" %.3f", dm);
                  }
                  std::printf(" |");
                }
                std::printf("\n");
              }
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
          std::printf("| %gx%g | %g | %g | %g | %.3f | %+.4f | %d |", w, h, dist, tilt, noise, sigma_c,
                      corner_n ? outward / (corner_n / 8) : NAN, fail);
          for (int e = 0; e < kNumEstimators; ++e)
            std::printf(" %.3f / %.3f | %.3f / %.3f |", Quantile(rot[e], 0.5), Quantile(rot[e], 0.9),
                        Quantile(pos[e], 0.5), Quantile(pos[e], 0.9));
          const double cr = rms(crb_rot), cp = rms(crb_pos);
          std::printf(" %.3f | %.3f | %.2f | %.2f |\n", cr, cp, rms(rot[kDefaultStereo]) / cr, rms(pos[kDefaultStereo]) / cp);
          std::fflush(stdout);
        }
}

void Table3(bool quick) {
  const Rig& rig = TheRig();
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
    const Features fl = det->Detect(p.left_img, rig.left.get());
    const Features fr = det->Detect(p.right_img, rig.right.get());
    if (fl.quads.empty() || fr.quads.empty()) continue;
    RectangleObservation o;
    o.left = rig.left.get();
    o.right = rig.right.get();
    o.T_right_left = rig.T_rl;
    o.left_quad = fl.quads[0];
    o.right_quad = fr.quads[0];
    obs.push_back(o);
  }
  for (const auto& spec : kEstimators) {
    const char* name = spec.c_str();
    auto est = MakeEstimator(spec);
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


// Diagnostic (--diag): axis-aligned fronto-parallel square, noise 8; compares
// the detector's left-edge position with a plain row-wise area crossing on the
// raw colour score around the true edge.
void Diag() {
  const Rig& rig = TheRig();
  Value dp = Value::Map();
  if (std::getenv("BENCH_EDGE_WINDOW")) dp.Set("edge_window_px", std::atof(std::getenv("BENCH_EDGE_WINDOW")));
  auto det = Reg().Create<FeatureDetector>("rect_vertices", dp);
  for (double noise : {0.0, 8.0}) {
    double det_off = 0, raw_off = 0;
    int n = 0;
    for (int k = 0; k < 30; ++k) {
      const Transform T = MarkPose(500, 0, 0, 0, {0.3 * k, 0.17 * k});
      const Pair p = RenderPair(rig, T, 100, 100, noise, 300 + k);
      const Features f = det->Detect(p.left_img, rig.left.get());
      if (f.quads.empty()) continue;
      const auto tc = TrueCorners(*rig.left, T, 100, 100);
      det_off += OutwardOffset(f.quads[0], tc);
      // raw: left edge, rows between the corners, score R - (G+B)/2
      const int v0 = static_cast<int>(std::min(tc[0].y(), tc[1].y())) + 15;
      const int v1 = static_cast<int>(std::max(tc[2].y(), tc[3].y())) - 15;
      double acc = 0;
      int m = 0;
      for (int v = v0; v < v1; ++v) {
        // true edge column at this row: interpolate between the two left corners
        Eigen::Vector2d a = tc[0], b = tc[3];
        for (int i = 0; i < 4; ++i)
          for (int j = 0; j < 4; ++j)
            if (i != j && tc[i].x() + tc[j].x() < a.x() + b.x() && std::abs(tc[i].y() - tc[j].y()) > 20) a = tc[i], b = tc[j];
        const double ue = a.x() + (v - a.y()) / (b.y() - a.y()) * (b.x() - a.x());
        const int u0 = static_cast<int>(std::round(ue)) - 4, u1 = u0 + 8;  // u0 outside, u1 inside
        auto S = [&](int u) {
          const uint8_t* px = p.left.ptr<uint8_t>(v) + 3 * u;
          return px[2] - 0.5 * (px[0] + px[1]);
        };
        const double B = (S(u0) + S(u0 + 1)) / 2, A = (S(u1) + S(u1 - 1)) / 2;
        double sum = 0;
        for (int u = u0; u <= u1; ++u) sum += (S(u) - B) / (A - B);
        const double edge = u1 + 0.5 - sum;  // inside is to the right
        acc += ue - edge;                     // > 0: found edge right of the truth = inward
        ++m;
      }
      raw_off -= acc / m;  // outward positive
      ++n;
    }
    std::printf("noise %g: detector mean outward corner offset %+.4f px; raw row-wise left-edge outward offset %+.4f px\n",
                noise, det_off / n, raw_off / n);
  }
}

// ---- speed ----
struct SpeedFixture {
  const Rig& rig = TheRig();
  Image left, right;
  cv::Mat left_mat, right_mat;
  Transform T = MarkPose(900, RadFromDeg(25), RadFromDeg(30), RadFromDeg(5), {20, -10});
  SpeedFixture() {
    const Pair p = RenderPair(rig, T, 100, 100, 2, 77);
    left_mat = p.left.clone();
    right_mat = p.right.clone();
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
BENCHMARK_CAPTURE(BM_Estimate, shape_ml, "shape_ml")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Estimate, shape_ml_stereo, "shape_ml_stereo")->Unit(benchmark::kMicrosecond);

void BM_FullPipelineStereoPair(benchmark::State& st) {
  auto det = Reg().Create<FeatureDetector>("rect_vertices");
  auto est = Reg().Create<PoseEstimator>("shape_ml_stereo");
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
  // Buffers reused across calls (as a camera loop would), so the timing is not
  // the VM's page-fault cost of fresh 1.3 MB images.
  cv::Mat hsv, a, b, mask;
  auto one = [&](const cv::Mat& bgr, const CameraModel& cam) {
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
    else if (!std::strcmp(argv[i], "--diag")) {
      vgrasp::Diag();
      return 0;
    }
    else rest.push_back(argv[i]);
  }
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  vgrasp::Speed();  // ray tables and renders outside every timed region
  benchmark::RunSpecifiedBenchmarks();
  if (accuracy) {
    vgrasp::Table3(quick);
    vgrasp::AccuracyTable(quick);
  }
  return 0;
}
