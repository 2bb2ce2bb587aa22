// MainWindow — the operator console: camera views, 3-D scene, stage panel,
// controls (Start / Abort) and log. In this first version the engine is not
// wired (issue 7/8): it shows the scenario's frames and says so in the status.
#pragma once

#include <QMainWindow>

#include <string>

class QLabel;
class QListWidget;
class QPlainTextEdit;
class QPushButton;

namespace vgrasp::ui {

class SceneView;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(const std::string& scenario, QWidget* parent = nullptr);
  SceneView* scene() const { return scene_; }
  QPushButton* abort_button() const { return abort_; }
  QString status_text() const;
  void Log(const QString& line);

 public slots:
  void Abort();

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void LoadScenario(const std::string& scenario);
  SceneView* scene_ = nullptr;
  QListWidget* stages_ = nullptr;
  QPlainTextEdit* log_ = nullptr;
  QPushButton* start_ = nullptr;
  QPushButton* abort_ = nullptr;
  QLabel* status_ = nullptr;
};

}  // namespace vgrasp::ui
