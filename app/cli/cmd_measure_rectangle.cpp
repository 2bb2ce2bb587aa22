// vgrasp measure rectangle: the pose of a rectangle mark from image files.
//
//   vgrasp measure rectangle --rig FILE --left L.png [--right R.png] --size WxH
//       [--color red] [--estimator NAME] [--pick unique|largest] [--json]
//   vgrasp measure rectangle --rig FILE --corners "u,v;u,v;u,v;u,v" [--right-corners ...] --size WxH
//   vgrasp measure rectangle --rig FILE --pairs LIST --size WxH     (one JSON line per pair + summary)
//   vgrasp measure rectangle --rig FILE --pairs LIST --bench [--repeat N]   (timing table)
//
// Exit codes (docs/cli.md): 0 measured; 5 (not found) no mark, or more than one
// with --pick unique; 4 (bad input) unreadable/missing image, image size not the
// rig's, left and right identical; 2 (usage) malformed --size/--corners;
// 8 (degenerate) the estimator could not produce a pose. Messages name the file.
#include <chrono>
#include <iomanip>
#include <iostream>

#include "cmd_measure_bench.h"
#include "cmd_measure_input.h"
#include "cmd_measure_pipeline.h"
#include "subcommand.h"
#include "vgrasp/camera/rig_file.h"
#include "vgrasp/error.h"
#include "vgrasp/io/yaml.h"

