#include "vgrasp/control/stage_blackboard.h"

namespace vgrasp {

std::map<std::string, Transform> StageBlackboard::BelievedFrames(const std::optional<Transform>& T_base_world) const {
  std::map<std::string, Transform> frames;
  if (T_base_valve) frames["valve"] = *T_base_valve;
  else if (T_world_valve && T_base_world) frames["valve"] = *T_base_world * *T_world_valve;
  return frames;
}

}  // namespace vgrasp
