#include "vgrasp/camera/camera_io.h"

#include <Eigen/Dense>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "vgrasp/camera/rig_file.h"
#include "vgrasp/io/yaml.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/plugin/registry.h"

namespace vgrasp {

const char* CameraFileFormatName(CameraFileFormat f) {
  switch (f) {
    case CameraFileFormat::kAuto: return "auto";
    case CameraFileFormat::kVgrasp: return "vgrasp";
    case CameraFileFormat::kOpenCv: return "opencv";
    case CameraFileFormat::kRos: return "ros";
    case CameraFileFormat::kKalibr: return "kalibr";
  }
  return "?";
}

CameraFileFormat ParseCameraFileFormat(const std::string& name) {
  for (auto f : {CameraFileFormat::kAuto, CameraFileFormat::kVgrasp, CameraFileFormat::kOpenCv,
                 CameraFileFormat::kRos, CameraFileFormat::kKalibr})
    if (name == CameraFileFormatName(f)) return f;
  throw Error(ExitCode::kUsage, "unknown camera file format '" + name +
                                    "'; choose one of: auto, vgrasp, opencv, ros, kalibr");
}

CameraFileFormat DetectCameraFileFormat(const Value& doc) {
  if (!doc.IsMap()) return CameraFileFormat::kAuto;
  if (doc.Has("image_size") && (doc.Has("left") || doc.Has("camera"))) return CameraFileFormat::kVgrasp;
  if (doc.Has("cam0")) return CameraFileFormat::kKalibr;
  if (doc.Has("camera_matrix") && doc.Has("distortion_model")) return CameraFileFormat::kRos;
  if (doc.Has("camera_matrix") || doc.Has("M1")) return CameraFileFormat::kOpenCv;
  return CameraFileFormat::kAuto;
}

namespace {

// OpenCV writes "%YAML:1.0", which is not a valid YAML 1.2 directive.
Value LoadForeignYaml(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw Error(ExitCode::kBadInput, "cannot read camera file", {path});
  std::stringstream ss;
  ss << f.rdbuf();
  std::string text = ss.str();
  if (text.rfind("%YAML:", 0) == 0) text = "#" + text;  // comment the directive out, keep lines
  return ParseYaml(text, path);
}

// {rows, cols, data} (OpenCV, ROS) or a flat/nested list (Kalibr) → matrix,
// read row-major. With rows, cols > 0 the element count must match and the
// result is reshaped to rows x cols (files write 5x1 or 1x5 for the same thing).
Eigen::MatrixXd ReadMatrix(const Value& v, int rows, int cols) {
  std::vector<double> data;
  if (v.IsMap()) {
    const int64_t r = v.At("rows").AsInt(), c = v.At("cols").AsInt();
    data = v.At("data").AsDoubleList();
    if (static_cast<int64_t>(data.size()) != r * c)
      v.At("data").Fail("has " + std::to_string(data.size()) + " numbers but rows x cols = " +
                        std::to_string(r * c));
  } else if (v.IsList() && !v.items().empty() && v[0].IsList()) {
    for (const auto& row : v.items())
      for (double x : row.AsDoubleList()) data.push_back(x);
  } else {
    data = v.AsDoubleList();
  }
  if (rows <= 0 || cols <= 0) {
    rows = 1;
    cols = static_cast<int>(data.size());
  }
  if (static_cast<int>(data.size()) != rows * cols)
    v.Fail("expected a " + std::to_string(rows) + "x" + std::to_string(cols) + " matrix (" +
           std::to_string(rows * cols) + " numbers), found " + std::to_string(data.size()) + " numbers");
  Eigen::MatrixXd M(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) M(i, j) = data[i * cols + j];
  return M;
}

// Distortion list in OpenCV's order → opencv camera (k1 k2 p1 p2 [k3 [k4 k5 k6 [s1..s4 [tx ty]]]]).
std::unique_ptr<CameraModel> MakeOpenCv(double fx, double fy, double cx, double cy,
                                        const std::vector<double>& d, int w, int h,
                                        const Value& where_d) {
  static const char* names[8] = {"k1", "k2", "p1", "p2", "k3", "k4", "k5", "k6"};
  if (!(d.size() == 0 || d.size() == 4 || d.size() == 5 || d.size() == 8 || d.size() == 12 || d.size() == 14))
    where_d.Fail("OpenCV distortion has 4, 5, 8, 12 or 14 coefficients, found " + std::to_string(d.size()));
  for (size_t i = 8; i < d.size(); ++i)
    if (d[i] != 0)
      where_d.Fail("thin-prism and tilt coefficients (beyond k6) are not supported; coefficient " +
                   std::to_string(i) + " is " + std::to_string(d[i]));
  Value p = Value::Map();
  p.Set("fx", fx);
  p.Set("fy", fy);
  p.Set("cx", cx);
  p.Set("cy", cy);
  for (size_t i = 0; i < std::min<size_t>(8, d.size()); ++i) p.Set(names[i], d[i]);
  p.Set("width", Value(static_cast<int64_t>(w)));
  p.Set("height", Value(static_cast<int64_t>(h)));
  p.SetWhere(where_d.where());
  return Registry::Default().Create<CameraModel>("opencv", p);
}

std::unique_ptr<CameraModel> FromKAndD(const Value& K_node, const Value& D_node, int w, int h) {
  const Eigen::MatrixXd K = ReadMatrix(K_node, 3, 3);
  if (std::abs(K(0, 1)) > 1e-9 * std::abs(K(0, 0)))
    K_node.Fail("camera matrix has skew (K[0][1] != 0); vgrasp models have no skew");
  const Eigen::MatrixXd D = ReadMatrix(D_node, -1, -1);
  std::vector<double> d(D.data(), D.data() + D.size());
  return MakeOpenCv(K(0, 0), K(1, 1), K(0, 2), K(1, 2), d, w, h, D_node);
}

int ReadDim(const Value& doc, const char* key) {
  const Value& v = doc.At(key);
  if (!v.IsInt() || v.AsInt() <= 0) v.Fail(std::string(key) + " must be a positive integer (pixels)");
  return static_cast<int>(v.AsInt());
}

const Value& KalibrCam(const Value& doc, const std::string& which) {
  std::string key = which;
  if (which == "left" || which.empty()) key = "cam0";
  if (which == "right") key = "cam1";
  return doc.At(key);
}

std::unique_ptr<CameraModel> KalibrCamera(const Value& cam) {
  const std::string model = cam.GetString("camera_model", "pinhole");
  if (model != "pinhole")
    cam.At("camera_model").Fail("Kalibr camera_model '" + model + "' is not supported (only pinhole)");
  const std::vector<double> k = cam.At("intrinsics").AsDoubleList();
  if (k.size() != 4) cam.At("intrinsics").Fail("Kalibr intrinsics must be [fu, fv, pu, pv]");
  const Value& res = cam.At("resolution");
  int w = 0, h = 0;
  ReadImageSize(res, &w, &h);
  const std::string dm = cam.GetString("distortion_model", "none");
  std::vector<double> d;
  if (dm == "radtan") {
    d = cam.At("distortion_coeffs").AsDoubleList();
    if (d.size() != 4) cam.At("distortion_coeffs").Fail("Kalibr radtan has 4 coefficients [k1, k2, r1, r2]");
  } else if (dm != "none") {
    cam.At("distortion_model").Fail("Kalibr distortion_model '" + dm +
                                    "' is not supported (radtan or none); equidistant/fov lenses need another camera_model");
  }
  return MakeOpenCv(k[0], k[1], k[2], k[3], d, w, h, cam.Find("distortion_coeffs") ? cam.At("distortion_coeffs") : cam);
}

std::string Num(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  std::string s = buf;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".";  // OpenCV reads "0." as a double
  return s;
}

std::string List(const std::vector<double>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : " ") + Num(v[i]);
  return s + " ]";
}

// The camera's K and OpenCV distortion (5 or 8 coefficients); refuses other models.
void OpenCvParts(const CameraModel& cam, const char* format, std::vector<double>* K, std::vector<double>* D) {
  const Eigen::Vector4d k = cam.intrinsics();
  *K = {k[0], 0, k[2], 0, k[1], k[3], 0, 0, 1};
  if (cam.model_name() == "pinhole") {
    *D = {0, 0, 0, 0, 0};
  } else if (cam.model_name() == "opencv") {
    const Eigen::VectorXd p = cam.params();
    *D = std::vector<double>(p.data() + 4, p.data() + 12);
    if ((*D)[5] == 0 && (*D)[6] == 0 && (*D)[7] == 0) D->resize(5);
  } else {
    throw Error(ExitCode::kBadInput,
                std::string("a ") + cam.model_name() + " camera cannot be written as " + format +
                    " (it has OpenCV's lens model): convert it first with FitCameraModel(camera, "
                    "\"opencv\") or `vgrasp camera convert --to opencv`, which report the pixel "
                    "disagreement");
  }
}

std::string CvMat(const std::string& name, int rows, int cols, const std::vector<double>& data) {
  return name + ": !!opencv-matrix\n   rows: " + std::to_string(rows) + "\n   cols: " +
         std::to_string(cols) + "\n   dt: d\n   data: " + List(data) + "\n";
}

std::string RosMat(const std::string& name, int rows, int cols, const std::vector<double>& data) {
  return name + ":\n  rows: " + std::to_string(rows) + "\n  cols: " + std::to_string(cols) +
         "\n  data: " + List(data) + "\n";
}

}  // namespace

