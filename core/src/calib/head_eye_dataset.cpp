// Head-eye dataset readers/writers (see head_eye_dataset.h, docs/formats.md).
#include "vgrasp/calib/head_eye_dataset.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "vgrasp/io/yaml.h"
#include "vgrasp/math/rotation.h"

namespace vgrasp {
namespace {

namespace fs = std::filesystem;

constexpr double kOrthonormalTol = 1e-3;
// A robot or camera pose further than this from its frame's origin is a unit or
// data error, checked AFTER the conversion to mm (1e306 m is finite in metres
// but infinite in mm).
constexpr double kMaxPlausibleTranslationMm = 1e7;  // 10 km

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ExitCode::kBadInput, "cannot read file", {path});
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// A matrix written as a list of rows, NaN/Inf allowed here (checked later with
// the sample named). Shape problems are configuration errors.
Eigen::MatrixXd RowsMatrix(const Value& v, const std::string& what) {
  if (!v.IsList() || (v.size() != 3 && v.size() != 4))
    v.Fail(what + ": expected a 4x4 or 3x4 matrix written as a list of rows", ExitCode::kConfig);
  Eigen::MatrixXd M(v.size(), 4);
  for (size_t r = 0; r < v.size(); ++r) {
    const Value& row = v[r];
    if (!row.IsList() || row.size() != 4)
      row.Fail(what + ": row " + std::to_string(r) + " must hold 4 numbers", ExitCode::kConfig);
    for (size_t c = 0; c < 4; ++c) M(r, c) = row[c].AsDoubleAllowNonFinite();
  }
  return M;
}

// A flat list of rows*cols numbers (OpenCV FileStorage `data`).
Eigen::MatrixXd FlatMatrix(const Value& data, int rows, int cols, const std::string& what) {
  if (!data.IsList() || static_cast<int>(data.size()) != rows * cols)
    data.Fail(what + ": expected " + std::to_string(rows * cols) + " numbers", ExitCode::kConfig);
  Eigen::MatrixXd M(rows, cols);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) M(r, c) = data[r * cols + c].AsDoubleAllowNonFinite();
  return M;
}

double ScaleToMm(const std::string& units, const Value* node, const std::string& source) {
  if (units == "mm") return 1.0;
  if (units == "m") return 1000.0;
  ErrorContext where = node ? node->where() : ErrorContext{source};
  where.key = "units";
  throw Error(ExitCode::kConfig, "unknown units \"" + units + "\" (expected mm or m)", where);
}

HeadEyeDataset ReadVgrasp(const std::string& path) {
  return HeadEyeDatasetFromValue(LoadYamlFile(path), path);
}

// --- ViSP: folder of vpPoseVector YAML files -------------------------------
Transform FromPoseVector(const Value& doc, const std::string& file, int sample, const std::string& what,
                         ProblemList* problems) {
  const Value& data = doc.At("data");
  std::vector<double> p;
  if (data.IsList()) {
    for (const Value& item : data.items()) {
      if (item.IsList()) {
        for (const Value& x : item.items()) p.push_back(x.AsDoubleAllowNonFinite());
      } else {
        p.push_back(item.AsDoubleAllowNonFinite());
      }
    }
  }
  if (p.size() != 6) data.Fail("expected a pose vector of 6 numbers [tx ty tz θux θuy θuz]", ExitCode::kConfig);
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  bool finite = true;
  for (double x : p) finite = finite && std::isfinite(x);
  if (!finite) {
    problems->Add(what + " holds NaN or Inf", {file, -1, -1, what, sample});
    return Transform::Identity();
  }
  M.block<3, 3>(0, 0) = RotationFromAxisAngle(Eigen::Vector3d(p[3], p[4], p[5]));
  M.block<3, 1>(0, 3) = Eigen::Vector3d(p[0], p[1], p[2]);
  return CheckedTransform(M, what, sample, {file}, 1000.0, problems);
}

