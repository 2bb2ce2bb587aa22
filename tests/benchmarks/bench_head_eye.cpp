// Head-eye calibration accuracy: every head_eye_calibrator side by side on
// synthetic sets over noise levels and motion counts, many seeds. Prints
// median and 90th-percentile rotation (deg) and translation (mm) errors of
// T_head_cam; results are recorded in docs/benchmarks.md ("Head-eye calibration").
//
// Noise: camera pose (T_cam_pattern) rotation σ_r per axis and translation σ_t
// per axis; the robot pose (T_base_head) gets σ_r/5 and σ_t/5.
//
// When CMake finds ViSP (Debian libvisp-dev; optional, tests/benchmarks/
// CMakeLists.txt) the method `visp` is ViSP's vpHandEyeCalibration::calibrate
// fed in metres, its native unit (`visp_mm`: the same fed millimetres).
//
//   bench_head_eye [--seeds=N] [--methods=a,b:key=value,...] [--level=ROT_DEG,TRANS_MM] [--motions=N]
//   (and Google Benchmark's flags)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <functional>
#include <iostream>
#include <memory>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "head_eye/head_eye_synthetic.h"
#include "vgrasp/calib/head_eye_calibrator.h"
#include "vgrasp/io/yaml.h"
#include "vgrasp/plugin/registry.h"

#ifdef VGRASP_HAVE_VISP
#include <unistd.h>

#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/vision/vpHandEyeCalibration.h>
#endif

namespace {

using namespace vgrasp;

int g_seeds = 50;
std::vector<std::string> g_methods = {"refined", "shen2007", "tsai_lenz",  "park_martin",
                                      "horaud",  "andreff",  "daniilidis"
#ifdef VGRASP_HAVE_VISP
                                      , "visp"
#endif
};

struct Level {
  double rot_deg, trans_mm;
};
// The range, both corners: rotation 0.05-1°, translation 0.1-2 mm.
std::vector<Level> kLevels = {{0.05, 0.1}, {0.05, 2.0}, {0.2, 0.5}, {0.5, 1.0}, {1.0, 0.1}, {1.0, 2.0}};
std::vector<int> kMotions = {3, 10, 30};

double Quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5));
  return v[i];
}

using Solver = std::function<Transform(const std::vector<HeadEyeSample>&)>;

#ifdef VGRASP_HAVE_VISP
// ViSP 3.5: eye-in-hand rMe = T_base_head, cMo = T_cam_pattern, eMc =
// T_head_cam. It prints its residuals to stdout; that is silenced.
Transform SolveVisp(const std::vector<HeadEyeSample>& samples, double unit_per_mm) {
  auto to_visp = [unit_per_mm](const Transform& T) {
    vpHomogeneousMatrix M;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) M[r][c] = T.matrix()(r, c);
      M[r][3] = T.translation()[r] * unit_per_mm;
    }
    return M;
  };
  std::vector<vpHomogeneousMatrix> cMo, rMe;
  for (const auto& s : samples) {
    cMo.push_back(to_visp(s.T_cam_pattern));
    rMe.push_back(to_visp(s.T_base_head));
  }
  vpHomogeneousMatrix eMc;
  std::fflush(stdout);
  const int saved = dup(1);
  FILE* null = std::fopen("/dev/null", "w");
  dup2(fileno(null), 1);
  std::streambuf* cout_buf = std::cout.rdbuf(nullptr);
  vpHandEyeCalibration::calibrate(cMo, rMe, eMc);
  std::cout.rdbuf(cout_buf);
  std::fflush(stdout);
  dup2(saved, 1);
  close(saved);
  std::fclose(null);
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) M(r, c) = eMc[r][c];
    M(r, 3) = eMc[r][3] / unit_per_mm;
  }
  return TransformFromMatrix(M);
}
#endif