std::unique_ptr<CameraModel> CameraFromDocument(const Value& doc, const std::string& which,
                                                CameraFileFormat format) {
  if (format == CameraFileFormat::kAuto) format = DetectCameraFileFormat(doc);
  switch (format) {
    case CameraFileFormat::kVgrasp: {
      int w = 0, h = 0;
      ReadImageSize(doc.At("image_size"), &w, &h);
      if (doc.Has("camera")) return CameraModelFromValue(doc.At("camera"), w, h);  // one-camera file
      return CameraModelFromValue(doc.At(which == "right" ? "right" : "left"), w, h);
    }
    case CameraFileFormat::kKalibr: return KalibrCamera(KalibrCam(doc, which));
    case CameraFileFormat::kRos: {
      const std::string dm = doc.At("distortion_model").AsString();
      if (dm != "plumb_bob" && dm != "rational_polynomial")
        doc.At("distortion_model").Fail("ROS distortion_model '" + dm +
                                        "' is not supported (plumb_bob or rational_polynomial)");
      return FromKAndD(doc.At("camera_matrix"), doc.At("distortion_coefficients"),
                       ReadDim(doc, "image_width"), ReadDim(doc, "image_height"));
    }
    case CameraFileFormat::kOpenCv: {
      if (doc.Has("M1")) {  // stereo_calib's intrinsics file
        const bool right = which == "right";
        return FromKAndD(doc.At(right ? "M2" : "M1"), doc.At(right ? "D2" : "D1"),
                         ReadDim(doc, "image_width"), ReadDim(doc, "image_height"));
      }
      return FromKAndD(doc.At("camera_matrix"), doc.At("distortion_coefficients"),
                       ReadDim(doc, "image_width"), ReadDim(doc, "image_height"));
    }
    case CameraFileFormat::kAuto: break;
  }
  doc.Fail("not a camera file this version understands: expected a vgrasp rig (image_size, left), "
           "a Kalibr camchain (cam0), a ROS camera_info (camera_matrix, distortion_model) or an "
           "OpenCV FileStorage file (camera_matrix or M1)",
           ExitCode::kBadInput);
}

