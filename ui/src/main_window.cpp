#include "vgrasp_ui/main_window.h"

#include <QApplication>
#include <QComboBox>
#include <QDateTime>
#include <QDockWidget>
#include <QFileDialog>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QSlider>
#include <QSplitter>
#include <QStatusBar>
#include <QTabWidget>
#include <QTimer>
#include <QVBoxLayout>

#include <chrono>
#include <filesystem>

#include "vgrasp/engine/recorder.h"
#include "vgrasp/error.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp_ui/calibration_panel.h"
#include "vgrasp_ui/camera_view.h"
#include "vgrasp_ui/engine_session.h"
#include "vgrasp_ui/frame_tree_panel.h"
#include "vgrasp_ui/plot_panel.h"
#include "vgrasp_ui/scene_view.h"
#include "vgrasp_ui/stage_panel.h"

namespace vgrasp::ui {

namespace {

const char* kCameraNames[] = {"head_left", "head_right", "wrist_left", "wrist_right"};

// Believed frames drawn as axes in the 3-D view (others are listed in the tree).
const char* kShownFrames[] = {"base", "neck", "head", "head_left", "head_right", "hand_left",
                              "hand_right", "wrist_left", "wrist_right", "target", "rect", "valve"};

Transform TransformFromValue(const Value& f) {
  const std::vector<double> p = f.At("p_mm").AsDoubleList();
  const Value& q = f.At("q");
  const Eigen::Quaterniond quat(q.At("w").AsDouble(), q.At("x").AsDouble(), q.At("y").AsDouble(),
                                q.At("z").AsDouble());
  return MakeTransform(quat.normalized().toRotationMatrix(), {p.at(0), p.at(1), p.at(2)});
}

// A camera frustum (pyramid to `depth` mm) for the 3-D view, from a nominal 60° x 45° field.
std::vector<std::vector<Eigen::Vector3d>> Frustum(const Transform& T_world_cam, double depth) {
  const double hx = depth * std::tan(RadFromDeg(30)), hy = depth * std::tan(RadFromDeg(22.5));
  const Eigen::Vector3d o = T_world_cam.translation();
  std::vector<Eigen::Vector3d> c;
  for (auto [sx, sy] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}})
    c.push_back(T_world_cam * Eigen::Vector3d(sx * hx, sy * hy, depth));
  return {{o, c[0]}, {o, c[1]}, {o, c[2]}, {o, c[3]}, {c[0], c[1], c[2], c[3], c[0]}};
}

}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  BuildUi();
  qApp->installEventFilter(this);  // Esc / Space abort whatever has focus
  timer_ = new QTimer(this);
  connect(timer_, &QTimer::timeout, this, &MainWindow::Poll);
  timer_->start(33);
  UpdateButtons();
}

MainWindow::~MainWindow() {
  timer_->stop();
  session_.reset();  // joins the worker before widgets go
}

