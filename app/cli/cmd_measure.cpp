// vgrasp measure rectangle | marks: the perception pipeline on image files.
//
//   vgrasp measure rectangle --rig FILE --left L.png [--right R.png] --size WxH
//       [--color red] [--estimator NAME] [--pick unique|largest] [--json]
//   vgrasp measure rectangle --rig FILE --corners "u,v;u,v;u,v;u,v" [--right-corners ...] --size WxH
//   vgrasp measure rectangle --rig FILE --pairs LIST --size WxH     (one JSON line per pair + summary)
//   vgrasp measure marks --image I [--color green] [--json]
//
// Exit codes (docs/cli.md): 0 measured; 5 (not found) no mark, or more than one
// with --pick unique; 4 (bad input) unreadable/missing image, image size not the
// rig's, left and right identical; 2 (usage) malformed --size/--corners;
// 8 (degenerate) the estimator could not produce a pose. Messages name the file.
#include <opencv2/imgcodecs.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "subcommand.h"
#include "vgrasp/camera/rig_file.h"
#include "vgrasp/io/yaml.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/perception/feature_detector.h"
#include "vgrasp/perception/pose_estimator.h"
#include "vgrasp/plugin/registry.h"

namespace vgrasp::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct RectOptions {
  std::string rig = kDefaultRig;
  std::string left, right, size = "100x100", color = "red", estimator, pick = "unique";
  std::string corners, right_corners, pairs;
};

struct MarksOptions {
  std::string image, color = "green";
  double min_area_px = 30;
};

double Us(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}

void ParseSize(const std::string& s, double* w, double* h) {
  const size_t x = s.find_first_of("xX");
  bool ok = x != std::string::npos;
  if (ok) {
    try {
      size_t n1 = 0, n2 = 0;
      *w = std::stod(s.substr(0, x), &n1);
      *h = std::stod(s.substr(x + 1), &n2);
      ok = n1 == x && n2 == s.size() - x - 1 && *w > 0 && *h > 0;
    } catch (const std::exception&) {
      ok = false;
    }
  }
  if (!ok) throw Error(ExitCode::kUsage, "--size must be WIDTHxHEIGHT in mm, e.g. 100x100 (got '" + s + "')");
}

Quad ParseCorners(const std::string& s, const std::string& option, const CameraModel& cam) {
  std::vector<Eigen::Vector2d> pts;
  std::stringstream ss(s);
  std::string item;
  bool ok = true;
  while (std::getline(ss, item, ';')) {
    const size_t c = item.find(',');
    if (c == std::string::npos) {
      ok = false;
      break;
    }
    try {
      size_t n1 = 0, n2 = 0;
      const std::string a = item.substr(0, c), b = item.substr(c + 1);
      const double u = std::stod(a, &n1), v = std::stod(b, &n2);
      if (n1 != a.size() && a.find_first_not_of(' ', n1) != std::string::npos) ok = false;
      if (n2 != b.size() && b.find_first_not_of(' ', n2) != std::string::npos) ok = false;
      pts.emplace_back(u, v);
    } catch (const std::exception&) {
      ok = false;
    }
  }
  if (!ok || pts.size() != 4)
    throw Error(ExitCode::kUsage, option + " must be four corners \"u,v;u,v;u,v;u,v\" in pixels (got '" + s + "')");
  Quad q;
  for (int i = 0; i < 4; ++i) {
    q.corners[i] = pts[i];
    q.ideal_corners[i] = cam.UndistortPixel(pts[i]);
  }
  return q;
}

cv::Mat ReadImage(const std::string& path, const CameraModel* cam, const std::string& which) {
  if (!fs::exists(path)) throw Error(ExitCode::kBadInput, which + " image does not exist", {.file = path});
  cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
  if (img.empty()) throw Error(ExitCode::kBadInput, which + " image cannot be read (not an image?)", {.file = path});
  if (cam && (img.cols != cam->width() || img.rows != cam->height())) {
    std::ostringstream os;
    os << which << " image is " << img.cols << "x" << img.rows << " but the rig's " << which << " camera is "
       << cam->width() << "x" << cam->height();
    throw Error(ExitCode::kBadInput, os.str(), {.file = path});
  }
  return img;
}

Image Wrap(const cv::Mat& m) {
  Image img(m.cols, m.rows, 3);
  cv::Mat dst(m.rows, m.cols, CV_8UC3, img.data());
  m.copyTo(dst);
  return img;
}

Value CornersValue(const std::array<Eigen::Vector2d, 4>& c) {
  Value l = Value::List();
  for (const auto& p : c) l.Append(Value::List({Value(p.x()), Value(p.y())}));
  return l;
}

// One measurement: the result as a Value, or an Error thrown.
struct Measurement {
  Value out = Value::Map();
  double detect_us = 0, estimate_us = 0;
};

class RectangleMeasurer {
 public:
  RectangleMeasurer(const RectOptions& o, const StereoRig& rig, double w, double h, bool stereo)
      : o_(o), rig_(rig), w_(w), h_(h), stereo_(stereo) {
    Value dp = Value::Map();
    dp.Set("color", o.color);
    detector_ = Registry::Default().Create<FeatureDetector>("rect_vertices", dp);
    const std::string name = !o.estimator.empty() ? o.estimator : (stereo ? "shape_constraint_stereo" : "shape_constraint");
    estimator_name_ = name;
    estimator_ = Registry::Default().Create<PoseEstimator>(name);
  }