std::unique_ptr<CameraModel> ImportCamera(const std::string& path, const std::string& which,
                                          CameraFileFormat format) {
  return CameraFromDocument(LoadForeignYaml(path), which, format);
}

StereoRig StereoRigFromDocument(const Value& doc, CameraFileFormat format) {
  if (format == CameraFileFormat::kAuto) format = DetectCameraFileFormat(doc);
  switch (format) {
    case CameraFileFormat::kVgrasp: return StereoRigFromValue(doc);
    case CameraFileFormat::kKalibr: {
      auto left = KalibrCamera(doc.At("cam0"));
      auto right = KalibrCamera(doc.At("cam1"));
      Transform T = ReadTransform(doc.At("cam1").At("T_cn_cnm1"));
      T.translation() *= 1000.0;  // Kalibr: metres
      StereoRig rig(std::move(left), std::move(right), T);
      rig.set_source(doc.where().file);
      return rig;
    }
    case CameraFileFormat::kOpenCv: {
      if (!doc.Has("M1"))
        doc.Fail("an OpenCV stereo file needs M1, D1, M2, D2, R, T (stereo_calib's format)", ExitCode::kBadInput);
      auto left = CameraFromDocument(doc, "left", format);
      auto right = CameraFromDocument(doc, "right", format);
      const Eigen::Matrix3d R = ReadMatrix(doc.At("R"), 3, 3);
      const Eigen::Vector3d t = ReadMatrix(doc.At("T"), 3, 1);
      if (OrthonormalityError(R) > 1e-3) doc.At("R").Fail("R is not a rotation (orthonormal within 1e-3)");
      StereoRig rig(std::move(left), std::move(right), MakeTransform(Orthonormalize(R), t));
      rig.set_source(doc.where().file);
      return rig;
    }
    case CameraFileFormat::kRos:
      doc.Fail("a ROS camera_info file holds one camera; import each camera with ImportCamera", ExitCode::kBadInput);
    case CameraFileFormat::kAuto: break;
  }
  doc.Fail("not a stereo rig file this version understands: expected a vgrasp rig (image_size, left, "
           "right), a Kalibr camchain (cam0, cam1) or an OpenCV stereo file (M1 D1 M2 D2 R T)",
           ExitCode::kBadInput);
}

