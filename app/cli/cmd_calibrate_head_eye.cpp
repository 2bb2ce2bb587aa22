// vgrasp calibrate head-eye --data FILE [--method NAME|all] [--pairs consecutive|all]
//   [--setup eye-in-hand|eye-to-hand] [--format auto|vgrasp|visp|moveit|camodocal]
//   [--out FILE] [--force] [--json]
// Solves T_head_cam (AX = XB) with one head_eye_calibrator (default `refined`)
// or all of them side by side, and reports residuals, the chapter's
// T_base_pattern spread and the data diagnostics. docs/cli.md.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "head_eye_images.h"
#include "subcommand.h"
#include "vgrasp/calib/head_eye_calibrator.h"
#include "vgrasp/calib/head_eye_dataset.h"
#include "vgrasp/calib/head_eye_diagnostics.h"
#include "vgrasp/io/yaml.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/plugin/registry.h"

namespace vgrasp::cli {
namespace {

constexpr const char* kDefaultMethod = "refined";

struct HeadEyeCliOptions {
  std::string data;
  std::string method = kDefaultMethod;
  std::string pairs = "consecutive";
  std::string setup;  // empty: from the file/format
  std::string format = "auto";
  std::string out;
  std::vector<std::string> params;  // KEY=VALUE for the (single) method
};

std::string Num(double x, int precision = 4) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", precision, x);
  return buf;
}

std::string MatrixText(const Transform& T, const std::string& indent) {
  std::ostringstream out;
  const Eigen::Matrix4d M = T.matrix();
  for (int r = 0; r < 4; ++r) {
    out << indent << "[";
    for (int c = 0; c < 4; ++c) {
      char buf[32];
      std::snprintf(buf, sizeof buf, c == 3 ? "%12.4f" : "%10.6f", M(r, c));
      out << buf << (c < 3 ? "," : "");
    }
    out << " ]\n";
  }
  return out.str();
}

Value ResidualsValue(const HeadEyeResult& r) {
  Value list = Value::List();
  for (const auto& s : r.residuals) {
    Value v = Value::Map();
    v.Set("sample", s.sample);
    v.Set("rotation_deg", s.rotation_deg);
    v.Set("translation_mm", s.translation_mm);
    v.Set("translation_error_mm", VectorToValue(s.translation_error_mm));
    v.Set("rotation_error_deg", VectorToValue(s.rotation_error_deg));
    list.Append(v);
  }
  return list;
}

Value DiagnosticsValue(const HeadEyeDiagnostics& d) {
  Value v = Value::Map();
  v.Set("num_samples", d.num_samples);
  v.Set("num_motions", d.num_motions);
  v.Set("min_axis_angle_deg", d.min_axis_angle_deg);
  v.Set("max_axis_angle_deg", d.max_axis_angle_deg);
  Value pair = Value::List();
  pair.Append(Value(d.min_axis_motions[0]));
  pair.Append(Value(d.min_axis_motions[1]));
  v.Set("min_axis_motions", pair);
  v.Set("min_motion_angle_deg", d.min_motion_angle_deg);
  v.Set("max_motion_angle_deg", d.max_motion_angle_deg);
  v.Set("min_motion_index", d.min_motion_index);
  v.Set("rotation_condition", std::isfinite(d.rotation_condition) ? Value(d.rotation_condition) : Value());
  v.Set("translation_condition",
        std::isfinite(d.translation_condition) ? Value(d.translation_condition) : Value());
  return v;
}

std::vector<std::string> OutlierWarnings(const HeadEyeResult& r, std::vector<int>* outliers) {
  *outliers = FindOutlierSamples(r.residuals);
  std::vector<std::string> w;
  for (int i : *outliers) {
    const auto& s = r.residuals[i];
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "WARNING: sample %d is an outlier: its T_base_pattern is %.3f deg / %.3f mm off the others "
                  "(rms %.3f deg / %.3f mm); check or drop it",
                  i, s.rotation_deg, s.translation_mm, r.rms_rotation_deg, r.rms_translation_mm);
    w.push_back(buf);
  }
  return w;
}

Value ResultValue(const HeadEyeResult& r, HeadEyeSetup setup, bool full) {
  Value v = Value::Map();
  v.Set("method", r.method);
  v.Set("status", CalibrationStatusName(r.status));
  v.Set("message", r.message);
  v.Set("T_head_cam", TransformToValue(r.T_head_cam));
  v.Set("T_base_pattern", TransformToValue(r.T_base_pattern));
  if (setup == HeadEyeSetup::kEyeToHand) {
    v.Set("T_base_cam", TransformToValue(r.T_head_cam));
    v.Set("T_hand_pattern", TransformToValue(r.T_base_pattern));
  }
  v.Set("rms_rotation_deg", r.rms_rotation_deg);
  v.Set("rms_translation_mm", r.rms_translation_mm);
  v.Set("spread_mm", VectorToValue(r.spread_mm));
  if (full) v.Set("residuals", ResidualsValue(r));
  return v;
}

