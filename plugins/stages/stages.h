// The five stage controllers (chapter §5, Table 4). Each has a plain options
// struct (defaults in the declaration, one Fields() naming key, doc and range):
// the parameter schema is generated from it (Schema()) and the constructor parses
// the scenario's params into it once (vgrasp/plugin/options.h), so a bad value is
// an Error(kConfig) naming the key at engine set-up, never a lookup in Step().
#pragma once

#include <array>
#include <deque>

#include "stage_common.h"

namespace vgrasp::stages {

// 1. search — look-then-move: head pan/tilt scan, body turns between scans, until
// the red mark is seen in both head cameras.
struct SearchOptions {
  ComponentChoice detector{"color_marks"};
  double min_area_px = 20;
  int confirm_frames = 2;
  double scan_yaw_max_rad = 1.2;
  double scan_rate_rad_s = 0.5;
  std::vector<double> scan_tilts_rad = {0.0, -0.25, 0.2};
  double turn_step_rad = 1.2;
  double turn_rate_rad_s = 0.4;
  double neck_gain = 1.5;
  double neck_max_rate_rad_s = 0.8;
  double assumed_depth_mm = 5000;
  double lost_after_s = 1.0;
  int reject_after_pairs = 6;
  double reject_cone_rad = 0.06;

  template <class F>
  void Fields(F& f) {
    f.Component("detector", detector, "detector of the red mark (blobs)");
    f.Number("min_area_px", min_area_px, "smallest blob area that counts as a sighting (px)", Range::NonNegative());
    f.Integer("confirm_frames", confirm_frames, "consecutive fresh stereo frames with the mark in both cameras",
              Range::AtLeast(1));
    f.Number("scan_yaw_max_rad", scan_yaw_max_rad, "head pan sweep half-range (rad)", Range::Positive());
    f.Number("scan_rate_rad_s", scan_rate_rad_s, "head pan speed while scanning (rad/s)", Range::Positive());
    f.NumberList("scan_tilts_rad", scan_tilts_rad, "head tilts, one sweep each (rad)");
    f.Number("turn_step_rad", turn_step_rad, "body turn between sweeps (rad)", Range::NonNegative());
    f.Number("turn_rate_rad_s", turn_rate_rad_s, "body turn speed (rad/s)", Range::Positive());
    f.Number("neck_gain", neck_gain, "head centring gain (1/s)", Range::NonNegative());
    f.Number("neck_max_rate_rad_s", neck_max_rate_rad_s, "head centring speed limit (rad/s)", Range::Positive());
    f.Number("assumed_depth_mm", assumed_depth_mm, "depth of a mark seen in one camera only, for centring (mm)",
             Range::Positive());
    f.Number("lost_after_s", lost_after_s, "return to scanning when a sighting is not renewed for this long (s)",
             Range::NonNegative());
    f.Integer("reject_after_pairs", reject_after_pairs,
              "stereo pairs with blobs but no mark-sized match before a red thing is ignored", Range::AtLeast(1));
    f.Number("reject_cone_rad", reject_cone_rad, "ignored red things: blobs within this angle of one are skipped (rad)",
             Range::NonNegative());
  }
};

class SearchStage final : public StageController {
 public:
  static ParamSchema Schema() { return SchemaFor<SearchOptions>(); }
  explicit SearchStage(const Value& p) : o_(OptionsFromValue<SearchOptions>(p, "stage_controller/search")) {}
  std::vector<std::string> RequiredCameras() const override { return {"head_left", "head_right"}; }
  void Prepare(StageContext& ctx) override;
  void Enter(StageContext& ctx) override;
  StageOutput Step(StageContext& ctx, const Observation& obs) override;

