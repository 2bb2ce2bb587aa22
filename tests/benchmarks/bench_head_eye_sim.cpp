// Head-eye calibration on simulated IMAGES, end to end, through the user's
// commands: `vgrasp simulate head-eye` (render, corners, stereo board pose)
// then `vgrasp calibrate head-eye --method all --json`; every method's
// T_head_cam against the simulator's truth.yaml. One table row per scenario
// (head moved by the neck: `headeye`; by a manipulator: `headeye_carrier`),
// motion count and method: median / p90 / max of the rotation (deg) and
// translation (mm) errors over the seeds. Recorded in docs/benchmarks.md
// ("Head-eye on simulated images").
//
//   bench_head_eye_sim [--seeds=N] [--motions=4,8,...] [--scenarios=a,b] [--json]
//   (and Google Benchmark's flags; the timed benchmark is one N = 8 set)
#include <benchmark/benchmark.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "vgrasp/io/yaml.h"
#include "vgrasp/math/rigid_transform.h"
#include "vgrasp/math/rotation.h"

namespace {

namespace fs = std::filesystem;
using namespace vgrasp;

int g_seeds = 10;
std::vector<int> g_motions = {4, 8, 16, 32};
std::vector<std::string> g_scenarios = {"headeye", "headeye_carrier"};
bool g_json = false;

// stdout of `vgrasp <args>` (stderr discarded); exit code in *code.
std::string RunVgrasp(const std::string& args, int* code) {
  const std::string cmd = std::string(VGRASP_CLI) + " " + args + " --plugin-path " + VGRASP_PLUGIN_DIR + " 2>/dev/null";
  std::string out;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) {
    *code = -1;
    return out;
  }
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) out.append(buf.data(), n);
  const int status = pclose(pipe);
  *code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

struct Errors {
  std::vector<double> rot_deg, trans_mm;
  int failures = 0;
};

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double at = q * (v.size() - 1);
  const size_t lo = static_cast<size_t>(at);
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (at - lo) * (v[hi] - v[lo]);
}