StereoRig ImportStereoRig(const std::string& path, CameraFileFormat format) {
  return StereoRigFromDocument(LoadForeignYaml(path), format);
}

std::string ExportCamera(const CameraModel& cam, CameraFileFormat format, const std::string& name) {
  std::vector<double> K, D;
  std::string out;
  switch (format) {
    case CameraFileFormat::kOpenCv:
      OpenCvParts(cam, "an OpenCV file", &K, &D);
      out = "%YAML:1.0\n---\nimage_width: " + std::to_string(cam.width()) +
            "\nimage_height: " + std::to_string(cam.height()) + "\n";
      out += CvMat("camera_matrix", 3, 3, K);
      out += CvMat("distortion_coefficients", 1, static_cast<int>(D.size()), D);
      return out;
    case CameraFileFormat::kRos: {
      OpenCvParts(cam, "a ROS camera_info file", &K, &D);
      const Eigen::Vector4d k = cam.intrinsics();
      out = "image_width: " + std::to_string(cam.width()) + "\nimage_height: " +
            std::to_string(cam.height()) + "\ncamera_name: " + name + "\n";
      out += RosMat("camera_matrix", 3, 3, K);
      out += std::string("distortion_model: ") + (D.size() == 8 ? "rational_polynomial" : "plumb_bob") + "\n";
      out += RosMat("distortion_coefficients", 1, static_cast<int>(D.size()), D);
      out += RosMat("rectification_matrix", 3, 3, {1, 0, 0, 0, 1, 0, 0, 0, 1});
      out += RosMat("projection_matrix", 3, 4, {k[0], 0, k[2], 0, 0, k[1], k[3], 0, 0, 0, 1, 0});
      return out;
    }
    case CameraFileFormat::kKalibr: {
      OpenCvParts(cam, "a Kalibr camchain", &K, &D);
      if (D.size() > 4 && (D[4] != 0 || (D.size() > 5 && (D[5] != 0 || D[6] != 0 || D[7] != 0))))
        throw Error(ExitCode::kBadInput,
                    "Kalibr's radtan model has only k1 k2 p1 p2; this camera has k3..k6 != 0");
      const Eigen::Vector4d k = cam.intrinsics();
      out = "cam0:\n  camera_model: pinhole\n  intrinsics: " + List({k[0], k[1], k[2], k[3]}) +
            "\n  distortion_model: radtan\n  distortion_coeffs: " + List({D[0], D[1], D[2], D[3]}) +
            "\n  resolution: [" + std::to_string(cam.width()) + ", " + std::to_string(cam.height()) +
            "]\n  rostopic: /" + name + "/image_raw\n";
      return out;
    }
    case CameraFileFormat::kVgrasp: {
      Value v = Value::Map();
      Value size = Value::List();
      size.Append(Value(static_cast<int64_t>(cam.width())));
      size.Append(Value(static_cast<int64_t>(cam.height())));
      v.Set("image_size", size);
      v.Set("camera", cam.ToValue());
      return ToYaml(v);
    }
    case CameraFileFormat::kAuto: break;
  }
  throw Error(ExitCode::kUsage, "choose an output format for the camera file");
}