 private:
  enum class Mode { kScan, kTurn, kCenter };
  SearchOptions o_;
  FeatureDetector* detector_ = nullptr;
  Mode mode_ = Mode::kScan;
  int tilt_index_ = 0, direction_ = 1, confirmed_ = 0;
  double turn_until_s_ = 0, last_seen_s_ = -1;
  bool reached_min_ = false;
  int unmatched_pairs_ = 0;
  std::vector<Eigen::Vector3d> rejected_world_;  // directions of red things that are not the mark
  Sighting left_, right_;
};

// 2. approach — PBVS on the triangulated mark centroid, eq. 42.
struct ApproachOptions {
  ComponentChoice detector{"color_marks"};
  double min_area_px = 20;
  double stop_distance_mm = 2000;
  double tolerance_mm = 100;
  double yaw_tolerance_rad = 0.05;
  double gain = 0.6;
  double yaw_gain = 1.0;
  double max_speed_mm_s = 350;
  double neck_gain = 2.0;
  double neck_max_rate_rad_s = 0.8;
  double filter = 0.5;
  double lost_timeout_s = 1.5;
  int settle_cycles = 5;

  template <class F>
  void Fields(F& f) {
    f.Component("detector", detector, "detector of the red mark (blobs)");
    f.Number("min_area_px", min_area_px, "smallest blob area accepted (px)", Range::NonNegative());
    f.Number("stop_distance_mm", stop_distance_mm, "distance to the mark where the approach ends (mm)",
             Range::NonNegative());
    f.Number("tolerance_mm", tolerance_mm, "end when |e_xy| is below this (mm)", Range::Positive());
    f.Number("yaw_tolerance_rad", yaw_tolerance_rad, "and the target bearing is below this (rad)", Range::Positive());
    f.Number("gain", gain, "K of eq. 42 (1/s)", Range::Positive());
    f.Number("yaw_gain", yaw_gain, "body turn gain on the target bearing (1/s)", Range::NonNegative());
    f.Number("max_speed_mm_s", max_speed_mm_s, "base speed limit of this stage (mm/s)", Range::Positive());
    f.Number("neck_gain", neck_gain, "head tracking gain (1/s)", Range::NonNegative());
    f.Number("neck_max_rate_rad_s", neck_max_rate_rad_s, "head tracking speed limit (rad/s)", Range::Positive());
    f.Number("filter", filter, "weight of a new fix in the position filter (0..1]", Range::Fraction());
    f.Number("lost_timeout_s", lost_timeout_s, "report the target lost after this long without a stereo fix (s)",
             Range::Positive());
    f.Integer("settle_cycles", settle_cycles, "cycles within tolerance before the stage ends", Range::AtLeast(1));
  }
};

class ApproachStage final : public StageController {
 public:
  static ParamSchema Schema() { return SchemaFor<ApproachOptions>(); }
  explicit ApproachStage(const Value& p) : o_(OptionsFromValue<ApproachOptions>(p, "stage_controller/approach")) {}
  std::vector<std::string> RequiredCameras() const override { return {"head_left", "head_right"}; }
  void Prepare(StageContext& ctx) override;
  void Enter(StageContext& ctx) override;
  StageOutput Step(StageContext& ctx, const Observation& obs) override;

 private:
  ApproachOptions o_;
  FeatureDetector* detector_ = nullptr;
  Sighting left_, right_;
  std::optional<Eigen::Vector3d> p_world_target_;
  double last_fix_s_ = -1;
  int settled_ = 0;
};

// 3. coarse_align — body alignment (eq. 43) then arm PBVS (eq. 44) from the
// rectangle pose in the head cameras. Needs task.target.mark_size_mm and a
// pregrasp pose for every arm used (checked in Prepare).
struct CoarseAlignOptions {
  ComponentChoice quad_detector{"rect_vertices"};
  ComponentChoice estimator{"shape_constraint_stereo"};
  ComponentChoice wrist_detector{"color_marks"};
  double standoff_mm = 700;
  double lateral_offset_mm = 0;
  double body_gain = 0.8;
  double body_yaw_gain = 1.0;
  double body_max_speed_mm_s = 200;
  double body_tolerance_mm = 15;
  double body_tolerance_rad = 0.015;
  double filter = 0.4;
  int settle_samples = 8;
  double arm_gain = 1.0;
  double arm_rot_gain = 1.0;
  double arm_max_speed_mm_s = 120;
  double arm_max_rot_rad_s = 0.4;
  double goal_tolerance_mm = 2;
  double goal_tolerance_rad = 0.01;
  double green_area_px = 2000;
  double green_near_mm = 25;
  double green_near_rad = 0.01;
  double neck_gain = 2.0;
  double lost_timeout_s = 2.0;

