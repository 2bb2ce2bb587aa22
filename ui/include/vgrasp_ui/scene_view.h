// SceneView — the console's 3-D view (VTK): floor grid and labelled axes for
// named frames (T_world_<frame>, mm). Heavy VTK headers stay in the .cpp.
#pragma once

#include <QWidget>

#include <memory>
#include <string>
#include <vector>

#include "vgrasp/math/rigid_transform.h"

namespace vgrasp::ui {

class SceneView : public QWidget {
  Q_OBJECT
 public:
  explicit SceneView(QWidget* parent = nullptr);
  ~SceneView() override;
  // Adds or moves the axes of `frame`; `length_mm` is the axis length.
  void SetFrame(const std::string& frame, const Transform& T_world_frame, double length_mm = 150);
  // Adds or replaces a named set of line segments / polylines (world frame, mm):
  // robot links, the valve outline, camera frusta, the hand trail.
  struct Lines {
    std::vector<std::vector<Eigen::Vector3d>> polylines;
    Eigen::Vector3d rgb = Eigen::Vector3d(1, 1, 1);
    double width_px = 2;
  };
  void SetLines(const std::string& name, const Lines& lines);
  void RemoveFrame(const std::string& frame);
  bool HasFrame(const std::string& frame) const;
  void ResetCamera();
  // Points the camera at `center` (world, mm) from `distance_mm` away, from behind-left-above.
  void LookAt(const Eigen::Vector3d& center, double distance_mm);
  void Render();
  int frame_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vgrasp::ui
