# The default scenario: a humanoid on a mobile base in an 16 x 16 m room, a valve
# with a red 100 x 100 mm mark and two handles with green marks about 4.7 m away,
# to the robot's left and NOT in view at the start (the search stage has work).
# Documented key by key in docs/formats.md, "Scenario file".
#
# TRUE vs BELIEVED: the simulator uses `rig:` and `robot:` (the truth). The engine
# is told `believed:` where given (each node replaces the robot: node of the same
# name whole), else `robot:`. Here the believed head-eye transform is the CAD value
# and the true one is off by ~0.6 deg and ~3 mm, as after mounting a real head.
# Units: mm, and radians unless a key ends in _deg. Poses: a 4x4 matrix (rows), or
# {p_mm: [x, y, z], rpy_deg: [roll, pitch, yaw]} with R = Rz(yaw) Ry(pitch) Rx(roll).
units: mm
seed: 1
rig: rigs/chapter2007.yaml          # TRUE stereo rig (Shen et al. 2007, Tables 1 and 5)
backend: {name: sim}

sim:
  control_rate_hz: 100
  head_camera_rate_hz: 25
  wrist_camera_rate_hz: 30
  physics_substeps: 10
  joint_noise_deg: 0.0
  force_noise: 0.1                 # N (torque noise: 20 mm lever)
  render: {antialias_samples: 4, noise_sigma: 1.5, exposure: 1.0, motion_blur_steps: 1}
  cameras: [head_left, head_right, wrist_left, wrist_right]

robot:
  base:
    initial_pose: {x: 0, y: 0, yaw_deg: 0}
    chest_height: 1150             # the base frame (chest) above the floor
    v_max: 600                     # mm/s
    w_max_deg: 60                  # deg/s
    a_max: 800                     # mm/s^2
    alpha_max_deg: 120             # deg/s^2
    odometry_drift: 0.0            # odometry over-reports distance by this fraction
  # Neck: yaw then pitch, standard D-H (d1 = 120, a2 = 60); root = base, tool = head
  # (head frame at the midpoint of the cameras: x forward, y left, z up at q = 0;
  # positive pitch looks up). T_base_head = mount * A1(yaw) * A2(pitch) * tool.
  neck:
    mount: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 250], [0, 0, 0, 1]]
    links:
      - {d: 120, alpha_deg: 90, q_min_deg: -100, q_max_deg: 100, q_dot_max_deg: 90}
      - {a: 60, q_min_deg: -50, q_max_deg: 35, q_dot_max_deg: 90}
    tool: [[1, 0, 0, 0], [0, 0, 1, 0], [0, -1, 0, 0], [0, 0, 0, 1]]
  neck_q0_deg: [0, -8]
  # TRUE pose of the left camera (rig frame) in the head frame.
  T_head_cam:
    - [0.007015, 0.005982, 0.999958, 64.907]
    - [-0.999963, 0.005021, 0.006985, 45.054]
    - [-0.004979, -0.999970, 0.006017, -1.659]
    - [0, 0, 0, 1]
  # Arms: human-size 6-DOF chains (upper arm 300, forearm 280, spherical wrist,
  # wrist-to-flange 80, flange-to-fingertips 100). Root = base (chest), tool = hand
  # (between the fingertips; z = approach, fingers close along y). Joint 1 abducts
  # about the forward axis, 2 flexes the shoulder, 3 the elbow (negative bends
  # forward), 4-6 the wrist.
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
  # Wrist cameras: a mini camera on each hand, 90 mm behind and 55 mm beside the
  # fingertips, tilted 16 deg about the hand's y axis to look between the fingers
  # (roughly aligned with the hand frame).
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
    max_opening: 100               # mm between the fingers
    speed: 120                     # mm/s
    finger_length: 60
    grasp_position_tolerance: 10   # handle axis to the hand's z axis, mm
    grasp_angle_tolerance_deg: 20  # hand z vs the handle's axis (reversed)

