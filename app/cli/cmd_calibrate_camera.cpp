// vgrasp calibrate camera|stereo: chessboard corners (feature_detector `chessboard`) → camera_calibrator
// (default ceres_ba) → a camera file or a rig file (docs/cli.md, "Cameras and rigs").
#include <glob.h>

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "chessboard_corners.h"
#include "image_mat.h"
#include "subcommand.h"
#include "vgrasp/calib/camera_calibrator.h"
#include "vgrasp/camera/camera_io.h"
#include "vgrasp/camera/rig_file.h"
#include "vgrasp/error.h"
#include "vgrasp/io/yaml.h"
#include "vgrasp/plugin/registry.h"

namespace vgrasp::cli {
namespace {

struct CalibOptions {
  std::string images, right, pattern, model = "radial2", out;
  std::string calibrator = "ceres_ba";
  std::string loss = "huber";
  bool rational = false;
};

struct Pattern {
  int cols = 0, rows = 0;  // inner corners
  double square_mm = 0;
};

Pattern ParsePattern(const std::string& spec) {
  Pattern p;
  char kind[32] = {0};
  char x = 0;
  double sq = 0;
  int cols = 0, rows = 0;
  if (std::sscanf(spec.c_str(), "%31[a-z]:%d%c%d:%lf", kind, &cols, &x, &rows, &sq) != 5 ||
      std::string(kind) != "chessboard" || (x != 'x' && x != 'X') || cols < 2 || rows < 2 || !(sq > 0))
    throw Error(ExitCode::kUsage, "--pattern '" + spec +
                                      "': expected chessboard:COLSxROWS:SQUARE_MM (inner corners, "
                                      "square size in mm), e.g. chessboard:9x6:25");
  p.cols = cols;
  p.rows = rows;
  p.square_mm = sq;
  return p;
}

// A folder (its images, sorted) or a glob pattern (sorted).
std::vector<std::string> ListImages(const std::string& spec, const std::string& option) {
  namespace fs = std::filesystem;
  std::vector<std::string> files;
  std::error_code ec;
  if (fs::is_directory(spec, ec)) {
    for (const auto& e : fs::directory_iterator(spec)) {
      std::string ext = e.path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
      if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".pgm" ||
          ext == ".ppm" || ext == ".tif" || ext == ".tiff")
        files.push_back(e.path().string());
    }
  } else {
    glob_t g;
    if (glob(spec.c_str(), 0, nullptr, &g) == 0)
      for (size_t i = 0; i < g.gl_pathc; ++i) files.emplace_back(g.gl_pathv[i]);
    globfree(&g);
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw Error(ExitCode::kBadInput, option + ": no images match '" + spec + "'");
  return files;
}

// Corners of one image, or false when the pattern is not found.
bool DetectCorners(const FeatureDetector& detector, const std::string& file, const Pattern& pat, cv::Size* size,
                   PatternView* view) {
  const cv::Mat gray = cv::imread(file, cv::IMREAD_GRAYSCALE);
  if (gray.empty()) throw Error(ExitCode::kBadInput, "cannot read image", {file});
  if (size->width == 0) *size = gray.size();
  if (gray.size() != *size)
    throw Error(ExitCode::kBadInput, "image is " + std::to_string(gray.cols) + "x" + std::to_string(gray.rows) +
                                         " but the first image is " + std::to_string(size->width) + "x" +
                                         std::to_string(size->height),
                {file});
  const Features found = detector.Detect(ImageFromMat(gray), nullptr);
  if (found.grid.corners.empty()) return false;
  view->source = file;
  view->object_points.clear();
  view->image_points.clear();
  for (int r = 0; r < pat.rows; ++r)
    for (int c = 0; c < pat.cols; ++c) {
      view->object_points.emplace_back(c * pat.square_mm, r * pat.square_mm, 0.0);
      view->image_points.push_back(found.grid.corners[r * pat.cols + c]);
    }
  return true;
}

int RunCalibrate(const CalibOptions& o, const Context& ctx, bool stereo) {
  const Pattern pat = ParsePattern(o.pattern);
  if (!ctx.force && std::filesystem::exists(o.out))
    throw Error(ExitCode::kOutputExists, "output exists (use --force to overwrite)", {o.out});
  LoadPlugins(ctx);
  Value params = Value::Map();
  params.Set("loss", o.loss);
  params.Set("rational", o.rational);
  const auto calibrator = Registry::Default().Create<CameraCalibrator>(o.calibrator, params);
  if (!Registry::Default().Find(kind::kCameraModel, o.model))
    throw Error(ExitCode::kUsage, "--model: unknown camera model '" + o.model + "' (see `vgrasp plugins --kind camera_model`)");

  // Same detector settings as OpenCV's stereo_calib sample (sub-pixel 11x11, 30 iterations, 0.01).
  const auto detector = CreateChessboardDetector({pat.cols, pat.rows, 11, 30, 0.01, "as_found"});
  const std::vector<std::string> left = ListImages(o.images, "--images");
  std::vector<std::string> right;
  if (stereo) {
    right = ListImages(o.right, "--right");
    if (right.size() != left.size())
      throw Error(ExitCode::kBadInput, "--images gives " + std::to_string(left.size()) + " images but --right gives " +
                                           std::to_string(right.size()) + "; stereo images are paired in sorted order");
  }
  CameraCalibrationProblem problem;
  problem.model = o.model;
  cv::Size size(0, 0);
  Progress progress("detecting corners", static_cast<int>(left.size()));
  std::vector<Value> images;  // one entry per image (pair)
  std::vector<size_t> used;  // image index of each view
  for (size_t i = 0; i < left.size(); ++i) {
    PatternView vl, vr;
    const bool fl = DetectCorners(*detector, left[i], pat, &size, &vl);
    const bool fr = stereo ? DetectCorners(*detector, right[i], pat, &size, &vr) : true;
    progress.Step(std::filesystem::path(left[i]).filename().string() + (fl && fr ? "" : " (pattern not found)"));
    Value iv = Value::Map();
    iv.Set("left", left[i]);
    if (stereo) iv.Set("right", right[i]);
    iv.Set("found", fl && fr);
    images.push_back(iv);
    if (!(fl && fr)) continue;
    problem.left.push_back(vl);
    if (stereo) problem.right.push_back(vr);
    used.push_back(i);
  }
  progress.Done(std::to_string(used.size()) + " of " + std::to_string(left.size()) + " usable");
  problem.width = size.width;
  problem.height = size.height;
  if (used.size() < 3)
    throw Error(ExitCode::kDegenerate,
                "the " + std::to_string(pat.cols) + "x" + std::to_string(pat.rows) + " chessboard was found in only " +
                    std::to_string(used.size()) + " of " + std::to_string(left.size()) +
                    (stereo ? " image pairs (in both images)" : " images") +
                    "; at least 3 views are needed (check --pattern: COLSxROWS counts INNER corners)");
  Progress solve("calibrating", 6);
  problem.progress = [&solve](const std::string& m) { solve.Step(m); };
  const CameraCalibrationResult r = calibrator->Calibrate(problem);
  solve.Done(r.message);
  if (!r.ok) throw Error(ExitCode::kDegenerate, "calibration failed: " + r.message);

  // Write the result.
  if (stereo) {
    SaveStereoRig(o.out, StereoRig(r.left->Clone(), r.right->Clone(), r.T_right_left), ctx.force);
  } else {
    SaveTextFile(o.out, ExportCamera(*r.left, CameraFileFormat::kVgrasp), ctx.force);
  }
  const size_t nv = used.size();
  for (size_t k = 0; k < nv; ++k) {
    images[used[k]].Set("rms_px_left", r.per_view_rms_px[k]);
    if (stereo) images[used[k]].Set("rms_px_right", r.per_view_rms_px[nv + k]);
  }
  Value outliers = Value::List();
  for (int v : r.outlier_views) {
    const size_t k = static_cast<size_t>(v) % nv;
    outliers.Append(Value((static_cast<size_t>(v) >= nv ? right : left)[used[k]]));
  }
  Value out = Value::Map();
  out.Set("ok", true);
  out.Set("model", o.model);
  out.Set("calibrator", o.calibrator);
  out.Set("image_size", VectorToValue(Eigen::Vector2d(size.width, size.height)));
  out.Set("views", static_cast<int64_t>(nv));
  out.Set("rms_px", r.rms_px);
  out.Set("left", r.left->ToValue());
  if (stereo) {
    out.Set("right", r.right->ToValue());
    out.Set("T_right_left", TransformToValue(r.T_right_left));
    out.Set("baseline_mm", r.T_right_left.translation().norm());
  }
  Value image_list = Value::List();
  for (auto& iv : images) image_list.Append(iv);
  out.Set("images", image_list);
  out.Set("outliers", outliers);
  out.Set("iterations", static_cast<int64_t>(r.iterations));
  out.Set("out", o.out);
  if (ctx.json) {
    PrintJson(out);
    return 0;
  }
  std::printf("%s calibration, model %s, %zu views: RMS %.4f px\n", stereo ? "stereo" : "camera", o.model.c_str(),
              nv, r.rms_px);
  for (size_t k = 0; k < nv; ++k) {
    std::printf("  %-40s %.4f px", std::filesystem::path(left[used[k]]).filename().c_str(), r.per_view_rms_px[k]);
    if (stereo) std::printf("  right %.4f px", r.per_view_rms_px[nv + k]);
    std::printf("\n");
  }
  for (const auto& f : outliers.items()) std::printf("  outlier view: %s\n", f.AsString().c_str());
  for (const auto& iv : images)
    if (!iv.At("found").AsBool()) std::printf("  pattern not found: %s\n", iv.At("left").AsString().c_str());
  if (stereo) std::printf("  baseline %.3f mm\n", r.T_right_left.translation().norm());
  std::printf("wrote %s\n", o.out.c_str());
  return 0;
}

void AddOptions(CLI::App& app, CalibOptions& o, Context& ctx, bool stereo) {
  app.add_option("--images", o.images, stereo ? "Left images: a folder or a glob (sorted; paired with --right)"
                                              : "Images: a folder or a glob")
      ->required();
  if (stereo) app.add_option("--right", o.right, "Right images: a folder or a glob (sorted)")->required();
  app.add_option("--pattern", o.pattern, "chessboard:COLSxROWS:SQUARE_MM (inner corners)")->required();
  app.add_option("--model", o.model, "Camera model to fit (radial2, opencv, pinhole, ...)")->capture_default_str();
  app.add_option("--out", o.out, stereo ? "Rig file to write" : "Camera file to write")->required();
  app.add_option("--calibrator", o.calibrator, "camera_calibrator component")->capture_default_str();
  app.add_option("--loss", o.loss, "Robust loss: huber, cauchy, soft_l1, none")->capture_default_str();
  app.add_flag("--rational", o.rational, "opencv model: also fit k4 k5 k6");
  AddJsonFlag(app, ctx);
  AddForceFlag(app, ctx);
}

Action SetupCamera(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<CalibOptions>();
  AddOptions(app, *o, ctx, false);
  return [o, &ctx] { return RunCalibrate(*o, ctx, false); };
}

Action SetupStereo(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<CalibOptions>();
  AddOptions(app, *o, ctx, true);
  return [o, &ctx] { return RunCalibrate(*o, ctx, true); };
}

}  // namespace

VGRASP_SUBCOMMAND("calibrate camera", "Calibrate one camera from chessboard images", SetupCamera);
VGRASP_SUBCOMMAND("calibrate stereo", "Calibrate a stereo rig from paired chessboard images", SetupStereo);

}  // namespace vgrasp::cli
