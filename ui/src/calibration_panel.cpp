#include "vgrasp_ui/calibration_panel.h"

#include <QFileDialog>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include "vgrasp/calib/head_eye_dataset.h"
#include "vgrasp/error.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/plugin/registry.h"

namespace vgrasp::ui {

CalibrationPanel::CalibrationPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  auto* open = new QPushButton("Head-eye: open dataset and compare methods…");
  connect(open, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getOpenFileName(this, "Head-eye dataset", {},
                                                   "Datasets (*.yaml *.yml *.json);;All files (*)");
    if (!f.isEmpty()) RunOnDataset(f.toStdString());
  });
  status_ = new QLabel("no dataset");
  status_->setWordWrap(true);
  methods_ = new QTableWidget(0, 6);
  methods_->setObjectName("calibration_methods");
  methods_->setHorizontalHeaderLabels({"method", "status", "T_head_cam t (mm)", "rotation (deg)",
                                       "RMS rot (deg)", "RMS trans (mm)"});
  methods_->verticalHeader()->setVisible(false);
  methods_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  methods_->setSelectionBehavior(QAbstractItemView::SelectRows);
  methods_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  residuals_ = new QTableWidget(0, 3);
  residuals_->setHorizontalHeaderLabels({"sample", "rotation (deg)", "translation (mm)"});
  residuals_->verticalHeader()->setVisible(false);
  residuals_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  connect(methods_, &QTableWidget::currentCellChanged, this, [this](int row) { ShowResiduals(row); });
  layout->addWidget(open);
  layout->addWidget(status_);
  layout->addWidget(methods_, 2);
  layout->addWidget(new QLabel("Per-sample residuals of the selected method (T_base_pattern disagreement)"));
  layout->addWidget(residuals_, 3);
}

bool CalibrationPanel::RunOnDataset(const std::string& path) {
  results_.clear();
  methods_->setRowCount(0);
  residuals_->setRowCount(0);
  HeadEyeDataset ds;
  try {
    ds = LoadHeadEyeDataset(path);
  } catch (const Error& e) {
    status_->setText(QString("cannot read dataset: ") + e.what());
    return false;
  }
  const std::vector<HeadEyeSample> samples = EyeInHandForm(ds.samples, ds.setup);
  for (const auto& c : Registry::Default().Components(kind::kHeadEyeCalibrator)) {
    try {
      auto calib = Registry::Default().Create<HeadEyeCalibrator>(c.name);
      HeadEyeResult r = calib->Calibrate(samples, {});
      if (r.method.empty()) r.method = c.name;
      results_.push_back(std::move(r));
    } catch (const Error& e) {
      HeadEyeResult r;
      r.method = c.name;
      r.message = e.what();
      results_.push_back(std::move(r));
    }
  }
  methods_->setRowCount(static_cast<int>(results_.size()));
  for (int i = 0; i < static_cast<int>(results_.size()); ++i) {
    const HeadEyeResult& r = results_[i];
    const Eigen::Vector3d t = r.T_head_cam.translation();
    const Eigen::Vector3d w = AxisAngleFromRotation(r.T_head_cam.linear());
    const QString status = r.status == CalibrationStatus::kOk           ? "ok"
                           : r.status == CalibrationStatus::kDegenerate ? "degenerate"
                                                                        : "failed";
    const QString cells[6] = {QString::fromStdString(r.method), status,
                              QString("%1 %2 %3").arg(t.x(), 0, 'f', 2).arg(t.y(), 0, 'f', 2).arg(t.z(), 0, 'f', 2),
                              QString::number(DegFromRad(w.norm()), 'f', 3),
                              QString::number(r.rms_rotation_deg, 'f', 4),
                              QString::number(r.rms_translation_mm, 'f', 3)};
    for (int c = 0; c < 6; ++c) methods_->setItem(i, c, new QTableWidgetItem(cells[c]));
    methods_->item(i, 1)->setToolTip(QString::fromStdString(r.message));
  }
  status_->setText(QString("%1: %2 samples (%3, %4), %5 methods")
                       .arg(QString::fromStdString(path))
                       .arg(ds.samples.size())
                       .arg(QString::fromStdString(HeadEyeSetupName(ds.setup)))
                       .arg(QString::fromStdString(ds.format))
                       .arg(results_.size()));
  if (!results_.empty()) methods_->selectRow(0);
  ShowResiduals(0);
  return true;
}

void CalibrationPanel::ShowResiduals(int row) {
  residuals_->setRowCount(0);
  if (row < 0 || row >= static_cast<int>(results_.size())) return;
  const auto& res = results_[row].residuals;
  residuals_->setRowCount(static_cast<int>(res.size()));
  for (int i = 0; i < static_cast<int>(res.size()); ++i) {
    residuals_->setItem(i, 0, new QTableWidgetItem(QString::number(res[i].sample)));
    residuals_->setItem(i, 1, new QTableWidgetItem(QString::number(res[i].rotation_deg, 'f', 4)));
    residuals_->setItem(i, 2, new QTableWidgetItem(QString::number(res[i].translation_mm, 'f', 3)));
  }
}

int CalibrationPanel::method_rows() const { return methods_->rowCount(); }
QString CalibrationPanel::status() const { return status_->text(); }

}  // namespace vgrasp::ui
