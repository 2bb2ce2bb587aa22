#include "vgrasp_ui/plot_panel.h"

#include <QTabWidget>
#include <QVBoxLayout>
#include <QtCharts/QChart>
#include <QtCharts/QChartView>
#include <QtCharts/QLineSeries>
#include <QtCharts/QValueAxis>

#include <algorithm>
#include <cmath>

namespace vgrasp::ui {

using namespace QtCharts;

namespace {
constexpr int kMaxPoints = 2000;

struct Chart {
  QChart* chart = nullptr;
  QValueAxis* x = nullptr;
  QValueAxis* y = nullptr;
  std::map<std::string, QLineSeries*> series;
  double t_max = 1, y_min = 0, y_max = 1;
  double shown_t = 0, shown_lo = 0, shown_hi = 0;  // axis ranges on screen

  void Add(const std::string& name, double t, double v) {
    if (!std::isfinite(v)) return;
    QLineSeries*& s = series[name];
    if (!s) {
      s = new QLineSeries;
      s->setName(QString::fromStdString(name));
      chart->addSeries(s);
      s->attachAxis(x);
      s->attachAxis(y);
    }
    if (s->count() >= kMaxPoints) {  // thin: keep every other point
      QVector<QPointF> pts = s->pointsVector(), thin;
      for (int i = 0; i < pts.size(); i += 2) thin.push_back(pts[i]);
      s->replace(thin);
    }
    s->append(t, v);
    t_max = std::max(t_max, t);
    y_min = std::min(y_min, v);
    y_max = std::max(y_max, v);
    // Re-range only when the data leave the shown range, and then with headroom:
    // a chart re-layout per point is what makes a UI frame slow.
    if (t_max > shown_t) {
      shown_t = 1.25 * t_max;
      x->setRange(0, shown_t);
    }
    if (y_min < shown_lo || y_max > shown_hi) {
      const double pad = 0.1 * (y_max - y_min + 1e-9);
      shown_lo = y_min - pad;
      shown_hi = y_max + pad;
      y->setRange(shown_lo, shown_hi);
    }
  }
};
}  // namespace

struct PlotPanel::Impl {
  Chart errors, velocities, valve;
};

static QChartView* MakeChart(Chart& c, const QString& title, const QString& y_label) {
  c.chart = new QChart;
  c.chart->setTitle(title);
  c.x = new QValueAxis;
  c.x->setTitleText("simulated time (s)");
  c.y = new QValueAxis;
  c.y->setTitleText(y_label);
  c.chart->addAxis(c.x, Qt::AlignBottom);
  c.chart->addAxis(c.y, Qt::AlignLeft);
  c.chart->legend()->setAlignment(Qt::AlignRight);
  auto* view = new QChartView(c.chart);
  view->setRenderHint(QPainter::Antialiasing);
  return view;
}

PlotPanel::PlotPanel(QWidget* parent) : QWidget(parent), impl_(std::make_unique<Impl>()) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  auto* tabs = new QTabWidget;
  tabs->addTab(MakeChart(impl_->errors, "Error norm per stage", "error (stage units)"), "errors");
  tabs->addTab(MakeChart(impl_->velocities, "Commanded velocities", "mm/s or rad/s"), "velocities");
  tabs->addTab(MakeChart(impl_->valve, "Valve angle", "deg"), "valve");
  layout->addWidget(tabs);
}

PlotPanel::~PlotPanel() = default;

void PlotPanel::AddErrorNorm(const std::string& stage, double t, double v) { impl_->errors.Add(stage, t, v); }
void PlotPanel::AddVelocity(const std::string& ch, double t, double v) { impl_->velocities.Add(ch, t, v); }
void PlotPanel::AddValveAngle(double t, double deg) { impl_->valve.Add("valve angle", t, deg); }

void PlotPanel::Clear() {
  for (Chart* c : {&impl_->errors, &impl_->velocities, &impl_->valve}) {
    for (auto& [name, s] : c->series) s->clear();
    c->t_max = 1;
    c->y_min = 0;
    c->y_max = 1;
    c->shown_t = c->shown_lo = c->shown_hi = 0;
  }
}

int PlotPanel::point_count(const std::string& name) const {
  for (const Chart* c : {&impl_->errors, &impl_->velocities, &impl_->valve}) {
    auto it = c->series.find(name);
    if (it != c->series.end()) return it->second->count();
  }
  return 0;
}

}  // namespace vgrasp::ui
