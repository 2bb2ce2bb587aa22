// vgrasp measure marks: colour blob features (u, v, area, angle) of an image.
//
//   vgrasp measure marks --image I [--color green] [--min-area PX] [--json]
//
// Exit codes (docs/cli.md): 0 measured; 5 (not found) no blob of the colour;
// 4 (bad input) missing or unreadable image.
#include <chrono>
#include <iomanip>
#include <iostream>

#include "cmd_measure_input.h"
#include "subcommand.h"
#include "vgrasp/error.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/perception/feature_detector.h"
#include "vgrasp/plugin/registry.h"

namespace vgrasp::cli {
namespace {

using Clock = std::chrono::steady_clock;

struct MarksOptions {
  std::string image, color = "green";
  double min_area_px = 30;
};

int RunMarks(const MarksOptions& o, const Context& ctx) {
  LoadPlugins(ctx);
  const cv::Mat img = ReadImage(o.image, nullptr, "input");
  Value p = Value::Map();
  p.Set("color", o.color);
  p.Set("min_area_px", o.min_area_px);
  auto det = Registry::Default().Create<FeatureDetector>("color_marks", p);
  const auto t0 = Clock::now();
  const Features f = det->Detect(WrapImage(img), nullptr);
  const double us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
  if (f.blobs.empty()) throw Error(ExitCode::kNotFound, f.message, {.file = o.image});
  if (ctx.json) {
    Value out = Value::Map();
    Value blobs = Value::List();
    for (const Blob& b : f.blobs) {
      Value v = Value::Map();
      v.Set("u", b.centroid.x());
      v.Set("v", b.centroid.y());
      v.Set("area_px", b.area_px);
      v.Set("angle_rad", b.angle_rad);
      v.Set("bbox", Value::List({Value(b.bbox[0]), Value(b.bbox[1]), Value(b.bbox[2]), Value(b.bbox[3])}));
      blobs.Append(v);
    }
    out.Set("blobs", blobs);
    out.Set("detect_us", us);
    PrintJson(out);
  } else {
    std::cout << f.blobs.size() << " " << o.color << " blob(s) in " << o.image << " (largest first):\n"
              << "         u          v    area_px  angle_deg\n";
    for (const Blob& b : f.blobs) {
      std::cout << std::fixed << std::setprecision(2) << std::setw(10) << b.centroid.x() << std::setw(11)
                << b.centroid.y() << std::setprecision(0) << std::setw(11) << b.area_px << std::setprecision(2)
                << std::setw(11) << DegFromRad(b.angle_rad) << "\n";
    }
  }
  return 0;
}

Action SetupMarks(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<MarksOptions>();
  app.add_option("--image", o->image, "Image file")->required();
  app.add_option("--color", o->color, "Mark colour")->check(CLI::IsMember({"red", "green", "blue"}));
  app.add_option("--min-area", o->min_area_px, "Smallest blob (px, default 30)");
  AddJsonFlag(app, ctx);
  return [o, &ctx] { return RunMarks(*o, ctx); };
}

}  // namespace

VGRASP_SUBCOMMAND("measure marks", "Colour blob features (u, v, area, angle) of an image", SetupMarks);

}  // namespace vgrasp::cli
