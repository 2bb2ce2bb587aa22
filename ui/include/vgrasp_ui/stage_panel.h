// StagePanel — the task's stages as the chapter's Table 4 (controlled DOFs,
// features, cameras, control law), each pending / active / done / failed, with
// time in stage, current error norm and the reason of the last transition.
#pragma once

#include <QTableWidget>

#include <string>
#include <vector>

class QLabel;

namespace vgrasp::ui {

struct StageRow {
  std::string name;        // stage name in the task
  std::string controller;  // stage_controller component (selects the Table 4 row)
};

class StagePanel : public QWidget {
  Q_OBJECT
 public:
  explicit StagePanel(QWidget* parent = nullptr);
  void SetStages(const std::vector<StageRow>& stages);
  // state: pending | active | done | failed | lost | timeout | aborted | error
  void SetState(const std::string& stage, const std::string& state);
  void SetProgress(const std::string& stage, double time_in_stage_s, double error_norm);
  void SetLastTransition(const QString& text);
  QString StateOf(const std::string& stage) const;
  QString last_transition() const;
  int row_count() const;

 private:
  int RowOf(const std::string& stage) const;
  QTableWidget* table_;
  QLabel* transition_;
  std::vector<StageRow> stages_;
};

}  // namespace vgrasp::ui
