#include "vgrasp_ui/stage_panel.h"

#include <QHeaderView>
#include <QLabel>
#include <QVBoxLayout>

#include <map>

namespace vgrasp::ui {
namespace {

// The chapter's Table 4, by stage controller.
struct Table4Row {
  const char* controlled;
  const char* dof;
  const char* features;
  const char* cameras;
  const char* law;
};
const std::map<std::string, Table4Row>& Table4() {
  static const std::map<std::string, Table4Row> rows = {
      {"search", {"base→target", "2 head + 2 body", "colour", "head (EIH w.r.t. body)", "look-then-move"}},
      {"approach", {"base→target", "2 body", "centroid", "head", "position-based"}},
      {"coarse_align", {"base→target, hand→target", "3 body + 6 arm", "vertices", "head (EIH body, ETH arm)", "position-based"}},
      {"precise_align", {"hand→target", "4 arm", "centroid, area, angle", "wrist (EIH)", "image-based"}},
      {"grasp", {"hand→target", "6 arm + 2 hand", "—", "— (force)", "force"}},
  };
  return rows;
}

QColor StateColour(const QString& s) {
  if (s == "active") return QColor(255, 214, 102);
  if (s == "done") return QColor(140, 210, 140);
  if (s == "pending") return QColor(230, 230, 230);
  return QColor(240, 140, 130);  // failed, lost, timeout, aborted, error
}

}  // namespace

StagePanel::StagePanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  table_ = new QTableWidget(0, 9, this);
  table_->setObjectName("stage_table");
  table_->setHorizontalHeaderLabels(
      {"stage", "state", "time (s)", "error", "controlled", "DOF", "features", "cameras", "control law"});
  table_->verticalHeader()->setVisible(false);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  transition_ = new QLabel("last transition: —");
  transition_->setObjectName("last_transition");
  transition_->setWordWrap(true);
  layout->addWidget(table_);
  layout->addWidget(transition_);
}

void StagePanel::SetStages(const std::vector<StageRow>& stages) {
  stages_ = stages;
  table_->setRowCount(static_cast<int>(stages.size()));
  for (int r = 0; r < static_cast<int>(stages.size()); ++r) {
    const auto it = Table4().find(stages[r].controller);
    const Table4Row row = it != Table4().end() ? it->second : Table4Row{"?", "?", "?", "?", "?"};
    const QString cells[9] = {QString("%1 %2").arg(r + 1).arg(QString::fromStdString(stages[r].name)),
                              "pending", "", "", row.controlled, row.dof, row.features, row.cameras, row.law};
    for (int c = 0; c < 9; ++c) table_->setItem(r, c, new QTableWidgetItem(cells[c]));
    table_->item(r, 1)->setBackground(StateColour("pending"));
  }
  SetLastTransition("—");
}

int StagePanel::RowOf(const std::string& stage) const {
  for (int r = 0; r < static_cast<int>(stages_.size()); ++r)
    if (stages_[r].name == stage) return r;
  return -1;
}

void StagePanel::SetState(const std::string& stage, const std::string& state) {
  const int r = RowOf(stage);
  if (r < 0) return;
  const QString s = QString::fromStdString(state);
  table_->item(r, 1)->setText(s);
  table_->item(r, 1)->setBackground(StateColour(s));
}

void StagePanel::SetProgress(const std::string& stage, double t, double error_norm) {
  const int r = RowOf(stage);
  if (r < 0) return;
  table_->item(r, 2)->setText(QString::number(t, 'f', 1));
  table_->item(r, 3)->setText(QString::number(error_norm, 'g', 3));
}

void StagePanel::SetLastTransition(const QString& text) { transition_->setText("last transition: " + text); }

QString StagePanel::StateOf(const std::string& stage) const {
  const int r = RowOf(stage);
  return r < 0 ? QString() : table_->item(r, 1)->text();
}

QString StagePanel::last_transition() const { return transition_->text(); }

int StagePanel::row_count() const { return table_->rowCount(); }

}  // namespace vgrasp::ui
