// See vgrasp/calib/head_motion_drive.h.
#include "vgrasp/calib/head_motion_drive.h"

#include <algorithm>

#include "vgrasp/error.h"
#include "vgrasp/math/rotation.h"

namespace vgrasp {

Observation DriveNeckTo(RobotBackend& backend, const Eigen::Vector2d& target, const HeadDriveOptions& options) {
  const double dt_s = options.dt_s, v_max = options.neck_speed_rad_s, tol_rad = options.tolerance_rad;
  const int max_cycles = static_cast<int>(30.0 / dt_s);
  for (int i = 0; i < max_cycles; ++i) {
    const Observation o = backend.Observe();
    const Eigen::Vector2d err = target - o.neck_q;
    if (err.cwiseAbs().maxCoeff() <= tol_rad && o.neck_q_dot.isZero()) return o;
    Command c = Command::Zero(options.arm_dof);
    c.neck_q_dot = (err / dt_s).cwiseMax(-v_max).cwiseMin(v_max);
    if (err.cwiseAbs().maxCoeff() <= tol_rad) c.neck_q_dot.setZero();
    backend.Apply(c);
    backend.Advance(dt_s);
  }
  throw Error(ExitCode::kTaskFailed, "the neck did not reach the target pose (yaw " +
                                         std::to_string(DegFromRad(target.x())) + "°, pitch " +
                                         std::to_string(DegFromRad(target.y())) + "°) within 30 s");
}

Observation DriveCarrierTo(RobotBackend& backend, const DhChain& carrier, const Eigen::VectorXd& target,
                           const HeadDriveOptions& options) {
  const double dt_s = options.dt_s;
  const int max_cycles = static_cast<int>(60.0 / dt_s);
  for (int i = 0; i < max_cycles; ++i) {
    const Observation o = backend.Observe();
    VGRASP_CHECK(o.carrier_q.size() == target.size());  // the caller checked the backend's joint count
    const Eigen::VectorXd err = target - o.carrier_q;
    const bool there = err.cwiseAbs().maxCoeff() <= options.tolerance_rad;
    if (there && o.carrier_q_dot.isZero()) return o;
    Command c = Command::Zero(options.arm_dof);
    c.carrier_q_dot = Eigen::VectorXd::Zero(target.size());
    if (!there)
      for (int j = 0; j < target.size(); ++j) {
        const double v_max = 0.9 * carrier.links()[j].q_dot_max;
        c.carrier_q_dot[j] = std::clamp(err[j] / dt_s, -v_max, v_max);
      }
    backend.Apply(c);
    backend.Advance(dt_s);
  }
  throw Error(ExitCode::kTaskFailed, "the head carrier did not reach its target pose within 60 s");
}

Observation WaitForFreshFrames(RobotBackend& backend, const std::string& left, const std::string& right,
                               const HeadDriveOptions& options) {
  const int max_cycles = static_cast<int>(10.0 / options.dt_s);
  for (int i = 0; i < max_cycles; ++i) {
    backend.Apply(Command::Zero(options.arm_dof));
    backend.Advance(options.dt_s);
    const Observation o = backend.Observe();
    auto l = o.cameras.find(left), r = o.cameras.find(right);
    if (l != o.cameras.end() && r != o.cameras.end() && l->second.fresh && r->second.fresh &&
        !l->second.image.empty() && !r->second.image.empty())
      return o;
  }
  throw Error(ExitCode::kTaskFailed,
              "no fresh " + left + "/" + right + " frames within 10 s of simulated time");
}

}  // namespace vgrasp