# What the engine is told (replaces the robot: node of the same name).
believed:
  T_head_cam:                      # the CAD value (truth is ~0.6 deg, ~3 mm off)
    - [0, 0, 1, 63.107]
    - [-1, 0, 0, 46.254]
    - [0, -1, 0, -4.158]
    - [0, 0, 0, 1]

world:
  room_half_size: 8000
  wall_height: 3000
  floor: {color: [0.55, 0.50, 0.42], texture: noise, texture_scale: 400, texture_amplitude: 0.35}
  walls: {color: [0.75, 0.76, 0.72], texture: noise, texture_scale: 900, texture_amplitude: 0.15}
  light: {direction: [-0.3, -0.8, 0.6], ambient: 0.35, diffuse: 0.65}   # direction: toward the light
  valve:
    # Hub centre; z = the valve axis out of its face, y up, x to the viewer's right.
    # A vertical valve whose face looks along heading h: rpy_deg [90, 0, h - 90].
    # Here it faces the robot's start (heading -108.43 deg), 4.74 m away.
    pose: {p_mm: [1500, 4500, 1000], rpy_deg: [90, 0, -18.43]}
    mount: stand
    wheel_radius: 220
    mark_size: [100, 100]          # red mark width, height
    mark_color: [0.85, 0.08, 0.06]
    mark_border_color: [0.92, 0.92, 0.90]
    mark_standoff: 45              # mark plane in front of the wheel face
    handle_radius: 15
    handle_length: 110
    handle_offset: 150             # handle axis from the valve axis; handle_0 at -x, handle_1 at +x
    green_size: [80, 40]           # green mark under each handle: radial length, width
    green_color: [0.10, 0.75, 0.15]
    initial_angle_deg: 0
    static_friction: 800           # N mm
    viscous_friction: 3000         # N mm s / rad
    contact_stiffness: 2.0         # N / mm
    contact_damping: 0.02          # N s / mm
    grasp_stiffness: 10.0          # N / mm, a held handle is tied to the hand by this spring
    grasp_slip_distance: 40        # mm of stretch at which the grasp slips
  distractors:
    - {name: crate, shape: box, pose: {p_mm: [2700, 3900, 300], rpy_deg: [0, 0, 25]}, size: [600, 600, 600],
       color: [0.55, 0.38, 0.2], texture: noise, texture_scale: 120, texture_amplitude: 0.3}
    - {name: red_box, shape: box, pose: {p_mm: [-2500, 3000, 150], rpy_deg: [0, 0, 10]}, size: [400, 250, 300],
       color: [0.8, 0.15, 0.1]}
    - {name: green_drum, shape: cylinder, pose: {p_mm: [3200, 1200, 450]}, size: [240, 240, 900],
       color: [0.15, 0.6, 0.2]}
    - {name: blue_ball, shape: sphere, pose: {p_mm: [-1500, -2500, 200]}, size: [400, 400, 400],
       color: [0.1, 0.2, 0.75]}
    - {name: cabinet, shape: box, pose: {p_mm: [4000, -1500, 900], rpy_deg: [0, 0, -15]}, size: [500, 900, 1800],
       color: [0.6, 0.62, 0.66]}
  # Calibration boards (grid patterns) can be added, e.g. for head-eye calibration:
  # boards:
  #   - {name: board, pose: {p_mm: [1200, 0, 1300], rpy_deg: [0, -90, 0]}, rows: 6, cols: 9, square: 30, margin: 20}
  # (board frame at the first inner corner, x along cols, y along rows, z out of the face)