HeadEyeDataset ReadVisp(const std::string& dir) {
  // pose_fPe_3.yaml / franka_pose_rPe_3.yaml (robot) and pose_cPo_3.yaml (camera).
  const std::map<int, std::string> robot = FindVispPoseFiles(dir, true);
  const std::map<int, std::string> cam = FindVispPoseFiles(dir, false);
  if (robot.empty() || cam.empty())
    throw Error(ExitCode::kBadInput,
                "a ViSP data folder needs pose_fPe_N.yaml (or *rPe_N.yaml) and pose_cPo_N.yaml files; found " +
                    std::to_string(robot.size()) + " robot and " + std::to_string(cam.size()) + " camera poses",
                {dir});
  HeadEyeDataset ds;
  ds.source = dir;
  ds.format = "visp";
  ds.source_units = "m";
  ds.setup = HeadEyeSetup::kEyeInHand;
  ProblemList problems;
  for (const auto& [index, robot_file] : robot) {
    auto it = cam.find(index);
    if (it == cam.end()) {
      problems.Add("robot pose " + std::to_string(index) + " has no matching cPo file", {robot_file});
      continue;
    }
    const int sample = static_cast<int>(ds.samples.size());
    HeadEyeSample s;
    s.T_base_head = FromPoseVector(LoadYamlFile(robot_file), robot_file, sample, "T_base_head", &problems);
    s.T_cam_pattern = FromPoseVector(LoadYamlFile(it->second), it->second, sample, "T_cam_pattern", &problems);
    ds.samples.push_back(s);
  }
  problems.ThrowIfAny(ExitCode::kBadInput);
  return ds;
}

// --- MoveIt Calibration: JSON [[T_world_eef, T_cam_marker], ...] -------------
HeadEyeDataset ReadMoveIt(const std::string& path) {
  const Value doc = ParseJson(ReadText(path), path);
  if (!doc.IsList()) doc.Fail("expected a JSON list of [T_world_eef, T_cam_marker] pairs", ExitCode::kConfig);
  HeadEyeDataset ds;
  ds.source = path;
  ds.format = "moveit";
  ds.source_units = "m";
  ds.setup = HeadEyeSetup::kEyeToHand;
  ProblemList problems;
  for (size_t i = 0; i < doc.size(); ++i) {
    const Value& pair = doc[i];
    if (!pair.IsList() || pair.size() != 2)
      pair.Fail("sample " + std::to_string(i) + ": expected a pair of 4x4 matrices", ExitCode::kConfig);
    const int sample = static_cast<int>(i);
    HeadEyeSample s;
    s.T_base_head = CheckedTransform(RowsMatrix(pair[0], "T_base_head"), "T_base_head", sample, {path}, 1000.0,
                                     &problems);
    s.T_cam_pattern = CheckedTransform(RowsMatrix(pair[1], "T_cam_pattern"), "T_cam_pattern", sample, {path},
                                       1000.0, &problems);
    ds.samples.push_back(s);
  }
  problems.ThrowIfAny(ExitCode::kBadInput);
  return ds;
}

// --- camodocal: OpenCV FileStorage YAML ---------------------------------------
HeadEyeDataset ReadCamodocal(const std::string& path) {
  std::string text = ReadText(path);
  // yaml-cpp does not know OpenCV's "%YAML:1.0" directive; drop that line.
  if (text.rfind("%YAML", 0) == 0) {
    const size_t nl = text.find('\n');
    text = nl == std::string::npos ? std::string() : text.substr(nl + 1);
  }
  const Value doc = ParseYaml(text, path);
  if (!doc.IsMap() || !doc.Has("frameCount"))
    throw Error(ExitCode::kConfig, "expected an OpenCV FileStorage file with frameCount, T1_i and T2_i", {path});
  const int64_t n = doc.At("frameCount").AsInt();
  HeadEyeDataset ds;
  ds.source = path;
  ds.format = "camodocal";
  ds.source_units = "m";
  ds.setup = HeadEyeSetup::kEyeToHand;
  ProblemList problems;
  auto read = [&](const std::string& key, const std::string& what, int sample) {
    const Value& m = doc.At(key);
    const int rows = static_cast<int>(m.At("rows").AsInt());
    const int cols = static_cast<int>(m.At("cols").AsInt());
    if ((rows != 4 && rows != 3) || cols != 4) m.Fail(key + ": expected a 4x4 matrix", ExitCode::kConfig);
    return CheckedTransform(FlatMatrix(m.At("data"), rows, cols, key), what, sample, m.where(), 1000.0, &problems);
  };
  for (int64_t i = 0; i < n; ++i) {
    const int sample = static_cast<int>(i);
    HeadEyeSample s;
    s.T_base_head = read("T1_" + std::to_string(i), "T_base_head", sample);
    s.T_cam_pattern = read("T2_" + std::to_string(i), "T_cam_pattern", sample);
    ds.samples.push_back(s);
  }
  problems.ThrowIfAny(ExitCode::kBadInput);
  return ds;
}

