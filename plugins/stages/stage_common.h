// Helpers shared by the stage controllers of this plugin (not a public API).
// Frames: base (robot, x forward, y left, z up), world (floor, odometry),
// head_left (stereo rig = left camera, x right, y down, z forward). Units mm, rad.
#pragma once

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

#include "vgrasp/control/stage_controller.h"
#include "vgrasp/control/valve_frame.h"
#include "vgrasp/engine/stage_context.h"
#include "vgrasp/math/rigid_transform.h"
#include "vgrasp/perception/features.h"
#include "vgrasp/plugin/options.h"

namespace vgrasp::stages {

// Latest detection per camera, refreshed only when the camera delivers a fresh frame.
struct Sighting {
  std::optional<Blob> blob;  // the largest accepted blob
  std::vector<Blob> blobs;   // all accepted blobs, largest first
  std::optional<Quad> quad;
  double stamp_s = -1;     // stamp of the frame the sighting comes from
  bool updated = false;    // a fresh frame was processed this cycle

  // Tracking window (perception.camera_windows, see Look): the region the next
  // frame of this camera needs, nullopt = the whole image (nothing found yet,
  // target lost, or a detection cut by the last window).
  std::optional<ImageRect> next_window;
  bool clipped = false;              // the last frame was dropped: a detection touched the window's edge
  ImageRect track_box;               // bounding box of the detections (px) ...
  double track_stamp_s = -1;         // ... in the frame of this stamp
  Eigen::Vector2d track_motion_px = Eigen::Vector2d::Zero();  // box centre / half-size change per frame
};

// Tracking-window geometry (tunable for tests): a window is the detections'
// bounding box grown by max(kWindowMinMarginPx, kWindowMarginFraction · its
// larger side) plus kWindowMotionGain times the box's motion over the last frame
// interval; whole frame when that covers more than kWindowMaxFraction of the image.
constexpr int kWindowMinMarginPx = 24;
constexpr double kWindowMarginFraction = 0.15;
constexpr double kWindowMotionGain = 1.5;
constexpr double kWindowMaxFraction = 0.6;

// The next frame's window after a detection of `box` (px) in a width x height
// image, with `motion_px` the per-frame change (centre shift, half-size growth).
std::optional<ImageRect> TrackingWindow(const ImageRect& box, const Eigen::Vector2d& motion_px, int width, int height);

// Runs `detector` on camera `name` when its frame is fresh. Reports features
// into ctx.features()[name] (replacing what an earlier call this cycle put there). Returns the sighting (kept in `last`).
//
// Tracking windows: every call requests the camera from the engine
// (StageContext::RequestCamera) with `last->next_window`. After a detection the
// window is the accepted detections' box with a margin (TrackingWindow); with
// nothing accepted it is the whole frame. A windowed frame in which an accepted
// detection touches the window's inner edge (something cut by the window) is
// not used: the sighting keeps its previous content, `clipped` is set and the
// next frame is whole. So a detection inside the window is exactly the one a
// whole frame gives (the detectors scan only Image::ValidRect()).
void Look(StageContext& ctx, const Observation& obs, const std::string& camera, FeatureDetector& detector,
          double min_area_px, Sighting* last);

// Midpoint triangulation of one point seen in both head cameras: p in the LEFT
// camera frame (mm). nullopt for near-parallel rays or a point behind a camera.
std::optional<Eigen::Vector3d> Triangulate(const CameraModel& left, const CameraModel& right,
                                           const Transform& T_right_left, const Eigen::Vector2d& px_left,
                                           const Eigen::Vector2d& px_right);

// The mark seen in both head cameras: among blob pairs, the one whose rays meet
// best (gap below max_gap_mm) and whose physical size (area_px · Z²/(fx·fy))
// is within [min_ratio, max_ratio] of the mark's area — this rejects other red
// things (a red box is much larger). Optionally near `near_left` (mm, left camera).
struct StereoMark {
  Eigen::Vector3d p_left;  // mm, left camera frame
  double gap_mm = 0;
  double area_mm2 = 0;
};
std::optional<StereoMark> MatchStereoBlobs(const StageContext& ctx, const Sighting& left, const Sighting& right,
                                           double mark_area_mm2, double max_gap_mm = 40, double min_ratio = 0.25,
                                           double max_ratio = 2.0,
                                           const std::optional<Eigen::Vector3d>& near_left = std::nullopt,
                                           double near_mm = 600);

// Neck velocities that bring the base-frame point into the centre of the left
// head camera: q̇ = −k · J⁺ · x_n, with J = ∂x_n/∂q by finite differences on the
// believed neck chain (so no sign convention is assumed).
Eigen::Vector2d NeckTrack(const RobotModel& model, const Eigen::Vector2d& neck_q, const Eigen::Vector3d& p_base,
                          double gain, double max_rate);


// Mean of nearby rigid transforms: translations averaged, rotations by the
// normalised quaternion mean (fine for samples a few degrees apart). Not empty.
Transform MeanTransform(const std::vector<Transform>& Ts);

// The hand twist (in base) that moves a camera rigidly attached to the hand with
// the camera-frame twist [v; ω].
Twist HandTwistFromCameraTwist(const Transform& T_base_hand, const Transform& T_hand_cam, const Twist& cam_twist);

// P-law on a pose error: twist in base that moves the hand from T_base_hand to
// T_base_goal (eq. 44 style), saturated.
Twist PoseServo(const Transform& T_base_hand, const Transform& T_base_goal, double k_pos, double k_rot,
                double max_speed_mm_s, double max_rot_rad_s);

template <typename V>
V SaturateNorm(const V& v, double max_norm) {
  const double n = v.norm();
  return n > max_norm && n > 0 ? V(v * (max_norm / n)) : v;
}
double WrapAngle(double a);       // to (−π, π]
double WrapHalfTurn(double a);    // to (−π/2, π/2] (principal axes)

const char* ArmName(int arm);

}  // namespace vgrasp::stages
