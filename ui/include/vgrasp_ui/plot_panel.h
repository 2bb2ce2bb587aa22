// PlotPanel — Qt Charts of the run against simulated time: each stage's error
// norm, the commanded velocities, and the valve angle. Series are bounded (old
// points are thinned), so a long run never grows without limit.
#pragma once

#include <QWidget>

#include <map>
#include <memory>
#include <string>

namespace vgrasp::ui {

class PlotPanel : public QWidget {
  Q_OBJECT
 public:
  explicit PlotPanel(QWidget* parent = nullptr);
  ~PlotPanel() override;
  void AddErrorNorm(const std::string& stage, double t_s, double value);
  void AddVelocity(const std::string& channel, double t_s, double value);
  void AddValveAngle(double t_s, double angle_deg);
  void Clear();
  int point_count(const std::string& series) const;  // for tests

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vgrasp::ui