std::string ExportStereoRig(const StereoRig& rig, CameraFileFormat format) {
  switch (format) {
    case CameraFileFormat::kVgrasp: return ToYaml(StereoRigToValue(rig));
    case CameraFileFormat::kOpenCv: {
      std::vector<double> K1, D1, K2, D2;
      OpenCvParts(rig.left(), "an OpenCV file", &K1, &D1);
      OpenCvParts(rig.right(), "an OpenCV file", &K2, &D2);
      const Eigen::Matrix3d R = rig.T_right_left().linear();
      const Eigen::Vector3d t = rig.T_right_left().translation();
      std::string out = "%YAML:1.0\n---\nimage_width: " + std::to_string(rig.left().width()) +
                        "\nimage_height: " + std::to_string(rig.left().height()) + "\n";
      out += CvMat("M1", 3, 3, K1) + CvMat("D1", 1, static_cast<int>(D1.size()), D1);
      out += CvMat("M2", 3, 3, K2) + CvMat("D2", 1, static_cast<int>(D2.size()), D2);
      out += CvMat("R", 3, 3, {R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)});
      out += CvMat("T", 3, 1, {t.x(), t.y(), t.z()});
      return out;
    }
    case CameraFileFormat::kKalibr: {
      std::string out = ExportCamera(rig.left(), format, "cam0");
      std::string right = ExportCamera(rig.right(), format, "cam1");
      right.replace(0, 5, "cam1:");
      Transform T = rig.T_right_left();
      T.translation() /= 1000.0;  // Kalibr: metres
      const Eigen::Matrix4d M = T.matrix();
      std::string rows = "  T_cn_cnm1:\n";
      for (int r = 0; r < 4; ++r) rows += "  - " + List({M(r, 0), M(r, 1), M(r, 2), M(r, 3)}) + "\n";
      return out + right.substr(0, 6) + rows + right.substr(6);
    }
    case CameraFileFormat::kRos:
      throw Error(ExitCode::kUsage, "ROS camera_info holds one camera: export left and right separately");
    case CameraFileFormat::kAuto: break;
  }
  throw Error(ExitCode::kUsage, "choose an output format for the rig file");
}

// ----- model conversion -----

