#include "vgrasp/engine/task_score.h"

#include <algorithm>
#include <cmath>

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
    if (hand == truth->T_world.end()) continue;
    std::optional<double> best_mm, best_deg;
    for (int j = 0; j < 8; ++j) {
      auto handle = truth->T_world.find("handle_" + std::to_string(j));
      if (handle == truth->T_world.end()) continue;
      const Eigen::Vector3d p = handle->second.inverse() * hand->second.translation();
      const double radial = p.head<2>().norm();
      const double c = -hand->second.linear().col(2).dot(handle->second.linear().col(2));
      if (!best_mm || radial < *best_mm) {
        best_mm = radial;
        best_deg = DegFromRad(std::acos(std::clamp(c, -1.0, 1.0)));
      }
    }
    score_.alignment_error_mm[i] = best_mm;
    score_.alignment_error_deg[i] = best_deg;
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
