// Perception benchmarks (issues 6 and 15), recorded in docs/benchmarks.md:
//  1. accuracy vs distance / tilt / image noise on TWO image sources — the
//     simulator's renders and the independent area-coverage renderer
//     (tests/perception/stereo_sources.h) — for every registered pose_estimator
//     (by name, so a new one appears by itself) and the peers of
//     tests/perception/pose_peers.h (OpenCV IPPE and SQPnP on the left image, LM
//     over both images, triangulation + Umeyama), all on the same detector
//     quads; median rotation / translation errors, the Cramér–Rao bound of the
//     corner measurement, and the ratios the goals are stated in;
//  2. the chapter's Table 3: 100 repeated noisy renders of one pose, spread of
//     each estimator's results (both sources);
//  3. speed (Google Benchmark): detection + pose for one 768x576 stereo pair, and
//     an OpenCV-only pipeline (inRange + findContours + approxPolyDP + solvePnP).
// The detection-robustness table is bench_perception_robustness.cpp.
// Run: bench/bench_perception [--quick] [--no-accuracy] [--stereo-default NAME]
//      [--mono-default NAME] [benchmark flags]
#include <benchmark/benchmark.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <random>

#include "perception/pose_peers.h"
#include "perception/stereo_trial.h"
#include "vgrasp/math/statistics.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/perception/feature_detector.h"
#include "vgrasp/perception/pose_estimator.h"
#include "vgrasp/plugin/registry.h"