void MainWindow::BuildUi() {
  setWindowTitle("vgrasp console");
  auto* central = new QSplitter(Qt::Horizontal, this);

  auto* cams = new QWidget;
  auto* grid = new QGridLayout(cams);
  grid->setContentsMargins(2, 2, 2, 2);
  grid->setSpacing(3);
  for (int i = 0; i < 4; ++i) {
    auto* view = new CameraView(kCameraNames[i]);
    connect(view, &CameraView::Readout, this, [this](const QString& t) { readout_->setText(t); });
    grid->addWidget(view, i / 2, i % 2);
    cameras_.push_back(view);
  }
  central->addWidget(cams);

  auto* middle = new QSplitter(Qt::Vertical);
  scene_ = new SceneView;
  scene_->setMinimumSize(420, 320);
  plots_ = new PlotPanel;
  middle->addWidget(scene_);
  middle->addWidget(plots_);
  middle->setStretchFactor(0, 3);
  middle->setStretchFactor(1, 2);
  central->addWidget(middle);
  central->setStretchFactor(0, 3);
  central->setStretchFactor(1, 3);
  setCentralWidget(central);

  // Right: controls, stages, frames, log.
  auto* side = new QWidget;
  auto* side_layout = new QVBoxLayout(side);
  auto* row1 = new QHBoxLayout;
  open_ = new QPushButton("Open scenario…");
  open_recording_ = new QPushButton("Open recording…");
  row1->addWidget(open_);
  row1->addWidget(open_recording_);
  auto* row2 = new QHBoxLayout;
  start_ = new QPushButton("Start");
  pause_ = new QPushButton("Pause");
  step_ = new QPushButton("Step");
  reset_ = new QPushButton("Reset");
  for (auto* b : {start_, pause_, step_, reset_}) row2->addWidget(b);
  speed_ = new QComboBox;
  speed_->addItem("real time", 1.0);
  speed_->addItem("×2", 2.0);
  speed_->addItem("×5", 5.0);
  speed_->addItem("×10", 10.0);
  speed_->addItem("as fast as possible", 0.0);
  speed_->setObjectName("speed");
  abort_ = new QPushButton("ABORT  (Esc / Space)");
  abort_->setObjectName("abort");
  abort_->setMinimumHeight(60);
  abort_->setStyleSheet("QPushButton{background:#b3261e;color:white;font-weight:bold;font-size:17px;}"
                        "QPushButton:disabled{background:#7a4a47;color:#ddd;}");
  connect(open_, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getOpenFileName(this, "Open scenario", {}, "Scenario (*.yaml *.yml)");
    if (!f.isEmpty()) OpenScenario(f.toStdString());
  });
  connect(open_recording_, &QPushButton::clicked, this, [this] {
    const QString d = QFileDialog::getExistingDirectory(this, "Open recording folder");
    if (!d.isEmpty()) OpenRecording(d.toStdString());
  });
  connect(start_, &QPushButton::clicked, this, &MainWindow::Start);
  connect(pause_, &QPushButton::clicked, this, &MainWindow::Pause);
  connect(step_, &QPushButton::clicked, this, &MainWindow::StepOnce);
  connect(reset_, &QPushButton::clicked, this, &MainWindow::Reset);
  connect(abort_, &QPushButton::clicked, this, &MainWindow::Abort);
  connect(speed_, QOverload<int>::of(&QComboBox::currentIndexChanged), this, [this] {
    if (session_) session_->SetSpeed(speed_->currentData().toDouble());
  });
  side_layout->addLayout(row1);
  side_layout->addLayout(row2);
  auto* speed_row = new QHBoxLayout;
  speed_row->addWidget(new QLabel("Speed:"));
  speed_row->addWidget(speed_, 1);
  side_layout->addLayout(speed_row);
  side_layout->addWidget(abort_);
  replay_slider_ = new QSlider(Qt::Horizontal);
  replay_slider_->setObjectName("replay_slider");
  replay_slider_->setEnabled(false);
  connect(replay_slider_, &QSlider::valueChanged, this, &MainWindow::ShowReplayIndex);
  side_layout->addWidget(replay_slider_);

  auto* tabs = new QTabWidget;
  stages_ = new StagePanel;
  frame_tree_ = new FrameTreePanel;
  tabs->addTab(stages_, "Stages");
  tabs->addTab(frame_tree_, "Frames");
  calibration_ = new CalibrationPanel;
  tabs->addTab(calibration_, "Calibration");
  side_layout->addWidget(tabs, 3);
  log_ = new QPlainTextEdit;
  log_->setReadOnly(true);
  log_->setMaximumBlockCount(5000);  // bounded
  log_->setObjectName("log");
  side_layout->addWidget(new QLabel("Log"));
  side_layout->addWidget(log_, 2);
  auto* dock = new QDockWidget("Task", this);
  dock->setWidget(side);
  dock->setFeatures(QDockWidget::NoDockWidgetFeatures);
  dock->setMinimumWidth(440);
  addDockWidget(Qt::RightDockWidgetArea, dock);

  status_ = new QLabel("no scenario");
  status_->setObjectName("status");
  QFont f = status_->font();
  f.setBold(true);
  status_->setFont(f);
  readout_ = new QLabel;
  statusBar()->addWidget(status_, 1);
  statusBar()->addPermanentWidget(readout_);
  resize(1600, 940);
}

CameraView* MainWindow::camera(const std::string& name) const {
  for (auto* c : cameras_)
    if (c->name().toStdString() == name) return c;
  return nullptr;
}

