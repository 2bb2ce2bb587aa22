// `vgrasp calibrate stereo --model radial2` on images rendered by the simulator
// (issue 3, last "Done when" item): the recovered rig must match the scenario's
// TRUE rig (headeye.yaml `rig:` = rigs/chapter2007.yaml, which the sim reads in
// plugins/sim/sim_scenario.cpp) within tolerances derived below.
//
// Data: the `headeye` scenario, edited in memory. ONE board per capture: for each
// of 14 views a scenario with a single 9x6 (30 mm) chessboard in world.boards, at
// a chosen pose in the left head camera's frame (0.7–1.5 m ahead, tilted 30–45°
// about axes in the image plane of varied direction, in-plane turn ≤ 15°, spread
// over the image so the distortion terms are seen), is given to a fresh `sim`
// backend (created through the registry as `simulate head-eye` does); the robot
// stands still, the head_left/head_right frames are saved as PNG pairs. One board
// per capture keeps cv::findChessboardCorners unambiguous (no masking needed).
// The lamp is made mostly ambient (see the test) so that boards tilted away from
// it stay detectable. Seed: 1, or VGRASP_SIM_STEREO_SEED (image noise and a small
// per-seed pose jitter), used to measure the spread quoted with the tolerances.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "test_util.h"
#include "vgrasp/camera/rig_file.h"
#include "vgrasp/camera/stereo_rig.h"
#include "vgrasp/io/resources.h"
#include "vgrasp/io/yaml.h"
#include "vgrasp/math/rigid_transform.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/plugin/registry.h"
#include "vgrasp/robot/robot_backend.h"