  Quad Detect(const Image& img, const CameraModel& cam, const std::string& file) const {
    const Features f = detector_->Detect(img, &cam);
    if (f.quads.empty())
      throw Error(ExitCode::kNotFound, "no " + o_.color + " rectangle mark found: " + f.message, {.file = file});
    if (f.quads.size() > 1 && o_.pick == "unique") {
      throw Error(ExitCode::kNotFound,
                  std::to_string(f.quads.size()) + " " + o_.color +
                      " rectangle marks found, expected one (--pick largest takes the largest)",
                  {.file = file});
    }
    return f.quads[0];
  }

  Measurement Measure(const std::string& left_file, const std::string& right_file) const {
    Measurement m;
    RectangleObservation obs;
    obs.width_mm = w_;
    obs.height_mm = h_;
    obs.left = &rig_.left();
    obs.T_right_left = rig_.T_right_left();
    if (stereo_) obs.right = &rig_.right();
    const auto t0 = Clock::now();
    if (!o_.corners.empty()) {
      obs.left_quad = ParseCorners(o_.corners, "--corners", rig_.left());
      if (stereo_) obs.right_quad = ParseCorners(o_.right_corners, "--right-corners", rig_.right());
    } else {
      const cv::Mat L = ReadImage(left_file, &rig_.left(), "left");
      cv::Mat R;
      if (stereo_) {
        R = ReadImage(right_file, &rig_.right(), "right");
        std::error_code ec;
        if (fs::equivalent(left_file, right_file, ec) ||
            (L.size() == R.size() && cv::norm(L, R, cv::NORM_INF) == 0)) {
          throw Error(ExitCode::kBadInput, "left and right images are identical (" + left_file + ", " + right_file + ")",
                      {.file = right_file});
        }
      }
      const Image Li = Wrap(L), Ri = stereo_ ? Wrap(R) : Image();  // not timed: a copy
      const auto td = Clock::now();
      obs.left_quad = Detect(Li, rig_.left(), left_file);
      if (stereo_) obs.right_quad = Detect(Ri, rig_.right(), right_file);
      m.detect_us = Us(td, Clock::now());
    }
    const auto te = Clock::now();
    const PoseEstimate e = estimator_->Estimate(obs);
    m.estimate_us = Us(te, Clock::now());
    (void)t0;
    if (!e.ok) {
      throw Error(ExitCode::kDegenerate, "estimator " + estimator_name_ + " gave no pose: " + e.message,
                  {.file = left_file});
    }
    Value& out = m.out;
    out.Set("T_left_rect", TransformToValue(e.T_cam_rect));
    out.Set("estimator", estimator_name_);
    out.Set("size_mm", Value::List({Value(w_), Value(h_)}));
    Value corners = Value::Map();
    if (e.left_corners) corners.Set("left", CornersValue(*e.left_corners));
    if (e.right_corners) corners.Set("right", CornersValue(*e.right_corners));
    out.Set("corners", corners);
    Value res = Value::List();
    for (double r : e.residuals_px) res.Append(Value(r));
    out.Set("residuals_px", res);
    out.Set("rms_px", e.rms_px);
    Value flags = Value::List();
    for (const auto& f : e.flags) flags.Append(Value(f));
    out.Set("flags", flags);
    Value sd = Value::List();
    for (int i = 0; i < 6; ++i) sd.Append(Value(std::sqrt(std::max(0.0, e.covariance(i, i)))));
    out.Set("stddev_v_mm_w_rad", sd);
    if (e.alternative) out.Set("alternative_T_left_rect", TransformToValue(*e.alternative));
    out.Set("detect_us", m.detect_us);
    out.Set("estimate_us", m.estimate_us);
    return m;
  }

 private:
  const RectOptions& o_;
  const StereoRig& rig_;
  double w_, h_;
  bool stereo_;
  std::unique_ptr<FeatureDetector> detector_;
  std::unique_ptr<PoseEstimator> estimator_;
  std::string estimator_name_;
};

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

std::vector<std::pair<std::string, std::string>> ReadPairs(const std::string& list) {
  std::ifstream in(list);
  if (!in) throw Error(ExitCode::kBadInput, "cannot read the pairs list", {.file = list});
  const fs::path base = fs::path(list).parent_path();
  std::vector<std::pair<std::string, std::string>> pairs;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line = line.substr(0, hash);
    std::istringstream ls(line);
    std::string a, b, extra;
    if (!(ls >> a)) continue;  // blank/comment
    if (!(ls >> b) || (ls >> extra))
      throw Error(ExitCode::kBadInput, "each line must be \"left.png right.png\"", {.file = list, .line = n});
    auto resolve = [&](const std::string& p) { return fs::path(p).is_absolute() ? p : (base / p).string(); };
    pairs.emplace_back(resolve(a), resolve(b));
  }
  if (pairs.empty()) throw Error(ExitCode::kBadInput, "the pairs list has no pairs", {.file = list});
  return pairs;
}

