// FrameTreePanel — every believed frame as T_base_<frame>: position (mm) and
// rotation (axis-angle, degrees). Ctrl+C (or the context menu) copies the
// selected transform as a 4x4 YAML matrix.
#pragma once

#include <QTreeWidget>

#include <map>
#include <string>

#include "vgrasp/math/rigid_transform.h"

namespace vgrasp::ui {

class FrameTreePanel : public QTreeWidget {
  Q_OBJECT
 public:
  explicit FrameTreePanel(QWidget* parent = nullptr);
  // Frames as poses in `root` (e.g. all T_base_x).
  void SetFrames(const std::string& root, const std::map<std::string, Transform>& T_root_frames);
  // The 4x4 of the selected row as YAML rows ("" when nothing is selected).
  QString SelectedAsYaml() const;
  void CopySelected() const;

 protected:
  void keyPressEvent(QKeyEvent* e) override;
  void contextMenuEvent(QContextMenuEvent* e) override;

 private:
  std::map<std::string, Transform> frames_;
  std::string root_;
};

}  // namespace vgrasp::ui
