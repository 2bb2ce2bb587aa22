// vgrasp-console [SCENARIO] [--screenshot FILE] [--quit-after SECONDS]
#include <QApplication>
#include <QCommandLineParser>
#include <QSurfaceFormat>
#include <QTimer>
#include <QVTKOpenGLNativeWidget.h>

#include <iostream>

#include "vgrasp_ui/main_window.h"
#include "vgrasp_ui/scene_view.h"

int main(int argc, char** argv) {
  // Must precede QApplication so every GL context gets VTK's format.
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  QApplication::setApplicationName("vgrasp-console");
  QCommandLineParser parser;
  parser.setApplicationDescription("vgrasp operator console: camera views, 3-D frames, stages, abort.");
  parser.addHelpOption();
  parser.addPositionalArgument("scenario", "Scenario file or embedded name (default: valve)");
  QCommandLineOption screenshot("screenshot", "Save the whole window to FILE before quitting.", "FILE");
  QCommandLineOption quit_after("quit-after", "Quit after SECONDS (for tests and docs).", "SECONDS");
  parser.addOption(screenshot);
  parser.addOption(quit_after);
  parser.process(app);
  const QStringList args = parser.positionalArguments();
  const std::string scenario = args.isEmpty() ? "valve" : args.first().toStdString();

  vgrasp::ui::MainWindow window(scenario);
  window.show();
  if (parser.isSet(quit_after)) {
    bool ok = false;
    const double seconds = parser.value(quit_after).toDouble(&ok);
    if (!ok || seconds < 0) {
      std::cerr << "vgrasp-console: --quit-after needs a non-negative number of seconds\n";
      return 2;
    }
    QTimer::singleShot(static_cast<int>(seconds * 1000), [&] {
      if (parser.isSet(screenshot)) {
        window.scene()->Render();
        const QString file = parser.value(screenshot);
        if (!window.grab().save(file)) {
          std::cerr << "vgrasp-console: cannot save screenshot " << file.toStdString() << "\n";
          app.exit(4);
          return;
        }
      }
      app.quit();
    });
  }
  return app.exec();
}
