#include "vgrasp/engine/task_score.h"

#include "vgrasp/engine/robot_model.h"
#include "vgrasp/math/rotation.h"

namespace vgrasp {

TaskScorer::TaskScorer(const RobotBackend* backend, const std::vector<StageSpec>& stages, std::string align_stage)
    : backend_(backend), align_stage_(std::move(align_stage)) {
  if (align_stage_.empty())
    for (const auto& s : stages)
      if (s.controller == "precise_align") {
        align_stage_ = s.name;
        break;
      }
  if (align_stage_.empty() && stages.size() >= 2) align_stage_ = stages[stages.size() - 2].name;
}

void TaskScorer::ScoreAlignmentNow() {
  const std::optional<GroundTruth> truth = backend_ ? backend_->Truth() : std::nullopt;
  if (!truth) return;
  for (int i = 0; i < 2; ++i) {
    const std::string arm = kArmNames[i];
    auto hand = truth->T_world.find("hand_" + arm);
    auto grasp = truth->T_world.find("grasp_" + arm);
    if (hand == truth->T_world.end() || grasp == truth->T_world.end()) continue;
    const PoseDifference d = ComparePoses(grasp->second, hand->second);
    score_.alignment_error_mm[i] = d.translation_mm;
    score_.alignment_error_deg[i] = DegFromRad(d.rotation_rad);
  }
}

void TaskScorer::OnEvent(const Event& event) {
  if (!backend_) return;
  if (event.type == EventType::kStageEntered && !valve_angle0_) {
    if (auto truth = backend_->Truth()) {
      auto it = truth->scalars.find("valve_angle_rad");
      if (it != truth->scalars.end()) valve_angle0_ = it->second;
    }
  }
  if (event.type == EventType::kStageLeft && event.stage == align_stage_ && event.outcome == "done")
    ScoreAlignmentNow();
  if (event.type == EventType::kFinished || event.type == EventType::kStageLeft) {
    if (auto truth = backend_->Truth()) {
      auto it = truth->scalars.find("valve_angle_rad");
      if (it != truth->scalars.end() && valve_angle0_) score_.valve_angle_deg = DegFromRad(it->second - *valve_angle0_);
    }
  }
}

}  // namespace vgrasp