int RunHeadEye(const HeadEyeCliOptions& opts, const Context& ctx) {
  LoadPlugins(ctx);
  const Registry& reg = Registry::Default();
  std::vector<std::string> methods;
  if (opts.method == "all") {
    methods.push_back(kDefaultMethod);
    for (const auto& c : reg.Components(kind::kHeadEyeCalibrator))
      if (c.name != kDefaultMethod) methods.push_back(c.name);
  } else {
    if (!reg.Find(kind::kHeadEyeCalibrator, opts.method)) {
      std::string names;
      for (const auto& c : reg.Components(kind::kHeadEyeCalibrator)) names += (names.empty() ? "" : ", ") + c.name;
      throw Error(ExitCode::kUsage, "unknown head-eye method \"" + opts.method + "\"; available: " +
                                        (names.empty() ? "(none: is the head_eye plugin installed?)" : names) +
                                        ", or all");
    }
    methods.push_back(opts.method);
  }

  const HeadEyeFormat format = ParseHeadEyeFormat(opts.format);
  HeadEyeDataset ds = (format == HeadEyeFormat::kAuto || format == HeadEyeFormat::kVisp) && IsVispImageFolder(opts.data)
                          ? LoadVispImageFolder(opts.data)
                          : LoadHeadEyeDataset(opts.data, format);
  if (!opts.setup.empty()) ds.setup = ParseHeadEyeSetup(opts.setup);
  const std::vector<HeadEyeSample> samples = EyeInHandForm(ds.samples, ds.setup);
  HeadEyeOptions options;
  options.pairing = opts.pairs == "all" ? MotionPairing::kAll : MotionPairing::kConsecutive;
  if (const HeadEyeSolvability s = CheckHeadEyeSolvable(samples, options); !s.solvable)
    throw Error(ExitCode::kDegenerate, s.reason);
  const HeadEyeDiagnostics diag = DiagnoseHeadEyeData(samples, options);

  Value params = Value::Map();
  for (const auto& kv : opts.params) {
    const size_t eq = kv.find('=');
    if (eq == std::string::npos || eq == 0)
      throw Error(ExitCode::kUsage, "--param expects KEY=VALUE, got \"" + kv + "\"");
    params.Set(kv.substr(0, eq), ParseYaml(kv.substr(eq + 1), "--param " + kv));
  }
  if (!opts.params.empty() && methods.size() > 1)
    throw Error(ExitCode::kUsage, "--param applies to one method; not with --method all");

  std::vector<HeadEyeResult> results;
  for (const auto& name : methods) {
    auto calib = reg.Create<HeadEyeCalibrator>(name, params);
    HeadEyeResult r = calib->Calibrate(samples, options);
    if (r.method.empty()) r.method = name;
    results.push_back(r);
  }
  const HeadEyeResult& main = results.front();
  std::vector<int> outliers;
  std::vector<std::string> warnings = diag.warnings;
  for (const auto& r : results)
    for (const auto& w : r.warnings) warnings.push_back(w);
  if (main.status != CalibrationStatus::kFailed)
    for (const auto& w : OutlierWarnings(main, &outliers)) warnings.push_back(w);
  const bool degenerate = diag.degenerate;

  Value out = ResultValue(main, ds.setup, true);
  if (degenerate && main.status == CalibrationStatus::kOk) out.Set("status", "degenerate");
  out.Set("units", "mm");
  out.Set("setup", HeadEyeSetupName(ds.setup));
  out.Set("data", ds.source);
  out.Set("format", ds.format);
  out.Set("source_units", ds.source_units);
  out.Set("pairs", opts.pairs);
  out.Set("diagnostics", DiagnosticsValue(diag));
  Value outlier_list = Value::List();
  for (int i : outliers) outlier_list.Append(Value(i));
  out.Set("outliers", outlier_list);
  Value warn_list = Value::List();
  for (const auto& w : warnings) warn_list.Append(Value(w));
  out.Set("warnings", warn_list);
  if (results.size() > 1) {
    Value cmp = Value::List();
    for (const auto& r : results) {
      Value v = ResultValue(r, ds.setup, false);
      const PoseDifference d = ComparePoses(main.T_head_cam, r.T_head_cam);
      v.Set("rotation_from_default_deg", DegFromRad(d.rotation_rad));
      v.Set("translation_from_default_mm", d.translation_mm);
      cmp.Append(v);
    }
    out.Set("comparison", cmp);
  }

  if (!opts.out.empty()) {
    Value file = Value::Map();
    file.Set("units", "mm");
    for (const auto& [k, v] : out.entries())
      if (k != "units") file.Set(k, v);
    SaveTextFile(opts.out, "# vgrasp head-eye calibration result (docs/formats.md)\n" + ToYaml(file), ctx.force);
  }

  for (const auto& w : warnings) std::cerr << "vgrasp: " << w << "\n";
  if (ctx.json) {
    PrintJson(out);
  } else {
    const bool eth = ds.setup == HeadEyeSetup::kEyeToHand;
    std::cout << "head-eye calibration (" << main.method << ") of " << ds.source << ": " << samples.size()
              << " samples, " << diag.num_motions << " motions (" << opts.pairs << "), "
              << HeadEyeSetupName(ds.setup) << ", source units " << ds.source_units << "\n"
              << "status: " << out.At("status").AsString() << " — " << main.message << "\n\n"
              << (eth ? "T_base_cam (fixed camera in the robot base; mm):\n" : "T_head_cam (mm):\n")
              << MatrixText(main.T_head_cam, "  ") << "  " << ToString(main.T_head_cam) << "\n\n"
              << (eth ? "T_hand_pattern (mm):\n" : "T_base_pattern (mm):\n") << MatrixText(main.T_base_pattern, "  ")
              << "\nper-sample residuals of T_base_pattern:\n   sample   rot (deg)   trans (mm)\n";
    for (const auto& r : main.residuals) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "  %6d  %10.4f  %11.4f%s\n", r.sample, r.rotation_deg, r.translation_mm,
                    std::find(outliers.begin(), outliers.end(), r.sample) != outliers.end() ? "   <- outlier" : "");
      std::cout << buf;
    }
    std::cout << "  rms     " << Num(main.rms_rotation_deg) << "      " << Num(main.rms_translation_mm) << "\n"
              << "spread of T_base_pattern translation (max - min): x " << Num(main.spread_mm.x(), 3) << ", y "
              << Num(main.spread_mm.y(), 3) << ", z " << Num(main.spread_mm.z(), 3) << " mm\n\n"
              << "diagnostics:\n"
              << "  angle between motion rotation axes: smallest " << Num(diag.min_axis_angle_deg, 2)
              << " deg (motions " << diag.min_axis_motions[0] << ", " << diag.min_axis_motions[1] << "), largest "
              << Num(diag.max_axis_angle_deg, 2) << " deg\n"
              << "  motion rotation angle: smallest " << Num(diag.min_motion_angle_deg, 2) << " deg (motion "
              << diag.min_motion_index << "), largest " << Num(diag.max_motion_angle_deg, 2) << " deg\n"
              << "  condition: rotation system (eq. 20) " << Num(diag.rotation_condition, 2)
              << ", translation system (eq. 26) " << Num(diag.translation_condition, 2) << "\n";
    if (results.size() > 1) {
      std::cout << "\ncomparison (difference from " << main.method << "):\n"
                << "  method        status      rms rot (deg)  rms trans (mm)  d rot (deg)  d trans (mm)\n";
      for (const auto& r : results) {
        const PoseDifference d = ComparePoses(main.T_head_cam, r.T_head_cam);
        char buf[160];
        std::snprintf(buf, sizeof buf, "  %-12s  %-10s  %13.4f  %14.4f  %11.4f  %12.4f\n", r.method.c_str(),
                      CalibrationStatusName(r.status).c_str(), r.rms_rotation_deg, r.rms_translation_mm,
                      DegFromRad(d.rotation_rad), d.translation_mm);
        std::cout << buf;
      }
    }
    if (!opts.out.empty()) std::cout << "\nwrote " << opts.out << "\n";
  }
  if (main.status == CalibrationStatus::kFailed) {
    std::cerr << "vgrasp: " << main.method << " failed: " << main.message << "\n";
    return static_cast<int>(ExitCode::kTaskFailed);
  }
  return 0;
}