namespace vgrasp::cli {
namespace {

using Clock = std::chrono::steady_clock;

struct RectOptions {
  std::string rig = kDefaultRig;
  std::string left, right, size = "100x100", color = "red", estimator, pick = "unique";
  std::string corners, right_corners, pairs;
  bool bench = false;
  int repeat = 1;
};

// One pair (or the given corners) measured: the JSON object of docs/cli.md.
Value MeasureOne(const RectOptions& o, const StereoRig& rig, const RectanglePipeline& p, bool stereo,
                 const std::string& left_file, const std::string& right_file, PipelineTiming* t) {
  if (!o.corners.empty()) {
    std::optional<Quad> rq;
    if (stereo) rq = ParseCorners(o.right_corners, "--right-corners", rig.right());
    const PoseEstimate e = p.RunOnQuads(ParseCorners(o.corners, "--corners", rig.left()), rq, t);
    return p.ToValue(e, *t);
  }
  const cv::Mat L = ReadImage(left_file, &rig.left(), "left");
  cv::Mat R;
  if (stereo) {
    R = ReadImage(right_file, &rig.right(), "right");
    CheckNotIdentical(L, R, left_file, right_file);
  }
  const Image Li = WrapImage(L), Ri = stereo ? WrapImage(R) : Image();  // not timed: a copy
  const PoseEstimate e = p.Run(Li, stereo ? &Ri : nullptr, left_file, right_file, t);
  return p.ToValue(e, *t);
}

void PrintText(const Value& out) {
  const Transform T = ReadTransform(out.At("T_left_rect"), 1e-6);
  std::cout << "T_left_rect (mm), estimator " << out.At("estimator").AsString() << ":\n";
  const Eigen::Matrix4d M = T.matrix();
  for (int r = 0; r < 4; ++r) {
    std::cout << "  ";
    for (int c = 0; c < 4; ++c) std::cout << std::setw(12) << std::fixed << std::setprecision(c == 3 ? 3 : 6) << M(r, c);
    std::cout << "\n";
  }
  std::cout << "  (" << ToString(T) << ")\n";
  for (const auto& [side, cs] : out.At("corners").entries()) {
    std::cout << side << " corners (px):";
    for (const auto& p : cs.items()) std::cout << std::setprecision(2) << " (" << p[0].AsDouble() << ", " << p[1].AsDouble() << ")";
    std::cout << "\n";
  }
  std::cout << "residuals (px):";
  for (const auto& r : out.At("residuals_px").items()) std::cout << std::setprecision(3) << " " << r.AsDouble();
  std::cout << "  rms " << out.At("rms_px").AsDouble() << "\nflags:";
  if (out.At("flags").size() == 0) std::cout << " none";
  for (const auto& f : out.At("flags").items()) std::cout << " " << f.AsString();
  std::cout << std::setprecision(0) << "\ntime: detect " << out.At("detect_us").AsDouble() << " us, estimate "
            << out.At("estimate_us").AsDouble() << " us\n";
}

// Batch: one JSON line per pair, then a summary; exit code of the first failure.
int RunPairs(const RectOptions& o, const StereoRig& rig, const RectanglePipeline& p) {
  const auto pairs = ReadPairs(o.pairs);
  int exit_code = 0, found = 0;
  double sum_detect = 0, sum_estimate = 0, sum_compute = 0;
  const auto t0 = Clock::now();
  for (size_t i = 0; i < pairs.size(); ++i) {
    Value line = Value::Map();
    line.Set("pair", static_cast<int64_t>(i));
    line.Set("left", pairs[i].first);
    line.Set("right", pairs[i].second);
    try {
      PipelineTiming t;
      const Value m = MeasureOne(o, rig, p, true, pairs[i].first, pairs[i].second, &t);
      for (const auto& [k, v] : m.entries()) line.Set(k, v);
      sum_detect += t.detect_us;
      sum_estimate += t.estimate_us;
      sum_compute += t.compute_us;
      ++found;
    } catch (const Error& e) {
      line.Set("error", std::string(e.what()));
      line.Set("exit_code", static_cast<int64_t>(e.exit_code()));
      if (exit_code == 0) exit_code = e.exit_code();
    }
    PrintJson(line);
  }
  const double total_s = std::chrono::duration<double>(Clock::now() - t0).count();
  Value s = Value::Map();
  s.Set("pairs", static_cast<int64_t>(pairs.size()));
  s.Set("found", static_cast<int64_t>(found));
  s.Set("failed", static_cast<int64_t>(pairs.size() - found));
  s.Set("mean_detect_us", found ? sum_detect / found : 0.0);
  s.Set("mean_estimate_us", found ? sum_estimate / found : 0.0);
  s.Set("mean_compute_us", found ? sum_compute / found : 0.0);
  s.Set("pairs_per_s", total_s > 0 ? pairs.size() / total_s : 0.0);  // (decoding included)
  Value summary = Value::Map();
  summary.Set("summary", s);
  PrintJson(summary);
  return exit_code;
}

int RunRectangle(const RectOptions& o, const Context& ctx) {
  PipelineOptions po;
  ParseSize(o.size, &po.width_mm, &po.height_mm);
  const bool have_images = !o.left.empty() || !o.pairs.empty();
  if (o.corners.empty() && !have_images)
    throw Error(ExitCode::kUsage, "give --left (and --right), --pairs LIST, or --corners");
  if (!o.corners.empty() && (!o.left.empty() || !o.pairs.empty()))
    throw Error(ExitCode::kUsage, "--corners replaces detection: do not combine it with --left/--right/--pairs");
  if (!o.right_corners.empty() && o.corners.empty())
    throw Error(ExitCode::kUsage, "--right-corners needs --corners");
  if (o.bench && o.pairs.empty()) throw Error(ExitCode::kUsage, "--bench needs --pairs LIST");
  if (o.repeat < 1) throw Error(ExitCode::kUsage, "--repeat must be at least 1");
  LoadPlugins(ctx);
  const StereoRig rig = LoadStereoRig(o.rig);
  po.stereo = !o.pairs.empty() || !o.right.empty() || !o.right_corners.empty();
  po.color = o.color;
  po.estimator = o.estimator;
  po.pick_unique = o.pick == "unique";
  const RectanglePipeline pipeline(rig, po);
  if (o.bench) return RunRectangleBench(ReadPairs(o.pairs), rig, pipeline, o.repeat, ctx.json);
  if (!o.pairs.empty()) return RunPairs(o, rig, pipeline);
  PipelineTiming t;
  const Value out = MeasureOne(o, rig, pipeline, po.stereo, o.left, o.right, &t);
  if (ctx.json) PrintJson(out);
  else PrintText(out);
  return 0;
}

Action SetupRectangle(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<RectOptions>();
  app.add_option("--rig", o->rig, "Rig file or embedded rig name (default chapter2007)");
  app.add_option("--left", o->left, "Left image");
  app.add_option("--right", o->right, "Right image (stereo estimators)");
  app.add_option("--size", o->size, "Rectangle size WIDTHxHEIGHT in mm (default 100x100)");
  app.add_option("--color", o->color, "Mark colour")->check(CLI::IsMember({"red", "green", "blue"}));
  app.add_option("--estimator", o->estimator,
                 "pose_estimator (default shape_ml_stereo with --right or --pairs, else shape_ml)");
  app.add_option("--pick", o->pick, "With several marks: unique (fail) or largest")
      ->check(CLI::IsMember({"unique", "largest"}));
  app.add_option("--corners", o->corners, "Left corners \"u,v;u,v;u,v;u,v\" (px), skipping detection");
  app.add_option("--right-corners", o->right_corners, "Right corners, same format");
  app.add_option("--pairs", o->pairs, "Text file, one \"left.png right.png\" per line: batch mode (JSON lines)");
  app.add_flag("--bench", o->bench, "With --pairs: decode every pair first, then time the pipeline alone (table)");
  app.add_option("--repeat", o->repeat, "With --bench: passes over the pairs (default 1)");
  AddJsonFlag(app, ctx);
  return [o, &ctx] { return RunRectangle(*o, ctx); };
}

}  // namespace

VGRASP_SUBCOMMAND("measure rectangle", "Pose of a rectangle mark (T_left_rect) from one or two images", SetupRectangle);

}  // namespace vgrasp::cli