  template <class F>
  void Fields(F& f) {
    f.Component("quad_detector", quad_detector, "detector of the red rectangle's vertices");
    f.Component("estimator", estimator, "rectangle pose estimator");
    f.Component("wrist_detector", wrist_detector, "detector of the green handle marks (wrist cameras)");
    f.Number("standoff_mm", standoff_mm, "desired distance from the mark to the base along the mark normal (mm)",
             Range::Positive());
    f.Number("lateral_offset_mm", lateral_offset_mm, "desired base offset to the left of the mark (mm)");
    f.Number("body_gain", body_gain, "P gain on (e_x, e_y) of eq. 43 (1/s)", Range::Positive());
    f.Number("body_yaw_gain", body_yaw_gain, "P gain on θ_z of eq. 43 (1/s)", Range::NonNegative());
    f.Number("body_max_speed_mm_s", body_max_speed_mm_s, "base speed limit (mm/s)", Range::Positive());
    f.Number("body_tolerance_mm", body_tolerance_mm, "body aligned when |e_xy| is below (mm)", Range::Positive());
    f.Number("body_tolerance_rad", body_tolerance_rad, "and |θ_z| below (rad)", Range::Positive());
    f.Number("filter", filter, "weight of a new pose fix while the body moves (0..1]", Range::Fraction());
    f.Integer("settle_samples", settle_samples, "pose fixes averaged with the body still before moving the arms",
              Range::AtLeast(1));
    f.Number("arm_gain", arm_gain, "P gain on the hand position error of eq. 44 (1/s)", Range::Positive());
    f.Number("arm_rot_gain", arm_rot_gain, "P gain on the hand rotation error (1/s)", Range::NonNegative());
    f.Number("arm_max_speed_mm_s", arm_max_speed_mm_s, "hand speed limit (mm/s)", Range::Positive());
    f.Number("arm_max_rot_rad_s", arm_max_rot_rad_s, "hand rotation speed limit (rad/s)", Range::Positive());
    f.Number("goal_tolerance_mm", goal_tolerance_mm, "goal reached below this position error (mm)", Range::Positive());
    f.Number("goal_tolerance_rad", goal_tolerance_rad, "and this rotation error (rad)", Range::Positive());
    f.Number("green_area_px", green_area_px, "green mark area in the wrist camera that ends the stage (px)",
             Range::NonNegative());
    f.Number("green_near_mm", green_near_mm, "…when the pose error is also below this (mm)", Range::NonNegative());
    f.Number("green_near_rad", green_near_rad,
             "…and the rotation error below this (rad): the wrist IBVS corrects only θz", Range::NonNegative());
    f.Number("neck_gain", neck_gain, "head tracking gain (1/s)", Range::NonNegative());
    f.Number("lost_timeout_s", lost_timeout_s, "report the mark lost after this long without a pose (s)",
             Range::Positive());
  }
};

class CoarseAlignStage final : public StageController {
 public:
  static ParamSchema Schema() { return SchemaFor<CoarseAlignOptions>(); }
  explicit CoarseAlignStage(const Value& p)
      : o_(OptionsFromValue<CoarseAlignOptions>(p, "stage_controller/coarse_align")) {}
  std::vector<std::string> RequiredCameras() const override { return {"head_left", "head_right", "wrist_left", "wrist_right"}; }
  void Prepare(StageContext& ctx) override;
  void Enter(StageContext& ctx) override;
  StageOutput Step(StageContext& ctx, const Observation& obs) override;

