// vgrasp-console [SCENARIO | --replay DIR] [--start] [--speed F] [--exit-when-done]
//                [--screenshot FILE] [--abort-after SECONDS] [--quit-after SECONDS]
// The operator console; the scripting hooks serve tests and docs.
#include <QApplication>
#include <QCommandLineParser>
#include <QSurfaceFormat>
#include <QTimer>
#include <QVTKOpenGLNativeWidget.h>

#include <iostream>

#include "vgrasp_ui/engine_session.h"
#include "vgrasp_ui/main_window.h"
#include "vgrasp_ui/scene_view.h"

namespace {

bool SaveScreenshot(vgrasp::ui::MainWindow& w, const QString& file) {
  w.Poll();
  w.scene()->Render();
  if (w.grab().save(file)) return true;
  std::cerr << "vgrasp-console: cannot save screenshot " << file.toStdString() << "\n";
  return false;
}

double ParseSeconds(const QCommandLineParser& p, const QCommandLineOption& o, bool* ok) {
  const double s = p.value(o).toDouble(ok);
  if (!*ok || s < 0) {
    std::cerr << "vgrasp-console: --" << o.names().first().toStdString()
              << " needs a non-negative number, got '" << p.value(o).toStdString() << "'\n";
    *ok = false;
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  // Must precede QApplication so every GL context gets VTK's format.
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  QApplication::setApplicationName("vgrasp-console");
  QCommandLineParser parser;
  parser.setApplicationDescription(
      "vgrasp operator console: the robot's cameras, its believed frames in 3-D, the stages of the "
      "approach-to-grasp task; start, pause, step, reset and ABORT (Esc / Space).");
  parser.addHelpOption();
  parser.addPositionalArgument("scenario", "Scenario file or embedded name (default: valve)");
  QCommandLineOption replay("replay", "Open a recording folder (from `vgrasp run --record DIR`).", "DIR");
  QCommandLineOption start("start", "Start the task at once.");
  QCommandLineOption speed("speed", "Speed factor: 1 real time, N faster, 0 as fast as possible.", "F", "1");
  QCommandLineOption exit_when_done("exit-when-done", "Quit when the task ends (exit code 0 on success, 1 failure, 7 abort).");
  QCommandLineOption screenshot("screenshot", "Save the whole window to FILE when the run ends (or at --quit-after).", "FILE");
  QCommandLineOption abort_after("abort-after", "Press Abort after SECONDS of wall time.", "SECONDS");
  QCommandLineOption quit_after("quit-after", "Quit after SECONDS of wall time.", "SECONDS");
  for (const auto& o : {replay, start, speed, exit_when_done, screenshot, abort_after, quit_after}) parser.addOption(o);
  parser.process(app);

  vgrasp::ui::MainWindow window;
  window.show();
  const QStringList args = parser.positionalArguments();
  bool opened = parser.isSet(replay) ? window.OpenRecording(parser.value(replay).toStdString())
                                     : window.OpenScenario(args.isEmpty() ? "valve" : args.first().toStdString());
  bool ok = true;
  const double speed_factor = parser.value(speed).toDouble(&ok);
  if (!ok) {
    std::cerr << "vgrasp-console: --speed needs a number\n";
    return 2;
  }
  if (window.session()) window.session()->SetSpeed(speed_factor);
  if (!opened && (parser.isSet(exit_when_done) || parser.isSet(quit_after))) {
    std::cerr << "vgrasp-console: " << window.status_text().toStdString() << "\n"
              << window.log_text().toStdString() << "\n";
    return 3;
  }
  if (parser.isSet(start)) window.Start();
  const QString shot = parser.value(screenshot);
  if (parser.isSet(abort_after)) {
    const double s = ParseSeconds(parser, abort_after, &ok);
    if (!ok) return 2;
    QTimer::singleShot(static_cast<int>(s * 1000), &window, [&] { window.Abort(); });
  }
  if (parser.isSet(exit_when_done)) {
    QObject::connect(&window, &vgrasp::ui::MainWindow::Finished, &app, [&](const QString& outcome) {
      // Let the last snapshot reach the widgets before the screenshot.
      QTimer::singleShot(300, &app, [&, outcome] {
        if (!shot.isEmpty()) SaveScreenshot(window, shot);
        app.exit(outcome == "success" ? 0 : outcome == "aborted" ? 7 : 1);
      });
    });
  }
  if (parser.isSet(quit_after)) {
    const double s = ParseSeconds(parser, quit_after, &ok);
    if (!ok) return 2;
    QTimer::singleShot(static_cast<int>(s * 1000), &app, [&] {
      if (!shot.isEmpty() && !SaveScreenshot(window, shot)) {
        app.exit(4);
        return;
      }
      app.exit(window.done() ? (window.outcome() == "success" ? 0 : 1) : 0);
    });
  }
  return app.exec();
}
