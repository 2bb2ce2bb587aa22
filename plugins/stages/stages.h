// The five stage controllers (chapter §5, Table 4). Each declares its parameter
// schema; the registry validates the scenario's params against it.
#pragma once

#include <array>
#include <deque>

#include "stage_common.h"

namespace vgrasp::stages {

// 1. search — look-then-move: head pan/tilt scan, body turns between scans, until
// the red mark is seen in both head cameras.
class SearchStage final : public StageController {
 public:
  static ParamSchema Schema();
  explicit SearchStage(const Value& p) : p_(p) {}
  std::vector<std::string> RequiredCameras() const override { return {"head_left", "head_right"}; }
  void Enter(StageContext& ctx) override;
  StageOutput Step(StageContext& ctx, const Observation& obs) override;

 private:
  enum class Mode { kScan, kTurn, kCenter };
  Value p_;
  Mode mode_ = Mode::kScan;
  int tilt_index_ = 0, direction_ = 1, confirmed_ = 0;
  double turn_until_s_ = 0, last_seen_s_ = -1;
  bool reached_min_ = false;
  int unmatched_pairs_ = 0;
  std::vector<Eigen::Vector3d> rejected_world_;  // directions of red things that are not the mark
  Sighting left_, right_;
};

// 2. approach — PBVS on the triangulated mark centroid, eq. 42.
class ApproachStage final : public StageController {
 public:
  static ParamSchema Schema();
  explicit ApproachStage(const Value& p) : p_(p) {}
  std::vector<std::string> RequiredCameras() const override { return {"head_left", "head_right"}; }
  void Enter(StageContext& ctx) override;
  StageOutput Step(StageContext& ctx, const Observation& obs) override;

 private:
  Value p_;
  Sighting left_, right_;
  std::optional<Eigen::Vector3d> p_world_target_;
  double last_fix_s_ = -1;
  int settled_ = 0;
};

// 3. coarse_align — body alignment (eq. 43) then arm PBVS (eq. 44) from the
// rectangle pose in the head cameras.
class CoarseAlignStage final : public StageController {
 public:
  static ParamSchema Schema();
  explicit CoarseAlignStage(const Value& p) : p_(p) {}
  std::vector<std::string> RequiredCameras() const override { return {"head_left", "head_right", "wrist_left", "wrist_right"}; }
  void Enter(StageContext& ctx) override;
  StageOutput Step(StageContext& ctx, const Observation& obs) override;

 private:
  enum class Mode { kBody, kSettle, kArms };
  Value p_;
  Mode mode_ = Mode::kBody;
  Sighting left_, right_;
  std::array<Sighting, 2> wrist_;
  std::optional<Transform> T_world_valve_;  // filtered while the body moves
  std::deque<Transform> settle_;            // T_base_valve samples while still
  double last_fix_s_ = -1, mode_start_s_ = 0;
  int body_ok_ = 0;
  std::array<bool, 2> arm_done_ = {false, false};
};

// 4. precise_align — IBVS on the wrist camera, eq. 45–46.
class PreciseAlignStage final : public StageController {
 public:
  static ParamSchema Schema();
  explicit PreciseAlignStage(const Value& p) : p_(p) {}
  std::vector<std::string> RequiredCameras() const override { return {"wrist_left", "wrist_right"}; }
  void Enter(StageContext& ctx) override;
  StageOutput Step(StageContext& ctx, const Observation& obs) override;

  // f = (u, v, s, θ); e = (u* − u, v* − v, s/s* − 1, θ* − θ)   (eq. 45)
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
  Value p_;
  std::array<Sighting, 2> wrist_;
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
class GraspStage final : public StageController {
 public:
  static ParamSchema Schema();
  explicit GraspStage(const Value& p) : p_(p) {}
  std::vector<std::string> RequiredCameras() const override { return {"wrist_left", "wrist_right"}; }
  void Enter(StageContext& ctx) override;
  StageOutput Step(StageContext& ctx, const Observation& obs) override;

  // The turning law (hybrid force/position, base frame): hand at p_hand, force F
  // and torque tau ON the hand (base frame, N and N·mm), valve axis through c
  // along a (unit, out of the face), turning rate w (rad/s). Position control
  // along the tangent a × (p − c); admittance along F off the tangent and along
  // tau off the axis; tangential yield beyond turn_force_n.
  struct TurnGains {
    double force_gain = 1.5;    // mm/s per N
    double torque_gain = 2e-4;  // rad/s per N·mm
    double turn_force_n = 15;
    bool compliant = true;
    static TurnGains FromParams(const Value& p);
  };
  static Twist TurnTwist(const Eigen::Vector3d& p_hand, const Eigen::Vector3d& F, const Eigen::Vector3d& tau,
                         const Eigen::Vector3d& c, const Eigen::Vector3d& a, double w, const TurnGains& g);

 private:
  enum class Mode { kAdvance, kClose, kTurn };
  Value p_;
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