 private:
  enum class Mode { kBody, kSettle, kArms };
  void Bind(StageContext& ctx);
  CoarseAlignOptions o_;
  FeatureDetector* quad_detector_ = nullptr;
  PoseEstimator* estimator_ = nullptr;
  FeatureDetector* wrist_detector_ = nullptr;
  Mode mode_ = Mode::kBody;
  Sighting left_, right_;
  std::array<Sighting, 2> wrist_;
  std::optional<Transform> T_world_valve_;  // filtered while the body moves
  std::deque<Transform> settle_;            // T_base_valve samples while still
  double last_fix_s_ = -1, mode_start_s_ = 0;
  int body_ok_ = 0;
  std::array<bool, 2> arm_done_ = {false, false};
};

// 4. precise_align — IBVS on the wrist camera, eq. 45–46. Needs f* for every
// arm used (params.f_star or task.f_star; checked in Prepare).
struct PreciseAlignOptions {
  ComponentChoice detector{"color_marks"};
  Value f_star = Value::Map();
  Eigen::Vector4d gains{1.5, 1.5, 1.2, 1.5};
  double depth_mm = 150;
  double max_speed_mm_s = 40;
  double max_rot_rad_s = 0.3;
  double tolerance_px = 1.0;
  double tolerance_s = 0.01;
  double tolerance_rad = 0.005;
  int hold_frames = 3;
  double min_area_px = 50;
  double lost_timeout_s = 1.0;
  bool tilt_control = true;
  Eigen::Vector2d green_size_mm{80, 40};
  double tilt_gain = 1.0;
  double tilt_filter = 0.3;
  double tolerance_tilt_rad = 0.004;
  ComponentChoice quad_detector{"rect_vertices"};  // empty params: detector's params
  ComponentChoice estimator{"shape_constraint"};

  template <class F>
  void Fields(F& f) {
    f.Component("detector", detector, "detector of the green handle marks");
    f.Map("f_star", f_star, "desired features per arm {left: {u, v, s, theta_rad}, right: ...} (default: task.f_star)");
    f.Vector("gains", gains, "λ for (u, v, s, θ) (1/s)", Range::NonNegative());
    f.Number("depth_mm", depth_mm, "wrist camera to mark distance at f* (mm), scales pixel errors", Range::Positive());
    f.Number("max_speed_mm_s", max_speed_mm_s, "hand speed limit (mm/s)", Range::Positive());
    f.Number("max_rot_rad_s", max_rot_rad_s, "hand rotation speed limit (rad/s)", Range::Positive());
    f.Number("tolerance_px", tolerance_px, "|u* − u| and |v* − v| below this (px)", Range::Positive());
    f.Number("tolerance_s", tolerance_s, "|s/s* − 1| below this", Range::Positive());
    f.Number("tolerance_rad", tolerance_rad, "|θ* − θ| below this (rad)", Range::Positive());
    f.Integer("hold_frames", hold_frames, "consecutive fresh frames within tolerance to end", Range::AtLeast(1));
    f.Number("min_area_px", min_area_px, "smallest green blob accepted (px)", Range::NonNegative());
    f.Number("lost_timeout_s", lost_timeout_s, "report the mark lost after this long unseen (s)", Range::Positive());
    f.Bool("tilt_control", tilt_control,
           "also servo the two rotations eq. 46 leaves open (the mark plane's normal in the wrist camera, to "
           "f*.normal_in_cam); false = the chapter's 4-DOF law exactly");
    f.Vector("green_size_mm", green_size_mm, "green mark size (width, height) for the pose estimator (mm)",
             Range::Positive());
    f.Number("tilt_gain", tilt_gain, "λ_t of the tilt law ω = λ_t · (n* × n) (1/s)", Range::NonNegative());
    f.Number("tilt_filter", tilt_filter, "weight of a new normal in the running estimate (0..1]", Range::Fraction());
    f.Number("tolerance_tilt_rad", tolerance_tilt_rad, "angle between the filtered normal and n* below this (rad)",
             Range::Positive());
    f.Component("quad_detector", quad_detector,
                "detector of the green mark's vertices (tilt control; default params: detector_params)");
    f.Component("estimator", estimator, "monocular pose estimator of the green mark (tilt control)");
  }
};

class PreciseAlignStage final : public StageController {
 public:
  static ParamSchema Schema() { return SchemaFor<PreciseAlignOptions>(); }
  explicit PreciseAlignStage(const Value& p)
      : o_(OptionsFromValue<PreciseAlignOptions>(p, "stage_controller/precise_align")) {}
  std::vector<std::string> RequiredCameras() const override { return {"wrist_left", "wrist_right"}; }
  void Prepare(StageContext& ctx) override;
  void Enter(StageContext& ctx) override;
  StageOutput Step(StageContext& ctx, const Observation& obs) override;

