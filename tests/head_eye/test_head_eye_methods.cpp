// head_eye_calibrator components, dataset I/O and diagnostics, on exact and
// noisy synthetic data and on the chapter's Table 2.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>

#include "head_eye_synthetic.h"
#include "test_util.h"
#include "vgrasp/calib/head_eye_calibrator.h"
#include "vgrasp/calib/head_eye_dataset.h"
#include "vgrasp/calib/head_eye_diagnostics.h"
#include "vgrasp/io/yaml.h"
#include "vgrasp/plugin/registry.h"

namespace vgrasp {
namespace {

using testing::MakeSyntheticHeadEye;
using testing::SyntheticHeadEyeOptions;

const Registry& Reg() {
  static bool loaded = [] {
    Registry::Default().AddSearchPath(VGRASP_PLUGIN_DIR);
    Registry::Default().Load();
    return true;
  }();
  (void)loaded;
  return Registry::Default();
}

const std::vector<std::string> kMethods = {"shen2007",   "refined", "tsai_lenz", "park_martin",
                                           "horaud",     "andreff", "daniilidis"};

HeadEyeResult Solve(const std::string& method, const std::vector<HeadEyeSample>& s,
                  MotionPairing pairing = MotionPairing::kConsecutive, const Value& params = Value::Map()) {
  auto c = Reg().Create<HeadEyeCalibrator>(method, params);
  HeadEyeOptions o;
  o.pairing = pairing;
  return c->Calibrate(s, o);
}

TEST(HeadEyeCalibrator, AllSevenMethodsAreRegistered) {
  for (const auto& m : kMethods) EXPECT_NE(Reg().Find(kind::kHeadEyeCalibrator, m), nullptr) << m;
}

// A bad parameter is an Error(kConfig) at creation, naming the component and
// the key: NaN, out of range, wrong type, a value outside the choices, and an
// unknown key (for the parameterless OpenCV methods too).
TEST(HeadEyeCalibrator, BadParameterIsAConfigErrorNamingTheKey) {
  struct Case {
    std::string method, key;
    Value value;
    std::string says;
  };
  const std::vector<Case> cases = {
      {"refined", "loss_scale", Value(std::nan("")), "must be a finite number"},
      {"refined", "loss_scale", Value(0.0), "must be > 0"},
      {"refined", "rounds", Value(int64_t{-1}), "must be in [0, "},
      {"refined", "sigma_t_mm", Value("one"), "must be a number"},
      {"refined", "loss", Value("l2"), "l2"},
      {"refined", "lossscale", Value(4.0), "unknown parameter"},
      {"shen2007", "min_angle_deg", Value(-1.0), "must be >= 0"},
      {"shen2007", "refine_zyz", Value(int64_t{3}), "must be a bool"},
      {"tsai_lenz", "loss", Value("huber"), "unknown parameter"},
  };
  for (const Case& c : cases) {
    Value p = Value::Map();
    p.Set(c.key, c.value);
    try {
      Reg().Create<HeadEyeCalibrator>(c.method, p);
      ADD_FAILURE() << c.method << " accepted " << c.key;
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_EQ(e.code(), ExitCode::kConfig) << what;
      EXPECT_NE(what.find("head_eye_calibrator/" + c.method), std::string::npos) << what;
      EXPECT_NE(what.find("'" + c.key + "'"), std::string::npos) << what;
      EXPECT_NE(what.find(c.says), std::string::npos) << what;
    }
  }
}

// Exact data: every method must recover T_head_cam to 1e-6 deg and 1e-6 mm
// (the bar; double precision leaves ~1e-9 on these magnitudes).
TEST(HeadEyeCalibrator, NoiseFreeEveryMethodRecoversTruth) {
  for (unsigned seed : {1u, 2u, 3u}) {
    SyntheticHeadEyeOptions o;
    o.seed = seed;
    o.motions = 8;
    const auto data = MakeSyntheticHeadEye(o);
    for (const auto& m : kMethods) {
      for (auto pairing : {MotionPairing::kConsecutive, MotionPairing::kAll}) {
        const HeadEyeResult r = Solve(m, data.samples, pairing);
        ASSERT_NE(r.status, CalibrationStatus::kFailed) << m << ": " << r.message;
        const PoseDifference d = ComparePoses(data.T_head_cam, r.T_head_cam);
        EXPECT_LT(DegFromRad(d.rotation_rad), 1e-6) << m << " seed " << seed;
        EXPECT_LT(d.translation_mm, 1e-6) << m << " seed " << seed;
        const PoseDifference dp = ComparePoses(data.T_base_pattern, r.T_base_pattern);
        EXPECT_LT(dp.translation_mm, 1e-6) << m;
        EXPECT_LT(r.rms_translation_mm, 1e-6) << m;
        EXPECT_TRUE(FindOutlierSamples(r.residuals).empty()) << m;
      }
    }
  }
}

// Three samples (two motions) are enough: shen2007 adds the cross product of
// the two axes as the third equation of eq. 20.
TEST(HeadEyeCalibrator, Shen2007SolvesFromThreeSamples) {
  SyntheticHeadEyeOptions o;
  o.motions = 2;
  const auto data = MakeSyntheticHeadEye(o);
  for (const std::string m : {"shen2007", "refined"}) {
    const HeadEyeResult r = Solve(m, data.samples);
    const PoseDifference d = ComparePoses(data.T_head_cam, r.T_head_cam);
    EXPECT_LT(DegFromRad(d.rotation_rad), 1e-6) << m;
    EXPECT_LT(d.translation_mm, 1e-6) << m;
  }
}

TEST(HeadEyeCalibrator, Shen2007WithoutZyzRefinementIsExactOnExactData) {
  const auto data = MakeSyntheticHeadEye({});
  Value p = Value::Map();
  p.Set("refine_zyz", false);
  const HeadEyeResult r = Solve("shen2007", data.samples, MotionPairing::kConsecutive, p);
  EXPECT_LT(DegFromRad(ComparePoses(data.T_head_cam, r.T_head_cam).rotation_rad), 1e-6);
}

// The Z-Y-Z refinement must help (or at least not hurt) the orthonormalised
// linear estimate on noisy data: J is what eq. 22 minimises.
TEST(HeadEyeCalibrator, ZyzRefinementDoesNotWorsenRotation) {
  double lin = 0, ref = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    SyntheticHeadEyeOptions o;
    o.seed = seed;
    o.rot_noise_deg = 0.3;
    o.trans_noise_mm = 1;
    const auto data = MakeSyntheticHeadEye(o);
    Value p = Value::Map();
    p.Set("refine_zyz", false);
    lin += ComparePoses(data.T_head_cam, Solve("shen2007", data.samples, MotionPairing::kConsecutive, p).T_head_cam)
               .rotation_rad;
    ref += ComparePoses(data.T_head_cam, Solve("shen2007", data.samples).T_head_cam).rotation_rad;
  }
  EXPECT_LE(ref, lin * 1.05);  // 5 %: 20 trials are a small sample
}

// With noise, `refined` must be at least as accurate as the best OpenCV
// method (median over seeds; the benchmark covers all noise levels).
TEST(HeadEyeCalibrator, RefinedBeatsOpenCvMethodsOnNoisyData) {
  std::map<std::string, std::vector<double>> rot, tr;
  for (unsigned seed = 1; seed <= 15; ++seed) {
    SyntheticHeadEyeOptions o;
    o.seed = seed;
    o.motions = 10;
    o.rot_noise_deg = 0.2;
    o.trans_noise_mm = 1.0;
    const auto data = MakeSyntheticHeadEye(o);
    for (const auto& m : kMethods) {
      const PoseDifference d = ComparePoses(data.T_head_cam, Solve(m, data.samples).T_head_cam);
      rot[m].push_back(d.rotation_rad);
      tr[m].push_back(d.translation_mm);
    }
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  for (const auto& m : kMethods) {
    if (m == "refined" || m == "shen2007") continue;
    EXPECT_LE(median(rot["refined"]), median(rot[m])) << m;
    EXPECT_LE(median(tr["refined"]), median(tr[m])) << m;
  }
}

// The benchmark's tight cell (σ_r 0.05°, σ_t 2 mm, 3 motions, same seeds and
// robot noise as bench_head_eye): translations carry little rotation
// information, so `refined` can only match the rotation-only methods — it must
// not lose to them (it did by 5 % with MAD noise scales: 0.1422° vs 0.1352°).
// Measured: 0.1348° vs horaud 0.1352°, 5.64 vs 5.88 mm. 2 % allows for
// last-digit differences between Ceres/OpenCV builds, not for that regression.
TEST(HeadEyeCalibrator, RefinedNotWorseThanRotationOnlyWhenTranslationsAreNoisy) {
  std::vector<double> rot_r, rot_h, tr_r, tr_h;
  for (int seed = 1; seed <= 200; ++seed) {
    SyntheticHeadEyeOptions o;
    o.motions = 3;
    o.seed = static_cast<unsigned>(seed * 7919 + 3);
    o.rot_noise_deg = 0.05;
    o.trans_noise_mm = 2.0;
    o.robot_rot_noise_deg = 0.01;
    o.robot_trans_noise_mm = 0.4;
    const auto data = MakeSyntheticHeadEye(o);
    const PoseDifference r = ComparePoses(data.T_head_cam, Solve("refined", data.samples).T_head_cam);
    const PoseDifference h = ComparePoses(data.T_head_cam, Solve("horaud", data.samples).T_head_cam);
    rot_r.push_back(r.rotation_rad);
    rot_h.push_back(h.rotation_rad);
    tr_r.push_back(r.translation_mm);
    tr_h.push_back(h.translation_mm);
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  };
  EXPECT_LE(median(rot_r), 1.02 * median(rot_h));
  EXPECT_LE(median(tr_r), median(tr_h));
}

// Chapter Table 2 row 1: T_h1 · T_m · T_c1 = T_p1 (eq. 8). The OCR'd numbers
// are rounded to 4 digits (rotations) and 0.1 mm; 0.05 mm is the bar
// (the spec measured 0.03 mm).
TEST(HeadEyeCalibrator, ChapterTable2Row1ReproducesTp1) {
  // The printed (rounded, slightly non-orthonormal) matrices are multiplied as
  // they are, like the chapter did.
  auto T = [](std::initializer_list<double> v) {
    Eigen::Matrix<double, 3, 4, Eigen::RowMajor> M;
    std::copy(v.begin(), v.end(), M.data());
    Eigen::Matrix4d H = Eigen::Matrix4d::Identity();
    H.topRows<3>() = M;
    return H;
  };
  const Eigen::Matrix4d T_h1 = T({0.0162, -0.1186, 0.9928, 1100.3, 0.9269, -0.3706, -0.0594, -275.3, 0.3749, 0.9212,
                            0.1040, 357.7});
  const Eigen::Matrix4d T_c1 =
      T({0.9989, 0.0195, -0.0418, 2.0, -0.0362, 0.8924, -0.4497, -9.0, 0.0286, 0.4508, 0.8922, 320.4});
  const Eigen::Matrix4d T_m = T({-0.0217, -0.6649, -0.7466, 55.1906, -0.0426, 0.7467, -0.6638, -97.8522, 0.9989, 0.0174,
                           -0.0446, 26.0224});
  const Eigen::Matrix4d T_p1 = T({0.9989, -0.0437, 0.0152, 1148.50, -0.0439, -0.9990, 0.0092, -323.55, 0.0148, -0.0098,
                            -0.9998, 0.02});
  const Eigen::Matrix4d T_p = T_h1 * T_m * T_c1;  // eq. 8
  EXPECT_LT((T_p.block<3, 1>(0, 3) - T_p1.block<3, 1>(0, 3)).norm(), 0.05);
  // Rotation: 4-digit entries, so agreement to ~1e-3 per entry.
  EXPECT_LT((T_p.block<3, 3>(0, 0) - T_p1.block<3, 3>(0, 0)).cwiseAbs().maxCoeff(), 2e-3);
  // The same chain through our typed transforms.
  const Transform Tp = TransformFromMatrix(T_h1) * TransformFromMatrix(T_m) * TransformFromMatrix(T_c1);
  EXPECT_LT((Tp.translation() - T_p1.block<3, 1>(0, 3)).norm(), 0.05);
}

// Eye-to-hand: camera fixed in the base, pattern on the hand. The dataset's
// conversion makes X = T_base_cam and the constant T_hand_pattern.
TEST(HeadEyeDataset, EyeToHandFormSolvesFixedCamera) {
  const auto eih = MakeSyntheticHeadEye({});
  // Reuse the generator's transforms as T_base_cam and T_hand_pattern.
  const Transform T_base_cam = eih.T_base_pattern;
  const Transform T_hand_pattern = eih.T_head_cam;
  std::vector<HeadEyeSample> eth;
  for (const auto& s : eih.samples) {
    HeadEyeSample e;
    e.T_base_head = s.T_base_head;  // the hand's pose in the base
    e.T_cam_pattern = T_base_cam.inverse() * s.T_base_head * T_hand_pattern;
    eth.push_back(e);
  }
  const auto solved = EyeInHandForm(eth, HeadEyeSetup::kEyeToHand);
  for (const std::string m : {"refined", "shen2007", "park_martin"}) {
    const HeadEyeResult r = Solve(m, solved);
    EXPECT_LT(ComparePoses(T_base_cam, r.T_head_cam).translation_mm, 1e-6) << m;
    EXPECT_LT(ComparePoses(T_hand_pattern, r.T_base_pattern).translation_mm, 1e-6) << m;
  }
}

TEST(HeadEyeDataset, RoundTripThroughYaml) {
  testing::TempDir dir;
  HeadEyeDataset ds;
  ds.samples = MakeSyntheticHeadEye({}).samples;
  ds.setup = HeadEyeSetup::kEyeToHand;
  SaveHeadEyeDataset(dir / "d.yaml", ds, false);
  const HeadEyeDataset back = LoadHeadEyeDataset(dir / "d.yaml");
  ASSERT_EQ(back.samples.size(), ds.samples.size());
  EXPECT_EQ(back.setup, HeadEyeSetup::kEyeToHand);
  for (size_t i = 0; i < ds.samples.size(); ++i) {
    EXPECT_LT(ComparePoses(ds.samples[i].T_cam_pattern, back.samples[i].T_cam_pattern).translation_mm, 1e-9);
    EXPECT_LT(ComparePoses(ds.samples[i].T_base_head, back.samples[i].T_base_head).rotation_rad, 1e-12);
  }
  EXPECT_THROW(SaveHeadEyeDataset(dir / "d.yaml", ds, false), Error);  // no overwrite without force
}

// Metres in, millimetres inside: the same data in m and mm give the same
// answer (ViSP 3.5 moves by ~1 mm / 0.4° here; we must not move at all).
TEST(HeadEyeDataset, UnitsMetresAndMillimetresGiveTheSameResult) {
  SyntheticHeadEyeOptions o;
  o.rot_noise_deg = 0.2;
  o.trans_noise_mm = 1;
  HeadEyeDataset ds;
  ds.samples = MakeSyntheticHeadEye(o).samples;
  Value doc = HeadEyeDatasetToValue(ds);
  Value doc_m = Value::Map();
  doc_m.Set("units", "m");
  Value list = Value::List();
  for (const auto& s : ds.samples) {
    Value item = Value::Map();
    Transform a = s.T_base_head, b = s.T_cam_pattern;
    a.translation() /= 1000;
    b.translation() /= 1000;
    item.Set("T_base_head", TransformToValue(a));
    item.Set("T_cam_pattern", TransformToValue(b));
    list.Append(item);
  }
  doc_m.Set("samples", list);
  const auto mm = HeadEyeDatasetFromValue(ParseYaml(ToYaml(doc)), "mm").samples;
  const auto m = HeadEyeDatasetFromValue(ParseYaml(ToYaml(doc_m)), "m").samples;
  for (const auto& method : kMethods) {
    const PoseDifference d = ComparePoses(Solve(method, mm).T_head_cam, Solve(method, m).T_head_cam);
    EXPECT_LT(d.translation_mm, 1e-6) << method;
    EXPECT_LT(DegFromRad(d.rotation_rad), 1e-6) << method;
  }
}

TEST(HeadEyeDiagnostics, NamesTheCorruptedSample) {
  SyntheticHeadEyeOptions o;
  o.motions = 15;
  o.rot_noise_deg = 0.1;
  o.trans_noise_mm = 0.5;
  auto data = MakeSyntheticHeadEye(o);
  // Sample 6's camera pose 20° off, as in camodocal's example set.
  data.samples[6].T_cam_pattern.linear() =
      data.samples[6].T_cam_pattern.rotation() * RotationFromAxisAngle(Eigen::Vector3d(0, RadFromDeg(20), 0));
  const HeadEyeResult r = Solve("refined", data.samples);
  EXPECT_EQ(FindOutlierSamples(r.residuals), std::vector<int>{6});
  // The robust loss keeps the answer close to the truth despite the outlier.
  EXPECT_LT(DegFromRad(ComparePoses(data.T_head_cam, r.T_head_cam).rotation_rad), 0.3);
}

// Tabulated χ² quantiles (e.g. Abramowitz & Stegun table 26.8).
TEST(HeadEyeDiagnostics, ChiSquareQuantileMatchesTables) {
  EXPECT_NEAR(ChiSquareQuantile(0.95, 3), 7.814728, 1e-5);
  EXPECT_NEAR(ChiSquareQuantile(0.99, 3), 11.344867, 1e-5);
  EXPECT_NEAR(ChiSquareQuantile(0.999, 3), 16.266236, 1e-5);
  EXPECT_NEAR(ChiSquareQuantile(0.95, 1), 3.841459, 1e-5);
  EXPECT_NEAR(ChiSquareQuantile(0.5, 10), 9.341818, 1e-5);
}

// Clean Gaussian data: the outlier rule (robust start, leave-one-out
// covariance, F bound at 1 % over the samples, 3x the median residual) must
// rarely name anyone. Nominal family-wise rate ≤ 1 %; measured over 300 sets
// per level: 0 % (5 motions), 0–1.3 % (10 motions); the old rule (median +
// 5 MAD, 3x median) 1.0–1.3 % and 0.7–3.0 %. Bound: 3 of 100.
TEST(HeadEyeDiagnostics, CleanDataRarelyNameAnOutlier) {
  for (int motions : {5, 10}) {
    int flagged = 0;
    for (unsigned seed = 1; seed <= 100; ++seed) {
      SyntheticHeadEyeOptions o;
      o.seed = seed * 31 + motions;
      o.motions = motions;
      o.rot_noise_deg = 0.2;
      o.trans_noise_mm = 0.5;
      o.robot_rot_noise_deg = 0.04;
      o.robot_trans_noise_mm = 0.1;
      const auto data = MakeSyntheticHeadEye(o);
      if (!FindOutlierSamples(Solve("refined", data.samples).residuals).empty()) ++flagged;
    }
    EXPECT_LE(flagged, 3) << motions << " motions";
  }
}

// A translation outlier (one sample's camera pose 15 mm off, 30x the noise)
// is named, alone.
TEST(HeadEyeDiagnostics, NamesATranslationOutlier) {
  SyntheticHeadEyeOptions o;
  o.motions = 12;
  o.rot_noise_deg = 0.1;
  o.trans_noise_mm = 0.5;
  auto data = MakeSyntheticHeadEye(o);
  data.samples[9].T_cam_pattern.translation() += Eigen::Vector3d(10, -10, 5);
  EXPECT_EQ(FindOutlierSamples(Solve("refined", data.samples).residuals), std::vector<int>{9});
}

// `refined`'s noise scales: variance components (the residual sums over each
// group's redundancy) recover the simulated camera noise; the plain MAD of the
// fitted residuals is biased low (the 12 unknowns absorb part of the noise).
TEST(HeadEyeCalibrator, RefinedNoiseEstimateIsUnbiased) {
  double vce_rot = 0, vce_t = 0, mad_rot = 0;
  const int seeds = 40;
  for (unsigned seed = 1; seed <= seeds; ++seed) {
    SyntheticHeadEyeOptions o;
    o.seed = seed;
    o.motions = 5;  // 6 samples: redundancy 24 of 36 rows
    o.rot_noise_deg = 0.2;
    o.trans_noise_mm = 1.0;
    const auto data = MakeSyntheticHeadEye(o);
    auto parse = [](const std::string& msg, double* rot, double* t) {
      const size_t at = msg.find("noise estimate ");
      ASSERT_NE(at, std::string::npos) << msg;
      ASSERT_EQ(std::sscanf(msg.c_str() + at, "noise estimate %lf deg, [%lf", rot, t), 2) << msg;
    };
    double r = 0, t = 0;
    parse(Solve("refined", data.samples).message, &r, &t);
    vce_rot += r / seeds;
    vce_t += t / seeds;
    Value p = Value::Map();
    p.Set("noise", "mad");
    parse(Solve("refined", data.samples, MotionPairing::kConsecutive, p).message, &r, &t);
    mad_rot += r / seeds;
  }
  // Mean of 40 estimates, each from 18 residuals per group: ±~4 % (1 σ).
  EXPECT_NEAR(vce_rot, 0.2, 0.2 * 0.12);
  EXPECT_NEAR(vce_t, 1.0, 0.12);
  EXPECT_LT(mad_rot, vce_rot);
}

TEST(HeadEyeDiagnostics, ReportsAxesAnglesAndConditioning) {
  const auto data = MakeSyntheticHeadEye({});
  const HeadEyeDiagnostics d = DiagnoseHeadEyeData(data.samples, {});
  EXPECT_EQ(d.num_samples, 11);
  EXPECT_EQ(d.num_motions, 10);
  EXPECT_GT(d.max_axis_angle_deg, 45);
  EXPECT_LE(d.min_axis_angle_deg, d.max_axis_angle_deg);
  EXPECT_GT(d.min_motion_angle_deg, 5);
  EXPECT_GE(d.rotation_condition, 1);
  EXPECT_LT(d.rotation_condition, 100);
  EXPECT_TRUE(d.warnings.empty());
  HeadEyeOptions all;
  all.pairing = MotionPairing::kAll;
  EXPECT_EQ(DiagnoseHeadEyeData(data.samples, all).num_motions, 55);
}

// Degenerate-but-solvable: axes only a few degrees apart give a result plus a warning.
TEST(HeadEyeDiagnostics, WarnsOnNearlyParallelAxes) {
  const auto base = MakeSyntheticHeadEye({});
  const std::vector<HeadEyeSample> s = NearlyParallelAxesSamples(base);
  const HeadEyeDiagnostics d = DiagnoseHeadEyeData(s, {});
  EXPECT_LT(d.max_axis_angle_deg, 10);
  EXPECT_GT(d.max_axis_angle_deg, 1);  // above the error threshold
  ASSERT_FALSE(d.warnings.empty());
  EXPECT_NE(d.warnings[0].find("axes span only"), std::string::npos);
  EXPECT_TRUE(CheckHeadEyeSolvable(s, {}).solvable);
}

TEST(HeadEyeDiagnostics, ParallelAxesAndTooFewSamplesAreErrors) {
  const auto base = MakeSyntheticHeadEye({});
  std::vector<HeadEyeSample> s;
  for (int i = 0; i < 5; ++i) {
    HeadEyeSample smp;
    smp.T_base_head = MakeTransform(RotZ(RadFromDeg(20.0 * i)), Eigen::Vector3d(0, 0, 0));
    smp.T_cam_pattern = base.T_head_cam.inverse() * smp.T_base_head.inverse() * base.T_base_pattern;
    s.push_back(smp);
  }
  const HeadEyeSolvability parallel = CheckHeadEyeSolvable(s, {});
  EXPECT_FALSE(parallel.solvable) << "parallel axes accepted";
  EXPECT_NE(parallel.reason.find("parallel"), std::string::npos) << parallel.reason;
  // Every method refuses them the same way, through Calibrate's check.
  for (const auto& m : kMethods) {
    const HeadEyeResult r = Solve(m, s);
    EXPECT_EQ(r.status, CalibrationStatus::kFailed) << m;
    EXPECT_EQ(r.message, parallel.reason) << m;
    EXPECT_EQ(r.method, m);
  }
  s.resize(2);
  const HeadEyeSolvability two = CheckHeadEyeSolvable(s, {});
  EXPECT_FALSE(two.solvable) << "two samples accepted";
  EXPECT_NE(two.reason.find("at least 3 samples"), std::string::npos) << two.reason;
  // The plugins report it as a status, not an exception.
  EXPECT_EQ(Solve("refined", s).status, CalibrationStatus::kFailed);
}

}  // namespace
}  // namespace vgrasp
