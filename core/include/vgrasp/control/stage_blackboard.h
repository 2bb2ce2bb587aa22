// vgrasp::StageBlackboard — what one stage hands to the next during a run, as
// typed fields (StageContext::blackboard(); cleared by Engine::Reset). Each field
// names the stage that writes it; a stage that needs one checks it is set.
// Frames and units as everywhere: T_a_b = pose of b in a, mm, rad.
#pragma once

#include <Eigen/Core>

#include <map>
#include <optional>
#include <string>

#include "vgrasp/math/rigid_transform.h"

namespace vgrasp {

struct StageBlackboard {
  // search: when the red mark was confirmed in both head cameras (s).
  std::optional<double> search_found_s;
  // approach: the filtered mark centroid in the odometry (world) frame.
  std::optional<Eigen::Vector3d> p_world_mark;
  // coarse_align: the valve pose averaged with the body still, in base at that
  // time and in world (carried through odometry by later stages).
  std::optional<Transform> T_base_valve;
  std::optional<Transform> T_world_valve;
  // grasp: where its valve axis came from, and the angle turned so far (deg).
  std::optional<std::string> grasp_axis_source;
  std::optional<double> valve_turned_deg;

  // The believed valve as a frame of the telemetry tree: T_base_valve, else
  // T_world_valve through T_base_world (when known). Empty when neither is set.
  std::map<std::string, Transform> BelievedFrames(const std::optional<Transform>& T_base_world) const;
};

}  // namespace vgrasp
