// vgrasp camera project|unproject|undistort: the camera models of a rig file
// from the command line (docs/cli.md, "Cameras and rigs").
#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>

#include "subcommand.h"
#include "vgrasp/camera/camera_io.h"
#include "vgrasp/camera/rig_file.h"
#include "vgrasp/camera/undistorter.h"
#include "vgrasp/error.h"
#include "vgrasp/io/yaml.h"

namespace vgrasp::cli {
namespace {

struct CameraOptions {
  std::string rig = kDefaultRig;
  std::string camera = "left";
  std::string points, pixels, image, out;
  std::string to, format = "vgrasp";
  bool rational = false;
};

// A file in any supported format (vgrasp, Kalibr, OpenCV stereo), or the name
// of an embedded rig.
StereoRig LoadRig(const std::string& spec) {
  if (std::ifstream(spec).good()) return ImportStereoRig(spec);
  return LoadStereoRig(spec);
}

// "a,b[,c];a,b[,c];..." → vectors of `dim` numbers. Errors name the bad item.
std::vector<Eigen::VectorXd> ParseTuples(const std::string& text, int dim, const std::string& option) {
  std::vector<Eigen::VectorXd> out;
  std::stringstream items(text);
  std::string item;
  int index = 0;
  while (std::getline(items, item, ';')) {
    if (item.find_first_not_of(" \t") == std::string::npos) continue;
    std::stringstream fields(item);
    std::string field;
    std::vector<double> values;
    bool ok = true;
    while (std::getline(fields, field, ',')) {
      try {
        size_t used = 0;
        values.push_back(std::stod(field, &used));
        if (field.find_first_not_of(" \t", used) != std::string::npos) ok = false;
      } catch (const std::exception&) {
        ok = false;
      }
    }
    if (!ok || static_cast<int>(values.size()) != dim)
      throw Error(ExitCode::kUsage, option + ": item " + std::to_string(index) + " '" + item +
                                        "' is not " + std::to_string(dim) + " comma-separated numbers");
    out.push_back(Eigen::Map<Eigen::VectorXd>(values.data(), dim));
    ++index;
  }
  if (out.empty()) throw Error(ExitCode::kUsage, option + ": no values given");
  return out;
}

std::string Fmt(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.12g", x);
  return buf;
}

int RunProject(const CameraOptions& o, const Context& ctx) {
  LoadPlugins(ctx);
  const StereoRig rig = LoadRig(o.rig);
  const CameraModel& cam = rig.camera(o.camera);
  Value pixels = Value::List();
  Value in_image = Value::List();
  for (const auto& p : ParseTuples(o.points, 3, "--points")) {
    const auto px = cam.Project(p.head<3>());
    if (px) {
      pixels.Append(VectorToValue(*px));
      in_image.Append(Value(cam.InImage(*px)));
    } else {
      pixels.Append(Value());
      in_image.Append(Value(false));
    }
  }
  if (ctx.json) {
    Value out = Value::Map();
    out.Set("rig", rig.source());
    out.Set("camera", o.camera);
    out.Set("model", cam.model_name());
    out.Set("pixels", pixels);
    out.Set("in_image", in_image);
    PrintJson(out);
  } else {
    for (size_t i = 0; i < pixels.size(); ++i) {
      if (pixels[i].IsNull()) {
        std::cout << "behind the camera\n";
        continue;
      }
      std::cout << Fmt(pixels[i][0].AsDouble()) << " " << Fmt(pixels[i][1].AsDouble())
                << (in_image[i].AsBool() ? "" : "  (outside the image)") << "\n";
    }
  }
  return 0;
}

int RunUnproject(const CameraOptions& o, const Context& ctx) {
  LoadPlugins(ctx);
  const StereoRig rig = LoadRig(o.rig);
  const CameraModel& cam = rig.camera(o.camera);
  Value rays = Value::List();
  for (const auto& px : ParseTuples(o.pixels, 2, "--pixels"))
    rays.Append(VectorToValue(cam.Unproject(px.head<2>())));
  if (ctx.json) {
    Value out = Value::Map();
    out.Set("rig", rig.source());
    out.Set("camera", o.camera);
    out.Set("model", cam.model_name());
    out.Set("rays", rays);
    PrintJson(out);
  } else {
    for (const auto& r : rays.items())
      std::cout << Fmt(r[0].AsDouble()) << " " << Fmt(r[1].AsDouble()) << " 1\n";
  }
  return 0;
}

int RunUndistort(const CameraOptions& o, const Context& ctx) {
  LoadPlugins(ctx);
  const StereoRig rig = LoadRig(o.rig);
  const CameraModel& cam = rig.camera(o.camera);
  const cv::Mat in = cv::imread(o.image, cv::IMREAD_UNCHANGED);
  if (in.empty()) throw Error(ExitCode::kBadInput, "cannot read image", {o.image});
  if (in.depth() != CV_8U || (in.channels() != 1 && in.channels() != 3))
    throw Error(ExitCode::kBadInput, "expected an 8-bit grey or colour image", {o.image});
  if (in.cols != cam.width() || in.rows != cam.height())
    throw Error(ExitCode::kBadInput,
                "image is " + std::to_string(in.cols) + "x" + std::to_string(in.rows) + " but the " +
                    o.camera + " camera of the rig is " + std::to_string(cam.width()) + "x" +
                    std::to_string(cam.height()),
                {o.image});
  if (!ctx.force && std::ifstream(o.out).good())
    throw Error(ExitCode::kOutputExists, "output exists (use --force to overwrite)", {o.out});
  Image img(in.cols, in.rows, in.channels());
  for (int r = 0; r < in.rows; ++r) std::memcpy(img.row(r), in.ptr(r), img.stride());
  const Image und = CachedUndistorter(cam).Apply(img);
  const cv::Mat out(und.height, und.width, CV_8UC(und.channels), const_cast<uint8_t*>(und.data()));
  if (!cv::imwrite(o.out, out)) throw Error(ExitCode::kBadInput, "cannot write image", {o.out});
  if (ctx.json) {
    Value v = Value::Map();
    v.Set("rig", rig.source());
    v.Set("camera", o.camera);
    v.Set("image", o.image);
    v.Set("out", o.out);
    Value K = MatrixToValue(cam.K());
    v.Set("K", K);
    PrintJson(v);
  } else {
    std::cout << "wrote " << o.out << " (undistorted; pinhole K of the " << o.camera << " camera)\n";
  }
  return 0;
}

int RunConvert(const CameraOptions& o, const Context& ctx) {
  LoadPlugins(ctx);
  const CameraFileFormat format = ParseCameraFileFormat(o.format);
  if (format == CameraFileFormat::kAuto || format == CameraFileFormat::kRos)
    throw Error(ExitCode::kUsage, "--format: choose vgrasp, opencv or kalibr for a stereo rig (ROS holds one camera)");
  StereoRig rig = LoadRig(o.rig);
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
                << ", max disagreement " << Fmt(c.At("max_px").AsDouble()) << " px, rms "
                << Fmt(c.At("rms_px").AsDouble()) << " px over the image\n";
    }
    std::cout << "wrote " << o.out << " (" << o.format << ")\n";
  }
  return 0;
}