HeadEyeFormat DetectFormat(const std::string& path) {
  if (fs::is_directory(path)) return HeadEyeFormat::kVisp;
  if (Lower(fs::path(path).extension().string()) == ".json") return HeadEyeFormat::kMoveIt;
  std::ifstream in(path);
  std::string first;
  std::getline(in, first);
  if (first.rfind("%YAML", 0) == 0) return HeadEyeFormat::kCamodocal;
  return HeadEyeFormat::kVgrasp;
}

}  // namespace

std::map<int, std::string> FindIndexedFiles(const std::string& dir, const std::string& pattern) {
  const std::regex re(pattern);
  std::map<int, std::string> out;
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    std::smatch m;
    if (!std::regex_match(name, m, re)) continue;
    const std::string digits = m[2];
    // Nine digits always fit an int; more is not a sample index anybody meant.
    if (digits.size() > 9)
      throw Error(ExitCode::kBadInput, "file index " + digits + " out of range (at most 9 digits)",
                  {e.path().string()});
    out[std::stoi(digits)] = e.path().string();
  }
  return out;
}

std::map<int, std::string> FindVispPoseFiles(const std::string& dir, bool robot) {
  return FindIndexedFiles(dir, robot ? R"((.*)[fr]Pe_(\d+)\.yaml)" : R"((.*)cPo_(\d+)\.yaml)");
}

Transform ReadVispPoseVector(const std::string& file) {
  ProblemList problems;
  const Transform T = FromPoseVector(LoadYamlFile(file), file, -1, "pose", &problems);
  problems.ThrowIfAny(ExitCode::kBadInput);
  return T;
}

std::string HeadEyeSetupName(HeadEyeSetup s) {
  return s == HeadEyeSetup::kEyeInHand ? "eye-in-hand" : "eye-to-hand";
}

HeadEyeSetup ParseHeadEyeSetup(const std::string& name) {
  if (name == "eye-in-hand") return HeadEyeSetup::kEyeInHand;
  if (name == "eye-to-hand") return HeadEyeSetup::kEyeToHand;
  throw Error(ExitCode::kUsage, "unknown setup \"" + name + "\" (expected eye-in-hand or eye-to-hand)");
}

HeadEyeFormat ParseHeadEyeFormat(const std::string& name) {
  if (name == "auto") return HeadEyeFormat::kAuto;
  if (name == "vgrasp") return HeadEyeFormat::kVgrasp;
  if (name == "visp") return HeadEyeFormat::kVisp;
  if (name == "moveit") return HeadEyeFormat::kMoveIt;
  if (name == "camodocal") return HeadEyeFormat::kCamodocal;
  throw Error(ExitCode::kUsage,
              "unknown format \"" + name + "\" (expected auto, vgrasp, visp, moveit or camodocal)");
}

std::string HeadEyeFormatName(HeadEyeFormat f) {
  switch (f) {
    case HeadEyeFormat::kAuto: return "auto";
    case HeadEyeFormat::kVgrasp: return "vgrasp";
    case HeadEyeFormat::kVisp: return "visp";
    case HeadEyeFormat::kMoveIt: return "moveit";
    case HeadEyeFormat::kCamodocal: return "camodocal";
  }
  return "?";
}

Transform CheckedTransform(const Eigen::MatrixXd& M, const std::string& what, int sample,
                           const ErrorContext& where, double scale_to_mm, ProblemList* problems) {
  ErrorContext ctx = where;
  ctx.sample = sample;
  if (sample >= 0 && (ctx.key.empty() || ctx.key.find(what) == std::string::npos))
    ctx.key = "samples[" + std::to_string(sample) + "]." + what;
  if (!M.allFinite()) {
    problems->Add(what + " holds NaN or Inf", ctx);
    return Transform::Identity();
  }
  if (M.rows() == 4 && (M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9) {
    problems->Add(what + ": bottom row must be [0, 0, 0, 1]", ctx);
    return Transform::Identity();
  }
  const Eigen::Matrix3d R = M.block<3, 3>(0, 0);
  const double err = OrthonormalityError(R);
  if (!(err <= kOrthonormalTol)) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "%s: rotation is not orthonormal (max |R^T R - I| or |det R - 1| = %.3g, tolerance %.0e)",
                  what.c_str(), err, kOrthonormalTol);
    problems->Add(buf, ctx);
    return Transform::Identity();
  }
  const Eigen::Vector3d t_mm = M.block<3, 1>(0, 3) * scale_to_mm;
  if (!t_mm.allFinite() || t_mm.cwiseAbs().maxCoeff() > kMaxPlausibleTranslationMm) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "%s: translation of %.3g mm (after conversion to mm) is not plausible (limit %.0e mm)",
                  what.c_str(), t_mm.cwiseAbs().maxCoeff(), kMaxPlausibleTranslationMm);
    problems->Add(buf, ctx);
    return Transform::Identity();
  }
  return MakeTransform(Orthonormalize(R), t_mm);
}