  static Eigen::Vector4d FeatureError(const Eigen::Vector4d& f_star, const Eigen::Vector4d& f);
  // Decoupled P-law (eq. 46): camera-frame twist [v; ω] from the error, with the
  // depth Z (mm) and focal lengths (px) turning pixel errors into millimetres.
  // Camera x right, y down, z forward: every sign is negative (see
  // docs/algorithms.md, "Precise alignment").
  static Twist CameraTwist(const Eigen::Vector4d& e, const Eigen::Vector4d& gains, double depth_mm, double fx,
                           double fy);
  // Tilt extension (ours): camera angular velocity ω = gain · (n* × n) that turns
  // the mark normal n (camera frame, unit) onto n*; and the angle between them.
  static Eigen::Vector3d TiltRate(const Eigen::Vector3d& n_star, const Eigen::Vector3d& n, double gain);
  static double TiltError(const Eigen::Vector3d& n_star, const Eigen::Vector3d& n);

 private:
  void UpdateNormal(StageContext& ctx, const Observation& obs, int arm);
  void Bind(StageContext& ctx);
  void ReadFStar(const StageContext& ctx);
  PreciseAlignOptions o_;
  FeatureDetector* detector_ = nullptr;
  FeatureDetector* quad_detector_ = nullptr;  // tilt control only
  PoseEstimator* estimator_ = nullptr;        // tilt control only
  std::array<Sighting, 2> wrist_;
  // f* per arm, and n* (the taught mark normal) for the tilt law: from Prepare.
  std::array<Eigen::Vector4d, 2> f_star_;
  std::array<double, 2> last_seen_s_ = {-1, -1};
  std::array<int, 2> ok_cycles_ = {0, 0};
  std::array<std::optional<Twist>, 2> last_twist_;
  // Tilt control: n* per arm, the filtered normal and mark centre (camera frame).
  std::array<Eigen::Vector3d, 2> n_star_ = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ()};
  std::array<std::optional<Eigen::Vector3d>, 2> normal_;
  std::array<Eigen::Vector3d, 2> p_mark_ = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::array<double, 2> tilt_stamp_s_ = {-1, -1};
  std::array<std::optional<Transform>, 2> last_T_cam_mark_;
};

// 5. grasp — advance until contact (force sensor), close, turn the valve with a
// hybrid force/position law.
//
// The turning law's gains (hybrid force/position, base frame), a part of
// GraspOptions: see GraspStage::TurnTwist.
struct TurnGains {
  double force_gain = 1.5;    // mm/s per N
  double torque_gain = 2e-4;  // rad/s per N·mm
  double turn_force_n = 15;
  bool compliant = true;
};

struct GraspOptions {
  Eigen::Vector3d approach_axis_in_hand{0, 0, 1};
  double advance_speed_mm_s = 15;
  double contact_force_n = 2.0;
  double max_advance_mm = 60;
  double close_timeout_s = 3.0;
  double turn_angle_deg = 90;
  double turn_rate_rad_s = 0.25;
  TurnGains turn;
  bool axis_from_hands = true;
  double max_force_n = 60;