bool MainWindow::OpenScenario(const std::string& scenario) {
  timer_->stop();
  session_.reset();
  replay_.clear();
  replaying_ = false;
  replay_slider_->setEnabled(false);
  done_ = false;
  outcome_.clear();
  hand_trail_[0].clear();
  hand_trail_[1].clear();
  plots_->Clear();
  try {
    session_ = std::make_unique<EngineSession>(scenario);
  } catch (const Error& e) {
    Log(QString("cannot open scenario: ") + e.what());
    SetStatus("error: cannot open scenario (see log)");
    UpdateButtons();
    timer_->start(33);
    return false;
  }
  session_->SetSpeed(speed_->currentData().toDouble());
  refocus_ = true;
  std::vector<StageRow> rows;
  for (const auto& s : session_->stages()) rows.push_back({s.name, s.controller});
  stages_->SetStages(rows);
  Log("opened scenario " + QString::fromStdString(session_->scenario_name()));
  SetStatus("ready — press Start");
  UpdateButtons();
  timer_->start(33);
  return true;
}

void MainWindow::Start() {
  if (!session_ || done_) return;
  session_->Start();
  SetStatus("running");
  UpdateButtons();
}
void MainWindow::Pause() {
  if (!session_) return;
  session_->Pause();
  SetStatus("paused");
  UpdateButtons();
}
void MainWindow::StepOnce() {
  if (!session_ || done_) return;
  session_->Step();
  SetStatus("paused (stepping)");
  UpdateButtons();
}
void MainWindow::Reset() {
  if (!session_) return;
  session_->Reset();
  done_ = false;
  outcome_.clear();
  hand_trail_[0].clear();
  hand_trail_[1].clear();
  plots_->Clear();
  std::vector<StageRow> rows;
  for (const auto& s : session_->stages()) rows.push_back({s.name, s.controller});
  stages_->SetStages(rows);
  Log("reset");
  SetStatus("ready — press Start");
  UpdateButtons();
}

void MainWindow::Abort() {
  if (!session_) {
    Log("abort: nothing is running");
    return;
  }
  session_->Abort();
  Log("ABORT requested by operator");
  SetStatus("aborting…");
}

bool MainWindow::eventFilter(QObject* watched, QEvent* event) {
  if (event->type() == QEvent::KeyPress) {
    const int key = static_cast<QKeyEvent*>(event)->key();
    // Only keys aimed at this window (not at a file dialog, say).
    auto* w = qobject_cast<QWidget*>(watched);
    if ((key == Qt::Key_Escape || key == Qt::Key_Space) && w && w->window() == this) {
      Abort();
      return true;
    }
  }
  return QMainWindow::eventFilter(watched, event);
}

void MainWindow::SetStatus(const QString& text) { status_->setText(text); }
QString MainWindow::status_text() const { return status_->text(); }
QString MainWindow::log_text() const { return log_->toPlainText(); }

void MainWindow::Log(const QString& line, double sim_time_s) {
  QString stamp = QDateTime::currentDateTime().toString("hh:mm:ss.zzz");
  if (sim_time_s >= 0) stamp += QString("  t=%1s").arg(sim_time_s, 0, 'f', 2);
  log_->appendPlainText(stamp + "  " + line);
}

void MainWindow::UpdateButtons() {
  const bool live = session_ != nullptr;
  start_->setEnabled(live && !done_);
  pause_->setEnabled(live && !done_);
  step_->setEnabled(live && !done_);
  reset_->setEnabled(live);
  abort_->setEnabled(live);  // always enabled while a session exists
}

void MainWindow::Poll() {
  if (!session_) return;
  const auto t0 = std::chrono::steady_clock::now();
  for (const SessionEvent& e : session_->TakeEvents()) ApplyEvent(e);
  if (auto snap = session_->TakeSnapshot()) ApplySnapshot(*snap);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  max_poll_ms_ = std::max(max_poll_ms_, ms);
  if (ms > 50) ++slow_polls_;
  ++polls_;
}

