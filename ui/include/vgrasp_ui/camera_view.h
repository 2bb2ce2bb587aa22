// CameraView — one camera image with overlays, zoom (wheel), pan (drag) and a
// pixel readout (u, v, RGB) under the cursor. Overlay coordinates are image
// pixels in OpenCV's convention (integer = pixel centre), so detector output can
// be drawn as is.
#pragma once

#include <QColor>
#include <QImage>
#include <QPointF>
#include <QString>
#include <QWidget>

#include <vector>

namespace vgrasp::ui {

struct Overlay {
  struct Polygon {
    std::vector<QPointF> points;
    QColor color;
    bool closed = true;
    bool vertices = false;  // draw a marker on each vertex
  };
  struct Marker {
    QPointF at;
    QColor color;
    double angle_rad = 0;    // principal axis (drawn as a line) when axis_len_px > 0
    double axis_len_px = 0;
    bool cross = true;       // cross or circle
    QString label;
  };
  std::vector<Polygon> polygons;
  std::vector<Marker> markers;
  QString caption;           // drawn top-left (e.g. stage, feature error)
};

class CameraView : public QWidget {
  Q_OBJECT
 public:
  explicit CameraView(const QString& name, QWidget* parent = nullptr);
  void SetImage(const QImage& image);
  void SetOverlay(Overlay overlay);
  const QImage& image() const { return image_; }
  const Overlay& overlay() const { return overlay_; }
  const QString& name() const { return name_; }
  // Resets zoom and pan to fit the image.
  void Fit();
  // Readout text for a widget position ("u 123, v 45: RGB 200 10 10"), "" outside.
  QString ReadoutAt(const QPointF& widget_pos) const;
  QPointF ToImage(const QPointF& widget_pos) const;

 signals:
  void Readout(const QString& text);

 protected:
  void paintEvent(QPaintEvent*) override;
  void wheelEvent(QWheelEvent*) override;
  void mousePressEvent(QMouseEvent*) override;
  void mouseMoveEvent(QMouseEvent*) override;
  void mouseDoubleClickEvent(QMouseEvent*) override;
  void resizeEvent(QResizeEvent*) override;

 private:
  double BaseScale() const;
  QString name_;
  QImage image_;
  Overlay overlay_;
  double zoom_ = 1.0;         // on top of the fit scale
  QPointF pan_{0, 0};         // widget px
  QPointF drag_start_;
  QPointF pan_start_;
  QString readout_;
};

// vgrasp::Image (BGR or grey, 8-bit) → QImage (RGB888 or Grayscale8), deep copy.
class ImageConverter {
 public:
  static QImage ToQImage(int width, int height, int channels, const unsigned char* data);
};

}  // namespace vgrasp::ui
