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
#include "head_eye_result_report.h"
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
    HeadEyeTextReport report;
    report.dataset = &ds;
    report.num_samples = samples.size();
    report.pairs = opts.pairs;
    report.status = out.At("status").AsString();
    report.outliers = outliers;
    PrintHeadEyeText(results, diag, report);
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
