#include "vgrasp_ui/camera_view.h"

#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QWheelEvent>

#include <algorithm>
#include <cmath>

namespace vgrasp::ui {

QImage ImageConverter::ToQImage(int width, int height, int channels, const unsigned char* data) {
  if (!data || width <= 0 || height <= 0) return {};
  if (channels == 1) {
    QImage img(width, height, QImage::Format_Grayscale8);
    for (int v = 0; v < height; ++v) std::copy_n(data + v * width, width, img.scanLine(v));
    return img;
  }
  QImage img(width, height, QImage::Format_RGB888);
  for (int v = 0; v < height; ++v) {
    const unsigned char* src = data + static_cast<size_t>(v) * width * channels;
    unsigned char* dst = img.scanLine(v);
    for (int u = 0; u < width; ++u) {  // BGR → RGB
      dst[3 * u] = src[channels * u + 2];
      dst[3 * u + 1] = src[channels * u + 1];
      dst[3 * u + 2] = src[channels * u];
    }
  }
  return img;
}

CameraView::CameraView(const QString& name, QWidget* parent) : QWidget(parent), name_(name) {
  setMouseTracking(true);
  setMinimumSize(200, 150);
  setObjectName("camera_" + name);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
}

void CameraView::SetImage(const QImage& image) {
  const bool size_changed = image.size() != image_.size();
  image_ = image;
  if (size_changed) Fit();
  update();
}

void CameraView::SetOverlay(Overlay overlay) {
  overlay_ = std::move(overlay);
  update();
}

void CameraView::Fit() {
  zoom_ = 1.0;
  pan_ = {0, 0};
  update();
}

double CameraView::BaseScale() const {
  if (image_.isNull()) return 1.0;
  return std::min(width() / double(image_.width()), height() / double(image_.height()));
}

// Image pixel (u, v) (centre convention) ↔ widget coordinates. The image's
// top-left pixel edge is at (-0.5, -0.5) in image coordinates.
QPointF CameraView::ToImage(const QPointF& w) const {
  const double s = BaseScale() * zoom_;
  const QPointF origin((width() - image_.width() * s) / 2 + pan_.x(),
                       (height() - image_.height() * s) / 2 + pan_.y());
  return {(w.x() - origin.x()) / s - 0.5, (w.y() - origin.y()) / s - 0.5};
}

QString CameraView::ReadoutAt(const QPointF& widget_pos) const {
  if (image_.isNull()) return {};
  const QPointF p = ToImage(widget_pos);
  const int u = static_cast<int>(std::lround(p.x())), v = static_cast<int>(std::lround(p.y()));
  if (u < 0 || v < 0 || u >= image_.width() || v >= image_.height()) return {};
  const QColor c = image_.pixelColor(u, v);
  return QString("%1  u %2, v %3   RGB %4 %5 %6")
      .arg(name_)
      .arg(p.x(), 0, 'f', 1)
      .arg(p.y(), 0, 'f', 1)
      .arg(c.red())
      .arg(c.green())
      .arg(c.blue());
}

void CameraView::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  painter.fillRect(rect(), QColor(24, 26, 30));
  if (image_.isNull()) {
    painter.setPen(QColor(150, 160, 170));
    painter.drawText(rect(), Qt::AlignCenter, name_ + "\n(no frame yet)");
    return;
  }
  const double s = BaseScale() * zoom_;
  const QPointF origin((width() - image_.width() * s) / 2 + pan_.x(),
                       (height() - image_.height() * s) / 2 + pan_.y());
  painter.save();
  painter.translate(origin);
  painter.scale(s, s);
  painter.setRenderHint(QPainter::SmoothPixmapTransform, zoom_ < 2);
  painter.drawImage(QPointF(0, 0), image_);
  // From here on, draw in image pixel coordinates (centre convention).
  painter.translate(0.5, 0.5);
  painter.setRenderHint(QPainter::Antialiasing);
  const double pen_w = 1.6 / s;
  for (const auto& poly : overlay_.polygons) {
    if (poly.points.empty()) continue;
    painter.setPen(QPen(poly.color, pen_w));
    QPainterPath path(poly.points[0]);
    for (size_t i = 1; i < poly.points.size(); ++i) path.lineTo(poly.points[i]);
    if (poly.closed) path.closeSubpath();
    painter.drawPath(path);
    if (poly.vertices)
      for (const auto& p : poly.points) painter.drawEllipse(p, 3 / s, 3 / s);
  }
  for (const auto& m : overlay_.markers) {
    painter.setPen(QPen(m.color, pen_w));
    const double r = 6 / s;
    if (m.cross) {
      painter.drawLine(m.at + QPointF(-r, 0), m.at + QPointF(r, 0));
      painter.drawLine(m.at + QPointF(0, -r), m.at + QPointF(0, r));
    } else {
      painter.drawEllipse(m.at, r, r);
    }
    if (m.axis_len_px > 0) {
      const QPointF d(std::cos(m.angle_rad) * m.axis_len_px, std::sin(m.angle_rad) * m.axis_len_px);
      painter.drawLine(m.at - d, m.at + d);
    }
    if (!m.label.isEmpty()) {
      QFont f = painter.font();
      f.setPointSizeF(9 / s);
      painter.setFont(f);
      painter.drawText(m.at + QPointF(r, -r), m.label);
    }
  }
  painter.restore();
  painter.setPen(QColor(230, 230, 230));
  painter.drawText(QPointF(6, 14), name_ + (overlay_.caption.isEmpty() ? "" : "   " + overlay_.caption));
  if (!readout_.isEmpty()) painter.drawText(QPointF(6, height() - 6), readout_);
}

void CameraView::wheelEvent(QWheelEvent* e) {
  const QPointF pos = e->position();
  const QPointF before = ToImage(pos);
  zoom_ = std::clamp(zoom_ * std::pow(1.0015, e->angleDelta().y()), 1.0, 40.0);
  // Keep the pixel under the cursor where it is.
  const QPointF after = ToImage(pos);
  const double s = BaseScale() * zoom_;
  pan_ += QPointF((after.x() - before.x()) * s, (after.y() - before.y()) * s);
  update();
}

void CameraView::mousePressEvent(QMouseEvent* e) {
  drag_start_ = e->pos();
  pan_start_ = pan_;
}

void CameraView::mouseMoveEvent(QMouseEvent* e) {
  if (e->buttons() & Qt::LeftButton) {
    pan_ = pan_start_ + (e->pos() - drag_start_);
  }
  readout_ = ReadoutAt(e->pos());
  emit Readout(readout_);
  update();
}

void CameraView::mouseDoubleClickEvent(QMouseEvent*) { Fit(); }

void CameraView::resizeEvent(QResizeEvent*) { update(); }

}  // namespace vgrasp::ui
