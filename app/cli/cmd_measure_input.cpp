#include "cmd_measure_input.h"

#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "vgrasp/error.h"

namespace vgrasp::cli {

namespace fs = std::filesystem;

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

void CheckNotIdentical(const cv::Mat& L, const cv::Mat& R, const std::string& left_file,
                       const std::string& right_file) {
  std::error_code ec;
  if (fs::equivalent(left_file, right_file, ec) || (L.size() == R.size() && cv::norm(L, R, cv::NORM_INF) == 0)) {
    throw Error(ExitCode::kBadInput, "left and right images are identical (" + left_file + ", " + right_file + ")",
                {.file = right_file});
  }
}

Image WrapImage(const cv::Mat& m) {
  Image img(m.cols, m.rows, 3);
  cv::Mat dst(m.rows, m.cols, CV_8UC3, img.data());
  m.copyTo(dst);
  return img;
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

Value CornersValue(const std::array<Eigen::Vector2d, 4>& c) {
  Value l = Value::List();
  for (const auto& p : c) l.Append(Value::List({Value(p.x()), Value(p.y())}));
  return l;
}

}  // namespace vgrasp::cli
