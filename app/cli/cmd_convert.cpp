// vgrasp convert INPUT --out FILE [--format auto|visp|moveit|camodocal|vgrasp]
//   [--setup eye-in-hand|eye-to-hand] [--force] [--json]
// Converts a head-eye data set from a public source's format (ViSP pose-vector
// YAML folder, MoveIt Calibration JSON, camodocal OpenCV FileStorage) into our
// dataset.yaml (docs/formats.md), in millimetres.
#include <iostream>

#include "head_eye_images.h"
#include "subcommand.h"
#include "vgrasp/calib/head_eye_dataset.h"
#include "vgrasp/io/yaml.h"

namespace vgrasp::cli {
namespace {

struct ConvertOptions {
  std::string input;
  std::string out;
  std::string format = "auto";
  std::string setup;
};

int RunConvert(const ConvertOptions& opts, const Context& ctx) {
  const HeadEyeFormat format = ParseHeadEyeFormat(opts.format);
  const bool images = (format == HeadEyeFormat::kAuto || format == HeadEyeFormat::kVisp) && IsVispImageFolder(opts.input);
  if (images) LoadPlugins(ctx);  // the chessboard detector
  HeadEyeDataset ds = images ? LoadVispImageFolder(opts.input) : LoadHeadEyeDataset(opts.input, format);
  if (!opts.setup.empty()) ds.setup = ParseHeadEyeSetup(opts.setup);
  SaveHeadEyeDataset(opts.out, ds, ctx.force);
  if (ctx.json) {
    Value v = Value::Map();
    v.Set("input", ds.source);
    v.Set("format", ds.format);
    v.Set("source_units", ds.source_units);
    v.Set("setup", HeadEyeSetupName(ds.setup));
    v.Set("samples", static_cast<int64_t>(ds.samples.size()));
    v.Set("out", opts.out);
    PrintJson(v);
  } else {
    std::cout << "converted " << ds.samples.size() << " samples (" << ds.format << ", " << ds.source_units
              << " -> mm, " << HeadEyeSetupName(ds.setup) << ") from " << ds.source << " to " << opts.out << "\n";
  }
  return 0;
}

Action SetupConvert(CLI::App& app, Context& ctx) {
  auto opts = std::make_shared<ConvertOptions>();
  app.add_option("input", opts->input, "ViSP data folder, MoveIt pose_samples.json or camodocal .yml")->required();
  app.add_option("--out", opts->out, "Output dataset.yaml")->required();
  app.add_option("--format", opts->format, "Input format (default: detected)")
      ->check(CLI::IsMember({"auto", "vgrasp", "visp", "moveit", "camodocal"}));
  app.add_option("--setup", opts->setup, "Override the setup recorded in the output")
      ->check(CLI::IsMember({"eye-in-hand", "eye-to-hand"}));
  AddForceFlag(app, ctx);
  AddJsonFlag(app, ctx);
  return [opts, &ctx] { return RunConvert(*opts, ctx); };
}

}  // namespace

VGRASP_SUBCOMMAND("convert", "Convert a head-eye data set (ViSP, MoveIt, camodocal) into dataset.yaml", SetupConvert);

}  // namespace vgrasp::cli
