// `vgrasp simulate head-eye`: the whole head-eye chain on simulated images
// (scenario `headeye`: the valve robot in front of a 9x6, 30 mm chessboard at
// ~1.1 m), then `vgrasp calibrate head-eye --method refined` on the result,
// compared with the simulator's truth; reproducibility; every user-facing error.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include <Eigen/SVD>

#include "test_util.h"
#include "vgrasp/calib/head_eye_dataset.h"
#include "vgrasp/io/resources.h"
#include "vgrasp/io/yaml.h"
#include "vgrasp/math/rigid_transform.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/math/statistics.h"

namespace vgrasp {
namespace {

using testing::CliResult;
using testing::RunCli;
using testing::TempDir;

std::string PluginArg() { return std::string(" --plugin-path ") + VGRASP_PLUGIN_DIR; }
std::string Simulate(const std::string& args) { return "simulate head-eye" + PluginArg() + " " + args; }

std::string Bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

// Error budget for N = 8 motions (9 poses), seed 7.
// - Image noise: the renderer adds σ = 1.5 grey levels; the subpixel corners
//   then reproject with 0.12–0.15 px rms in both images (measured, printed by
//   the command), i.e. corner noise σ_px ≈ 0.14 px at Z ≈ 1.1 m, f ≈ 1100 px.
// - Board pose from the stereo pair (54 corners): lateral σ ≈ σ_px·Z/(f·√54)
//   ≈ 0.02 mm; depth, from the disparity over the B ≈ 93 mm baseline,
//   σ_Z ≈ Z²·√2·σ_px/(f·B·√54) ≈ 0.3 mm; tilt ≈ depth noise of a corner
//   (≈2.4 mm) over the board's ±70…120 mm lever arms and √54 corners, reduced
//   by the monocular (perspective) constraints of both views. Measured against
//   the truth over 10 seeds: 0.075° rms rotation, 0.13–0.15 mm rms translation.
//   The command writes this covariance per sample (cov_cam_pattern, from the
//   fit's Jacobian and residuals); the test below checks it against the truth.
// - `refined` weighs each direction by it, so the well-measured ones carry
//   R_X: the board's lateral position (0.02 mm) moves by ~130 mm across the
//   neck's yaw/pitch swings, δθ_X ≈ 0.02 mm / 130 mm / √8 ≈ 0.003° per axis
//   from positions alone, plus the in-plane rotation; the poorly seen head-z
//   direction (pitch motions only) is what is left.
// - T_head_cam translation: t_X = p_head_pattern − R_X·p_cam_pattern inherits
//   δθ_X × Z: 0.01–0.02° × 1100 mm ≈ 0.2–0.4 mm.
// Over seeds 1–10 (bench_head_eye_sim, docs/benchmarks.md): median 0.027° /
// 0.26 mm, max 0.048° / 0.77 mm; seed 7 0.019° / 0.13 mm. (With the isotropic
// noise model — `covariance: ignore` — 0.049° / 1.05 mm median, 1.69 mm max:
// the depth and tilt noise then leaked into R_X.) Bounds ≈ 2x the worst of the
// ten: 0.1° and 1.5 mm, both well below the error of the CAD value the
// scenario starts from (0.6°, 3.3 mm).
constexpr double kMaxRotationDeg = 0.1;
constexpr double kMaxTranslationMm = 1.5;

TEST(SimulateHeadEyeCli, CalibrationOnSimulatedImagesRecoversTheTruth) {
  TempDir dir;
  const std::string out = dir / "set";
  CliResult r = RunCli(Simulate("--motions 8 --seed 7 --out " + out + " --json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Value summary = ParseJson(r.out);
  EXPECT_EQ(summary.At("samples").AsInt(), 9);
  // Corners are subpixel-accurate (noise σ ≈ 0.14 px; 0.5 px would mean a bad fit or order).
  EXPECT_LT(summary.At("reprojection_rms_px").AsDouble(), 0.5);
  // Board poses vs the truth: 5x the measured 0.075° / 0.15 mm rms.
  EXPECT_LT(summary.At("T_cam_pattern_error").At("rms_rotation_deg").AsDouble(), 0.4);
  EXPECT_LT(summary.At("T_cam_pattern_error").At("rms_translation_mm").AsDouble(), 0.75);

  const Value truth = LoadYamlFile(out + "/truth.yaml");
  EXPECT_EQ(truth.At("units").AsString(), "mm");
  const Transform X_true = ReadTransform(truth.At("T_head_cam"));
  const Transform believed = ReadTransform(truth.At("believed_T_head_cam"));
  // The truth is the scenario's robot.T_head_cam, not the believed CAD value.
  EXPECT_NEAR(X_true.translation().x(), 64.907, 1e-6);
  EXPECT_GT(ComparePoses(X_true, believed).translation_mm, 3.0);

  r = RunCli("calibrate head-eye" + PluginArg() + " --data " + out + "/dataset.yaml --method refined --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Value cal = ParseJson(r.out);
  const Transform X = ReadTransform(cal.At("T_head_cam"));
  const PoseDifference d = ComparePoses(X_true, X);
  std::cout << "T_head_cam error: " << DegFromRad(d.rotation_rad) << " deg, " << d.translation_mm << " mm\n";
  EXPECT_LT(DegFromRad(d.rotation_rad), kMaxRotationDeg);
  EXPECT_LT(d.translation_mm, kMaxTranslationMm);
  // Clean simulated data: no sample is named an outlier (seeds 1-10 of this
  // set name none; the old median + 5 MAD rule, on the earlier fit, named one).
  EXPECT_EQ(cal.At("outliers").size(), 0u);
  // The derived board pose agrees with the true one: ≈ δθ_X·Z + δt_X ≈ 2 mm typical.
  const Transform P_true = ReadTransform(truth.At("T_base_pattern"));
  const PoseDifference dp = ComparePoses(P_true, ReadTransform(cal.At("T_base_pattern")));
  EXPECT_LT(DegFromRad(dp.rotation_rad), kMaxRotationDeg);
  EXPECT_LT(dp.translation_mm, 2 * kMaxTranslationMm);
}

// Scenario `headeye_carrier`: the head carried by a 6-DOF arm, as in the
// chapter's experiment, with the board at ~0.7 m. Error budget (N = 8, seed 7):
// - Board poses at 0.7 m: measured 0.034° / 0.07 mm rms (the depth and tilt
//   noise of the 1.1 m budget above scale with Z² and Z; lateral ~0.01 mm).
// - Motions: rotations about any axis (roll about the line of sight up to
//   ±30°, yaw/pitch from ±100 mm offsets, ≥ 8° per motion), so R_X is fixed in
//   all three directions by the well-measured lateral positions and in-plane
//   rotations: seeds 1-10 gave 0.003° median, 0.009° max.
// - t_X inherits δθ_X × Z ≈ 0.003° × 700 mm ≈ 0.04 mm: measured 0.04 mm
//   median, 0.12 mm max (seed 7: 0.04 mm). The neck-only set of seed 7 above:
//   0.13 mm. (Isotropic noise model: 0.017° / 0.22 mm median.)
// Bounds ≈ 3x the worst of the ten: 0.03° and 0.4 mm.
TEST(SimulateHeadEyeCli, HeadCarrierMotionsCalibrateFromAllDirections) {
  TempDir dir;
  const std::string out = dir / "carried";
  CliResult r = RunCli(Simulate("--scenario headeye_carrier --motions 8 --seed 7 --out " + out + " --json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Value summary = ParseJson(r.out);
  EXPECT_EQ(summary.At("moved_by").AsString(), "head_carrier");
  EXPECT_EQ(summary.At("samples").AsInt(), 9);
  EXPECT_LT(summary.At("T_cam_pattern_error").At("rms_rotation_deg").AsDouble(), 0.2);
  EXPECT_LT(summary.At("T_cam_pattern_error").At("rms_translation_mm").AsDouble(), 0.4);
  // The motion rotation axes (head frame) span all three directions: the
  // smallest singular value of the stacked unit axes is a sizeable share of
  // the largest: 0.14-0.36 over seeds 1, 5, 7; the neck's yaw/pitch axes lie
  // close to one plane (0.025 for the same seeds).
  const Value ds = LoadYamlFile(out + "/dataset.yaml");
  const Value& samples = ds.At("samples");
  ASSERT_EQ(samples.size(), 9u);
  Eigen::Matrix3Xd axes(3, 8);
  for (int i = 0; i < 8; ++i) {
    const Transform A = ReadTransform(samples[i].At("T_base_head")).inverse() *
                        ReadTransform(samples[i + 1].At("T_base_head"));
    const Eigen::Vector3d w = AxisAngleFromRotation(A.rotation());
    EXPECT_GT(DegFromRad(w.norm()), 8.0) << "motion " << i;
    axes.col(i) = w.normalized();
  }
  const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::Matrix3Xd>(axes).singularValues();
  EXPECT_GT(sv[2] / sv[0], 0.1) << sv.transpose();

  r = RunCli("calibrate head-eye" + PluginArg() + " --data " + out + "/dataset.yaml --method refined --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Value cal = ParseJson(r.out);
  const Value truth = LoadYamlFile(out + "/truth.yaml");
  EXPECT_EQ(truth.At("moved_by").AsString(), "head_carrier");
  const PoseDifference d = ComparePoses(ReadTransform(truth.At("T_head_cam")), ReadTransform(cal.At("T_head_cam")));
  std::cout << "T_head_cam error (carrier): " << DegFromRad(d.rotation_rad) << " deg, " << d.translation_mm << " mm\n";
  EXPECT_LT(DegFromRad(d.rotation_rad), 0.03);
  EXPECT_LT(d.translation_mm, 0.4);
  EXPECT_EQ(cal.At("outliers").size(), 0u);
  EXPECT_NE(cal.At("message").AsString().find("weighted by the samples' cov_cam_pattern"), std::string::npos);
  // The noise scales converge, weighted by the covariance or not (the
  // isotropic model's variance components of this set cycled with period 3 up
  // to the 20-round limit while the gross-outlier screen used a MAD pooled over
  // x, y, z: stereo depth noise is ~15x the lateral here).
  auto rounds_of = [](const std::string& message) {
    const size_t at = message.find(" rounds");
    EXPECT_NE(at, std::string::npos) << message;
    return at == std::string::npos ? 999 : std::stoi(message.substr(message.rfind(' ', at - 1) + 1));
  };
  EXPECT_LE(rounds_of(cal.At("message").AsString()), 12) << cal.At("message").AsString();
  r = RunCli("calibrate head-eye" + PluginArg() + " --data " + out +
             "/dataset.yaml --method refined --param covariance=ignore --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Value iso = ParseJson(r.out);
  EXPECT_EQ(iso.At("message").AsString().find("cov_cam_pattern"), std::string::npos);
  EXPECT_LE(rounds_of(iso.At("message").AsString()), 8) << iso.At("message").AsString();
  // Weighing by the covariance is what brings the error down: the isotropic
  // model is several times further from the truth on this set (0.16 mm).
  const PoseDifference d_iso =
      ComparePoses(ReadTransform(truth.At("T_head_cam")), ReadTransform(iso.At("T_head_cam")));
  EXPECT_GT(d_iso.translation_mm, 2 * d.translation_mm);
}

// The covariance `simulate head-eye` writes for each board pose matches the
// pose's actual error against the truth: e = [log(R_measᵀR_true); t_true −
// t_meas] gives eᵀC⁻¹e ~ χ²(6), mean 6. Pooled over the neck and carrier sets
// of seed 7 (18 poses): measured 6.3 (κ ≈ 1.0-1.3 in `refined`: corner errors
// are a little correlated). Bounds: 3-12.
TEST(SimulateHeadEyeCli, BoardPoseCovarianceMatchesTheActualErrors) {
  TempDir dir;
  double sum = 0;
  int count = 0;
  for (const std::string scenario : {"headeye", "headeye_carrier"}) {
    const std::string out = dir / scenario;
    const CliResult r = RunCli(Simulate("--scenario " + scenario + " --motions 8 --seed 7 --out " + out));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const Value truth = LoadYamlFile(out + "/truth.yaml");
    const Transform X = ReadTransform(truth.At("T_head_cam")), Y = ReadTransform(truth.At("T_base_pattern"));
    const HeadEyeDataset ds = LoadHeadEyeDataset(out + "/dataset.yaml");
    for (const HeadEyeSample& s : ds.samples) {
      ASSERT_TRUE(s.cov_cam_pattern.has_value());
      // The scenarios' kinematics are exact (no joint noise), so this is the true board pose.
      const Transform T_true = (s.T_base_head * X).inverse() * Y;
      Eigen::Matrix<double, 6, 1> e;
      e << AxisAngleFromRotation(s.T_cam_pattern.rotation().transpose() * T_true.rotation()),
          T_true.translation() - s.T_cam_pattern.translation();
      sum += e.dot(s.cov_cam_pattern->ldlt().solve(e));
      ++count;
    }
  }
  const double mean = sum / count;
  std::cout << "mean chi2 of the board pose errors: " << mean << " over " << count << " poses\n";
  EXPECT_GT(mean, 3.0);
  EXPECT_LT(mean, 12.0);
}

// Joint-angle noise (sim.joint_noise_deg 0.02°, on every reported joint of
// carrier and neck): the dataset then also carries each robot pose's
// covariance (cov_base_head, the joint noise through the believed kinematics),
// and `refined` weighs by both, finding the robot's scale near 1. Over seeds
// 1-5 its median error is well below the isotropic model's (measured 0.084° /
// 0.82 mm against 0.169° / 1.69 mm; seeds 1-10 in docs/benchmarks.md).
TEST(SimulateHeadEyeCli, JointNoiseIsWeighedThroughTheKinematics) {
  TempDir dir;
  std::string text = *EmbeddedResource("scenarios/headeye_carrier.yaml");
  const size_t at = text.find("joint_noise_deg: 0.0");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, std::string("joint_noise_deg: 0.0").size(), "joint_noise_deg: 0.02");
  const std::string scenario = dir / "noisy_joints.yaml";
  std::ofstream(scenario) << text;
  std::vector<double> rot_cov, rot_iso, trans_cov, trans_iso;
  for (int seed = 1; seed <= 5; ++seed) {
    const std::string out = dir / ("s" + std::to_string(seed));
    CliResult r = RunCli(Simulate("--scenario " + scenario + " --motions 8 --seed " + std::to_string(seed) +
                                  " --out " + out));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const HeadEyeDataset ds = LoadHeadEyeDataset(out + "/dataset.yaml");
    ASSERT_TRUE(ds.samples[0].cov_base_head.has_value());
    const Transform X_true = ReadTransform(LoadYamlFile(out + "/truth.yaml").At("T_head_cam"));
    for (const bool iso : {false, true}) {
      r = RunCli("calibrate head-eye" + PluginArg() + " --data " + out + "/dataset.yaml --json" +
                 (iso ? " --param covariance=ignore" : ""));
      ASSERT_EQ(r.exit_code, 0) << r.err;
      const Value cal = ParseJson(r.out);
      const PoseDifference d = ComparePoses(X_true, ReadTransform(cal.At("T_head_cam")));
      (iso ? rot_iso : rot_cov).push_back(DegFromRad(d.rotation_rad));
      (iso ? trans_iso : trans_cov).push_back(d.translation_mm);
      const std::string message = cal.At("message").AsString();
      if (iso || seed != 1) continue;
      EXPECT_NE(message.find("cov_cam_pattern and cov_base_head"), std::string::npos) << message;
      // "..., K x the robot's (...": the robot covariance's scale.
      const size_t k = message.find(" x the robot's");
      ASSERT_NE(k, std::string::npos) << message;
      const double kappa_r = std::stod(message.substr(message.rfind(' ', k - 1) + 1));
      EXPECT_GT(kappa_r, 0.3) << message;
      EXPECT_LT(kappa_r, 3.0) << message;
    }
  }
  std::cout << "median error, cov + robot: " << Median(rot_cov) << " deg " << Median(trans_cov)
            << " mm; isotropic: " << Median(rot_iso) << " deg " << Median(trans_iso) << " mm\n";
  EXPECT_LT(Median(trans_cov), 0.7 * Median(trans_iso));
  EXPECT_LT(Median(rot_cov), 0.7 * Median(rot_iso));
}

TEST(SimulateHeadEyeCli, SameSeedSameDataset) {
  TempDir dir;
  ASSERT_EQ(RunCli(Simulate("--motions 3 --seed 11 --out " + dir / "a")).exit_code, 0);
  ASSERT_EQ(RunCli(Simulate("--motions 3 --seed 11 --out " + dir / "b")).exit_code, 0);
  ASSERT_EQ(RunCli(Simulate("--motions 3 --seed 12 --out " + dir / "c")).exit_code, 0);
  // The dataset records its own path in a comment; compare the samples.
  auto samples = [](const std::string& folder) {
    const std::string text = Bytes(folder + "/dataset.yaml");
    return text.substr(text.find("samples:"));
  };
  EXPECT_FALSE(samples(dir / "a").empty());
  EXPECT_EQ(samples(dir / "a"), samples(dir / "b"));
  EXPECT_NE(samples(dir / "a"), samples(dir / "c"));
  EXPECT_EQ(Bytes(dir / "a/truth.yaml"), Bytes(dir / "b/truth.yaml"));
  // N+1 poses, all distinct.
  const Value ds = LoadYamlFile(dir / "a/dataset.yaml");
  ASSERT_EQ(ds.At("samples").size(), 4u);
  for (size_t i = 0; i < 4; ++i)
    for (size_t j = i + 1; j < 4; ++j)
      EXPECT_GT(ComparePoses(ReadTransform(ds.At("samples")[i].At("T_base_head")),
                             ReadTransform(ds.At("samples")[j].At("T_base_head")))
                    .rotation_rad,
                RadFromDeg(1.0));
}

TEST(SimulateHeadEyeCli, RefusesTooFewMotions) {
  TempDir dir;
  const CliResult r = RunCli(Simulate("--motions 1 --out " + dir / "x"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--motions must be at least 2"), std::string::npos) << r.err;
  const CliResult big = RunCli(Simulate("--motions 201 --out " + dir / "x"));
  EXPECT_EQ(big.exit_code, 2);
  EXPECT_NE(big.err.find("at most 200"), std::string::npos) << big.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "x"));
}

TEST(SimulateHeadEyeCli, RefusesToOverwriteWithoutForce) {
  TempDir dir;
  const std::string out = dir / "set";
  ASSERT_EQ(RunCli(Simulate("--motions 2 --seed 1 --out " + out)).exit_code, 0);
  const std::string before = Bytes(out + "/dataset.yaml");
  CliResult r = RunCli(Simulate("--motions 2 --seed 2 --out " + out));
  EXPECT_EQ(r.exit_code, 9);
  EXPECT_NE(r.err.find("refusing to overwrite"), std::string::npos) << r.err;
  EXPECT_EQ(Bytes(out + "/dataset.yaml"), before);
  r = RunCli(Simulate("--motions 2 --seed 2 --out " + out + " --force"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(Bytes(out + "/dataset.yaml"), before);
}

TEST(SimulateHeadEyeCli, OutMustBeAFolder) {
  TempDir dir;
  std::ofstream(dir / "file") << "x";
  const CliResult r = RunCli(Simulate("--motions 2 --out " + dir / "file"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("must name a folder"), std::string::npos) << r.err;
}

TEST(SimulateHeadEyeCli, ScenarioWithoutBoard) {
  TempDir dir;
  const CliResult r = RunCli(Simulate("--motions 2 --scenario valve --out " + dir / "x"));
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("has no calibration board"), std::string::npos) << r.err;
}

TEST(SimulateHeadEyeCli, BoardOutOfView) {
  TempDir dir;
  // The headeye scenario with the board moved behind the robot.
  std::string text = Bytes(std::string(VGRASP_SOURCE_DIR) + "/resources/scenarios/headeye.yaml");
  const std::string from = "p_mm: [1200, -187, 1395]";
  const size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, from.size(), "p_mm: [-1200, -187, 1395]");
  std::ofstream(dir / "behind.yaml") << text;
  const CliResult r = RunCli(Simulate("--motions 2 --scenario " + dir / "behind.yaml" + " --out " + dir / "x"));
  EXPECT_EQ(r.exit_code, 5);
  EXPECT_NE(r.err.find("not found in the head_left image at pose 0"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace vgrasp