Action SetupHeadEye(CLI::App& app, Context& ctx) {
  auto opts = std::make_shared<HeadEyeCliOptions>();
  app.add_option("--data", opts->data, "Dataset: dataset.yaml, a ViSP folder, MoveIt JSON or camodocal YAML")
      ->required();
  app.add_option("--method", opts->method, "head_eye_calibrator to use, or `all` for a comparison (default refined)");
  app.add_option("--pairs", opts->pairs, "Motion pairs: consecutive samples (the chapter) or all pairs")
      ->check(CLI::IsMember({"consecutive", "all"}));
  app.add_option("--setup", opts->setup, "eye-in-hand (camera on the moving part) or eye-to-hand (camera fixed)")
      ->check(CLI::IsMember({"eye-in-hand", "eye-to-hand"}));
  app.add_option("--format", opts->format, "Input format (default: detected)")
      ->check(CLI::IsMember({"auto", "vgrasp", "visp", "moveit", "camodocal"}));
  app.add_option("--out", opts->out, "Write the result (YAML, mm)");
  app.add_option("--param", opts->params, "Method parameter KEY=VALUE (repeatable; see vgrasp plugins -v)");
  AddForceFlag(app, ctx);
  AddJsonFlag(app, ctx);
  return [opts, &ctx] { return RunHeadEye(*opts, ctx); };
}

}  // namespace

VGRASP_SUBCOMMAND("calibrate head-eye", "Head-eye calibration (AX = XB): T_head_cam from robot and pattern poses",
                  SetupHeadEye);

}  // namespace vgrasp::cli