int RunRectangle(const RectOptions& o, const Context& ctx) {
  double w = 0, h = 0;
  ParseSize(o.size, &w, &h);
  const bool have_images = !o.left.empty() || !o.pairs.empty();
  if (o.corners.empty() && !have_images)
    throw Error(ExitCode::kUsage, "give --left (and --right), --pairs LIST, or --corners");
  if (!o.corners.empty() && (!o.left.empty() || !o.pairs.empty()))
    throw Error(ExitCode::kUsage, "--corners replaces detection: do not combine it with --left/--right/--pairs");
  if (!o.right_corners.empty() && o.corners.empty())
    throw Error(ExitCode::kUsage, "--right-corners needs --corners");
  LoadPlugins(ctx);
  const StereoRig rig = LoadStereoRig(o.rig);
  const bool stereo = !o.pairs.empty() || !o.right.empty() || !o.right_corners.empty();
  RectangleMeasurer measurer(o, rig, w, h, stereo);

  if (o.pairs.empty()) {
    const Measurement m = measurer.Measure(o.left, o.right);
    if (ctx.json) PrintJson(m.out);
    else PrintText(m.out);
    return 0;
  }
  // Batch: one JSON line per pair, then a summary; exit code of the first failure.
  const auto pairs = ReadPairs(o.pairs);
  int exit_code = 0, found = 0;
  double sum_detect = 0, sum_estimate = 0;
  const auto t0 = Clock::now();
  for (size_t i = 0; i < pairs.size(); ++i) {
    Value line = Value::Map();
    line.Set("pair", static_cast<int64_t>(i));
    line.Set("left", pairs[i].first);
    line.Set("right", pairs[i].second);
    try {
      const Measurement m = measurer.Measure(pairs[i].first, pairs[i].second);
      for (const auto& [k, v] : m.out.entries()) line.Set(k, v);
      sum_detect += m.detect_us;
      sum_estimate += m.estimate_us;
      ++found;
    } catch (const Error& e) {
      line.Set("error", std::string(e.what()));
      line.Set("exit_code", static_cast<int64_t>(e.exit_code()));
      if (exit_code == 0) exit_code = e.exit_code();
    }
    PrintJson(line);
  }
  const double total_s = Us(t0, Clock::now()) * 1e-6;
  Value s = Value::Map();
  s.Set("pairs", static_cast<int64_t>(pairs.size()));
  s.Set("found", static_cast<int64_t>(found));
  s.Set("failed", static_cast<int64_t>(pairs.size() - found));
  s.Set("mean_detect_us", found ? sum_detect / found : 0.0);
  s.Set("mean_estimate_us", found ? sum_estimate / found : 0.0);
  s.Set("pairs_per_s", total_s > 0 ? pairs.size() / total_s : 0.0);
  Value summary = Value::Map();
  summary.Set("summary", s);
  PrintJson(summary);
  return exit_code;
}

int RunMarks(const MarksOptions& o, const Context& ctx) {
  LoadPlugins(ctx);
  const cv::Mat img = ReadImage(o.image, nullptr, "input");
  Value p = Value::Map();
  p.Set("color", o.color);
  p.Set("min_area_px", o.min_area_px);
  auto det = Registry::Default().Create<FeatureDetector>("color_marks", p);
  const auto t0 = Clock::now();
  const Features f = det->Detect(Wrap(img), nullptr);
  const double us = Us(t0, Clock::now());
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

Action SetupRectangle(CLI::App& app, Context& ctx) {
  auto o = std::make_shared<RectOptions>();
  app.add_option("--rig", o->rig, "Rig file or embedded rig name (default chapter2007)");
  app.add_option("--left", o->left, "Left image");
  app.add_option("--right", o->right, "Right image (stereo estimators)");
  app.add_option("--size", o->size, "Rectangle size WIDTHxHEIGHT in mm (default 100x100)");
  app.add_option("--color", o->color, "Mark colour")->check(CLI::IsMember({"red", "green", "blue"}));
  app.add_option("--estimator", o->estimator,
                 "pose_estimator (default shape_constraint_stereo with --right, else shape_constraint)");
  app.add_option("--pick", o->pick, "With several marks: unique (fail) or largest")
      ->check(CLI::IsMember({"unique", "largest"}));
  app.add_option("--corners", o->corners, "Left corners \"u,v;u,v;u,v;u,v\" (px), skipping detection");
  app.add_option("--right-corners", o->right_corners, "Right corners, same format");
  app.add_option("--pairs", o->pairs, "Text file, one \"left.png right.png\" per line: batch mode (JSON lines)");
  AddJsonFlag(app, ctx);
  return [o, &ctx] { return RunRectangle(*o, ctx); };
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

VGRASP_SUBCOMMAND("measure rectangle", "Pose of a rectangle mark (T_left_rect) from one or two images", SetupRectangle);
VGRASP_SUBCOMMAND("measure marks", "Colour blob features (u, v, area, angle) of an image", SetupMarks);

}  // namespace vgrasp::cli
