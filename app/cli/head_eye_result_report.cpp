// See head_eye_result_report.h.
#include "head_eye_result_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "subcommand.h"
#include "vgrasp/io/yaml.h"
#include "vgrasp/math/rotation.h"

namespace vgrasp::cli {
namespace {

std::string Num(double x, int precision = 4) { return FixedText(x, precision); }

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

}  // namespace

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

void PrintHeadEyeText(const std::vector<HeadEyeResult>& results, const HeadEyeDiagnostics& diag,
                      const HeadEyeTextReport& report) {
  const HeadEyeResult& main = results.front();
  const bool eth = report.dataset->setup == HeadEyeSetup::kEyeToHand;
  std::cout << "head-eye calibration (" << main.method << ") of " << report.dataset->source << ": " << report.num_samples
            << " samples, " << diag.num_motions << " motions (" << report.pairs << "), "
            << HeadEyeSetupName(report.dataset->setup) << ", source units " << report.dataset->source_units << "\n"
            << "status: " << report.status << " — " << main.message << "\n\n"
            << (eth ? "T_base_cam (fixed camera in the robot base; mm):\n" : "T_head_cam (mm):\n")
            << MatrixText(main.T_head_cam, "  ") << "  " << ToString(main.T_head_cam) << "\n\n"
            << (eth ? "T_hand_pattern (mm):\n" : "T_base_pattern (mm):\n") << MatrixText(main.T_base_pattern, "  ")
            << "\nper-sample residuals of T_base_pattern:\n   sample   rot (deg)   trans (mm)\n";
  for (const auto& r : main.residuals) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "  %6d  %10.4f  %11.4f%s\n", r.sample, r.rotation_deg, r.translation_mm,
                  std::find(report.outliers.begin(), report.outliers.end(), r.sample) != report.outliers.end() ? "   <- outlier" : "");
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
}

}  // namespace vgrasp::cli
