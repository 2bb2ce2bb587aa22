// Console smoke tests under Xvfb: the window starts, the VTK view really
// renders (not blank), and Abort (button, Esc, Space) reaches the status bar.
#include <QApplication>
#include <QImage>
#include <QPushButton>
#include <QSurfaceFormat>
#include <QVTKOpenGLNativeWidget.h>
#include <QtTest/QtTest>

#include <set>

#include "vgrasp_ui/main_window.h"
#include "vgrasp_ui/scene_view.h"

class ConsoleTest : public QObject {
  Q_OBJECT
 private slots:
  void sceneViewRendersSomethingOtherThanBackground() {
    vgrasp::ui::MainWindow window("valve");
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QTest::qWait(300);
    window.scene()->Render();
    const QImage shot = window.grab().toImage();
    QVERIFY(shot.width() >= 1000);
    const QString dir = qEnvironmentVariable("VGRASP_SCREENSHOT_DIR", ".");
    shot.save(dir + "/console_smoke.png");
    // The 3-D view shows a gradient background, a grid and frame axes: many
    // distinct colours. A blank (unrendered) GL widget would be one or two.
    const QImage view = window.scene()->grab().toImage();
    std::set<QRgb> colours;
    for (int y = 0; y < view.height(); y += 3)
      for (int x = 0; x < view.width(); x += 3) colours.insert(view.pixel(x, y));
    QVERIFY2(colours.size() > 50, qPrintable(QString("only %1 colours in the 3-D view").arg(colours.size())));
    // Pure red-ish pixels exist: the x axes of the world and base frames.
    int red = 0;
    for (int y = 0; y < view.height(); ++y)
      for (int x = 0; x < view.width(); ++x) {
        const QColor c = view.pixelColor(x, y);
        if (c.red() > 180 && c.green() < 80 && c.blue() < 80) ++red;
      }
    QVERIFY2(red > 20, "no frame axes visible in the 3-D view");
    QCOMPARE(window.scene()->frame_count(), 2);
  }

  void abortFromButtonAndKeys() {
    for (int how = 0; how < 3; ++how) {
      vgrasp::ui::MainWindow window("valve");
      window.show();
      QVERIFY(QTest::qWaitForWindowExposed(&window));
      QVERIFY(!window.status_text().contains("aborted"));
      if (how == 0) QTest::mouseClick(window.abort_button(), Qt::LeftButton);
      if (how == 1) QTest::keyClick(&window, Qt::Key_Escape);
      if (how == 2) QTest::keyClick(&window, Qt::Key_Space);
      QVERIFY2(window.status_text() == QString::fromUtf8("aborted — robot stopped"),
               qPrintable(QString("abort path %1 left status '%2'").arg(how).arg(window.status_text())));
    }
  }
};

int main(int argc, char** argv) {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  ConsoleTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_console.moc"