class ScratchDir {
 public:
  ScratchDir() {
    std::random_device rd;
    path_ = fs::temp_directory_path() / ("vgrasp_bench_he_" + std::to_string(rd()));
    fs::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// One simulated set, calibrated by every method: adds each method's error.
void OneSet(const std::string& scenario, int motions, int seed, std::map<std::string, Errors>* by_method) {
  ScratchDir dir;
  const std::string out = (dir.path() / "set").string();
  int code = 0;
  RunVgrasp("simulate head-eye --scenario " + scenario + " --motions " + std::to_string(motions) + " --seed " +
                std::to_string(seed) + " --out " + out + " --json",
            &code);
  if (code != 0) {
    std::fprintf(stderr, "  %s N=%d seed %d: simulate exit %d\n", scenario.c_str(), motions, seed, code);
    ++(*by_method)["(simulate)"].failures;
    return;
  }
  const Transform X_true = ReadTransform(LoadYamlFile(out + "/truth.yaml").At("T_head_cam"));
  const std::string cal = RunVgrasp("calibrate head-eye --data " + out + "/dataset.yaml --method all --json", &code);
  if (code != 0 && code != 1) {
    std::fprintf(stderr, "  %s N=%d seed %d: calibrate exit %d\n", scenario.c_str(), motions, seed, code);
    ++(*by_method)["(calibrate)"].failures;
    return;
  }
  const Value j = ParseJson(cal);
  for (const Value& m : j.At("comparison").items()) {
    Errors& e = (*by_method)[m.At("method").AsString()];
    if (m.At("status").AsString() == "failed" || !m.Has("T_head_cam")) {
      ++e.failures;
      continue;
    }
    const PoseDifference d = ComparePoses(X_true, ReadTransform(m.At("T_head_cam")));
    e.rot_deg.push_back(DegFromRad(d.rotation_rad));
    e.trans_mm.push_back(d.translation_mm);
  }
}

void BM_HeadEyeSimulatedImages(benchmark::State& state) {
  for (auto _ : state) {
    std::map<std::string, Errors> unused;
    OneSet("headeye_carrier", 8, 1, &unused);
  }
}
BENCHMARK(BM_HeadEyeSimulatedImages)->Iterations(3)->Unit(benchmark::kMillisecond);

void PrintTable() {
  Value rows = Value::List();
  if (!g_json) {
    std::printf("head-eye on simulated images: T_head_cam error vs truth, seeds 1-%d\n", g_seeds);
    std::printf("| scenario | N | method | rot med / p90 / max (deg) | trans med / p90 / max (mm) | failed |\n");
    std::printf("|---|---|---|---|---|---|\n");
  }
  for (const std::string& scenario : g_scenarios) {
    for (int motions : g_motions) {
      std::map<std::string, Errors> by_method;
      for (int seed = 1; seed <= g_seeds; ++seed) {
        std::fprintf(stderr, "\r%s N=%d seed %d/%d   ", scenario.c_str(), motions, seed, g_seeds);
        OneSet(scenario, motions, seed, &by_method);
      }
      std::fprintf(stderr, "\n");
      for (const auto& [method, e] : by_method) {
        if (g_json) {
          Value r = Value::Map();
          r.Set("scenario", scenario);
          r.Set("motions", motions);
          r.Set("method", method);
          r.Set("sets", static_cast<int64_t>(e.rot_deg.size()));
          r.Set("failed", e.failures);
          r.Set("rotation_deg_median", Quantile(e.rot_deg, 0.5));
          r.Set("rotation_deg_p90", Quantile(e.rot_deg, 0.9));
          r.Set("rotation_deg_max", Quantile(e.rot_deg, 1.0));
          r.Set("translation_mm_median", Quantile(e.trans_mm, 0.5));
          r.Set("translation_mm_p90", Quantile(e.trans_mm, 0.9));
          r.Set("translation_mm_max", Quantile(e.trans_mm, 1.0));
          rows.Append(r);
          continue;
        }
        if (e.rot_deg.empty()) {
          std::printf("| %s | %d | %s | — | — | %d |\n", scenario.c_str(), motions, method.c_str(), e.failures);
          continue;
        }
        std::printf("| %s | %d | %s | %.3f / %.3f / %.3f | %.2f / %.2f / %.2f | %d |\n", scenario.c_str(), motions,
                    method.c_str(), Quantile(e.rot_deg, 0.5), Quantile(e.rot_deg, 0.9), Quantile(e.rot_deg, 1.0),
                    Quantile(e.trans_mm, 0.5), Quantile(e.trans_mm, 0.9), Quantile(e.trans_mm, 1.0), e.failures);
      }
      std::fflush(stdout);
    }
  }
  if (g_json) std::cout << ToJson(rows) << "\n";
}

std::vector<std::string> SplitList(const char* text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(item);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--seeds=", 8) == 0) {
      g_seeds = std::max(1, std::atoi(argv[i] + 8));
    } else if (std::strncmp(argv[i], "--motions=", 10) == 0) {
      g_motions.clear();
      for (const auto& m : SplitList(argv[i] + 10)) g_motions.push_back(std::max(2, std::atoi(m.c_str())));
    } else if (std::strncmp(argv[i], "--scenarios=", 12) == 0) {
      g_scenarios = SplitList(argv[i] + 12);
    } else if (std::strcmp(argv[i], "--json") == 0) {
      g_json = true;
    } else if (std::strcmp(argv[i], "--help") == 0) {
      std::printf(
          "bench_head_eye_sim [--seeds=N] [--motions=4,8,...] [--scenarios=headeye,headeye_carrier] [--json]\n"
          "  Runs `vgrasp simulate head-eye` + `vgrasp calibrate head-eye --method all` per seed and prints\n"
          "  each method's T_head_cam error against truth.yaml (median / p90 / max); then Google Benchmark's\n"
          "  timing of one N = 8 carrier set (its flags pass through).\n");
      return 0;
    } else {
      rest.push_back(argv[i]);
    }
  }
  PrintTable();
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