void MainWindow::ApplyEvent(const SessionEvent& e) {
  switch (e.type) {
    case EventType::kStageEntered:
      current_stage_ = e.stage;
      refocus_ = true;
      last_features_.clear();
      stages_->SetState(e.stage, "active");
      stages_->SetLastTransition(QString::fromStdString("entered " + e.stage + " (" + e.message + ")"));
      Log(QString::fromStdString("stage " + e.stage + " entered: " + e.message), e.time_s);
      emit StageChanged(QString::fromStdString(e.stage), "entered");
      break;
    case EventType::kStageLeft:
      stages_->SetState(e.stage, e.outcome);
      stages_->SetLastTransition(QString::fromStdString("left " + e.stage + " — " + e.outcome + ": " + e.message));
      Log(QString::fromStdString("stage " + e.stage + " " + e.outcome + ": " + e.message), e.time_s);
      emit StageChanged(QString::fromStdString(e.stage), QString::fromStdString(e.outcome));
      break;
    case EventType::kFinished:
      done_ = true;
      outcome_ = QString::fromStdString(e.outcome);
      if (e.outcome == "aborted")
        SetStatus("aborted — robot stopped");
      else if (e.outcome == "success")
        SetStatus("success — " + QString::fromStdString(e.message));
      else
        SetStatus("failed — " + QString::fromStdString(e.message));
      Log(QString::fromStdString("finished: " + e.outcome + " — " + e.message), e.time_s);
      UpdateButtons();
      emit Finished(outcome_);
      break;
    case EventType::kLog:
      Log(QString::fromStdString(e.message), e.time_s);
      break;
    default:
      break;
  }
}

