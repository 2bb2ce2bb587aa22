#include "vgrasp_ui/calibration_panel.h"

#include <QApplication>
#include <QCoreApplication>
#include <QFileDialog>
#include <QFileInfo>
#include <QProcess>
#include <QTemporaryDir>

#include <optional>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include "vgrasp/calib/head_eye_dataset.h"
#include "vgrasp/error.h"
#include "vgrasp/io/yaml.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/plugin/registry.h"

namespace vgrasp::ui {

CalibrationPanel::CalibrationPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  auto* simulate = new QPushButton("Head-eye: simulate 8 head motions and compare methods");
  connect(simulate, &QPushButton::clicked, this, [this] { RunOnSimulatedMotions(8); });
  auto* open = new QPushButton("Head-eye: open dataset and compare methods…");
  connect(open, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getOpenFileName(this, "Head-eye dataset", {},
                                                   "Datasets (*.yaml *.yml *.json);;All files (*)");
    if (!f.isEmpty()) RunOnDataset(f.toStdString());
  });
  status_ = new QLabel("no dataset");
  status_->setWordWrap(true);
  methods_ = new QTableWidget(0, 7);
  methods_->setObjectName("calibration_methods");
  methods_->setHorizontalHeaderLabels({"method", "status", "T_head_cam t (mm)", "rotation (deg)",
                                       "RMS rot (deg)", "RMS trans (mm)", "error vs truth"});
  methods_->verticalHeader()->setVisible(false);
  methods_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  methods_->setSelectionBehavior(QAbstractItemView::SelectRows);
  methods_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  residuals_ = new QTableWidget(0, 3);
  residuals_->setHorizontalHeaderLabels({"sample", "rotation (deg)", "translation (mm)"});
  residuals_->verticalHeader()->setVisible(false);
  residuals_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  connect(methods_, &QTableWidget::currentCellChanged, this, [this](int row) { ShowResiduals(row); });
  layout->addWidget(simulate);
  layout->addWidget(open);
  layout->addWidget(status_);
  layout->addWidget(methods_, 2);
  layout->addWidget(new QLabel("Per-sample residuals of the selected method (T_base_pattern disagreement)"));
  layout->addWidget(residuals_, 3);
}

bool CalibrationPanel::RunOnSimulatedMotions(int motions, uint64_t seed) {
  QTemporaryDir dir;
  dir.setAutoRemove(true);
  const QString out = dir.path() + "/sim";
  // The CLI is installed beside the console (bin/); tests run from tests/ beside bin/.
  QString exe = QCoreApplication::applicationDirPath() + "/vgrasp";
  if (!QFileInfo(exe).isExecutable()) exe = QCoreApplication::applicationDirPath() + "/../bin/vgrasp";
  QProcess proc;
  status_->setText("simulating head motions…");
  QApplication::setOverrideCursor(Qt::WaitCursor);
  proc.start(exe, {"simulate", "head-eye", "--motions", QString::number(motions), "--seed",
                   QString::number(seed), "--out", out});
  const bool finished = proc.waitForFinished(180000);
  QApplication::restoreOverrideCursor();
  if (!finished || proc.exitStatus() != QProcess::NormalExit || proc.exitCode() != 0) {
    status_->setText(QString("`%1 simulate head-eye` failed (exit %2): %3")
                         .arg(exe)
                         .arg(proc.exitCode())
                         .arg(QString::fromLocal8Bit(proc.readAllStandardError()).trimmed()));
    return false;
  }
  return RunOnDataset((out + "/dataset.yaml").toStdString(), (out + "/truth.yaml").toStdString());
}

bool CalibrationPanel::RunOnDataset(const std::string& path, const std::string& truth_path) {
  results_.clear();
  truth_errors_.clear();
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
  std::optional<Transform> truth;
  if (!truth_path.empty()) {
    try {
      truth = ReadTransform(LoadYamlFile(truth_path).At("T_head_cam"));
    } catch (const Error& e) {
      status_->setText(QString("cannot read truth: ") + e.what());
      return false;
    }
  }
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
    QString cells[7] = {QString::fromStdString(r.method), status,
                              QString("%1 %2 %3").arg(t.x(), 0, 'f', 2).arg(t.y(), 0, 'f', 2).arg(t.z(), 0, 'f', 2),
                              QString::number(DegFromRad(w.norm()), 'f', 3),
                              QString::number(r.rms_rotation_deg, 'f', 4),
                              QString::number(r.rms_translation_mm, 'f', 3), QString()};
    if (truth) {
      const PoseDifference d = ComparePoses(*truth, r.T_head_cam);
      truth_errors_.push_back(d);
      cells[6] = QString("%1° / %2 mm").arg(DegFromRad(d.rotation_rad), 0, 'f', 3).arg(d.translation_mm, 0, 'f', 2);
    }
    for (int c = 0; c < 7; ++c) methods_->setItem(i, c, new QTableWidgetItem(cells[c]));
    methods_->item(i, 1)->setToolTip(QString::fromStdString(r.message));
  }
  status_->setText(QString("%1: %2 samples (%3, %4), %5 methods%6")
                       .arg(QString::fromStdString(path))
                       .arg(ds.samples.size())
                       .arg(QString::fromStdString(HeadEyeSetupName(ds.setup)))
                       .arg(QString::fromStdString(ds.format))
                       .arg(results_.size())
                       .arg(truth ? " — compared with the simulator's true T_head_cam" : ""));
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
