// See head_eye_images.h.
#include "head_eye_images.h"

#include <cmath>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "chessboard_corners.h"
#include "image_mat.h"
#include "vgrasp/error.h"
#include "vgrasp/math/rotation.h"

namespace vgrasp::cli {
namespace {

namespace fs = std::filesystem;

std::map<int, std::string> FindImages(const std::string& dir) {
  return FindIndexedFiles(dir, R"((.*)image-(\d+)\.(png|jpg|pgm))");
}

std::string FindFile(const std::string& dir, const std::regex& re) {
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (std::regex_match(name, re)) return e.path().string();
  }
  return "";
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

double XmlNumber(const std::string& text, const std::string& tag, const std::string& file) {
  std::smatch m;
  if (!std::regex_search(text, m, std::regex("<" + tag + ">\\s*([-+0-9.eE]+)\\s*</" + tag + ">")))
    throw Error(ExitCode::kBadInput, "camera file has no <" + tag + ">", {file});
  return std::stod(m[1]);
}

}  // namespace

bool IsVispImageFolder(const std::string& dir) {
  return fs::is_directory(dir) && FindVispPoseFiles(dir, false).empty() && !FindVispPoseFiles(dir, true).empty() &&
         !FindImages(dir).empty();
}

HeadEyeDataset LoadVispImageFolder(const std::string& dir) {
  const std::string xml = FindFile(dir, std::regex(R"(.*camera\.xml)"));
  const std::string board = FindFile(dir, std::regex(R"(chessboard.*\.txt)"));
  if (xml.empty() || board.empty())
    throw Error(ExitCode::kBadInput, "an image folder needs *camera.xml (ViSP intrinsics) and chessboard-data.txt",
                {dir});
  const std::string cam_text = ReadAll(xml);
  const double px = XmlNumber(cam_text, "px", xml), py = XmlNumber(cam_text, "py", xml);
  const double u0 = XmlNumber(cam_text, "u0", xml), v0 = XmlNumber(cam_text, "v0", xml);
  const std::string board_text = ReadAll(board);
  std::smatch m;
  if (!std::regex_search(board_text, m, std::regex(R"((\d+)\s*x\s*(\d+))")))
    throw Error(ExitCode::kBadInput, "expected \"W x H\" inner corners", {board});
  // A board has 2..1000 inner corners a side; anything else (0 x 0, digits past an
  // int) is a bad file, not a crash.
  auto corners = [&](const std::string& digits) {
    const int n = digits.size() <= 4 ? std::stoi(digits) : -1;
    if (n < 2 || n > 1000)
      throw Error(ExitCode::kBadInput, "board inner corners must be 2..1000 a side, found \"" + digits + "\"", {board});
    return n;
  };
  const int width = corners(m[1]), height = corners(m[2]);
  if (!std::regex_search(board_text, m, std::regex(R"(square size:\s*([0-9.eE+-]+)\s*(mm|m))")))
    throw Error(ExitCode::kBadInput, "expected \"square size: S m\"", {board});
  const double square = std::strtod(m[1].str().c_str(), nullptr);
  if (!std::isfinite(square) || square <= 0)
    throw Error(ExitCode::kBadInput, "square size must be a positive number, found \"" + m[1].str() + "\"", {board});
  const double square_mm = square * (m[2] == "m" ? 1000.0 : 1.0);

  std::vector<cv::Point3d> object;
  for (int r = 0; r < height; ++r)
    for (int c = 0; c < width; ++c) object.emplace_back(c * square_mm, r * square_mm, 0.0);
  const cv::Matx33d K(px, 0, u0, 0, py, v0, 0, 0, 1);

  const auto detector = CreateChessboardDetector({width, height, 5, 50, 1e-3, "as_found"});
  HeadEyeDataset ds;
  ds.source = dir;
  ds.format = "visp-images";
  ds.source_units = "m";
  ds.setup = HeadEyeSetup::kEyeInHand;
  const auto robot = FindVispPoseFiles(dir, true);
  for (const auto& [index, image_file] : FindImages(dir)) {
    auto it = robot.find(index);
    if (it == robot.end()) continue;
    const cv::Mat image = cv::imread(image_file, cv::IMREAD_GRAYSCALE);
    if (image.empty()) throw Error(ExitCode::kBadInput, "cannot read image", {image_file});
    const Features found = detector->Detect(ImageFromMat(image), nullptr);
    if (found.grid.corners.empty())
      throw Error(ExitCode::kNotFound, "chessboard " + std::to_string(width) + "x" + std::to_string(height) +
                                           " not found", {image_file});
    std::vector<cv::Point2d> pts;
    for (const Eigen::Vector2d& p : found.grid.corners) pts.emplace_back(p.x(), p.y());
    cv::Vec3d rvec, tvec;
    cv::solvePnP(object, pts, K, cv::noArray(), rvec, tvec, false, cv::SOLVEPNP_ITERATIVE);
    HeadEyeSample s;
    s.T_base_head = ReadVispPoseVector(it->second);
    s.T_cam_pattern = MakeTransform(RotationFromAxisAngle(Eigen::Vector3d(rvec[0], rvec[1], rvec[2])),
                                    Eigen::Vector3d(tvec[0], tvec[1], tvec[2]));
    ds.samples.push_back(s);
  }
  return ds;
}

}  // namespace vgrasp::cli
