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
  bool RunOnDataset(const std::string& path);
  const std::vector<HeadEyeResult>& results() const { return results_; }
  int method_rows() const;
  QString status() const;

 private:
  void ShowResiduals(int row);
  QTableWidget* methods_;
  QTableWidget* residuals_;
  QLabel* status_;
  std::vector<HeadEyeResult> results_;
};

}  // namespace vgrasp::ui
