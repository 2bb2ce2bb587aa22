// See rig_arg.h.
#include "rig_arg.h"

#include <cstdio>
#include <fstream>

#include "vgrasp/camera/camera_io.h"
#include "vgrasp/camera/rig_file.h"

namespace vgrasp::cli {

StereoRig LoadRigArg(const std::string& spec) {
  if (std::ifstream(spec).good()) return ImportStereoRig(spec);
  return LoadStereoRig(spec);
}

std::string ShortNumber(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.12g", x);
  return buf;
}

}  // namespace vgrasp::cli
