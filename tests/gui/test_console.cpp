// Console tests under Xvfb, driving the real window with QTest: the default
// scenario runs through its stages to success; abort during approach stops the
// robot; a recording opens and scrubs; the views are not blank.
#include <QApplication>
#include <QDir>
#include <QImage>
#include <QPushButton>
#include <QSlider>
#include <QSurfaceFormat>
#include <QVTKOpenGLNativeWidget.h>
#include <QtTest/QtTest>

#include <cmath>
#include <filesystem>
#include <optional>
#include <set>

#include "vgrasp/calib/head_eye_calibrator.h"
#include "vgrasp/engine/recorder.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/plugin/registry.h"
#include "vgrasp_ui/calibration_panel.h"
#include "vgrasp_ui/camera_view.h"
#include "vgrasp_ui/engine_session.h"
#include "vgrasp_ui/main_window.h"
#include "vgrasp_ui/scene_view.h"
#include "vgrasp_ui/stage_panel.h"

using vgrasp::ui::MainWindow;

namespace {

int CountDistinctColours(const QImage& img) {
  std::set<QRgb> colours;
  for (int y = 0; y < img.height(); y += 3)
    for (int x = 0; x < img.width(); x += 3) colours.insert(img.pixel(x, y));
  return static_cast<int>(colours.size());
}

int CountRedPixels(const QImage& img) {
  int red = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) {
      const QColor c = img.pixelColor(x, y);
      if (c.red() > 120 && c.red() > 2 * c.green() && c.red() > 2 * c.blue()) ++red;
    }
  return red;
}

// Where screenshots go: ctest sets the build folder; never the source tree.
QString ShotDir() { return qEnvironmentVariable("VGRASP_SCREENSHOT_DIR", QDir::tempPath()); }

}  // namespace

class ConsoleTest : public QObject {
  Q_OBJECT
 private slots:
  void abortWithoutSessionIsHarmless() {
    MainWindow window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QTest::keyClick(&window, Qt::Key_Escape);
    QVERIFY(window.log_text().contains("nothing is running"));
  }

  void badScenarioIsReportedNotCrashed() {
    MainWindow window;
    window.show();
    QVERIFY(!window.OpenScenario("/nonexistent/scenario.yaml"));
    QVERIFY(window.status_text().contains("error"));
    QVERIFY(window.log_text().contains("/nonexistent/scenario.yaml"));
  }

