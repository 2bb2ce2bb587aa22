# Head-eye calibration scenario for `vgrasp simulate head-eye`: the robot of
# valve.yaml (same TRUE neck, rig and head-eye transform, same BELIEVED CAD
# T_head_cam) standing still in front of a 9 x 6 inner-corner chessboard
# (30 mm squares) about 1 m ahead of the head cameras. The neck moves, the board
# stays: eye-in-hand with the pattern fixed in the base frame.
# Documented key by key in docs/formats.md, "Scenario file".
# Units: mm, and radians unless a key ends in _deg. Poses: a 4x4 matrix (rows), or
# {p_mm: [x, y, z], rpy_deg: [roll, pitch, yaw]} with R = Rz(yaw) Ry(pitch) Rx(roll).
units: mm
seed: 1
rig: rigs/chapter2007.yaml          # TRUE stereo rig (Shen et al. 2007, Tables 1 and 5)
backend: {name: sim}

sim:
  control_rate_hz: 100
  # The head cameras capture at 2 Hz here: the neck moves between captures and
  # `simulate head-eye` waits for the next frame with the head still.
  head_camera_rate_hz: 2
  wrist_camera_rate_hz: 30
  physics_substeps: 10
  joint_noise_deg: 0.0
  force_noise: 0.1
  render: {antialias_samples: 4, noise_sigma: 1.5, exposure: 1.0, motion_blur_steps: 1}
  cameras: [head_left, head_right]

robot:
  base:
    initial_pose: {x: 0, y: 0, yaw_deg: 0}
    chest_height: 1150
    v_max: 600
    w_max_deg: 60
    a_max: 800
    alpha_max_deg: 120
    odometry_drift: 0.0
  # Neck: yaw then pitch, standard D-H (d1 = 120, a2 = 60); root = base, tool = head.
  neck:
    mount: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 250], [0, 0, 0, 1]]
    links:
      - {d: 120, alpha_deg: 90, q_min_deg: -100, q_max_deg: 100, q_dot_max_deg: 90}
      - {a: 60, q_min_deg: -50, q_max_deg: 35, q_dot_max_deg: 90}
    tool: [[1, 0, 0, 0], [0, 0, 1, 0], [0, -1, 0, 0], [0, 0, 0, 1]]
  neck_q0_deg: [0, -8]
  # TRUE pose of the left camera (rig frame) in the head frame (as in valve.yaml).
  T_head_cam:
    - [0.007015, 0.005982, 0.999958, 64.907]
    - [-0.999963, 0.005021, 0.006985, 45.054]
    - [-0.004979, -0.999970, 0.006017, -1.659]
    - [0, 0, 0, 1]
  # Arms lowered along the body, out of the head cameras' view.
  arms:
    left:
      mount: [[0, 0, 1, 0], [0, 1, 0, 200], [-1, 0, 0, 150], [0, 0, 0, 1]]
      links:
        - {alpha_deg: -90, q_min_deg: -35, q_max_deg: 95, q_dot_max_deg: 80}
        - {a: 300, q_min_deg: -150, q_max_deg: 45, q_dot_max_deg: 80}
        - {alpha_deg: 90, offset_deg: 90, q_min_deg: -140, q_max_deg: 5, q_dot_max_deg: 90}
        - {alpha_deg: -90, d: 280, q_min_deg: -150, q_max_deg: 150, q_dot_max_deg: 120}
        - {alpha_deg: 90, q_min_deg: -105, q_max_deg: 105, q_dot_max_deg: 120}
        - {d: 80, q_min_deg: -160, q_max_deg: 160, q_dot_max_deg: 150}
      tool: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 100], [0, 0, 0, 1]]
    right:
      mount: [[0, 0, 1, 0], [0, 1, 0, -200], [-1, 0, 0, 150], [0, 0, 0, 1]]
      links:
        - {alpha_deg: -90, q_min_deg: -95, q_max_deg: 35, q_dot_max_deg: 80}
        - {a: 300, q_min_deg: -150, q_max_deg: 45, q_dot_max_deg: 80}
        - {alpha_deg: 90, offset_deg: 90, q_min_deg: -140, q_max_deg: 5, q_dot_max_deg: 90}
        - {alpha_deg: -90, d: 280, q_min_deg: -150, q_max_deg: 150, q_dot_max_deg: 120}
        - {alpha_deg: 90, q_min_deg: -105, q_max_deg: 105, q_dot_max_deg: 120}
        - {d: 80, q_min_deg: -160, q_max_deg: 160, q_dot_max_deg: 150}
      tool: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 100], [0, 0, 0, 1]]
  arm_q0_deg:
    left: [0, -15, -60, 0, 0, 0]
    right: [0, -15, -60, 0, 0, 0]
  wrist_cameras:
    left:
      image_size: [640, 480]
      camera: {model: opencv, fx: 520, fy: 520, cx: 320, cy: 240, k1: -0.12, k2: 0.03}
      T_hand_cam:
        - [0.961262, 0, 0.275637, -55]
        - [0, 1, 0, 0]
        - [-0.275637, 0, 0.961262, -90]
        - [0, 0, 0, 1]
    right:
      image_size: [640, 480]
      camera: {model: opencv, fx: 520, fy: 520, cx: 320, cy: 240, k1: -0.12, k2: 0.03}
      T_hand_cam:
        - [0.961262, 0, 0.275637, -55]
        - [0, 1, 0, 0]
        - [-0.275637, 0, 0.961262, -90]
        - [0, 0, 0, 1]
  gripper:
    max_opening: 100
    speed: 120
    finger_length: 60
    grasp_position_tolerance: 10
    grasp_angle_tolerance_deg: 20

# What the engine (and `simulate head-eye`) is told: the CAD head-eye transform.
believed:
  T_head_cam:
    - [0, 0, 1, 63.107]
    - [-1, 0, 0, 46.254]
    - [0, -1, 0, -4.158]
    - [0, 0, 0, 1]

world:
  room_half_size: 8000
  wall_height: 3000
  floor: {color: [0.55, 0.50, 0.42], texture: noise, texture_scale: 400, texture_amplitude: 0.35}
  walls: {color: [0.75, 0.76, 0.72], texture: noise, texture_scale: 900, texture_amplitude: 0.15}
  light: {direction: [-0.3, -0.8, 0.6], ambient: 0.35, diffuse: 0.65}
  valve:   # as in valve.yaml, out of view (to the robot's left, 4.7 m away)
    pose: {p_mm: [1500, 4500, 1000], rpy_deg: [90, 0, -18.43]}
    mount: stand
  # The calibration board: a vertical board facing the robot (z toward it), its
  # long side (x, along cols) horizontal to the robot's left, y (along rows) down;
  # its centre ~1.1 m ahead of the head cameras at the neck's start pose. Board
  # frame at the first inner corner (docs/formats.md).
  boards:
    - {name: board, pose: {p_mm: [1200, -187, 1395], rpy_deg: [-90, 0, 90]}, rows: 6, cols: 9, square: 30, margin: 20}
