// MainWindow — the operator console: four camera views with overlays, the 3-D
// scene (VTK), stage panel (the chapter's Table 4), frame tree, plots, log, and
// the controls: Open, Start, Pause, Step, Reset, speed, and a large Abort
// (Esc / Space, from anywhere in the window). The engine runs on a worker thread
// (EngineSession); a 30 Hz timer pulls its latest snapshot, so the UI never
// waits on it and nothing queues without bound. Also opens recordings
// (`--replay DIR`) and scrubs through them.
#pragma once

#include <QMainWindow>
#include <QString>

#include <memory>
#include <set>
#include <string>
#include <vector>

#include "vgrasp/engine/stage_features.h"
#include "vgrasp/io/value.h"

class QComboBox;
class QLabel;
class QPlainTextEdit;
class QPushButton;
class QSlider;
class QTimer;

namespace vgrasp::ui {

class CalibrationPanel;
class CameraView;
class EngineSession;
class FrameTreePanel;
class PlotPanel;
class SceneView;
class StagePanel;
struct Snapshot;
struct SessionEvent;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  // Returns false (and says why in the log/status) when the scenario is bad.
  bool OpenScenario(const std::string& scenario);
  bool OpenRecording(const std::string& dir);

  SceneView* scene() const { return scene_; }
  StagePanel* stage_panel() const { return stages_; }
  FrameTreePanel* frame_tree() const { return frame_tree_; }
  PlotPanel* plots() const { return plots_; }
  CalibrationPanel* calibration() const { return calibration_; }
  CameraView* camera(const std::string& name) const;
  QPushButton* abort_button() const { return abort_; }
  QSlider* replay_slider() const { return replay_slider_; }
  EngineSession* session() const { return session_.get(); }
  QString status_text() const;
  QString log_text() const;
  // Engine finished (success/failure/abort) — for --exit-when-done.
  bool done() const { return done_; }
  QString outcome() const { return outcome_; }
  void Log(const QString& line, double sim_time_s = -1);
  // Longest time one Poll() (events + snapshot → widgets) took, and how many ran:
  // the UI's responsiveness budget is 50 ms per frame (docs/benchmarks.md).
  double max_poll_ms() const { return max_poll_ms_; }
  // Cameras that have shown the reprojected mark model at least once (tests).
  const std::set<std::string>& reprojected_cameras() const { return reprojected_cameras_; }
  int polls() const { return polls_; }
  int slow_polls() const { return slow_polls_; }  // polls over 50 ms

 signals:
  void Finished(const QString& outcome);
  void StageChanged(const QString& stage, const QString& what);

 public slots:
  void Start();
  void Pause();
  void StepOnce();
  void Reset();
  void Abort();
  void Poll();  // pull events and the latest snapshot from the engine thread

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void BuildUi();
  void ApplySnapshot(const Snapshot& snap);
  void ApplyEvent(const SessionEvent& e);
  void ShowReplayIndex(int index);
  void AddToPlots(const Snapshot& snap);
  void SetStatus(const QString& text);
  void UpdateButtons();

  std::unique_ptr<EngineSession> session_;
  std::vector<CameraView*> cameras_;
  SceneView* scene_ = nullptr;
  StagePanel* stages_ = nullptr;
  FrameTreePanel* frame_tree_ = nullptr;
  PlotPanel* plots_ = nullptr;
  CalibrationPanel* calibration_ = nullptr;
  QPlainTextEdit* log_ = nullptr;
  QPushButton *open_ = nullptr, *start_ = nullptr, *pause_ = nullptr, *step_ = nullptr,
              *reset_ = nullptr, *abort_ = nullptr, *open_recording_ = nullptr;
  QComboBox* speed_ = nullptr;
  QLabel* status_ = nullptr;
  QLabel* readout_ = nullptr;
  QSlider* replay_slider_ = nullptr;
  QTimer* timer_ = nullptr;
  bool done_ = false;
  QString outcome_;
  std::string current_stage_;
  std::vector<std::vector<double>> hand_trail_[2];
  std::vector<Value> replay_;  // recorded lines (replay mode)
  std::string replay_dir_;
  bool replaying_ = false;
  bool refocus_ = true;
  double max_poll_ms_ = 0;
  int polls_ = 0;
  int slow_polls_ = 0;
  std::set<std::string> reprojected_cameras_;
  FeatureReport last_features_;  // per camera, until the stage changes  // frame robot + valve at the next snapshot
};

}  // namespace vgrasp::ui
