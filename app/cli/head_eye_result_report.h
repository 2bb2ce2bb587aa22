// How `vgrasp calibrate head-eye` reports a calibration: the result, the data
// diagnostics and the outlier warnings as values (the --json line and the
// --out file, docs/formats.md), and the same as text on stdout. Units: mm, deg.
#pragma once

#include <string>
#include <vector>

#include "vgrasp/calib/head_eye_calibrator.h"
#include "vgrasp/calib/head_eye_dataset.h"
#include "vgrasp/calib/head_eye_diagnostics.h"
#include "vgrasp/io/value.h"

namespace vgrasp::cli {

Value DiagnosticsValue(const HeadEyeDiagnostics& d);
// One method's result; `full` adds the per-sample residuals.
Value ResultValue(const HeadEyeResult& r, HeadEyeSetup setup, bool full);
// A warning per outlier sample of r (FindOutlierSamples); their indices in *outliers.
std::vector<std::string> OutlierWarnings(const HeadEyeResult& r, std::vector<int>* outliers);

struct HeadEyeTextReport {
  const HeadEyeDataset* dataset = nullptr;
  size_t num_samples = 0;       // in eye-in-hand form
  std::string pairs;            // "consecutive" | "all"
  std::string status;           // as reported (may say "degenerate")
  std::vector<int> outliers;
};

// results.front() is the main method; the others are compared with it.
void PrintHeadEyeText(const std::vector<HeadEyeResult>& results, const HeadEyeDiagnostics& diag,
                      const HeadEyeTextReport& report);

}  // namespace vgrasp::cli
