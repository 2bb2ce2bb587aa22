#include "vgrasp_ui/main_window.h"

#include <QDateTime>
#include <QDockWidget>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QApplication>
#include <QKeyEvent>
#include <QSplitter>
#include <QStatusBar>
#include <QToolBar>
#include <QVBoxLayout>

#include "vgrasp/error.h"
#include "vgrasp/io/resources.h"
#include "vgrasp_ui/scene_view.h"

namespace vgrasp::ui {

namespace {
QLabel* CameraPlaceholder(const QString& name) {
  auto* label = new QLabel(name + "\n(no frames: engine not connected)");
  label->setAlignment(Qt::AlignCenter);
  label->setMinimumSize(256, 192);
  label->setStyleSheet("background:#202228; color:#9aa; border:1px solid #444;");
  label->setObjectName("camera_" + name);
  return label;
}
}  // namespace

MainWindow::MainWindow(const std::string& scenario, QWidget* parent) : QMainWindow(parent) {
  setWindowTitle("vgrasp console");
  auto* central = new QSplitter(Qt::Horizontal, this);

  auto* cameras = new QWidget;
  auto* grid = new QGridLayout(cameras);
  grid->addWidget(CameraPlaceholder("head_left"), 0, 0);
  grid->addWidget(CameraPlaceholder("head_right"), 0, 1);
  grid->addWidget(CameraPlaceholder("wrist_left"), 1, 0);
  grid->addWidget(CameraPlaceholder("wrist_right"), 1, 1);
  central->addWidget(cameras);

  scene_ = new SceneView;
  scene_->setMinimumSize(480, 400);
  central->addWidget(scene_);
  setCentralWidget(central);

  auto* side = new QWidget;
  auto* side_layout = new QVBoxLayout(side);
  start_ = new QPushButton("Start");
  start_->setEnabled(false);
  start_->setToolTip("The engine is not wired into the console yet");
  abort_ = new QPushButton("ABORT (Esc / Space)");
  abort_->setMinimumHeight(56);
  abort_->setStyleSheet("background:#b3261e; color:white; font-weight:bold; font-size:16px;");
  connect(abort_, &QPushButton::clicked, this, &MainWindow::Abort);
  // Esc and Space abort from anywhere in the application, whatever has focus:
  // an application-wide event filter sees the key before any widget does.
  qApp->installEventFilter(this);
  stages_ = new QListWidget;
  for (const char* s : {"1 search", "2 approach", "3 coarse_align", "4 precise_align", "5 grasp"})
    stages_->addItem(QString(s) + "  — pending");
  log_ = new QPlainTextEdit;
  log_->setReadOnly(true);
  side_layout->addWidget(start_);
  side_layout->addWidget(abort_);
  side_layout->addWidget(new QLabel("Stages"));
  side_layout->addWidget(stages_);
  side_layout->addWidget(new QLabel("Log"));
  side_layout->addWidget(log_);
  auto* dock = new QDockWidget("Task", this);
  dock->setWidget(side);
  dock->setFeatures(QDockWidget::NoDockWidgetFeatures);
  addDockWidget(Qt::RightDockWidgetArea, dock);

  status_ = new QLabel;
  statusBar()->addWidget(status_, 1);
  LoadScenario(scenario);
  resize(1240, 760);
}

void MainWindow::LoadScenario(const std::string& scenario) {
  try {
    const Value doc = LoadDocument(scenario, "scenarios");
    Log("loaded scenario " + QString::fromStdString(doc.where().file));
    status_->setText("idle — engine not connected yet (issue 7/8); showing scenario frames");
  } catch (const Error& e) {
    Log(QString("error: ") + e.what());
    status_->setText("error loading scenario");
  }
  // Frames known without an engine: the robot base at the world origin, 1.2 m up (chest).
  scene_->SetFrame("base", MakeTransform(Eigen::Matrix3d::Identity(), {0, 0, 1200}), 250);
}

bool MainWindow::eventFilter(QObject* watched, QEvent* event) {
  if (event->type() == QEvent::KeyPress) {
    const int key = static_cast<QKeyEvent*>(event)->key();
    if (key == Qt::Key_Escape || key == Qt::Key_Space) {
      Abort();
      return true;
    }
  }
  return QMainWindow::eventFilter(watched, event);
}

void MainWindow::Abort() {
  status_->setText("aborted — robot stopped");
  Log("abort requested by operator");
}

QString MainWindow::status_text() const { return status_->text(); }

void MainWindow::Log(const QString& line) {
  log_->appendPlainText(QDateTime::currentDateTime().toString("hh:mm:ss.zzz  ") + line);
}

}  // namespace vgrasp::ui
