// The one pose shorthand of vgrasp files: a 4x4 / 3x4 matrix (rows), or
//   {p_mm: [x, y, z], rpy_deg: [roll, pitch, yaw]}
// with R = Rz(yaw)·Ry(pitch)·Rx(roll) and the translation in mm (the unit is in
// the key, as everywhere in our files). Either key may be left out (zero); any
// other key is an error naming it. Used by scenarios (world objects, boards),
// task.target.pregrasp and every other pose a user writes by hand.
//
//   Transform T_world_valve = vgrasp::ReadPose(doc.At("world").At("valve").At("pose"));
#pragma once

#include "vgrasp/io/value.h"
#include "vgrasp/math/rigid_transform.h"

namespace vgrasp {

// Throws Error(kConfig) naming file, line and key on unknown keys, wrong
// types, lists of the wrong length and non-finite numbers.
Transform ReadPose(const Value& v);

}  // namespace vgrasp