namespace vgrasp {
namespace {

using testing::CliResult;
using testing::RunCli;
using testing::TempDir;

constexpr int kRows = 6, kCols = 9;
constexpr double kSquare = 30;

bool LoadPlugins() { return ::vgrasp::testing::LoadBuildPlugins({{"robot_backend", "sim"}, {"camera_model", "radial2"}}); }

// A board pose in the LEFT camera frame: centre at (x, y, z) mm, tilted by
// `tilt_deg` about the image-plane axis at `axis_deg` from the camera x axis,
// turned by `spin_deg` about the viewing direction.
struct ViewSpec {
  double x, y, z, axis_deg, tilt_deg, spin_deg;
};

Transform BoardInLeft(const ViewSpec& s) {
  // Facing the camera as in headeye.yaml: board x = −camera x, y = camera y
  // (down), z = −camera z (toward the camera).
  const Eigen::Matrix3d R0 = Eigen::Vector3d(-1, 1, -1).asDiagonal();
  const double a = RadFromDeg(s.axis_deg);
  const Eigen::Matrix3d R = RotationFromAxisAngle(RadFromDeg(s.tilt_deg) * Eigen::Vector3d(std::cos(a), std::sin(a), 0)) *
                            RotZ(RadFromDeg(s.spin_deg)) * R0;
  const Eigen::Vector3d centre_in_board((kCols - 1) * kSquare / 2, (kRows - 1) * kSquare / 2, 0);
  Transform T = Transform::Identity();
  T.linear() = R;
  T.translation() = Eigen::Vector3d(s.x, s.y, s.z) - R * centre_in_board;
  return T;
}

// Lateral positions around the middle of the two cameras' views (the right
// camera sits ~93 mm to the right and ~126 mm behind the left one).
const std::vector<ViewSpec>& Views() {
  static const std::vector<ViewSpec> v = {
      {46, 0, 700, 0, 35, 0},          {46, 10, 700, 90, -40, 5},      {-15, -50, 850, 45, 40, -10},
      {130, 50, 850, 135, -35, 10},    {-90, 70, 1000, 90, 45, 0},     {180, -70, 1000, 0, -45, 0},
      {46, 0, 1100, 30, 30, 15},       {-130, -110, 1200, 120, 40, -5}, {220, 110, 1200, 60, -40, 5},
      {-90, 120, 1300, 0, 35, -15},   {250, -120, 1300, 90, 35, 0},   {46, 0, 1500, 150, -45, 10},
      {-160, -150, 1500, 90, -30, 0},  {290, 150, 1500, 0, -30, 0},
  };
  return v;
}

// Uniform in [−1, 1) from the raw 64-bit engine (portable across standard libraries).
double Symmetric(std::mt19937_64& rng) { return 2 * (static_cast<double>(rng() >> 11) * 0x1.0p-53) - 1; }

// The table above, each pose jittered by ±4 mm in position and ±1.5° in the
// angles from `seed`: the sub-pixel phase of every corner changes with the
// seed, so different seeds sample the renderer's (deterministic, per-corner)
// corner error as well as its image noise.
std::vector<ViewSpec> JitteredViews(uint64_t seed) {
  std::mt19937_64 rng(seed ^ 0x73746572656fULL);  // "stereo"
  std::vector<ViewSpec> out = Views();
  for (ViewSpec& v : out) {
    v.x += 4 * Symmetric(rng), v.y += 4 * Symmetric(rng), v.z += 4 * Symmetric(rng);
    v.axis_deg += 1.5 * Symmetric(rng), v.tilt_deg += 1.5 * Symmetric(rng), v.spin_deg += 1.5 * Symmetric(rng);
  }
  return out;
}

cv::Mat GrayOf(const Image& img) {
  cv::Mat m(img.height, img.width, img.channels == 3 ? CV_8UC3 : CV_8UC1, const_cast<uint8_t*>(img.data()));
  cv::Mat gray;
  if (img.channels == 3) cv::cvtColor(m, gray, cv::COLOR_BGR2GRAY);
  else gray = m.clone();
  return gray;
}

// The detector of `calibrate stereo` (cmd_calibrate_camera.cpp): same flags,
// same sub-pixel window and stop criteria.
std::vector<Eigen::Vector2d> Detect(const cv::Mat& gray) {
  std::vector<cv::Point2f> c;
  if (!cv::findChessboardCorners(gray, cv::Size(kCols, kRows), c,
                                 cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE))
    return {};
  cv::cornerSubPix(gray, c, cv::Size(11, 11), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 0.01));
  std::vector<Eigen::Vector2d> out;
  for (const auto& p : c) out.emplace_back(p.x, p.y);
  return out;
}

// Detected corners vs the TRUE projections of the board corners. OpenCV lists
// them row by row but may start at any of the four grid corners: the four
// orders are tried; `*order` tells which one matched. Returns the squared errors.
std::vector<double> CornerErrors(const std::vector<Eigen::Vector2d>& detected,
                                 const std::vector<Eigen::Vector2d>& truth, int* order) {
  auto index = [](int flip, int i) {
    const int r = i / kCols, c = i % kCols;
    return ((flip & 1) ? kRows - 1 - r : r) * kCols + ((flip & 2) ? kCols - 1 - c : c);
  };
  const int n = static_cast<int>(truth.size());
  double best = 1e300;
  for (int flip = 0; flip < 4; ++flip) {
    double sum = 0;
    for (int i = 0; i < n; ++i) sum += (detected[i] - truth[index(flip, i)]).squaredNorm();
    if (sum < best) best = sum, *order = flip;
  }
  std::vector<double> e;
  for (int i = 0; i < n; ++i) e.push_back((detected[i] - truth[index(*order, i)]).squaredNorm());
  return e;
}

std::unique_ptr<RobotBackend> MakeBackend(const Value& scenario, uint64_t seed) {
  Value params = Value::Map();
  params.Set("scenario", scenario);
  auto backend = Registry::Default().Create<RobotBackend>("sim", params);
  backend->Reset(seed);
  backend->SetActiveCameras({"head_left", "head_right"});
  return backend;
}

// Holds still until both head cameras deliver a fresh frame (as `simulate head-eye`).
Observation WaitForFrames(RobotBackend& backend, int arm_dof) {
  for (int i = 0; i < 1000; ++i) {
    backend.Apply(Command::Zero(arm_dof));
    backend.Advance(0.01);
    const Observation o = backend.Observe();
    auto l = o.cameras.find("head_left"), r = o.cameras.find("head_right");
    if (l != o.cameras.end() && r != o.cameras.end() && l->second.fresh && r->second.fresh &&
        !l->second.image.empty() && !r->second.image.empty())
      return o;
  }
  return {};
}

double RelErr(double x, double truth) { return std::abs(x - truth) / std::abs(truth); }

// ---- Tolerances -------------------------------------------------------------
// Corner noise, measured here (detected sub-pixel corners vs the TRUE
// projections of the TRUE board pose): σ = 0.060–0.061 px per coordinate, max
// 0.31 px, over the 14 × 54 × 2 = 1512 corners (20 seeds). It is mostly the
// renderer's deterministic, per-corner antialiasing error (4 samples/pixel),
// not its σ = 1.5 grey-level noise: with the poses fixed, changing only the
// image-noise seed moved σ by < 0.001 px and u0, v0 by ≤ 0.2 px (10 seeds). So each seed also jitters every pose (±4 mm, ±1.5°), which re-samples
// the sub-pixel phase of each corner — the spread over seeds is then the
// spread of the estimate for this pose table at this corner noise.
// Over seeds 1–20 (VGRASP_SIM_STEREO_SEED=s; docs/benchmarks.md), errors vs the
// TRUE rig, rms (max) over seeds:
//   kx, ky (both cameras)   0.026–0.031 % (0.063 %)
//   u0, v0                  0.54–0.67 px  (1.74 px)
//   ku, kv                  0.26–0.43 %   (1.15 %)
//   T_right_left            0.13 mm, 0.050° (0.25 mm, 0.10°); |t| 0.07 mm (0.19 mm)
// Seed 1, used here, is the worst of the 20 in right ku, kv (0.62 %, 1.03 %).
// Order-of-magnitude check: 1512 corners at σ = 0.06 px fix a ~1100 px focal to
// σ/f/√1512 ≈ 1.4e-6 if the depth were known; the focal–depth coupling, broken
// only by the 30–45° tilts, inflates this ~20× to the 3e-4 measured; the
// principal point (≈ 0.6 px) couples to the board rotations likewise.
// Bounds: ≈ 3× the worst of 20 seeds (≥ 4σ): kx, ky 0.2 %; u0, v0 3 px (1.7×
// the worst, 4.5σ); ku, kv 3 %; T_right_left 0.75 mm, 0.2° (2× the worst, 4σ),
// baseline length 0.5 mm. Every bound is at or below the brief's suggestion
// (0.3 %, 3 px, 5 %, 1 mm / 0.2°). The reprojection RMS must stay < 0.5 px
// (a wrong model or corner order gives several px) and consistent with the
// measured corner noise (≈ √2·σ per point; < 1.5·√2·σ).
constexpr double kMaxFocalRel = 0.002;
constexpr double kMaxPrincipalPx = 3.0;
constexpr double kMaxDistortionRel = 0.03;
constexpr double kMaxTranslationMm = 0.75;
constexpr double kMaxRotationDeg = 0.2;
constexpr double kMaxBaselineMm = 0.5;
constexpr double kMaxRmsPx = 0.5;
constexpr double kMaxCornerNoisePx = 0.2;  // 3× the measured 0.061: the data are what the budget assumes

TEST(SimStereoCalibration, Radial2RigFromSimulatedImagesMatchesTheTrueRig) {
  if (!LoadPlugins()) GTEST_SKIP() << "sim / camera_models plugins not built";
  Value scenario = LoadDocument("headeye", "scenarios");
  Value sim = scenario.At("sim");
  Value cams = Value::List();
  cams.Append(Value("head_left"));
  cams.Append(Value("head_right"));
  sim.Set("cameras", cams);
  scenario.Set("sim", sim);
  // Mostly ambient light: with the scenario's lamp (ambient 0.35) a board tilted
  // 45° away from it renders its white squares as dark as the wall behind and
  // the chessboard detector fails; the geometry is unchanged.
  Value world0 = scenario.At("world");
  Value light = world0.At("light");
  light.Set("ambient", 0.75);
  light.Set("diffuse", 0.25);
  world0.Set("light", light);
  scenario.Set("world", world0);
  // The TRUE rig, read exactly as the simulator reads it.
  const StereoRig truth_rig = LoadStereoRig(scenario.At("rig").AsString());
  const int arm_dof = 6;
  uint64_t seed = 1;
  if (const char* s = std::getenv("VGRASP_SIM_STEREO_SEED")) seed = std::strtoull(s, nullptr, 10);

  // The left camera's pose in the world with the robot at rest.
  Transform T_world_left;
  {
    auto backend = MakeBackend(scenario, seed);
    const auto truth = backend->Truth();
    ASSERT_TRUE(truth && truth->T_world.count("head_left"));
    T_world_left = truth->T_world.at("head_left");
  }

  TempDir dir;
  const Value board_template = scenario.At("world").At("boards")[0];
  std::vector<Eigen::Vector3d> corners;  // board frame, r * cols + c
  for (int r = 0; r < kRows; ++r)
    for (int c = 0; c < kCols; ++c) corners.emplace_back(c * kSquare, r * kSquare, 0);
  double sum_e2 = 0;
  size_t n_e = 0;
  double max_e = 0;
  const std::vector<ViewSpec> views = JitteredViews(seed);
  for (size_t k = 0; k < views.size(); ++k) {
    const Transform T_left_board = BoardInLeft(views[k]);
    Value board = board_template;
    board.Set("pose", TransformToValue(T_world_left * T_left_board));
    Value boards = Value::List();
    boards.Append(board);
    Value world = scenario.At("world");
    world.Set("boards", boards);
    Value sc = scenario;
    sc.Set("world", world);
    auto backend = MakeBackend(sc, seed * 1000 + k);
    const Observation o = WaitForFrames(*backend, arm_dof);
    ASSERT_EQ(o.cameras.count("head_left"), 1u) << "view " << k << ": no frames";
    const auto truth = backend->Truth();
    ASSERT_TRUE(truth && truth->T_world.count("board"));
    const Transform T_left_board_true = truth->T_world.at("head_left").inverse() * truth->T_world.at("board");
    ASSERT_LT(ComparePoses(T_left_board_true, T_left_board).translation_mm, 1e-6) << "the robot moved";

    const cv::Mat gl = GrayOf(o.cameras.at("head_left").image), gr = GrayOf(o.cameras.at("head_right").image);
    char name[32];
    std::snprintf(name, sizeof(name), "left_%02zu.png", k);
    ASSERT_TRUE(cv::imwrite(dir / name, gl));
    std::snprintf(name, sizeof(name), "right_%02zu.png", k);
    ASSERT_TRUE(cv::imwrite(dir / name, gr));

    // Corner noise: detected vs the TRUE projections (true rig, true board pose).
    std::vector<Eigen::Vector2d> true_l, true_r;
    for (const auto& p : corners) {
      const Eigen::Vector3d pl = T_left_board_true * p;
      const auto ul = truth_rig.left().Project(pl), ur = truth_rig.right().Project(truth_rig.T_right_left() * pl);
      ASSERT_TRUE(ul && ur);
      true_l.push_back(*ul);
      true_r.push_back(*ur);
    }
    // Precondition of the pose table: the whole board (corners ± one square) inside both images.
    for (int side = 0; side < 2; ++side) {
      Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
      for (double bx : {-kSquare, kCols * kSquare})
        for (double by : {-kSquare, kRows * kSquare}) {
          const Eigen::Vector3d pl = T_left_board_true * Eigen::Vector3d(bx, by, 0);
          const auto u = side == 0 ? truth_rig.left().Project(pl) : truth_rig.right().Project(truth_rig.T_right_left() * pl);
          ASSERT_TRUE(u);
          lo = lo.cwiseMin(*u), hi = hi.cwiseMax(*u);
        }
      if (std::getenv("VGRASP_SIM_STEREO_DEBUG"))
        std::printf("view %zu %s: u %.0f..%.0f v %.0f..%.0f\n", k, side ? "right" : "left", lo.x(), hi.x(), lo.y(), hi.y());
      EXPECT_TRUE(lo.minCoeff() > 0 && hi.x() < gl.cols && hi.y() < gl.rows)
          << "view " << k << (side ? " right" : " left") << ": board partly outside the image";
    }
    if (const char* d = std::getenv("VGRASP_SIM_STEREO_DEBUG")) {
      cv::imwrite(std::string(d) + "/" + std::to_string(k) + "_l.png", gl);
      cv::imwrite(std::string(d) + "/" + std::to_string(k) + "_r.png", gr);
    }
    const auto dl = Detect(gl), dr = Detect(gr);
    ASSERT_EQ(dl.size(), corners.size()) << "view " << k << ": board not found in the left image";
    ASSERT_EQ(dr.size(), corners.size()) << "view " << k << ": board not found in the right image";
    int order_l = 0, order_r = 0;
    std::vector<double> e = CornerErrors(dl, true_l, &order_l);
    const std::vector<double> er = CornerErrors(dr, true_r, &order_r);
    // `calibrate stereo` pairs corners by index: both images must list them alike.
    ASSERT_EQ(order_l, order_r) << "view " << k << ": OpenCV ordered the corners differently in the two images";
    e.insert(e.end(), er.begin(), er.end());
    for (double x : e) {
      sum_e2 += x;
      max_e = std::max(max_e, std::sqrt(x));
    }
    n_e += e.size();
  }
  const double corner_sigma = std::sqrt(sum_e2 / (2.0 * n_e));  // per coordinate
  std::printf("corner noise: %.4f px per coordinate (max %.3f px) over %zu corners\n", corner_sigma, max_e, n_e);
  EXPECT_LT(corner_sigma, kMaxCornerNoisePx);

  const CliResult r = RunCli("calibrate stereo --plugin-path " + std::string(VGRASP_PLUGIN_DIR) + " --images '" +
                             (dir / "left_*.png") + "' --right '" + (dir / "right_*.png") +
                             "' --pattern chessboard:9x6:30 --model radial2 --out " + (dir / "rig.yaml") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Value res = ParseJson(r.out);
  EXPECT_EQ(res.At("views").AsInt(), static_cast<int64_t>(views.size()));
  const double rms = res.At("rms_px").AsDouble();
  EXPECT_LT(rms, kMaxRmsPx);
  EXPECT_LT(rms, 1.5 * std::sqrt(2.0) * corner_sigma);
  std::printf("calibrate stereo: %lld views, rms %.4f px\n", static_cast<long long>(res.At("views").AsInt()), rms);

  const Value truth_left = truth_rig.left().ToValue(), truth_right = truth_rig.right().ToValue();
  for (const char* side : {"left", "right"}) {
    const Value& est = res.At(side);
    const Value& tru = std::string(side) == "left" ? truth_left : truth_right;
    ASSERT_EQ(est.At("model").AsString(), "radial2");
    const double ekx = RelErr(est.At("kx").AsDouble(), tru.At("kx").AsDouble());
    const double eky = RelErr(est.At("ky").AsDouble(), tru.At("ky").AsDouble());
    const double eu0 = std::abs(est.At("u0").AsDouble() - tru.At("u0").AsDouble());
    const double ev0 = std::abs(est.At("v0").AsDouble() - tru.At("v0").AsDouble());
    const double eku = RelErr(est.At("ku").AsDouble(), tru.At("ku").AsDouble());
    const double ekv = RelErr(est.At("kv").AsDouble(), tru.At("kv").AsDouble());
    std::printf("%-5s kx %.4f%%  ky %.4f%%  u0 %.3f px  v0 %.3f px  ku %.3f%%  kv %.3f%%\n", side, 100 * ekx,
                100 * eky, eu0, ev0, 100 * eku, 100 * ekv);
    EXPECT_LT(ekx, kMaxFocalRel) << side;
    EXPECT_LT(eky, kMaxFocalRel) << side;
    EXPECT_LT(eu0, kMaxPrincipalPx) << side;
    EXPECT_LT(ev0, kMaxPrincipalPx) << side;
    EXPECT_LT(eku, kMaxDistortionRel) << side;
    EXPECT_LT(ekv, kMaxDistortionRel) << side;
  }
  const Transform T_est = ReadTransform(res.At("T_right_left"));
  const PoseDifference d = ComparePoses(truth_rig.T_right_left(), T_est);
  const double baseline_err = std::abs(T_est.translation().norm() - truth_rig.T_right_left().translation().norm());
  std::printf("T_right_left: %.4f mm, %.4f deg; baseline %.4f mm\n", d.translation_mm, DegFromRad(d.rotation_rad),
              baseline_err);
  EXPECT_LT(d.translation_mm, kMaxTranslationMm);
  EXPECT_LT(DegFromRad(d.rotation_rad), kMaxRotationDeg);
  EXPECT_LT(baseline_err, kMaxBaselineMm);
}

}  // namespace
}  // namespace vgrasp