void AddCommon(CLI::App& app, CameraOptions& o, Context& ctx) {
  app.add_option("--rig", o.rig, "Rig file or embedded rig name")->capture_default_str();
  app.add_option("--camera", o.camera, "Which camera of the rig")
      ->check(CLI::IsMember({"left", "right"}))
      ->capture_default_str();
  AddJsonFlag(app, ctx);
}

Action SetupProject(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<CameraOptions>();
  AddCommon(app, *o, ctx);
  app.add_option("--points", o->points, "Camera-frame points in mm: \"x,y,z;x,y,z\"")->required();
  return [o, &ctx] { return RunProject(*o, ctx); };
}

Action SetupUnproject(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<CameraOptions>();
  AddCommon(app, *o, ctx);
  app.add_option("--pixels", o->pixels, "Real pixels: \"u,v;u,v\"")->required();
  return [o, &ctx] { return RunUnproject(*o, ctx); };
}

Action SetupUndistort(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<CameraOptions>();
  AddCommon(app, *o, ctx);
  app.add_option("--image", o->image, "Input image (the camera's size)")->required();
  app.add_option("--out", o->out, "Output image")->required();
  AddForceFlag(app, ctx);
  return [o, &ctx] { return RunUndistort(*o, ctx); };
}

Action SetupConvert(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<CameraOptions>();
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
VGRASP_SUBCOMMAND("camera project", "Camera-frame points (mm) -> real pixels", SetupProject);
VGRASP_SUBCOMMAND("camera unproject", "Real pixels -> normalised rays (x/z, y/z, 1)", SetupUnproject);
VGRASP_SUBCOMMAND("camera undistort", "Remove lens distortion from an image", SetupUndistort);

}  // namespace vgrasp::cli
