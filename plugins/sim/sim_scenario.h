// The simulator's view of a scenario file (docs/formats.md, "Scenario file"):
// the TRUE robot (`robot:`, `rig:`), the world (`world:`) and the simulation
// settings (`sim:`), parsed into typed structs. The engine reads the BELIEVED
// robot itself (`believed:` over `robot:`, see vgrasp/engine/robot_model.h);
// nothing here is given to the pipeline. Units: mm, rad (files: *_deg in degrees).
//
// Every problem found is reported at once, as Error(kConfig) naming file, line and key.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "scene.h"
#include "vgrasp/camera/camera_model.h"
#include "vgrasp/io/value.h"
#include "vgrasp/robot/dh_chain.h"

namespace vgrasp::sim {

struct BaseSpec {
  Eigen::Vector3d initial_pose{0, 0, 0};  // x, y (mm), yaw (rad) of `base` on the floor
  double chest_height = 1150;             // base frame (chest) above the floor, mm
  double v_max = 600, w_max = 1.0;        // mm/s, rad/s
  double a_max = 1000, alpha_max = 2.0;   // mm/s², rad/s²
  double odometry_drift = 0;              // fraction of distance travelled (truth vs reported)
};

struct GripperSpec {
  double max_opening = 100;    // mm
  double speed = 120;          // mm/s
  double finger_length = 60;   // mm, fingertips at the hand frame origin
  double grasp_position_tolerance = 10;  // handle axis to hand z axis, mm
  double grasp_angle_tolerance = 0.35;   // hand z vs approach direction, rad
};

struct WristCameraSpec {
  std::unique_ptr<CameraModel> camera;
  Transform T_hand_cam = Transform::Identity();
};

struct RobotSpec {
  BaseSpec base;
  DhChain neck;                       // root base (or the carrier's tool), tool head
  Eigen::Vector2d neck_q0 = Eigen::Vector2d::Zero();
  // Optional manipulator holding the neck (root base, tool = neck root), for
  // head-eye calibration as in the chapter's experiment. dof 0: none.
  DhChain head_carrier;
  Eigen::VectorXd carrier_q0;
  std::unique_ptr<CameraModel> head_left, head_right;
  Transform T_right_left = Transform::Identity();
  Transform T_head_cam = Transform::Identity();  // left camera in head (TRUE)
  std::array<DhChain, 2> arms;        // root base, tool hand
  std::array<Eigen::VectorXd, 2> arm_q0;
  std::array<WristCameraSpec, 2> wrist;
  GripperSpec gripper;
};

struct ValveSpec {
  Transform T_world_valve = Transform::Identity();  // hub centre; z = axis, out of the face
  double wheel_radius = 220;
  Eigen::Vector2d mark_size{100, 100};        // red mark width, height (mm)
  Eigen::Vector3f mark_color{0.85f, 0.08f, 0.06f};
  Eigen::Vector3f mark_border_color{0.92f, 0.92f, 0.9f};
  double mark_standoff = 45;                   // mark plane in front of the wheel (mm)
  double handle_radius = 15, handle_length = 110, handle_offset = 150;  // from the axis
  Eigen::Vector2d green_size{80, 40};          // radial length, width (mm)
  Eigen::Vector3f green_color{0.1f, 0.75f, 0.15f};
  Eigen::Vector3f wheel_color{0.25f, 0.25f, 0.28f};
  Eigen::Vector3f body_color{0.45f, 0.47f, 0.5f};
  double initial_angle = 0;                    // rad
  double static_friction = 800;                // N·mm
  double viscous_friction = 3000;              // N·mm·s/rad
  double contact_stiffness = 2.0;              // N/mm (spring of the contact / grasp)
  double contact_damping = 0.02;               // N·s/mm
  double grasp_stiffness = 10.0;               // N/mm, spring tying a held handle to the hand
  double grasp_slip_distance = 40;             // mm of stretch at which the grasp slips
  std::string mount = "stand";                 // stand | wall
};

struct BoxSpec {
  std::string name, shape;  // shape: box | cylinder | sphere
  Transform T_world = Transform::Identity();
  Eigen::Vector3d size{100, 100, 100};  // box: extents; cylinder: [2r, 2r, length]; sphere: [2r, ...]
  Material material;
};

struct BoardSpec {
  std::string name;
  Transform T_world_board = Transform::Identity();  // board frame at the first inner corner
  int rows = 6, cols = 9;          // inner corners
  double square = 30;              // mm
  double margin = 20;              // white border beyond the outer squares, mm
};

struct WorldSpec {
  ValveSpec valve;
  std::vector<BoxSpec> distractors;
  std::vector<BoardSpec> boards;
  double room_half_size = 8000, wall_height = 3000;
  Material floor, walls;
  bool has_walls = true;
  Light light;
};

struct RenderSpec {
  int antialias_samples = 4;
  double noise_sigma = 1.5;   // 8-bit levels
  double exposure = 1.0;
  int motion_blur_steps = 1;  // > 1: average over the last control period's motion
};

struct SimSpec {
  uint64_t seed = 1;
  double control_rate_hz = 100, head_camera_rate_hz = 25, wrist_camera_rate_hz = 30;
  int physics_substeps = 10;
  double joint_noise = 0;      // rad, reported joint angles
  double force_noise = 0.1;    // N, F/T sensor
  RenderSpec render;
  std::vector<std::string> cameras = {"head_left", "head_right", "wrist_left", "wrist_right"};
};

struct SimScenario {
  std::string source;
  RobotSpec robot;
  WorldSpec world;
  SimSpec sim;
};

// `doc` is the whole scenario. Camera models are created through the registry.
SimScenario ParseSimScenario(const Value& doc);

}  // namespace vgrasp::sim
