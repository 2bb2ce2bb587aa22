// vgrasp::sim::SimBackend — the `sim` robot_backend: a simulated humanoid
// (mobile base, 2-DOF neck with a stereo head, two 6-DOF arms with wrist
// cameras, F/T sensors and parallel grippers) in a room with the valve.
//
// Time is simulated: Advance(dt) integrates the state in `physics_substeps`
// steps; cameras capture at their own rates (head 25 Hz, wrist 30 Hz by
// default) and a frame is rendered only when one is due. Everything random
// (sensor noise) comes from the seed given to Reset, so a run is reproducible
// bit for bit. Ground truth is exposed through Truth() only.
#pragma once

#include <array>
#include <map>
#include <set>
#include <memory>
#include <random>
#include <string>

#include "renderer.h"
#include "sim_scenario.h"
#include "vgrasp/plugin/param_schema.h"
#include "vgrasp/robot/robot_backend.h"

namespace vgrasp::sim {

class SimBackend final : public RobotBackend {
 public:
  // params: {scenario: <map or file/embedded name>, pace: speed factor (0 = as fast
  // as possible), command_timeout_s: the contract's command timeout (0 = none)}
  static ParamSchema Schema();
  explicit SimBackend(const Value& params);
  SimBackend(SimScenario scenario, double pace, double command_timeout_s = CommandTimeout::kDefaultS);

  void Reset(uint64_t seed) override;
  Observation Observe() override;
  void Apply(const Command& command) override;
  void Advance(double dt_s) override;
  Clock& clock() override { return *clock_; }
  std::optional<GroundTruth> Truth() const override;
  // Only these cameras render (the engine passes each stage's needs); empty = all.
  // Rendering is most of the simulator's cost, so skipping unused cameras is
  // what makes headless runs fast. Inactive cameras keep their last frame, not fresh.
  void SetActiveCameras(const std::vector<std::string>& cameras) override;
  // Tracking windows (perception.camera_windows): a camera not wanted is not
  // rendered; a window hint renders only that region (Image::valid, 0 outside);
  // min_period_s thins the camera's frames. Unknown camera names are ignored.
  void SetCameraHints(const std::map<std::string, CameraHint>& hints) override;
  int frames_rendered(const std::string& camera) const;

  // For the CLI and tests: a frame of one camera at the current state (no rate
  // bookkeeping). Throws Error(kUsage) for an unknown camera name.
  Image RenderCamera(const std::string& camera);
  const SimScenario& scenario() const { return scenario_; }
  // The scene at the current state (world + robot), as the renderer sees it.
  Scene BuildScene() const;

  // True frames (world).
  Transform T_world_base() const;
  Transform T_world_neck_root() const;  // the base, or the head carrier's tool when there is one
  Transform T_world_head() const;
  Transform T_world_camera(const std::string& camera) const;
  Transform T_world_hand(int arm) const;
  Transform T_world_wheel() const;
  Transform T_world_handle(int handle) const;

 private:
  struct CameraState {
    std::string name;
    const CameraModel* model = nullptr;
    double period_s = 0.04;
    double next_capture_s = 0;
    uint64_t frames = 0;
    CameraFrame last;
    Transform T_world_cam_prev = Transform::Identity();
    bool has_prev = false;
    CameraHint hint;          // from SetCameraHints (default: whole frames at the camera's rate)
    std::vector<Image> pool;  // frame buffers, reused once nobody else holds them
  };
  // A frame of `camera` into a pooled buffer (window: see RenderOptions::window).
  Image RenderFrame(const std::string& camera, const ImageRect& window, CameraState* state);
  const RayTable& Table(const CameraModel& model);
  void Step(double h);
  void UpdateContacts(double h);
  double Gaussian();

  SimScenario scenario_;
  double pace_ = 0;
  std::unique_ptr<Clock> clock_;
  uint64_t seed_ = 1;
  std::mt19937_64 rng_;
  Command command_;
  CommandTimeout command_timeout_;

  // State.
  Eigen::Vector3d base_pose_, base_velocity_, odom_pose_;
  Eigen::Vector2d neck_q_, neck_q_dot_;
  Eigen::VectorXd carrier_q_, carrier_q_dot_;  // head carrier (empty: none)
  std::array<Eigen::VectorXd, 2> arm_q_, arm_q_dot_;
  std::array<double, 2> gripper_opening_{};
  std::array<GripperCommand, 2> gripper_mode_{GripperCommand::kHold, GripperCommand::kHold};
  std::array<int, 2> grasped_{-1, -1};            // handle index held by each hand
  std::array<Eigen::Vector3d, 2> grasp_point_in_handle_;
  std::array<Eigen::Matrix<double, 6, 1>, 2> wrench_;  // true, hand frame
  std::array<Eigen::Vector3d, 2> prev_contact_depth_;
  double valve_angle_ = 0, valve_velocity_ = 0;
  int slips_ = 0;

  std::map<std::string, CameraState> cameras_;
  std::set<std::string> active_cameras_;  // empty: all (unless none_wanted_)
  bool none_wanted_ = false;
};

}  // namespace vgrasp::sim
