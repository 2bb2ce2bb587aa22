// Shared by the `camera` subcommands: the --rig argument and how numbers are
// printed.
#pragma once

#include <string>

#include "vgrasp/camera/stereo_rig.h"

namespace vgrasp::cli {

// A file in any supported format (vgrasp, Kalibr, OpenCV stereo), or the name
// of an embedded rig.
StereoRig LoadRigArg(const std::string& spec);

// "%.12g": enough digits to round-trip what the camera models compute.
std::string ShortNumber(double x);

}  // namespace vgrasp::cli