// samples[i].<key> (cov_cam_pattern, cov_base_head): 6 rows of 6 numbers,
// symmetric, positive definite (or semidefinite, semidefinite_ok); the
// translation rows/columns are in the dataset's length unit.
static std::optional<Eigen::Matrix<double, 6, 6>> CheckedCovariance(const Value& v, const std::string& key, bool semidefinite_ok, int sample, double scale_to_mm,
                                                             ProblemList* problems) {
  ErrorContext ctx = v.where();
  ctx.sample = sample;
  ctx.key = "samples[" + std::to_string(sample) + "]." + key;
  if (!v.IsList() || v.size() != 6) {
    problems->Add(key + ": expected a 6x6 matrix written as a list of 6 rows", ctx);
    return std::nullopt;
  }
  Eigen::Matrix<double, 6, 6> C;
  for (int r = 0; r < 6; ++r) {
    const Value& row = v[r];
    if (!row.IsList() || row.size() != 6) {
      problems->Add(key + ": row " + std::to_string(r) + " must hold 6 numbers", ctx);
      return std::nullopt;
    }
    for (int c = 0; c < 6; ++c) C(r, c) = row[c].AsDoubleAllowNonFinite();
  }
  if (!C.allFinite()) {
    problems->Add(key + " holds NaN or Inf", ctx);
    return std::nullopt;
  }
  const double asym = (C - C.transpose()).cwiseAbs().maxCoeff();
  if (asym > 1e-6 * C.cwiseAbs().maxCoeff()) {
    problems->Add(key + " is not symmetric (max |C - C^T| = " + std::to_string(asym) + ")", ctx);
    return std::nullopt;
  }
  C = 0.5 * (C + C.transpose()).eval();
  C.block<3, 3>(0, 3) *= scale_to_mm;
  C.block<3, 3>(3, 0) *= scale_to_mm;
  C.block<3, 3>(3, 3) *= scale_to_mm * scale_to_mm;
  // The camera's covariance must be positive definite (it is what weighs the
  // sample); the robot's may be singular (a 2-joint neck moves the head in
  // 2 of 6 directions), only not negative.
  if (semidefinite_ok) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(C);
    if (eig.eigenvalues().minCoeff() < -1e-9 * std::max(eig.eigenvalues().maxCoeff(), 1e-300)) {
      problems->Add(key + " is not positive semidefinite", ctx);
      return std::nullopt;
    }
  } else if (C.llt().info() != Eigen::Success || !(C.diagonal().minCoeff() > 0)) {
    problems->Add(key + " is not positive definite", ctx);
    return std::nullopt;
  }
  return C;
}

HeadEyeDataset HeadEyeDatasetFromValue(const Value& doc, const std::string& source) {
  if (!doc.IsMap()) throw Error(ExitCode::kConfig, "expected a map with `units` and `samples`", {source});
  HeadEyeDataset ds;
  ds.source = source;
  ds.format = "vgrasp";
  const Value* units = doc.Find("units");
  if (!units) {
    throw Error(ExitCode::kConfig, "missing `units` (write `units: mm` or `units: m` at the top)",
                {source, -1, -1, "units"});
  }
  const double scale = ScaleToMm(units->AsString(), units, source);
  ds.source_units = units->AsString();
  if (const Value* setup = doc.Find("setup")) {
    try {
      ds.setup = ParseHeadEyeSetup(setup->AsString());
    } catch (const Error& e) {
      setup->Fail(e.problems().front().message, ExitCode::kConfig);
    }
  }
  const Value* samples = doc.Find("samples");
  if (!samples || !samples->IsList())
    throw Error(ExitCode::kConfig, "missing `samples` (a list of {T_base_head, T_cam_pattern})",
                {source, -1, -1, "samples"});
  ProblemList problems;
  for (size_t i = 0; i < samples->size(); ++i) {
    const Value& s = (*samples)[i];
    const int sample = static_cast<int>(i);
    if (!s.IsMap() || !s.Has("T_base_head") || !s.Has("T_cam_pattern")) {
      ErrorContext where = s.where();
      where.sample = sample;
      throw Error(ExitCode::kConfig, "each sample needs T_base_head and T_cam_pattern", where);
    }
    HeadEyeSample out;
    const Value& a = s.At("T_base_head");
    const Value& b = s.At("T_cam_pattern");
    out.T_base_head = CheckedTransform(RowsMatrix(a, "T_base_head"), "T_base_head", sample, a.where(), scale, &problems);
    out.T_cam_pattern =
        CheckedTransform(RowsMatrix(b, "T_cam_pattern"), "T_cam_pattern", sample, b.where(), scale, &problems);
    if (const Value* c = s.Find("cov_cam_pattern"))
      out.cov_cam_pattern = CheckedCovariance(*c, "cov_cam_pattern", false, sample, scale, &problems);
    if (const Value* c = s.Find("cov_base_head"))
      out.cov_base_head = CheckedCovariance(*c, "cov_base_head", true, sample, scale, &problems);
    ds.samples.push_back(out);
  }
  problems.ThrowIfAny(ExitCode::kBadInput);
  return ds;
}

