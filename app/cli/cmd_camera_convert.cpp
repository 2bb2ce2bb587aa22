// vgrasp camera convert --rig R [--to MODEL] [--format vgrasp|opencv|kalibr] --out FILE:
// a stereo rig in another lens model (fitted per camera, reporting the pixel
// disagreement over the image) and/or file format (docs/cli.md, "Cameras and rigs").
#include <iostream>
#include <memory>

#include "rig_arg.h"
#include "subcommand.h"
#include "vgrasp/camera/camera_io.h"
#include "vgrasp/camera/rig_file.h"
#include "vgrasp/error.h"
#include "vgrasp/io/yaml.h"

namespace vgrasp::cli {
namespace {

struct ConvertRigOptions {
  std::string rig = kDefaultRig;
  std::string to, format = "vgrasp", out;
  bool rational = false;
};

int RunConvert(const ConvertRigOptions& o, const Context& ctx) {
  LoadPlugins(ctx);
  const CameraFileFormat format = ParseCameraFileFormat(o.format);
  if (format == CameraFileFormat::kAuto || format == CameraFileFormat::kRos)
    throw Error(ExitCode::kUsage, "--format: choose vgrasp, opencv or kalibr for a stereo rig (ROS holds one camera)");
  StereoRig rig = LoadRigArg(o.rig);
  Value report = Value::Map();
  report.Set("rig", rig.source());
  Value cams = Value::Map();
  std::unique_ptr<CameraModel> out[2];
  for (int i = 0; i < 2; ++i) {
    const CameraModel& cam = i ? rig.right() : rig.left();
    Value c = Value::Map();
    c.Set("from", cam.model_name());
    if (o.to.empty() || o.to == cam.model_name()) {
      out[i] = cam.Clone();
      c.Set("to", cam.model_name());
      c.Set("max_px", 0.0);
      c.Set("rms_px", 0.0);
    } else {
      CameraFitOptions fo;
      fo.rational = o.rational;
      fo.fix_k3 = format == CameraFileFormat::kKalibr;  // radtan: k1 k2 p1 p2 only
      CameraFit fit = FitCameraModel(cam, o.to, fo);
      if (!fit.ok) throw Error(ExitCode::kDegenerate, std::string(i ? "right" : "left") + " camera: " + fit.message);
      out[i] = std::move(fit.model);
      c.Set("to", o.to);
      c.Set("max_px", fit.max_px);
      c.Set("rms_px", fit.rms_px);
    }
    cams.Set(i ? "right" : "left", c);
  }
  const StereoRig converted(std::move(out[0]), std::move(out[1]), rig.T_right_left());
  SaveTextFile(o.out, ExportStereoRig(converted, format), ctx.force);
  report.Set("cameras", cams);
  report.Set("format", o.format);
  report.Set("out", o.out);
  if (ctx.json) {
    PrintJson(report);
  } else {
    for (const char* side : {"left", "right"}) {
      const Value& c = cams.At(side);
      std::cout << side << ": " << c.At("from").AsString() << " -> " << c.At("to").AsString()
                << ", max disagreement " << ShortNumber(c.At("max_px").AsDouble()) << " px, rms "
                << ShortNumber(c.At("rms_px").AsDouble()) << " px over the image\n";
    }
    std::cout << "wrote " << o.out << " (" << o.format << ")\n";
  }
  return 0;
}

Action SetupConvert(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<ConvertRigOptions>();
  app.add_option("--rig", o->rig, "Rig file (vgrasp, Kalibr camchain, OpenCV stereo) or embedded name")
      ->capture_default_str();
  app.add_option("--to", o->to, "Camera model to fit to each camera (radial2, opencv, pinhole); default: keep");
  app.add_option("--format", o->format, "Output format: vgrasp, opencv, kalibr")->capture_default_str();
  app.add_flag("--rational", o->rational, "opencv target: also fit k4 k5 k6");
  app.add_option("--out", o->out, "Output file")->required();
  AddJsonFlag(app, ctx);
  AddForceFlag(app, ctx);
  return [o, &ctx] { return RunConvert(*o, ctx); };
}

}  // namespace

VGRASP_SUBCOMMAND("camera convert", "Convert a rig between lens models and file formats (reports pixel disagreement)",
                  SetupConvert);

}  // namespace vgrasp::cli