# ---------------------------------------------------------------------------
# The task (engine; docs/formats.md, "Scenario: the task section"): the stage
# sequence with each stage's controller (a stage_controller component), its
# parameters, watchdog timeout and fallback; safety limits; the BELIEVED model
# of the valve the stages share; f* for the precise alignment.
task:
  control_period_s: 0.01           # one control cycle (s); the sim's control rate is 100 Hz
  max_time_s: 400                  # whole-task watchdog (simulated s)
  arms: [left, right]              # both hands, one handle each (the chapter's experiment)
  safety:
    base_velocity_max: [400, 400, 0.6]       # vx, vy mm/s; wz rad/s
    base_acceleration_max: [700, 700, 1.8]
    neck_velocity_max: [1.2, 1.2]            # rad/s
    neck_acceleration_max: 8
    arm_velocity_max: 1.0                    # rad/s (and each joint's q_dot_max)
    arm_acceleration_max: 8
    hand_workspace_min: [-300, -1000, -1000] # box in base, mm
    hand_workspace_max: [1100, 1000, 700]
  # The engine's model of the target, in the VALVE frame the stages build from the
  # red mark: origin at the mark centre, z = mark normal away from the robot, y =
  # down in the mark plane, x = y × z (to the right as the robot sees it).
  target:
    mark_size_mm: [100, 100]
    # Pre-grasp hand poses: fingertips on the handle axis 115 mm from the wheel
    # face (69 mm in front of the mark), hand z into the valve, rolled 90 deg
    # (fingers close horizontally; the wrist camera looks from above). The grasp
    # stage then advances along hand z until the palm touches the handle's end.
    pregrasp:
      left: {p_mm: [-150, 0, -69], rpy_deg: [0, 0, 90]}
      right: {p_mm: [150, 0, -69], rpy_deg: [0, 0, 90]}
  stages:
    - name: search
      controller: search
      timeout_s: 120
      params: {detector_params: {color: red}}
      # Look-then-move: while nothing red is seen, a head frame every 0.2 s is enough
      # (the pan moves 0.1 rad between looks, a tenth of the field of view); once
      # something is seen the cameras run at their own rate with tracking windows.
      unseen_camera_rate_hz: {head_left: 5, head_right: 5}
    - name: approach
      controller: approach
      timeout_s: 90
      fallback: search             # target lost while approaching → search again
      max_retries: 3
      params: {detector_params: {color: red}, stop_distance_mm: 2000}
    - name: coarse_align
      controller: coarse_align
      timeout_s: 90
      fallback: search
      max_retries: 2
      params:
        quad_detector_params: {color: red}
        wrist_detector_params: {color: green}
        standoff_mm: 580           # 620 before: the descending hand's elbow straightened at 20–35° of turn
    - name: precise_align
      controller: precise_align
      timeout_s: 60
      fallback: coarse_align       # wrist mark lost → coarse alignment again
      max_retries: 3
      # eq. 45–46 plus our tilt control (tilt_control: true by default: the mark
      # normal in the wrist camera servoed to f*.normal_in_cam); tilt_control:
      # false = the chapter's 4-DOF law exactly.
      params: {detector_params: {color: green}}
    - name: grasp
      controller: grasp
      timeout_s: 60
      # Compliant turn about the axis re-anchored on the hands (defaults). 30°:
      # larger turns run into the arms' reach, not the force limit — at the 580 mm
      # standoff 45° fails in 2/20 trials at 43–44° (the descending hand's elbow
      # straightens), 60° at 52°; 30° passed 100/100 trials (docs/benchmarks.md,
      # "Alignment with wrist-camera tilt control"; docs/algorithms.md, "Turn angle").
      params: {turn_angle_deg: 30, max_advance_mm: 110}
  # Desired wrist features f* = (u, v, s, θ) of the green marks at the taught
  # pre-grasp poses, and the mark's unit plane normal in the wrist camera
  # (normal_in_cam, for precise_align's tilt control) — teach-by-showing:
  # `vgrasp teach --out f_star.yaml` (docs/formats.md, "f* file"). Taught with
  # the 620 mm standoff; re-teaching at 580 mm (same hand pose relative to the
  # valve) reproduces it within 0.01 px and 0.05° (render noise).
  f_star:
    left: {u: 303.78, v: 239.98, s: 12662, theta_rad: 1.57075, normal_in_cam: [-0.275042, -0.000472, 0.961432]}
    right: {u: 303.78, v: 240.02, s: 12661, theta_rad: 1.57077, normal_in_cam: [-0.276734, -0.000062, 0.960947]}