namespace vgrasp {
namespace {

using namespace vgrasp::testing;

// The defaults the goals are stated for (issue 15); --stereo-default /
// --mono-default name others (e.g. a new default under a new name).
std::string g_stereo_default = "shape_constraint_stereo";
std::string g_mono_default = "shape_constraint";

Registry& Reg() { return PerceptionRegistry(); }

using Rig = SimRig;
using Pair = SimPair;

Rig& TheRig() {
  static Rig r(Reg());
  return r;
}

Pair RenderPair(const Rig& rig, const Transform& T, double w, double h, double noise, unsigned seed) {
  return RenderSimPair(rig, T, w, h, noise, seed);
}

const std::vector<std::unique_ptr<StereoSource>>& Sources() {
  static const auto v = BothStereoSources(Reg());
  return v;
}

std::vector<std::string> EstimatorNames() {
  std::vector<std::string> names;
  for (const ComponentInfo& c : Reg().Components(PoseEstimator::kKind)) names.push_back(c.name);
  return names;
}

// An accuracy column: one of our estimators or a peer, run on an observation.
struct Method {
  std::string name;
  std::unique_ptr<PoseEstimator> ours;  // null for a peer
  Peer peer = Peer::kIppeLeft;
  std::optional<Transform> Run(const RectangleObservation& o) const {
    if (ours) {
      const PoseEstimate e = ours->Estimate(o);
      return e.ok ? std::optional<Transform>(e.T_cam_rect) : std::nullopt;
    }
    const PeerEstimate e = RunPeer(peer, o);
    return e.ok ? std::optional<Transform>(e.T_left_rect) : std::nullopt;
  }
};

std::vector<Method> Methods() {
  std::vector<Method> m;
  for (const std::string& n : EstimatorNames()) m.push_back({n, Reg().Create<PoseEstimator>(n), Peer::kIppeLeft});
  for (Peer p : AllPeers()) m.push_back({PeerName(p), nullptr, p});
  return m;
}

int IndexOf(const std::vector<Method>& m, const std::string& name) {
  for (size_t i = 0; i < m.size(); ++i)
    if (m[i].name == name) return static_cast<int>(i);
  return -1;
}

double Rms(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return v.empty() ? NAN : std::sqrt(s / v.size());
}

// RMS bound (rotation °, translation mm) of the corner measurement at the true
// pose: σ²(JᵀJ)⁻¹ of CornerPoseCovariance, J the Jacobian of the 4 corners in
// the left (and right) image w.r.t. the pose, σ the row's measured corner noise.
std::pair<double, double> CornerBound(const StereoSource& src, const Transform& T, double w, double h, double sigma,
                                      bool stereo) {
  const Transform T_rl = src.T_right_left();
  const Matrix6d C = stereo ? CornerPoseCovariance(T, w, h, src.left(), &src.right(), &T_rl, sigma)
                            : CornerPoseCovariance(T, w, h, src.left(), nullptr, nullptr, sigma);
  return {DegFromRad(std::sqrt(C.block<3, 3>(3, 3).trace())), std::sqrt(C.block<3, 3>(0, 0).trace())};
}

void PrintCorners(const StereoDetection& d) {
  if (!d.observation) return (void)std::printf("message %s\n", d.message.c_str());
  for (const Quad* q : {&*d.observation->left_quad, &*d.observation->right_quad})
    for (const auto& c : q->corners) std::printf("corner %.17g %.17g\n", c.x(), c.y());
}

struct RowGoals {  // rows meeting each goal of issue 15, per source
  int rows = 0, stereo_vs_peer_rot = 0, stereo_vs_peer_mm = 0, stereo_vs_crb_rot = 0, stereo_vs_crb_mm = 0,
      mono_vs_ippe_rot = 0, mono_vs_ippe_mm = 0;
};

void AccuracyTable(bool quick) {
  std::vector<Method> methods = Methods();
  auto det = Reg().Create<FeatureDetector>("rect_vertices");
  const int trials = quick ? 6 : 50;
  const int i_default = IndexOf(methods, g_stereo_default), i_mono = IndexOf(methods, g_mono_default);
  const int i_ippe = IndexOf(methods, PeerName(Peer::kIppeLeft));
  std::vector<int> stereo_peers, all_peers;
  for (size_t i = 0; i < methods.size(); ++i)
    if (!methods[i].ours) all_peers.push_back(static_cast<int>(i));
  std::printf("\n## Accuracy on two image sources (%d random poses per row: any tilt axis, roll ±10°, centre within "
              "±4%% of the distance; the same poses for both sources)\n", trials);
  std::printf("cells: median rotation error ° / median translation error mm. σc: RMS corner error of the detector\n"
              "(px per coordinate, 8 corners). CRB: RMS Cramér–Rao bound of 4 corners × 2 images (stereo) or the\n"
              "left image's 4 (left) at noise σc. best peer = the lowest median among the %zu peers, per column.\n"
              "stereo default: %s, mono default: %s.\n", all_peers.size(), g_stereo_default.c_str(),
              g_mono_default.c_str());
  const std::vector<std::pair<double, double>> sizes = {{100, 100}, {140, 100}};
  const std::vector<double> dists = quick ? std::vector<double>{500, 2000} : std::vector<double>{500, 1000, 1500, 2000};
  const std::vector<double> tilts = quick ? std::vector<double>{0, 60} : std::vector<double>{0, 30, 60};
  const std::vector<double> noises = {2, 8};
  for (const auto& src : Sources()) {
    std::printf("\n### source: %s\n\n| size | dist mm | tilt° | noise | σc px | fail |", src->name());
    for (const Method& m : methods) std::printf(" %s |", m.name.c_str());
    std::printf(" CRB stereo | CRB left | %s / best peer | %s RMS / CRB | %s / cv_ippe_left |\n|",
                g_stereo_default.c_str(), g_stereo_default.c_str(), g_mono_default.c_str());
    for (size_t i = 0; i < 6 + methods.size() + 5; ++i) std::printf("---|");
    std::printf("\n");
    RowGoals goals;
    int row_index = 0;
    for (const auto& [w, h] : sizes)
      for (double dist : dists)
        for (double tilt : tilts)
          for (double noise : noises) {
            std::mt19937 rng(42 + 1000 * row_index++);  // the row's poses: the same for every source
            std::uniform_real_distribution<double> U(-1, 1);
            std::vector<std::vector<double>> rot(methods.size()), pos(methods.size());
            std::vector<Transform> truths;
            std::vector<RectangleObservation> obs;
            double corner_ss = 0;
            int fail = 0;
            ImageConditions cond;
            cond.noise_sigma = noise;
            for (int k = 0; k < trials; ++k) {
              // Centred between the two optical axes (half the 93 mm baseline), so
              // the mark stays inside both images at 0.5 m.
              const Transform T = MarkPose(dist, RadFromDeg(tilt), M_PI * U(rng), RadFromDeg(10) * U(rng),
                                           {46 + 0.04 * dist * U(rng), 0.04 * dist * U(rng)});
              const StereoShot shot = src->Render(T, w, h, cond, 1000 + k);
              const StereoDetection d = DetectStereo(*src, shot, *det, w, h);
              if (std::getenv("BENCH_CORNERS")) PrintCorners(d);  // bit-exact dump: identity checks of speed work
              if (!d.observation) {
                ++fail;
                continue;
              }
              corner_ss += d.corner_ss_px2;
              truths.push_back(T);
              obs.push_back(*d.observation);
            }
            const double sigma_c = truths.empty() ? NAN : std::sqrt(corner_ss / (16.0 * truths.size()));
            std::vector<double> crb_r, crb_t, crbl_r, crbl_t;
            for (size_t k = 0; k < truths.size(); ++k) {
              for (size_t e = 0; e < methods.size(); ++e) {
                const auto T = methods[e].Run(obs[k]);
                if (!T) {  // a failed estimate counts as a gross error
                  rot[e].push_back(180), pos[e].push_back(1e4);
                  continue;
                }
                const PoseDifference d = CompareRectanglePoses(truths[k], *T, w, h);
                rot[e].push_back(DegFromRad(d.rotation_rad));
                pos[e].push_back(d.translation_mm);
              }
              const auto bs = CornerBound(*src, truths[k], w, h, sigma_c, true);
              const auto bl = CornerBound(*src, truths[k], w, h, sigma_c, false);
              crb_r.push_back(bs.first), crb_t.push_back(bs.second);
              crbl_r.push_back(bl.first), crbl_t.push_back(bl.second);
            }
            std::printf("| %gx%g | %g | %g | %g | %.3f | %d |", w, h, dist, tilt, noise, sigma_c, fail);
            for (size_t e = 0; e < methods.size(); ++e)
              std::printf(" %.3f / %.3f |", Quantile(rot[e], 0.5), Quantile(pos[e], 0.5));
            double peer_r = 1e300, peer_t = 1e300;
            for (int p : all_peers) {
              peer_r = std::min(peer_r, Quantile(rot[p], 0.5));
              peer_t = std::min(peer_t, Quantile(pos[p], 0.5));
            }
            const double cr = Rms(crb_r), ct = Rms(crb_t);
            std::printf(" %.3f / %.3f | %.3f / %.3f |", cr, ct, Rms(crbl_r), Rms(crbl_t));
            if (i_default >= 0) {
              const double rr = Quantile(rot[i_default], 0.5) / peer_r, rt = Quantile(pos[i_default], 0.5) / peer_t;
              const double br = Rms(rot[i_default]) / cr, bt = Rms(pos[i_default]) / ct;
              std::printf(" %.2f / %.2f | %.2f / %.2f |", rr, rt, br, bt);
              goals.stereo_vs_peer_rot += rr <= 0.8, goals.stereo_vs_peer_mm += rt <= 0.8;
              goals.stereo_vs_crb_rot += br <= 1.2, goals.stereo_vs_crb_mm += bt <= 1.2;
            } else {
              std::printf(" — | — |");
            }
            if (i_mono >= 0 && i_ippe >= 0) {
              const double mr = Quantile(rot[i_mono], 0.5) / Quantile(rot[i_ippe], 0.5);
              const double mt = Quantile(pos[i_mono], 0.5) / Quantile(pos[i_ippe], 0.5);
              std::printf(" %.2f / %.2f |\n", mr, mt);
              goals.mono_vs_ippe_rot += mr <= 1.0, goals.mono_vs_ippe_mm += mt <= 1.0;
            } else {
              std::printf(" — |\n");
            }
            ++goals.rows;
            std::fflush(stdout);
          }
    std::printf("\nsource %s, rows meeting the issue-15 goals (of %d): %s ≤ 0.8× best peer: rotation %d, "
                "translation %d; %s RMS ≤ 1.2× CRB: rotation %d, translation %d; %s ≤ 1.0× cv_ippe_left: "
                "rotation %d, translation %d\n",
                src->name(), goals.rows, g_stereo_default.c_str(), goals.stereo_vs_peer_rot, goals.stereo_vs_peer_mm,
                goals.stereo_vs_crb_rot, goals.stereo_vs_crb_mm, g_mono_default.c_str(), goals.mono_vs_ippe_rot,
                goals.mono_vs_ippe_mm);
  }
}

// One estimator's spread over repeated renders of one pose (errors in the rect frame).
void Table3Row(const std::string& name, const std::vector<RectangleObservation>& obs, const Transform& T) {
  auto est = Reg().Create<PoseEstimator>(name);
  std::vector<Twist> xi;
  double er = 0, ep = 0;
  for (const auto& o : obs) {
    RectangleObservation oo = o;
    oo.prior_T_cam_rect = T;
    const PoseEstimate r = est->Estimate(oo);
    if (!r.ok) continue;
    xi.push_back(LogSe3(T.inverse() * r.T_cam_rect));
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
  std::printf("| %s | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.2f |\n", name.c_str(), sd(0), sd(1),
              sd(2), DegFromRad(sd(3)), DegFromRad(sd(4)), DegFromRad(sd(5)), DegFromRad(maxdev), er / xi.size(),
              ep / xi.size());
}

void Table3(bool quick) {
  auto det = Reg().Create<FeatureDetector>("rect_vertices");
  const Transform T = MarkPose(900, RadFromDeg(20), RadFromDeg(30), RadFromDeg(5), {20, -15});
  const int reps = quick ? 20 : 100;
  ImageConditions cond;
  cond.noise_sigma = 4;
  for (const auto& src : Sources()) {
    std::printf("\n## Table 3 style, source %s: %d noisy renders (noise 4 grey levels) of one pose, 100x100 mm at "
                "900 mm, tilt 20°\n", src->name(), reps);
    std::printf("std over the repeats of x, y, z (mm) and of the rotation about the rect x, y, z axes (deg);\n"
                "largest rotation deviation from the mean (deg); mean errors against the truth\n\n");
    std::printf("| estimator | std x | std y | std z | std rx | std ry | std rz | max rot dev | mean rot err | "
                "mean pos err |\n|---|---|---|---|---|---|---|---|---|---|\n");
    std::vector<RectangleObservation> obs;
    for (int k = 0; k < reps; ++k) {
      const StereoDetection d = DetectStereo(*src, src->Render(T, 100, 100, cond, 5000 + k), *det, 100, 100);
      if (d.observation) obs.push_back(*d.observation);
    }
    for (const std::string& name : EstimatorNames()) Table3Row(name, obs, T);
    std::fflush(stdout);
  }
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

void BM_FullPipelineStereoPair(benchmark::State& st) {
  auto det = Reg().Create<FeatureDetector>("rect_vertices");
  auto est = Reg().Create<PoseEstimator>(g_stereo_default);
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
    else if (!std::strcmp(argv[i], "--stereo-default") && i + 1 < argc) vgrasp::g_stereo_default = argv[++i];
    else if (!std::strcmp(argv[i], "--mono-default") && i + 1 < argc) vgrasp::g_mono_default = argv[++i];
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