void MainWindow::ApplySnapshot(const Snapshot& snap) {
  // Cameras and overlays.
  if (snap.images_fresh)
    for (auto* view : cameras_) {
      auto it = snap.images.find(view->name().toStdString());
      if (it != snap.images.end()) view->SetImage(it->second);
    }
  for (auto* view : cameras_) {
    Overlay ov;
    const std::string cam = view->name().toStdString();
    // Features arrive only on cycles that processed a new frame: keep the last
    // ones per camera until the stage changes.
    if (auto fresh = snap.features.find(cam); fresh != snap.features.end()) last_features_[cam] = fresh->second;
    if (auto seen = last_features_.find(cam); seen != last_features_.end()) {
      const CameraFeatures& f = seen->second;
      if (f.quad) {
        Overlay::Polygon poly;
        for (const Eigen::Vector2d& c : *f.quad) poly.points.emplace_back(c.x(), c.y());
        poly.color = QColor(0, 255, 255);
        poly.vertices = true;
        ov.polygons.push_back(poly);
      }
      if (f.blob) {
        Overlay::Marker m;
        m.at = QPointF(f.blob->centroid.x(), f.blob->centroid.y());
        m.color = QColor(255, 255, 0);
        m.angle_rad = f.blob->angle_rad;
        m.axis_len_px = std::sqrt(std::max(0.0, f.blob->area_px)) * 0.7;
        ov.markers.push_back(m);
      }
    }
    if (auto it = snap.reprojected_mark.find(cam); it != snap.reprojected_mark.end()) {
      Overlay::Polygon model;
      for (const auto& p : it->second) model.points.emplace_back(p.x(), p.y());
      model.color = QColor(255, 0, 255);
      ov.polygons.push_back(model);
      reprojected_cameras_.insert(cam);
    }
    // Desired features f* (teach-by-showing) on the wrist cameras during precise alignment.
    if (session_ && snap.stage == "precise_align" && cam.rfind("wrist_", 0) == 0) {
      const std::string arm = cam.substr(6);
      if (const Value* fs = session_->task().Find("f_star"))
        if (const Value* a = fs->Find(arm)) {
          Overlay::Marker m;
          m.at = QPointF(a->GetDouble("u", 0), a->GetDouble("v", 0));
          m.color = QColor(80, 255, 80);
          m.cross = false;
          m.angle_rad = a->GetDouble("theta_rad", 0);
          m.axis_len_px = std::sqrt(std::max(0.0, a->GetDouble("s", 0))) * 0.7;
          m.label = "f*";
          ov.markers.push_back(m);
        }
    }
    if (cam == "head_left") ov.caption = QString::fromStdString(snap.stage);
    view->SetOverlay(ov);
  }

  // Stage progress and plots (a replay fills its plots once, when opened).
  if (!snap.stage.empty()) stages_->SetProgress(snap.stage, snap.time_in_stage_s, snap.error_norm);
  if (!replaying_) AddToPlots(snap);


  // Frames: believed (axes, tree) and true (simulator) beside them.
  frame_tree_->SetFrames("base", snap.T_base);
  Transform T_world_base = Transform::Identity();
  if (auto it = snap.T_base.find("world"); it != snap.T_base.end()) T_world_base = it->second.inverse();
  for (const char* name : kShownFrames) {
    auto it = snap.T_base.find(name);
    if (it == snap.T_base.end()) continue;
    scene_->SetFrame(name, T_world_base * it->second, std::string(name) == "base" ? 250 : 120);
  }
  // Robot links (believed): chest → neck → head, chest → hands.
  SceneView::Lines links;
  links.rgb = {0.9, 0.9, 0.95};
  links.width_px = 4;
  auto pos = [&](const char* n) -> std::optional<Eigen::Vector3d> {
    auto it = snap.T_base.find(n);
    if (it == snap.T_base.end()) return std::nullopt;
    return (T_world_base * it->second).translation();
  };
  std::vector<Eigen::Vector3d> spine;
  for (const char* n : {"base", "neck", "head"})
    if (auto p = pos(n)) spine.push_back(*p);
  links.polylines.push_back(spine);
  for (const char* hand : {"hand_left", "hand_right"})
    if (auto b = pos("base"), h = pos(hand); b && h) links.polylines.push_back({*b, *h});
  scene_->SetLines("links", links);
  // Camera frusta.
  SceneView::Lines frusta;
  frusta.rgb = {0.4, 0.8, 1.0};
  frusta.width_px = 1;
  for (const char* cam : {"head_left", "head_right", "wrist_left", "wrist_right"})
    if (auto it = snap.T_base.find(cam); it != snap.T_base.end())
      for (auto& l : Frustum(T_world_base * it->second, std::string(cam).rfind("head", 0) == 0 ? 400 : 150))
        frusta.polylines.push_back(l);
  scene_->SetLines("frusta", frusta);
  // Hand trail (bounded).
  SceneView::Lines trail;
  trail.rgb = {1.0, 0.6, 0.2};
  for (int a = 0; a < 2; ++a) {
    if (auto h = pos(a == 0 ? "hand_left" : "hand_right")) {
      auto& t = hand_trail_[a];
      if (t.empty() || (Eigen::Vector3d(t.back()[0], t.back()[1], t.back()[2]) - *h).norm() > 5)
        t.push_back({h->x(), h->y(), h->z()});
      if (t.size() > 3000) t.erase(t.begin(), t.begin() + 1000);
      std::vector<Eigen::Vector3d> pl;
      for (auto& p : t) pl.emplace_back(p[0], p[1], p[2]);
      trail.polylines.push_back(pl);
    }
  }
  scene_->SetLines("hand_trail", trail);
  // Simulator truth: the true valve and target beside the believed ones.
  for (const auto& [name, T] : snap.T_world_true) {
    if (name == "valve" || name == "rect" || name == "target" || name == "handle_left" || name == "handle_right")
      scene_->SetFrame("true " + name, T, 100);
  }
  if (auto it = snap.T_world_true.find("valve"); it != snap.T_world_true.end()) {
    SceneView::Lines valve;
    valve.rgb = {0.85, 0.2, 0.2};
    valve.width_px = 3;
    std::vector<Eigen::Vector3d> ring;
    for (int i = 0; i <= 48; ++i) {
      const double a = 2 * M_PI * i / 48;
      ring.push_back(it->second * Eigen::Vector3d(200 * std::cos(a), 200 * std::sin(a), 0));
    }
    valve.polylines.push_back(ring);
    scene_->SetLines("valve", valve);
  }
  // Frame the robot and the valve when a stage begins (or on the first snapshot),
  // leaving the operator's own view alone in between.
  if (refocus_) {
    refocus_ = false;
    Eigen::Vector3d center = T_world_base.translation();
    double distance = 3500;
    if (auto it = snap.T_world_true.find("valve"); it != snap.T_world_true.end()) {
      const Eigen::Vector3d valve = it->second.translation();
      center = 0.5 * (center + valve);
      // VTK's default 30° view angle shows about 0.5 x distance: 2.4 x the separation frames both.
      distance = std::max(3000.0, 2.4 * (valve - T_world_base.translation()).norm() + 800);
    }
    scene_->LookAt(center, distance);
  }
  scene_->Render();
}

