// Moving the head of a robot backend to planned poses and holding it still for
// a stereo capture (`vgrasp simulate head-eye`, with HeadEyeMotionPlan). The
// joints are driven by velocity commands, deadbeat within a speed limit: the
// commanded velocity covers the remaining error in one control period. Every
// function throws Error(kTaskFailed) when the backend does not get there in
// simulated time (30 s neck, 60 s carrier, 10 s for the frames). Units: rad, s.
//
//   HeadDriveOptions d;  d.dt_s = 0.01;  d.arm_dof = model.arms[0].dof();
//   DriveNeckTo(backend, q_target, d);
//   const Observation o = WaitForFreshFrames(backend, "head_left", "head_right", d);
#pragma once

#include <Eigen/Core>

#include <string>

#include "vgrasp/robot/dh_chain.h"
#include "vgrasp/robot/robot_backend.h"

namespace vgrasp {

struct HeadDriveOptions {
  double dt_s = 0.01;                // control period
  double neck_speed_rad_s = 1.0;     // neck joint speed limit
  double tolerance_rad = 1e-6;       // arrived when every joint is this close (and still)
  int arm_dof = 6;                   // for the zero arm commands sent meanwhile
};

// Drives the neck to `target` until it is there and still; the last observation.
Observation DriveNeckTo(RobotBackend& backend, const Eigen::Vector2d& target, const HeadDriveOptions& options);

// Drives the head carrier's joints to `target` (each within 90 % of its speed
// limit in `carrier`) until they are there and still.
Observation DriveCarrierTo(RobotBackend& backend, const DhChain& carrier, const Eigen::VectorXd& target,
                           const HeadDriveOptions& options);

// Holds the robot still until cameras `left` and `right` both deliver a fresh frame.
Observation WaitForFreshFrames(RobotBackend& backend, const std::string& left, const std::string& right,
                               const HeadDriveOptions& options);

}  // namespace vgrasp
