// CalibrationPanel — head-eye calibration in the console: open a dataset file
// (any format `vgrasp calibrate head-eye` reads), run every head_eye_calibrator
// the registry has, compare them side by side, and show the per-sample
// residuals of the selected method (outliers stand out).
#pragma once

#include <QWidget>

#include <string>
#include <vector>

#include "vgrasp/calib/head_eye_calibrator.h"

class QLabel;
class QTableWidget;

namespace vgrasp::ui {

class CalibrationPanel : public QWidget {
  Q_OBJECT
 public:
  explicit CalibrationPanel(QWidget* parent = nullptr);
  // Loads the dataset and runs every method. False (message in status) on error.
  // With a truth file (T_head_cam, 4x4 mm, as `vgrasp simulate head-eye` writes),
  // each method's error against it is shown too.
  bool RunOnDataset(const std::string& path, const std::string& truth_path = "");
  // Runs `vgrasp simulate head-eye --motions N` (the CLI beside this executable)
  // into a temporary folder, then RunOnDataset on its dataset and truth.
  // Blocks while the simulator runs (a few seconds). False on failure.
  bool RunOnSimulatedMotions(int motions, uint64_t seed = 1);
  const std::vector<HeadEyeResult>& results() const { return results_; }
  // Per result: error of T_head_cam against the truth file (empty without one).
  const std::vector<PoseDifference>& truth_errors() const { return truth_errors_; }
  int method_rows() const;
  QString status() const;

 private:
  void ShowResiduals(int row);
  QTableWidget* methods_;
  QTableWidget* residuals_;
  QLabel* status_;
  std::vector<HeadEyeResult> results_;
  std::vector<PoseDifference> truth_errors_;
};

}  // namespace vgrasp::ui