void MainWindow::AddToPlots(const Snapshot& snap) {
  if (!snap.stage.empty()) plots_->AddErrorNorm(snap.stage, snap.time_s, snap.error_norm);
  plots_->AddVelocity("base vx (mm/s)", snap.time_s, snap.command.base_velocity.x());
  plots_->AddVelocity("base vy (mm/s)", snap.time_s, snap.command.base_velocity.y());
  plots_->AddVelocity("base wz (rad/s)", snap.time_s, snap.command.base_velocity.z());
  for (int a = 0; a < 2; ++a)
    if (snap.command.arm_q_dot[a].size())
      plots_->AddVelocity(a == 0 ? "|q_dot| left arm (rad/s)" : "|q_dot| right arm (rad/s)", snap.time_s,
                          snap.command.arm_q_dot[a].norm());
  if (auto it = snap.truth_scalars.find("valve_angle_rad"); it != snap.truth_scalars.end())
    plots_->AddValveAngle(snap.time_s, DegFromRad(it->second));
}

bool MainWindow::OpenRecording(const std::string& dir) {
  timer_->stop();
  session_.reset();
  try {
    replay_ = ReadRecording(dir);
  } catch (const Error& e) {
    Log(QString("cannot open recording: ") + e.what());
    SetStatus("error: cannot open recording (see log)");
    UpdateButtons();
    return false;
  }
  replay_dir_ = dir;
  replaying_ = true;
  plots_->Clear();
  for (const Value& line : replay_) {
    const Value* tel = line.Find("telemetry");
    if (!tel) continue;
    Snapshot s;
    s.time_s = tel->GetDouble("time_s", 0);
    s.stage = tel->GetString("stage", "");
    s.error_norm = tel->GetDouble("error_norm", 0);
    AddToPlots(s);
  }
  // Stages from the recorded stage events, in first-seen order.
  std::vector<StageRow> rows;
  for (const Value& line : replay_) {
    if (line.GetString("type", "") != "stage_entered") continue;
    const std::string s = line.GetString("stage", "");
    bool seen = false;
    for (auto& r : rows) seen = seen || r.name == s;
    if (!seen) rows.push_back({s, s});
  }
  stages_->SetStages(rows);
  Log(QString("opened recording %1 (%2 lines)").arg(QString::fromStdString(dir)).arg(replay_.size()));
  replay_slider_->setEnabled(true);
  replay_slider_->setRange(0, std::max<int>(0, static_cast<int>(replay_.size()) - 1));
  replay_slider_->setValue(0);
  ShowReplayIndex(0);
  SetStatus("replay — drag the slider to scrub");
  done_ = true;
  UpdateButtons();
  return true;
}

void MainWindow::ShowReplayIndex(int index) {
  if (replay_.empty() || index < 0 || index >= static_cast<int>(replay_.size())) return;
  // Stage states up to this line.
  std::vector<StageRow> rows;
  for (int i = 0; i <= index; ++i) {
    const Value& line = replay_[i];
    const std::string type = line.GetString("type", "");
    if (type == "stage_entered") stages_->SetState(line.GetString("stage", ""), "active");
    if (type == "stage_left") stages_->SetState(line.GetString("stage", ""), line.GetString("outcome", ""));
  }
  // Nearest telemetry at or before this line, and the latest frames before it.
  Snapshot snap;
  bool have = false;
  for (int i = index; i >= 0 && !have; --i) {
    const Value& line = replay_[i];
    const Value* tel = line.Find("telemetry");
    if (!tel) continue;
    have = true;
    snap.time_s = tel->GetDouble("time_s", 0);
    snap.stage = tel->GetString("stage", "");
    snap.time_in_stage_s = tel->GetDouble("time_in_stage_s", 0);
    snap.error_norm = tel->GetDouble("error_norm", 0);
    if (const Value* frames = tel->Find("T_base"))
      for (const auto& [name, f] : frames->entries()) snap.T_base[name] = TransformFromValue(f);
    if (const Value* f = tel->Find("features")) snap.features = FeaturesFromValue(*f);
  }
  for (int i = index; i >= 0; --i) {
    const Value* frames = replay_[i].Find("frames");
    if (!frames) continue;
    for (const auto& [cam, file] : frames->entries()) {
      QImage img(QString::fromStdString((std::filesystem::path(replay_dir_) / file.AsString()).string()));
      if (!img.isNull()) snap.images[cam] = img;
    }
    snap.images_fresh = true;
    break;
  }
  if (have || snap.images_fresh) ApplySnapshot(snap);
}

}  // namespace vgrasp::ui