HeadEyeDataset LoadHeadEyeDataset(const std::string& path, HeadEyeFormat format) {
  if (!fs::exists(path)) throw Error(ExitCode::kBadInput, "no such file or folder", {path});
  if (format == HeadEyeFormat::kAuto) format = DetectFormat(path);
  switch (format) {
    case HeadEyeFormat::kVisp: return ReadVisp(path);
    case HeadEyeFormat::kMoveIt: return ReadMoveIt(path);
    case HeadEyeFormat::kCamodocal: return ReadCamodocal(path);
    case HeadEyeFormat::kVgrasp:
    case HeadEyeFormat::kAuto: break;
  }
  return ReadVgrasp(path);
}

Value HeadEyeDatasetToValue(const HeadEyeDataset& ds) {
  Value doc = Value::Map();
  doc.Set("units", "mm");
  doc.Set("setup", HeadEyeSetupName(ds.setup));
  Value list = Value::List();
  for (const HeadEyeSample& s : ds.samples) {
    Value item = Value::Map();
    item.Set("T_base_head", TransformToValue(s.T_base_head));
    item.Set("T_cam_pattern", TransformToValue(s.T_cam_pattern));
    if (s.cov_base_head) item.Set("cov_base_head", MatrixToValue(*s.cov_base_head));
    if (s.cov_cam_pattern) item.Set("cov_cam_pattern", MatrixToValue(*s.cov_cam_pattern));
    list.Append(item);
  }
  doc.Set("samples", list);
  return doc;
}

std::string HeadEyeDatasetToYaml(const HeadEyeDataset& ds) {
  std::string header = "# vgrasp head-eye dataset (docs/formats.md)";
  if (!ds.source.empty()) header += "; converted from " + ds.format + ": " + ds.source;
  header += "\n# T_base_head: robot pose of the moving part in the base; T_cam_pattern: vision.\n";
  bool cam = false, robot = false;
  for (const HeadEyeSample& s : ds.samples) {
    cam = cam || s.cov_cam_pattern.has_value();
    robot = robot || s.cov_base_head.has_value();
  }
  if (robot)
    header += "# cov_base_head: covariance of T_base_head, [dtheta (rad, head axes); dt (mm, base axes)].\n";
  if (cam)
    header += "# cov_cam_pattern: covariance of T_cam_pattern, [dtheta (rad, pattern axes); dt (mm, camera axes)].\n";
  return header + ToYaml(HeadEyeDatasetToValue(ds));
}

void SaveHeadEyeDataset(const std::string& path, const HeadEyeDataset& ds, bool overwrite) {
  SaveTextFile(path, HeadEyeDatasetToYaml(ds), overwrite);
}

std::vector<HeadEyeSample> EyeInHandForm(const std::vector<HeadEyeSample>& samples, HeadEyeSetup setup) {
  if (setup == HeadEyeSetup::kEyeInHand) return samples;
  std::vector<HeadEyeSample> out = samples;
  for (auto& s : out) {
    // A' = A⁻¹. With R_true = R·Exp(δθ), t_true = t + δt: δθ' = −R·δθ and
    // δt' = −Rᵀ·δt − [Rᵀt]×·δθ, to first order.
    if (s.cov_base_head) {
      const Eigen::Matrix3d R = s.T_base_head.rotation();
      const Eigen::Vector3d t = s.T_base_head.translation();
      Eigen::Matrix<double, 6, 6> M = Eigen::Matrix<double, 6, 6>::Zero();
      M.block<3, 3>(0, 0) = -R;
      M.block<3, 3>(3, 0) = -Skew(R.transpose() * t);
      M.block<3, 3>(3, 3) = -R.transpose();
      s.cov_base_head = (M * *s.cov_base_head * M.transpose()).eval();
    }
    s.T_base_head = s.T_base_head.inverse();
  }
  return out;
}

}  // namespace vgrasp
