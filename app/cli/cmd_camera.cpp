// vgrasp camera project|unproject|undistort: the camera models of a rig file
// from the command line (docs/cli.md, "Cameras and rigs"); `camera convert` is
// cmd_camera_convert.cpp.
#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <cmath>
#include <sstream>

#include "image_mat.h"
#include "rig_arg.h"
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
};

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
        if (!std::isfinite(values.back())) ok = false;  // "nan" and "inf" parse, but are no point
      } catch (const std::exception&) {
        ok = false;
      }
    }
    if (!ok || static_cast<int>(values.size()) != dim)
      throw Error(ExitCode::kUsage, option + ": item " + std::to_string(index) + " '" + item +
                                        "' is not " + std::to_string(dim) + " comma-separated finite numbers");
    out.push_back(Eigen::Map<Eigen::VectorXd>(values.data(), dim));
    ++index;
  }
  if (out.empty()) throw Error(ExitCode::kUsage, option + ": no values given");
  return out;
}

int RunProject(const CameraOptions& o, const Context& ctx) {
  LoadPlugins(ctx);
  const StereoRig rig = LoadRigArg(o.rig);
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
      std::cout << ShortNumber(pixels[i][0].AsDouble()) << " " << ShortNumber(pixels[i][1].AsDouble())
                << (in_image[i].AsBool() ? "" : "  (outside the image)") << "\n";
    }
  }
  return 0;
}

int RunUnproject(const CameraOptions& o, const Context& ctx) {
  LoadPlugins(ctx);
  const StereoRig rig = LoadRigArg(o.rig);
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
      std::cout << ShortNumber(r[0].AsDouble()) << " " << ShortNumber(r[1].AsDouble()) << " 1\n";
  }
  return 0;
}

int RunUndistort(const CameraOptions& o, const Context& ctx) {
  LoadPlugins(ctx);
  const StereoRig rig = LoadRigArg(o.rig);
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
  const Image und = CachedUndistorter(cam).Apply(ImageFromMat(in));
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

}  // namespace

VGRASP_SUBCOMMAND("camera project", "Camera-frame points (mm) -> real pixels", SetupProject);
VGRASP_SUBCOMMAND("camera unproject", "Real pixels -> normalised rays (x/z, y/z, 1)", SetupUnproject);
VGRASP_SUBCOMMAND("camera undistort", "Remove lens distortion from an image", SetupUndistort);

}  // namespace vgrasp::cli