  template <class F>
  void Fields(F& f) {
    f.Vector("approach_axis_in_hand", approach_axis_in_hand, "direction the hand advances, in the hand frame");
    f.Number("advance_speed_mm_s", advance_speed_mm_s, "advance speed (mm/s)", Range::Positive());
    f.Number("contact_force_n", contact_force_n, "force magnitude that counts as contact (N)", Range::Positive());
    f.Number("max_advance_mm", max_advance_mm, "fail when no contact after this travel (mm)", Range::Positive());
    f.Number("close_timeout_s", close_timeout_s, "fail when the gripper has not closed after this (s)",
             Range::Positive());
    f.Number("turn_angle_deg", turn_angle_deg,
             "commanded valve rotation (deg) about the valve axis pointing out of its face "
             "(towards the robot): positive = counter-clockwise as the robot sees it");
    f.Number("turn_rate_rad_s", turn_rate_rad_s, "valve turning speed (rad/s)", Range::Positive());
    f.Number("force_gain_mm_s_per_n", turn.force_gain,
             "admittance: hand velocity per newton of constraint force (mm/s/N)", Range::NonNegative());
    f.Number("torque_gain_rad_s_per_nmm", turn.torque_gain,
             "admittance: hand angular velocity per N·mm of torque off the valve axis (rad/s per N·mm)",
             Range::NonNegative());
    f.Number("turn_force_n", turn.turn_force_n,
             "tangential force the turn may use; above it the hand yields along the tangent (N)", Range::NonNegative());
    f.Bool("compliant", turn.compliant, "admittance law (false: the first cut — compliance off the tangent only, no yield)");
    f.Bool("axis_from_hands", axis_from_hands,
           "valve axis re-anchored on the hands' poses at the end of precise alignment via the taught "
           "task.target.pregrasp (false: the head cameras' valve pose from coarse alignment)");
    f.Number("max_force_n", max_force_n, "fail (safely) above this force magnitude (N): the safety abort",
             Range::Positive());
  }
  void Check(OptionProblems& p) const {
    if (approach_axis_in_hand.norm() < 1e-9) p.Add("approach_axis_in_hand", "must not be zero");
  }
};

class GraspStage final : public StageController {
 public:
  static ParamSchema Schema() { return SchemaFor<GraspOptions>(); }
  explicit GraspStage(const Value& p) : o_(OptionsFromValue<GraspOptions>(p, "stage_controller/grasp")) {}
  std::vector<std::string> RequiredCameras() const override { return {"wrist_left", "wrist_right"}; }
  void Enter(StageContext& ctx) override;
  StageOutput Step(StageContext& ctx, const Observation& obs) override;

  using TurnGains = stages::TurnGains;
  // The turning law (hybrid force/position, base frame): hand at p_hand, force F
  // and torque tau ON the hand (base frame, N and N·mm), valve axis through c
  // along a (unit, out of the face), turning rate w (rad/s). Position control
  // along the tangent a × (p − c); admittance along F off the tangent and along
  // tau off the axis; tangential yield beyond turn_force_n.
  static Twist TurnTwist(const Eigen::Vector3d& p_hand, const Eigen::Vector3d& F, const Eigen::Vector3d& tau,
                         const Eigen::Vector3d& c, const Eigen::Vector3d& a, double w, const TurnGains& g);

 private:
  enum class Mode { kAdvance, kClose, kTurn };
  GraspOptions o_;
  Mode mode_ = Mode::kAdvance;
  double mode_start_s_ = 0;
  std::array<bool, 2> contact_ = {false, false};
  std::array<Eigen::Vector3d, 2> start_p_;
  std::array<Eigen::Vector3d, 2> turn_start_p_;
  Transform T_base_valve_ = Transform::Identity();
  std::string axis_source_;
  double turned_rad_ = 0;
};

}  // namespace vgrasp::stages