  void defaultScenarioRunsToSuccessThroughEveryStage() {
    MainWindow window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY2(window.OpenScenario("valve"), qPrintable(window.log_text()));
    window.session()->SetSpeed(0);  // as fast as possible
    QStringList entered;
    QImage left_at_search_end;
    int red_at_search_end = -1;
    connect(&window, &MainWindow::StageChanged, [&](const QString& stage, const QString& what) {
      if (what == "entered") entered << stage;
      if (stage == "search" && what == "done" && red_at_search_end < 0) {
        // The frame shown when search found the mark: the red mark must be in it.
        window.Poll();
        left_at_search_end = window.camera("head_left")->image();
        red_at_search_end = CountRedPixels(left_at_search_end);
      }
    });
    window.Start();
    QTRY_VERIFY_WITH_TIMEOUT(window.done(), 240000);
    QCOMPARE(window.outcome(), QString("success"));
    for (const char* s : {"search", "approach", "coarse_align", "precise_align", "grasp"}) {
      QVERIFY2(entered.contains(s), qPrintable("never entered " + QString(s) + "; entered: " + entered.join(",")));
      QCOMPARE(window.stage_panel()->StateOf(s), QString("done"));
    }
    QVERIFY2(red_at_search_end > 30, qPrintable(QString("red pixels when search ended: %1").arg(red_at_search_end)));
    left_at_search_end.save(ShotDir() + "/console_search_found.png");
    // The 3-D view shows frames (many colours, not a blank GL widget).
    window.scene()->Render();
    QVERIFY(CountDistinctColours(window.scene()->grab().toImage()) > 50);
    QVERIFY(window.scene()->HasFrame("hand_left"));
    // The believed valve (from coarse alignment's estimate) beside the simulator's true one.
    QVERIFY(window.scene()->HasFrame("valve"));
    QVERIFY(window.scene()->HasFrame("true valve"));
    // The mark model reprojected from the believed pose was drawn in both head views.
    QVERIFY(window.reprojected_cameras().count("head_left"));
    QVERIFY(window.reprojected_cameras().count("head_right"));
    // ... and it sits on the red square: the estimate went in through the believed
    // head chain and comes back out through the same chain, so only measurement
    // noise and head motion since the estimate separate them (a few px; the
    // mark is ~130 px wide at this range).
    {
      const auto* view = window.camera("head_left");
      const QImage img = view->image();
      double su = 0, sv = 0;
      int n = 0;
      for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x) {
          const QColor c = img.pixelColor(x, y);
          if (c.red() > 120 && c.red() > 2 * c.green() && c.red() > 2 * c.blue()) su += x, sv += y, ++n;
        }
      QVERIFY(n > 100);
      const vgrasp::ui::Overlay::Polygon* model = nullptr;
      for (const auto& p : view->overlay().polygons)
        if (p.color == QColor(255, 0, 255)) model = &p;
      QVERIFY(model && model->points.size() == 4);
      QPointF c(0, 0);
      for (const auto& p : model->points) c += p / 4.0;
      const double d = std::hypot(c.x() - su / n, c.y() - sv / n);
      QVERIFY2(d < 10, qPrintable(QString("reprojected mark %1 px from the red square").arg(d)));
    }
    window.grab().save(ShotDir() + "/console_done.png");
    // Responsiveness is a benchmark figure (docs/benchmarks.md), not an assertion.
    qInfo("UI frames handled: %d, longest %.1f ms, over 50 ms: %d", window.polls(), window.max_poll_ms(),
          window.slow_polls());
  }

  void abortDuringApproachStopsTheRobot() {
    MainWindow window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY2(window.OpenScenario("valve"), qPrintable(window.log_text()));
    window.session()->SetSpeed(0);
    bool in_approach = false;
    connect(&window, &MainWindow::StageChanged, [&](const QString& stage, const QString& what) {
      if (stage == "approach" && what == "entered") in_approach = true;
    });
    window.Start();
    QTRY_VERIFY_WITH_TIMEOUT(in_approach || window.done(), 120000);
    QVERIFY(in_approach);
    window.session()->Pause();  // hold the engine inside approach, then abort
    QTest::keyClick(&window, Qt::Key_Escape);
    QTRY_VERIFY_WITH_TIMEOUT(window.done(), 10000);
    QCOMPARE(window.status_text(), QString::fromUtf8("aborted — robot stopped"));
    QCOMPARE(window.stage_panel()->StateOf("approach"), QString("aborted"));
    QVERIFY(window.session()->last_command().IsZero());
    QCOMPARE(window.session()->state(), vgrasp::EngineState::kAborted);
  }

  void sessionPauseIsTheEnginesAndStepRunsOneCycle() {
    // One run loop: the console's Pause is the engine's (before, the session
    // kept its own loop and state() said "running" while paused).
    vgrasp::ui::EngineSession session("valve");
    session.SetSpeed(0);
    QCOMPARE(session.state(), vgrasp::EngineState::kIdle);
    session.Start();
    int64_t cycle = -1;
    auto latest_cycle = [&] {
      if (auto snap = session.TakeSnapshot()) cycle = snap->cycle;
      return cycle;
    };
    QTRY_VERIFY_WITH_TIMEOUT(latest_cycle() > 5, 60000);
    session.Pause();
    QCOMPARE(session.state(), vgrasp::EngineState::kPaused);
    QVERIFY(session.paused());
    QTest::qWait(200);  // an in-flight cycle ends; then nothing runs
    latest_cycle();
    const int64_t paused_at = cycle;
    QTest::qWait(200);
    QCOMPARE(latest_cycle(), paused_at);
    session.Step();
    QTRY_COMPARE_WITH_TIMEOUT(latest_cycle(), paused_at + 1, 20000);
    QTest::qWait(200);
    QCOMPARE(latest_cycle(), paused_at + 1);
    QCOMPARE(session.state(), vgrasp::EngineState::kPaused);
    // The snapshot says what the engine says.
    session.Step();
    std::optional<vgrasp::ui::Snapshot> snap;
    auto take = [&] {  // QTRY_* evaluates its expression once more at the end
      if (auto s = session.TakeSnapshot()) snap = std::move(s);
      return snap.has_value();
    };
    QTRY_VERIFY_WITH_TIMEOUT(take(), 20000);
    QCOMPARE(snap->state, vgrasp::EngineState::kPaused);
    // Abort while paused stops the robot; Reset goes back to idle.
    session.Abort();
    QTRY_COMPARE_WITH_TIMEOUT(session.state(), vgrasp::EngineState::kAborted, 20000);
    QVERIFY(session.last_command().IsZero());
    session.Reset();
    QTRY_COMPARE_WITH_TIMEOUT(session.state(), vgrasp::EngineState::kIdle, 20000);
  }

  void calibrationPanelComparesMethodsOnARealDataset() {
    // MoveIt Calibration's 50 eye-to-hand samples (BSD, copied into tests/data).
    const std::string data = std::string(VGRASP_SOURCE_DIR) + "/tests/data/moveit/pose_samples.json";
    if (!std::filesystem::exists(data)) QSKIP("tests/data/moveit/pose_samples.json not present");
    vgrasp::Registry::Default().AddDefaultSearchPaths();
    vgrasp::Registry::Default().Load();
    MainWindow window;
    QVERIFY2(window.calibration()->RunOnDataset(data), qPrintable(window.calibration()->status()));
    QVERIFY(window.calibration()->method_rows() >= 2);
    int ok = 0;
    for (const auto& r : window.calibration()->results())
      if (r.status == vgrasp::CalibrationStatus::kOk && r.residuals.size() == 50) ++ok;
    QVERIFY2(ok >= 1, "no method calibrated the MoveIt set");
    QVERIFY(!window.calibration()->RunOnDataset("/nonexistent/dataset.yaml"));
    QVERIFY(window.calibration()->status().contains("/nonexistent/dataset.yaml"));
  }

  void calibrationPanelRunsOnSimulatedHeadMotions() {
    vgrasp::Registry::Default().AddDefaultSearchPaths();
    vgrasp::Registry::Default().Load();
    MainWindow window;
    QVERIFY2(window.calibration()->RunOnSimulatedMotions(6, 3), qPrintable(window.calibration()->status()));
    QVERIFY(window.calibration()->status().contains("true T_head_cam"));
    // The default method recovers the true head-eye transform from the simulated
    // images (the CLI test tests/sim_head_eye bounds it at 0.2° / 3 mm for 8 motions;
    // 6 motions get a little more room).
    const auto& results = window.calibration()->results();
    QCOMPARE(window.calibration()->truth_errors().size(), results.size());
    bool refined_seen = false;
    for (size_t i = 0; i < results.size(); ++i) {
      if (results[i].method != "refined") continue;
      refined_seen = true;
      QCOMPARE(int(results[i].residuals.size()), 7);
      const auto d = window.calibration()->truth_errors()[i];
      QVERIFY2(d.rotation_rad < vgrasp::RadFromDeg(0.3) && d.translation_mm < 4.0,
               qPrintable(QString("refined vs truth: %1 deg, %2 mm")
                              .arg(vgrasp::DegFromRad(d.rotation_rad)).arg(d.translation_mm)));
    }
    QVERIFY(refined_seen);
  }

  void opensARecordingAndScrubs() {
    namespace fs = std::filesystem;
    const fs::path dir = fs::path(ShotDir().toStdString()) / "gui_recording";
    fs::remove_all(dir);
    // A recording written by the real recorder: header, stage events, telemetry.
    {
      vgrasp::Recorder rec(dir.string(), vgrasp::RecorderOptions{0.2, 1}, true);
      vgrasp::Event e;
      e.type = vgrasp::EventType::kStageEntered;
      e.stage = "search";
      e.message = "task start";
      rec.OnEvent(e);
      vgrasp::Telemetry t;
      t.stage = "search";
      t.time_s = 0.5;
      t.error_norm = 3;
      t.frames.Set("base", vgrasp::Transform::Identity());
      t.frames.Set("hand_left", vgrasp::MakeTransform(Eigen::Matrix3d::Identity(), {300, 200, -100}));
      vgrasp::Event te;
      te.type = vgrasp::EventType::kTelemetry;
      te.time_s = 0.5;
      te.telemetry = &t;
      rec.OnEvent(te);
      vgrasp::Event left;
      left.type = vgrasp::EventType::kStageLeft;
      left.stage = "search";
      left.outcome = "done";
      left.time_s = 1.0;
      rec.OnEvent(left);
      rec.Flush();
    }
    MainWindow window;
    window.show();
    QVERIFY2(window.OpenRecording(dir.string()), qPrintable(window.log_text()));
    QVERIFY(window.replay_slider()->isEnabled());
    QVERIFY(window.replay_slider()->maximum() >= 3);
    window.replay_slider()->setValue(2);  // the telemetry line
    QCOMPARE(window.stage_panel()->StateOf("search"), QString("active"));
    QVERIFY(window.scene()->HasFrame("hand_left"));
    window.replay_slider()->setValue(window.replay_slider()->maximum());
    QCOMPARE(window.stage_panel()->StateOf("search"), QString("done"));
    QVERIFY(!window.OpenRecording("/nonexistent/recording"));
    QVERIFY(window.log_text().contains("no events.jsonl"));
  }
};

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  ConsoleTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_console.moc"
