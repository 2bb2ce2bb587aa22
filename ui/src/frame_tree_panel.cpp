#include "vgrasp_ui/frame_tree_panel.h"

#include <QApplication>
#include <QClipboard>
#include <QContextMenuEvent>
#include <QHeaderView>
#include <QKeyEvent>
#include <QMenu>

#include "vgrasp/math/rotation.h"

namespace vgrasp::ui {

FrameTreePanel::FrameTreePanel(QWidget* parent) : QTreeWidget(parent) {
  setColumnCount(3);
  setHeaderLabels({"T_a_b", "position (mm)", "rotation: axis-angle (deg)"});
  setRootIsDecorated(false);
  setSelectionMode(QAbstractItemView::SingleSelection);
  header()->setSectionResizeMode(QHeaderView::ResizeToContents);
  setObjectName("frame_tree");
}

void FrameTreePanel::SetFrames(const std::string& root, const std::map<std::string, Transform>& T) {
  root_ = root;
  frames_ = T;
  QString selected;
  if (currentItem()) selected = currentItem()->data(0, Qt::UserRole).toString();
  // Update in place when the set of frames is unchanged (keeps selection, no flicker).
  if (topLevelItemCount() != static_cast<int>(T.size())) clear();
  int row = 0;
  for (const auto& [name, pose] : T) {
    QTreeWidgetItem* item = row < topLevelItemCount() ? topLevelItem(row) : new QTreeWidgetItem(this);
    const Eigen::Vector3d p = pose.translation();
    const Eigen::Vector3d w = AxisAngleFromRotation(pose.linear());
    item->setText(0, QString::fromStdString("T_" + root + "_" + name));
    item->setData(0, Qt::UserRole, QString::fromStdString(name));
    item->setText(1, QString("%1  %2  %3").arg(p.x(), 9, 'f', 1).arg(p.y(), 9, 'f', 1).arg(p.z(), 9, 'f', 1));
    item->setText(2, QString("%1°  [%2 %3 %4]")
                         .arg(DegFromRad(w.norm()), 6, 'f', 2)
                         .arg(w.norm() > 1e-12 ? w.x() / w.norm() : 0, 6, 'f', 3)
                         .arg(w.norm() > 1e-12 ? w.y() / w.norm() : 0, 6, 'f', 3)
                         .arg(w.norm() > 1e-12 ? w.z() / w.norm() : 1, 6, 'f', 3));
    if (item->data(0, Qt::UserRole).toString() == selected) setCurrentItem(item);
    ++row;
  }
}

QString FrameTreePanel::SelectedAsYaml() const {
  if (!currentItem()) return {};
  const std::string name = currentItem()->data(0, Qt::UserRole).toString().toStdString();
  auto it = frames_.find(name);
  if (it == frames_.end()) return {};
  const Eigen::Matrix4d M = it->second.matrix();
  QString text = QString::fromStdString("T_" + root_ + "_" + name + ":  # mm\n");
  for (int r = 0; r < 4; ++r)
    text += QString("  - [%1, %2, %3, %4]\n")
                .arg(M(r, 0), 0, 'g', 10)
                .arg(M(r, 1), 0, 'g', 10)
                .arg(M(r, 2), 0, 'g', 10)
                .arg(M(r, 3), 0, 'g', 10);
  return text;
}

void FrameTreePanel::CopySelected() const {
  const QString text = SelectedAsYaml();
  if (!text.isEmpty()) QApplication::clipboard()->setText(text);
}

void FrameTreePanel::keyPressEvent(QKeyEvent* e) {
  if (e->matches(QKeySequence::Copy)) {
    CopySelected();
    return;
  }
  QTreeWidget::keyPressEvent(e);
}

void FrameTreePanel::contextMenuEvent(QContextMenuEvent* e) {
  QMenu menu(this);
  menu.addAction("Copy as 4x4 (YAML)", [this] { CopySelected(); });
  menu.exec(e->globalPos());
}

}  // namespace vgrasp::ui
