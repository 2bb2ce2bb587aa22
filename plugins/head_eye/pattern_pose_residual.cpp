#include "pattern_pose_residual.h"

#include "vgrasp/math/rotation.h"

namespace vgrasp::head_eye {

Residual6 PatternInCameraResidual(const Transform& T_base_head, const Transform& T_cam_pattern, const Transform& X,
                                  const Transform& Y) {
  const Transform pred = X.inverse() * T_base_head.inverse() * Y;
  Residual6 r;
  r.rot = AxisAngleFromRotation(T_cam_pattern.rotation().transpose() * pred.rotation());
  r.t = pred.translation() - T_cam_pattern.translation();
  return r;
}

std::vector<Residual6> SampleResiduals(const std::vector<HeadEyeSample>& samples, const Transform& X,
                                       const Transform& Y, bool base_frame) {
  std::vector<Residual6> out;
  for (const auto& s : samples) {
    if (base_frame) {
      const Transform E = s.T_base_head * X * s.T_cam_pattern;  // eq. 8
      Residual6 r;
      r.rot = AxisAngleFromRotation(Y.rotation().transpose() * E.rotation());
      r.t = E.translation() - Y.translation();
      out.push_back(r);
      continue;
    }
    out.push_back(PatternInCameraResidual(s.T_base_head, s.T_cam_pattern, X, Y));
  }
  return out;
}

}  // namespace vgrasp::head_eye