CameraFit FitCameraModel(const CameraModel& src, const std::string& target, const CameraFitOptions& o) {
  CameraFit fit;
  const Registry& reg = Registry::Default();
  const ComponentInfo* info = reg.Find(kind::kCameraModel, target);
  if (!info) throw Error(ExitCode::kPlugin, "unknown camera model '" + target + "' to convert to");
  const Eigen::Vector4d k = src.intrinsics();
  Value p = Value::Map();
  const bool chapter_names = info->schema->Find("kx") != nullptr;
  p.Set(chapter_names ? "kx" : "fx", k[0]);
  p.Set(chapter_names ? "ky" : "fy", k[1]);
  p.Set(chapter_names ? "u0" : "cx", k[2]);
  p.Set(chapter_names ? "v0" : "cy", k[3]);
  p.Set("width", Value(static_cast<int64_t>(src.width())));
  p.Set("height", Value(static_cast<int64_t>(src.height())));
  fit.model = reg.Create<CameraModel>(target, p);
  CameraModel& m = *fit.model;

  const std::vector<std::string> names = m.param_names();
  std::vector<int> free;
  for (int i = 0; i < static_cast<int>(names.size()); ++i) {
    const std::string& n = names[i];
    if (!o.rational && target == "opencv" && (n == "k4" || n == "k5" || n == "k6")) continue;
    if (o.fix_k3 && target == "opencv" && n == "k3") continue;
    free.push_back(i);
  }
  // Samples: a grid over the whole image, borders included.
  std::vector<Eigen::Vector3d> rays;
  std::vector<Eigen::Vector2d> pixels;
  for (int j = 0; j < o.grid_v; ++j)
    for (int i = 0; i < o.grid_u; ++i) {
      const Eigen::Vector2d px(-0.5 + src.width() * i / double(o.grid_u - 1),
                               -0.5 + src.height() * j / double(o.grid_v - 1));
      rays.push_back(src.Unproject(px));
      pixels.push_back(px);
    }
  const int n = static_cast<int>(free.size());
  auto cost_of = [&](const CameraModel& c, Eigen::MatrixXd* J, Eigen::VectorXd* r) {
    double cost = 0;
    if (J) J->setZero(2 * rays.size(), n);
    if (r) r->resize(2 * rays.size());
    for (size_t s = 0; s < rays.size(); ++s) {
      Eigen::MatrixXd Jp;
      const auto q = c.ProjectWithJacobians(rays[s], nullptr, J ? &Jp : nullptr);
      if (!q) return std::numeric_limits<double>::infinity();
      const Eigen::Vector2d e = *q - pixels[s];
      cost += e.squaredNorm();
      if (r) r->segment<2>(2 * s) = e;
      if (J)
        for (int f = 0; f < n; ++f) J->block<2, 1>(2 * s, f) = Jp.col(free[f]);
    }
    return cost;
  };
  double lambda = 1e-3;
  Eigen::MatrixXd J;
  Eigen::VectorXd r;
  double cost = cost_of(m, &J, &r);
  for (fit.iterations = 0; fit.iterations < o.max_iterations; ++fit.iterations) {
    const Eigen::MatrixXd H = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 12 && !improved; ++tries) {
      Eigen::MatrixXd Hd = H;
      Hd.diagonal() += lambda * H.diagonal().cwiseMax(1e-30);
      const Eigen::VectorXd step = -Hd.ldlt().solve(g);
      Eigen::VectorXd theta = m.params();
      for (int f = 0; f < n; ++f) theta[free[f]] += step[f];
      auto trial = m.Clone();
      trial->set_params(theta);
      const double c = cost_of(*trial, nullptr, nullptr);
      if (c < cost) {
        improved = true;
        const bool done = cost - c < 1e-14 * cost + 1e-24;
        m.set_params(theta);
        cost = cost_of(m, &J, &r);
        lambda = std::max(lambda / 10, 1e-12);
        if (done) fit.iterations = o.max_iterations;  // converged
      } else {
        lambda *= 10;
      }
    }
    if (!improved) break;
  }
  // Disagreement on a dense grid and the corners.
  double worst = 0, sum = 0;
  int count = 0;
  auto check = [&](double u, double v) {
    const auto q = m.Project(src.Unproject({u, v}));
    const double e = q ? (*q - Eigen::Vector2d(u, v)).norm() : std::numeric_limits<double>::infinity();
    worst = std::max(worst, e);
    sum += e * e;
    ++count;
  };
  for (int v = 0; v < src.height(); v += std::max(1, o.check_step_px))
    for (int u = 0; u < src.width(); u += std::max(1, o.check_step_px)) check(u, v);
  for (double u : {-0.5, src.width() - 0.5})
    for (double v : {-0.5, src.height() - 0.5}) check(u, v);
  fit.max_px = worst;
  fit.rms_px = std::sqrt(sum / count);
  fit.ok = std::isfinite(worst);
  fit.message = fit.ok ? "fitted " + target + " to " + src.model_name() + " over the image"
                       : "the fitted model cannot represent every pixel of the source";
  return fit;
}

}  // namespace vgrasp
