// Peer pose estimators for the perception benchmark and tests (issue 15): the
// standard methods of other code bases, fed the SAME detector quads as vgrasp's
// own estimators, so a table compares estimators and not detectors.
//  - ippe_left:   OpenCV solvePnP(SOLVEPNP_IPPE), left image only;
//  - sqpnp_left:  OpenCV solvePnP(SOLVEPNP_SQPNP), left image only;
//  - lm_stereo:   Levenberg–Marquardt (Ceres) on the 4 corners × 2 images'
//                 reprojection error through the camera models (the maximum-
//                 likelihood corner estimate), started from ippe_left;
//  - triangulate_umeyama: OpenCV triangulatePoints of the 4 corners, then
//                 Eigen::umeyama's rigid fit (no scale) of the model to them.
// OpenCV's PnP solvers know no radial2 lens: they get the corners undistorted by
// the camera model (ideal pixels) and K. The corner order of a quad is known up
// to its starting vertex: each peer tries the four cyclic shifts and keeps the
// one with the smallest reprojection (or rigid-fit) residual; errors are then
// compared modulo the rectangle's symmetry (CompareRectanglePoses).
#pragma once

#include <string>
#include <vector>

#include "vgrasp/math/rigid_transform.h"
#include "vgrasp/perception/pose_estimator.h"

namespace vgrasp::testing {

struct PeerEstimate {
  bool ok = false;
  Transform T_left_rect = Transform::Identity();
  std::string message;
};

enum class Peer { kIppeLeft, kSqpnpLeft, kLmStereo, kTriangulateUmeyama };
std::vector<Peer> AllPeers();
const char* PeerName(Peer p);
bool PeerIsStereo(Peer p);
// Needs obs.left_quad (and obs.right_quad, obs.right for the stereo peers).
PeerEstimate RunPeer(Peer p, const RectangleObservation& obs);

}  // namespace vgrasp::testing
