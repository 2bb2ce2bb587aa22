// The VALVE frame that the stages, `vgrasp teach` and the task target share,
// built from a pose of the red rectangular mark: origin at the mark centre,
// z = the mark normal (away from the robot), y = "down" (−z_base projected on the
// mark plane), x = y × z. It removes the in-plane ambiguity of a square mark.
//
//   const Transform T_base_valve = ValveFrameFromRect(T_base_head * T_head_cam * T_cam_rect);
#pragma once

#include "vgrasp/math/rigid_transform.h"

namespace vgrasp {

// A mark facing straight up or down (no "down" in its plane) keeps its own y.
Transform ValveFrameFromRect(const Transform& T_base_rect);

}  // namespace vgrasp