// "name" or "name:key=value:key=value" (parameters for variants).
std::unique_ptr<HeadEyeCalibrator> MakeMethod(const std::string& spec) {
  std::stringstream ss(spec);
  std::string name, kv;
  std::getline(ss, name, ':');
  Value params = Value::Map();
  while (std::getline(ss, kv, ':')) {
    const size_t eq = kv.find('=');
    params.Set(kv.substr(0, eq), ParseYaml(kv.substr(eq + 1)));
  }
  return Registry::Default().Create<HeadEyeCalibrator>(name, params);
}

void BM_HeadEyeAccuracy(benchmark::State& state) {
  Registry::Default().AddSearchPath(VGRASP_PLUGIN_DIR);
  Registry::Default().Load();
  std::vector<Solver> calibs;
  for (const auto& m : g_methods) {
#ifdef VGRASP_HAVE_VISP
    if (m == "visp" || m == "visp_mm") {
      const double unit = m == "visp" ? 1e-3 : 1.0;
      calibs.push_back([unit](const std::vector<HeadEyeSample>& s) { return SolveVisp(s, unit); });
      continue;
    }
#endif
    std::shared_ptr<HeadEyeCalibrator> c = MakeMethod(m);
    calibs.push_back([c](const std::vector<HeadEyeSample>& s) { return c->Calibrate(s, {}).T_head_cam; });
  }
  for (auto _ : state) {
    std::printf("\nHead-eye accuracy, %d seeds per cell; error of T_head_cam: median / p90\n", g_seeds);
    std::printf("| σ_r (deg) | σ_t (mm) | motions | method | rot median (deg) | rot p90 (deg) | trans median (mm) | "
                "trans p90 (mm) |\n|---|---|---|---|---|---|---|---|\n");
    for (const Level& lv : kLevels) {
      for (int motions : kMotions) {
        std::map<std::string, std::vector<double>> rot, tr;
        for (int seed = 1; seed <= g_seeds; ++seed) {
          testing::SyntheticHeadEyeOptions o;
          o.motions = motions;
          o.seed = static_cast<unsigned>(seed * 7919 + motions);
          o.rot_noise_deg = lv.rot_deg;
          o.trans_noise_mm = lv.trans_mm;
          o.robot_rot_noise_deg = lv.rot_deg / 5;
          o.robot_trans_noise_mm = lv.trans_mm / 5;
          const auto data = testing::MakeSyntheticHeadEye(o);
          for (size_t m = 0; m < calibs.size(); ++m) {
            const PoseDifference d = ComparePoses(data.T_head_cam, calibs[m](data.samples));
            rot[g_methods[m]].push_back(DegFromRad(d.rotation_rad));
            tr[g_methods[m]].push_back(d.translation_mm);
          }
        }
        for (const auto& m : g_methods) {
          std::printf("| %.2f | %.1f | %d | %s | %.4f | %.4f | %.3f | %.3f |\n", lv.rot_deg, lv.trans_mm, motions,
                      m.c_str(), Quantile(rot[m], 0.5), Quantile(rot[m], 0.9), Quantile(tr[m], 0.5),
                      Quantile(tr[m], 0.9));
        }
      }
    }
    std::fflush(stdout);
  }
}
BENCHMARK(BM_HeadEyeAccuracy)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--seeds=", 8) == 0) {
      g_seeds = std::max(1, std::atoi(argv[i] + 8));
    } else if (std::strncmp(argv[i], "--methods=", 10) == 0) {
      g_methods.clear();
      std::stringstream ss(argv[i] + 10);
      std::string m;
      while (std::getline(ss, m, ',')) g_methods.push_back(m);
    } else if (std::strncmp(argv[i], "--level=", 8) == 0) {
      Level lv{};
      if (std::sscanf(argv[i] + 8, "%lf,%lf", &lv.rot_deg, &lv.trans_mm) == 2) kLevels = {lv};
    } else if (std::strncmp(argv[i], "--motions=", 10) == 0) {
      kMotions = {std::max(2, std::atoi(argv[i] + 10))};
    } else {
      rest.push_back(argv[i]);
    }
  }
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
