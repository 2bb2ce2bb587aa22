// Stereo calibration on the real opencv-doc chessboard set (13 pairs, 9x6):
// RMS reprojection error of cv::stereoCalibrate vs our ceres_ba (opencv model,
// plain and Huber loss) and the radial2 fit, then timings. Results are
// recorded in docs/benchmarks.md ("Cameras and rigs").
#include <benchmark/benchmark.h>

#include <cstdio>

#include "camera/opencv_stereo_data.h"
#include "vgrasp/plugin/registry.h"

namespace {

using namespace vgrasp;

const testing::StereoChessboardSet& Set() {
  static const testing::StereoChessboardSet s = testing::LoadOpenCvStereoSet();
  return s;
}

std::unique_ptr<CameraCalibrator> Calibrator(const std::string& loss) {
  Value p = Value::Map();
  p.Set("loss", loss);
  return Registry::Default().Create<CameraCalibrator>("ceres_ba", p);
}

void PrintTable() {
  const auto& s = Set();
  if (!s.available) {
    std::printf("bench_stereo_calibration: skipped: %s\n", s.why_not.c_str());
    return;
  }
  const auto cv = testing::OpenCvStereoCalibrate(s);
  const auto plain = Calibrator("none")->Calibrate(s.Problem("opencv"));
  const auto huber = Calibrator("huber")->Calibrate(s.Problem("opencv"));
  const auto radial2 = Calibrator("none")->Calibrate(s.Problem("radial2"));
  const auto radial2_huber = Calibrator("huber")->Calibrate(s.Problem("radial2"));
  std::printf("\nStereo calibration, opencv-doc left/right 9x6 chessboard, %zu pairs, %dx%d\n", s.used.size(),
              s.image_size.width, s.image_size.height);
  std::printf("| method | model | loss | RMS (px) | baseline (mm, 25 mm squares) |\n|---|---|---|---|---|\n");
  std::printf("| cv::stereoCalibrate (after calibrateCamera, joint) | opencv k1 k2 p1 p2 k3 | none | %.6f | %.3f |\n",
              cv.rms_px, cv::norm(cv.T));
  auto row = [](const char* model, const char* loss, const CameraCalibrationResult& r) {
    std::printf("| ceres_ba | %s | %s | %.6f | %.3f |\n", model, loss, r.rms_px, r.T_right_left.translation().norm());
  };
  row("opencv k1 k2 p1 p2 k3", "none", plain);
  row("opencv k1 k2 p1 p2 k3", "huber 1 px", huber);
  row("radial2 (chapter)", "none", radial2);
  row("radial2 (chapter)", "huber 1 px", radial2_huber);
  std::printf("\n");
}

void BM_OpenCvStereoCalibrate(benchmark::State& state) {
  if (!Set().available) return state.SkipWithError(Set().why_not.c_str());
  for (auto _ : state) benchmark::DoNotOptimize(testing::OpenCvStereoCalibrate(Set()).rms_px);
}
BENCHMARK(BM_OpenCvStereoCalibrate)->Unit(benchmark::kMillisecond);

void BM_CeresBaStereo(benchmark::State& state, const char* model) {
  if (!Set().available) return state.SkipWithError(Set().why_not.c_str());
  const auto cal = Calibrator("huber");
  const auto problem = Set().Problem(model);
  for (auto _ : state) benchmark::DoNotOptimize(cal->Calibrate(problem).rms_px);
}
BENCHMARK_CAPTURE(BM_CeresBaStereo, opencv, "opencv")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_CeresBaStereo, radial2, "radial2")->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  vgrasp::Registry::Default().AddSearchPath(VGRASP_PLUGIN_DIR);
  vgrasp::Registry::Default().Load();
  PrintTable();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
