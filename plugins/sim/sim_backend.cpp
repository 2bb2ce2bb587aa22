#include "sim_backend.h"

#include <algorithm>
#include <cmath>
#include <mutex>

#include "split_mix64.h"
#include "vgrasp/io/resources.h"
#include "vgrasp/io/yaml.h"
#include "vgrasp/math/rotation.h"

namespace vgrasp::sim {
namespace {

constexpr std::array<const char*, 2> kArm = {"left", "right"};

Transform Translation(double x, double y, double z) {
  Transform T = Transform::Identity();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

Transform Rotation(const Eigen::Matrix3d& R) {
  Transform T = Transform::Identity();
  T.linear() = R;
  return T;
}

// A frame at `a` whose z axis points to `b`.
Transform FrameAlong(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d z = (b - a).normalized();
  Eigen::Vector3d x = std::fabs(z.z()) < 0.9 ? Eigen::Vector3d::UnitZ().cross(z) : Eigen::Vector3d::UnitX().cross(z);
  x.normalize();
  Eigen::Matrix3d R;
  R << x, z.cross(x), z;
  return MakeTransform(R, a);
}

// Ray tables are costly to build (one Unproject per sample) and depend only on
// the camera model, so they are shared process-wide.
std::shared_ptr<const RayTable> CachedTable(const CameraModel& cam, int samples) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const RayTable>> cache;
  const std::string key = ToJson(cam.ToValue()) + "|" + std::to_string(cam.width()) + "x" +
                          std::to_string(cam.height()) + "|" + std::to_string(samples);
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  // Lazy: rays are computed per tile when a frame first needs them.
  std::shared_ptr<const RayTable> table = RayTable::BuildLazy(cam, samples);
  cache[key] = table;
  return table;
}

// A stable hash of a camera name (std::hash may differ between libraries).
uint64_t NameHash(const std::string& s) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

Value ResolveScenario(const Value& params) {
  const Value& s = params.At("scenario");
  if (s.IsString()) return LoadDocument(s.AsString(), "scenarios");
  if (!s.IsMap()) s.Fail("scenario: a scenario map, a file path or an embedded scenario name");
  return s;
}

}  // namespace

ParamSchema SimBackend::Schema() {
  ParamSchema s;
  s.Add({"scenario", ParamType::kAny, Value("valve"), false,
         "the scenario (a map, a file path or an embedded name such as 'valve'); the simulator "
         "uses its TRUE robot (robot:, rig:), world: and sim: sections"});
  s.Number("pace", 0.0, "simulated seconds per wall second (0 = as fast as possible)");
  s.Number("command_timeout_s", CommandTimeout::kDefaultS,
           "no Apply() for this long (simulated s) stops every actuator (0 = never)");
  return s;
}

SimBackend::SimBackend(const Value& params)
    : SimBackend(ParseSimScenario(ResolveScenario(params)), params.GetDouble("pace", 0),
                 params.GetDouble("command_timeout_s", CommandTimeout::kDefaultS)) {}

SimBackend::SimBackend(SimScenario scenario, double pace, double command_timeout_s)
    : scenario_(std::move(scenario)), pace_(pace), command_timeout_(command_timeout_s) {
  if (!std::isfinite(command_timeout_s) || command_timeout_s < 0)
    throw Error(ExitCode::kConfig, "sim: command_timeout_s must be a finite number >= 0 (0 = never)");
  const SimSpec& sim = scenario_.sim;
  for (const auto& name : sim.cameras) {
    CameraState c;
    c.name = name;
    if (name == "head_left") c.model = scenario_.robot.head_left.get();
    if (name == "head_right") c.model = scenario_.robot.head_right.get();
    if (name == "wrist_left") c.model = scenario_.robot.wrist[0].camera.get();
    if (name == "wrist_right") c.model = scenario_.robot.wrist[1].camera.get();
    c.period_s = 1.0 / (name.rfind("head", 0) == 0 ? sim.head_camera_rate_hz : sim.wrist_camera_rate_hz);
    cameras_[name] = c;
  }
  Reset(sim.seed);
}

void SimBackend::Reset(uint64_t seed) {
  seed_ = seed;
  rng_.seed(SplitMix64(seed));
  if (pace_ > 0) {
    clock_ = std::make_unique<PacedClock>(std::make_unique<SimulatedClock>(), pace_);
  } else {
    auto c = std::make_unique<SimulatedClock>();
    c->Reset(0);
    clock_ = std::move(c);
  }
  const RobotSpec& r = scenario_.robot;
  base_pose_ = odom_pose_ = r.base.initial_pose;
  base_velocity_.setZero();
  neck_q_ = r.neck_q0;
  neck_q_dot_.setZero();
  carrier_q_ = r.carrier_q0;
  carrier_q_dot_ = Eigen::VectorXd::Zero(carrier_q_.size());
  for (int i = 0; i < 2; ++i) {
    arm_q_[i] = r.arm_q0[i];
    arm_q_dot_[i] = Eigen::VectorXd::Zero(arm_q_[i].size());
    gripper_opening_[i] = r.gripper.max_opening;
    gripper_mode_[i] = GripperCommand::kHold;
    grasped_[i] = -1;
    wrench_[i].setZero();
    prev_contact_depth_[i].setZero();
  }
  valve_angle_ = scenario_.world.valve.initial_angle;
  valve_velocity_ = 0;
  slips_ = 0;
  command_ = Command::Zero(static_cast<int>(arm_q_[0].size()));
  command_timeout_.Applied();
  for (auto& [name, c] : cameras_) {
    c.next_capture_s = 0;
    c.frames = 0;
    c.last = CameraFrame();
    c.hint = CameraHint();
    c.has_prev = false;
  }
}

double SimBackend::Gaussian() {
  // Box–Muller on mt19937_64 (its output sequence is specified, so runs repeat
  // across standard libraries).
  const double u1 = ((rng_() >> 11) + 0.5) * (1.0 / 9007199254740992.0);
  const double u2 = ((rng_() >> 11) + 0.5) * (1.0 / 9007199254740992.0);
  return std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
}

// ---------------------------------------------------------------- frames

Transform SimBackend::T_world_base() const {
  return Translation(base_pose_.x(), base_pose_.y(), scenario_.robot.base.chest_height) *
         Rotation(RotZ(base_pose_.z()));
}

Transform SimBackend::T_world_hand(int arm) const {
  return T_world_base() * scenario_.robot.arms[arm].Forward(arm_q_[arm]);
}

Transform SimBackend::T_world_neck_root() const {
  const RobotSpec& r = scenario_.robot;
  return r.head_carrier.dof() > 0 ? T_world_base() * r.head_carrier.Forward(carrier_q_) : T_world_base();
}

Transform SimBackend::T_world_head() const { return T_world_neck_root() * scenario_.robot.neck.Forward(neck_q_); }

Transform SimBackend::T_world_camera(const std::string& camera) const {
  const RobotSpec& r = scenario_.robot;
  const Transform T_world_left = T_world_head() * r.T_head_cam;
  if (camera == "head_left") return T_world_left;
  if (camera == "head_right") return T_world_left * r.T_right_left.inverse();
  if (camera == "wrist_left") return T_world_hand(0) * r.wrist[0].T_hand_cam;
  if (camera == "wrist_right") return T_world_hand(1) * r.wrist[1].T_hand_cam;
  throw Error(ExitCode::kUsage, "unknown camera '" + camera +
                                    "' (valid: head_left, head_right, wrist_left, wrist_right)");
}

Transform SimBackend::T_world_wheel() const {
  return scenario_.world.valve.T_world_valve * Rotation(RotZ(valve_angle_));
}

Transform SimBackend::T_world_handle(int j) const {
  const ValveSpec& v = scenario_.world.valve;
  return T_world_wheel() * Translation(j == 0 ? -v.handle_offset : v.handle_offset, 0, 0);
}

// ---------------------------------------------------------------- commands, physics

void SimBackend::Apply(const Command& command) {
  command_ = command;
  command_timeout_.Applied();
}

void SimBackend::Advance(double dt_s) {
  if (!(dt_s > 0)) return;
  // The contract's command timeout: nobody commanded for too long → stop.
  if (command_timeout_.Expires(dt_s)) command_ = Command::Stop(static_cast<int>(arm_q_[0].size()));
  const int n = scenario_.sim.physics_substeps;
  for (int k = 0; k < n; ++k) Step(dt_s / n);
  clock_->Advance(dt_s);
}

namespace {
// Moves `v` toward `target` by at most `max_change`.
Eigen::VectorXd Approach(const Eigen::VectorXd& v, const Eigen::VectorXd& target, double max_change) {
  const Eigen::VectorXd d = target - v;
  const double n = d.norm();
  return n <= max_change ? target : Eigen::VectorXd(v + d * (max_change / n));
}
}  // namespace

void SimBackend::Step(double h) {
  const RobotSpec& r = scenario_.robot;
  // Base: command clamped to the velocity limits, reached under the acceleration limits.
  {
    Eigen::Vector2d v_cmd = command_.base_velocity.head<2>();
    if (!v_cmd.allFinite()) v_cmd.setZero();
    if (v_cmd.norm() > r.base.v_max) v_cmd *= r.base.v_max / v_cmd.norm();
    double w_cmd = std::isfinite(command_.base_velocity.z()) ? command_.base_velocity.z() : 0;
    w_cmd = std::clamp(w_cmd, -r.base.w_max, r.base.w_max);
    const Eigen::Vector2d v = Approach(base_velocity_.head<2>(), v_cmd, r.base.a_max * h);
    const double w = base_velocity_.z() + std::clamp(w_cmd - base_velocity_.z(), -r.base.alpha_max * h,
                                                     r.base.alpha_max * h);
    base_velocity_ << v, w;
    auto integrate = [&](Eigen::Vector3d& pose, double scale) {
      const double c = std::cos(pose.z()), s = std::sin(pose.z());
      pose.x() += scale * (c * v.x() - s * v.y()) * h;
      pose.y() += scale * (s * v.x() + c * v.y()) * h;
      pose.z() += w * h;
    };
    integrate(base_pose_, 1.0);
    // Odometry over-reports distance by `odometry_drift` (a wheel-radius error).
    integrate(odom_pose_, 1.0 + r.base.odometry_drift);
  }
  // Joints: velocity-limited, position-limited (a joint stops at its limit).
  auto joints = [&](const DhChain& chain, Eigen::VectorXd& q, Eigen::VectorXd& q_dot,
                    const Eigen::VectorXd& cmd) {
    for (int i = 0; i < chain.dof(); ++i) {
      const DhLink& l = chain.links()[i];
      double qd = (cmd.size() == chain.dof() && std::isfinite(cmd[i])) ? cmd[i] : 0.0;
      qd = std::clamp(qd, -l.q_dot_max, l.q_dot_max);
      double qn = q[i] + qd * h;
      if (qn < l.q_min || qn > l.q_max) {
        qn = std::clamp(qn, l.q_min, l.q_max);
        qd = 0;
      }
      q[i] = qn;
      q_dot[i] = qd;
    }
  };
  {
    Eigen::VectorXd q = neck_q_, qd = neck_q_dot_;
    joints(r.neck, q, qd, command_.neck_q_dot);
    neck_q_ = q;
    neck_q_dot_ = qd;
  }
  if (r.head_carrier.dof() > 0) joints(r.head_carrier, carrier_q_, carrier_q_dot_, command_.carrier_q_dot);
  for (int i = 0; i < 2; ++i) joints(r.arms[i], arm_q_[i], arm_q_dot_[i], command_.arm_q_dot[i]);
  // Grippers and grasps.
  const ValveSpec& valve = scenario_.world.valve;
  for (int i = 0; i < 2; ++i) {
    const GripperCommand g = command_.gripper[i];
    if (g == GripperCommand::kStop) gripper_mode_[i] = GripperCommand::kHold;  // fingers stay where they are
    else if (g != GripperCommand::kHold) gripper_mode_[i] = g;
    if (gripper_mode_[i] == GripperCommand::kOpen) {
      grasped_[i] = -1;
      gripper_opening_[i] = std::min(r.gripper.max_opening, gripper_opening_[i] + r.gripper.speed * h);
    } else if (gripper_mode_[i] == GripperCommand::kClose && grasped_[i] < 0) {
      const double next = std::max(0.0, gripper_opening_[i] - r.gripper.speed * h);
      const double width = 2 * valve.handle_radius;
      // A handle between the fingers: hand z axis within tolerance of the
      // handle axis, fingertips along the handle, approach roughly along it.
      const Transform T_wh = T_world_hand(i);
      int between = -1;
      for (int j = 0; j < 2; ++j) {
        const Transform T_wj = T_world_handle(j);
        const Eigen::Vector3d p = T_wj.inverse() * T_wh.translation();
        const double radial = p.head<2>().norm();
        const double angle = std::acos(std::clamp(-T_wh.linear().col(2).dot(T_wj.linear().col(2)), -1.0, 1.0));
        if (radial <= r.gripper.grasp_position_tolerance && p.z() >= 0.15 * valve.handle_length &&
            p.z() <= valve.handle_length + 5 && angle <= r.gripper.grasp_angle_tolerance &&
            gripper_opening_[i] >= width) {
          between = j;
        }
      }
      if (between >= 0 && next <= width) {
        gripper_opening_[i] = width;
        grasped_[i] = between;
        grasp_point_in_handle_[i] = T_world_handle(between).inverse() * T_wh.translation();
      } else {
        gripper_opening_[i] = next;
      }
    }
  }
  UpdateContacts(h);
}

void SimBackend::UpdateContacts(double h) {
  const ValveSpec& v = scenario_.world.valve;
  const GripperSpec& g = scenario_.robot.gripper;
  const Transform T_wheel = T_world_wheel();
  const Eigen::Vector3d axis = T_wheel.linear().col(2), centre = T_wheel.translation();
  double torque = 0;  // about the valve axis, N·mm
  for (int i = 0; i < 2; ++i) {
    const Transform T_wh = T_world_hand(i);
    Eigen::Vector3d F = Eigen::Vector3d::Zero(), tau = Eigen::Vector3d::Zero();  // on the hand, world
    // Contact points: two fingertips and the palm.
    const std::array<Eigen::Vector3d, 3> pts = {
        T_wh * Eigen::Vector3d(0, gripper_opening_[i] / 2, 0),
        T_wh * Eigen::Vector3d(0, -gripper_opening_[i] / 2, 0),
        T_wh * Eigen::Vector3d(0, 0, -g.finger_length)};
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& p = pts[k];
      double depth = 0;
      Eigen::Vector3d normal = Eigen::Vector3d::Zero();
      bool on_wheel = false;
      // Wheel face (z = 0 of the wheel, inside its radius).
      const Eigen::Vector3d pw = T_wheel.inverse() * p;
      if (pw.head<2>().norm() <= v.wheel_radius && pw.z() < 0 && pw.z() > -60 && -pw.z() > depth) {
        depth = -pw.z();
        normal = axis;
        on_wheel = true;
      }
      // Hub plate with the red mark.
      const Eigen::Vector3d pv = v.T_world_valve.inverse() * p;
      const double hub = 0.5 * std::max(v.mark_size.x(), v.mark_size.y()) + 20;
      const double d_hub = v.mark_standoff - pv.z();
      if (std::fabs(pv.x()) <= hub && std::fabs(pv.y()) <= hub && d_hub > 0 && d_hub < 30 && d_hub > depth) {
        depth = d_hub;
        normal = v.T_world_valve.linear().col(2);
        on_wheel = false;
      }
      // Handles (not the one this hand holds): end cap and side.
      for (int j = 0; j < 2; ++j) {
        if (grasped_[i] == j) continue;
        const Transform T_wj = T_world_handle(j);
        const Eigen::Vector3d ph = T_wj.inverse() * p;
        const double radial = ph.head<2>().norm();
        const double finger_r = 4;
        if (ph.z() >= 0 && ph.z() <= v.handle_length && radial < v.handle_radius + finger_r && radial > 1e-6) {
          const double d_side = v.handle_radius + finger_r - radial;
          const double d_cap = v.handle_length - ph.z();
          if (d_cap < d_side && d_cap > depth) {
            depth = d_cap;
            normal = T_wj.linear().col(2);
            on_wheel = true;
          } else if (d_side > depth) {
            depth = d_side;
            normal = T_wj.linear() * Eigen::Vector3d(ph.x() / radial, ph.y() / radial, 0);
            on_wheel = true;
          }
        }
      }
      const double rate = (depth - prev_contact_depth_[i][k]) / h;
      prev_contact_depth_[i][k] = depth;
      if (depth <= 0) continue;
      // Spring–damper, never pulling.
      const double f = std::max(0.0, v.contact_stiffness * depth + v.contact_damping * rate);
      const Eigen::Vector3d Fk = f * normal;
      F += Fk;
      tau += (p - T_wh.translation()).cross(Fk);
      if (on_wheel) torque += axis.dot((p - centre).cross(-Fk));
    }
    // A held handle is tied to the hand by a stiff spring; the valve feels the
    // opposite force at the handle.
    if (grasped_[i] >= 0) {
      const Eigen::Vector3d p_attach = T_world_handle(grasped_[i]) * grasp_point_in_handle_[i];
      const Eigen::Vector3d stretch = p_attach - T_wh.translation();
      if (stretch.norm() > v.grasp_slip_distance) {
        grasped_[i] = -1;  // the grasp slips
        ++slips_;
      } else {
        const Eigen::Vector3d Fg = v.grasp_stiffness * stretch;
        F += Fg;
        torque += axis.dot((p_attach - centre).cross(-Fg));
      }
    }
    wrench_[i].head<3>() = T_wh.linear().transpose() * F;
    wrench_[i].tail<3>() = T_wh.linear().transpose() * tau;
  }
  // Valve: Coulomb + viscous friction, overdamped (no inertia).
  if (std::fabs(torque) > v.static_friction) {
    valve_velocity_ = (torque - std::copysign(v.static_friction, torque)) / v.viscous_friction;
  } else {
    valve_velocity_ = 0;
  }
  valve_angle_ += valve_velocity_ * h;
}

// ---------------------------------------------------------------- observation

const RayTable& SimBackend::Table(const CameraModel& model) {
  // Kept alive by the process-wide cache.
  return *CachedTable(model, scenario_.sim.render.antialias_samples);
}

Image SimBackend::RenderCamera(const std::string& camera) { return RenderFrame(camera, ImageRect{}, nullptr); }

Image SimBackend::RenderFrame(const std::string& camera, const ImageRect& window, CameraState* state) {
  const Transform T_world_cam = T_world_camera(camera);  // validates the name
  const CameraModel* model = nullptr;
  if (camera == "head_left") model = scenario_.robot.head_left.get();
  if (camera == "head_right") model = scenario_.robot.head_right.get();
  if (camera == "wrist_left") model = scenario_.robot.wrist[0].camera.get();
  if (camera == "wrist_right") model = scenario_.robot.wrist[1].camera.get();
  const RenderSpec& rs = scenario_.sim.render;
  RenderOptions opt;
  opt.exposure = rs.exposure;
  opt.noise_sigma = rs.noise_sigma;
  uint64_t frames = 0;
  auto it = cameras_.find(camera);
  if (it != cameras_.end()) frames = it->second.frames;
  opt.seed = SplitMix64(seed_ ^ NameHash(camera));
  // The noise pattern follows the camera's capture slot (time / period), not the
  // number of frames rendered so far: skipping frames (inactive or unwanted
  // cameras, thinned rates) leaves every later frame as it would have been.
  opt.frame_index = it != cameras_.end()
                        ? static_cast<uint64_t>(std::max<long long>(0, std::llround(clock_->Now() / it->second.period_s)))
                        : frames;
  opt.blur_steps = rs.motion_blur_steps;
  opt.window = window;
  const Scene scene = BuildScene();
  const Transform* prev = (it != cameras_.end() && it->second.has_prev) ? &it->second.T_world_cam_prev : nullptr;
  // A free pooled buffer (no allocation, no page faults), else a new one.
  Image fresh;
  Image* out = &fresh;
  if (state) {
    for (Image& b : state->pool)
      if (b.pixels.use_count() == 1) out = &b;
    if (out == &fresh && state->pool.size() < 4) {
      state->pool.emplace_back();
      out = &state->pool.back();
    }
  }
  // Motion blur from the previous control cycle's pose to now.
  if (prev && rs.motion_blur_steps > 1) RenderInto(scene, Table(*model), *prev, opt, out, &T_world_cam);
  else RenderInto(scene, Table(*model), T_world_cam, opt, out);
  return *out;
}

Observation SimBackend::Observe() {
  Observation o;
  const double now = clock_->Now();
  o.time_s = now;
  o.base_pose = odom_pose_;
  o.base_velocity = base_velocity_;
  const double jn = scenario_.sim.joint_noise, fn = scenario_.sim.force_noise;
  o.neck_q = neck_q_;
  if (jn > 0) o.neck_q += Eigen::Vector2d(jn * Gaussian(), jn * Gaussian());
  o.neck_q_dot = neck_q_dot_;
  o.carrier_q = carrier_q_;
  for (int k = 0; k < o.carrier_q.size() && jn > 0; ++k) o.carrier_q[k] += jn * Gaussian();
  o.carrier_q_dot = carrier_q_dot_;
  for (int i = 0; i < 2; ++i) {
    ArmState& a = o.arms[i];
    a.q = arm_q_[i];
    if (jn > 0)
      for (int k = 0; k < a.q.size(); ++k) a.q[k] += jn * Gaussian();
    a.q_dot = arm_q_dot_[i];
    a.wrench = wrench_[i];
    if (fn > 0) {
      for (int k = 0; k < 3; ++k) a.wrench[k] += fn * Gaussian();
      for (int k = 3; k < 6; ++k) a.wrench[k] += fn * 20 * Gaussian();  // 20 mm lever
    }
    a.gripper_opening_mm = gripper_opening_[i];
    a.gripper_closed = grasped_[i] >= 0 || gripper_opening_[i] <= 0.5;
  }
  for (auto& [name, c] : cameras_) {
    // Tracking-window hints: not wanted (nobody looks at it), or thinned.
    const bool thinned = c.hint.min_period_s > 0 && c.frames > 0 &&
                         now - c.last.stamp_s < c.hint.min_period_s - 0.5 * c.period_s;
    const bool active = !none_wanted_ && (active_cameras_.empty() || active_cameras_.count(name) > 0) &&
                        c.hint.wanted && !thinned;
    const bool due = now + 1e-9 >= c.next_capture_s;
    if (due && !active) {
      // Keep the camera's schedule so it resumes on its own slots when reactivated.
      while (c.next_capture_s <= now + 1e-9) c.next_capture_s += c.period_s;
    } else if (due) {
      c.last.image = RenderFrame(name, c.hint.window ? *c.hint.window : ImageRect{}, &c);
      c.last.stamp_s = now;
      ++c.frames;
      while (c.next_capture_s <= now + 1e-9) c.next_capture_s += c.period_s;
    }
    c.last.fresh = due && active;
    c.T_world_cam_prev = T_world_camera(name);
    c.has_prev = true;
    o.cameras[name] = c.last;
  }
  return o;
}

void SimBackend::SetActiveCameras(const std::vector<std::string>& cameras) {
  // A hint: names this simulation has no camera for (a scenario may switch
  // cameras off) are ignored; an empty list after that still means "none wanted".
  active_cameras_.clear();
  bool any = false;
  for (const auto& name : cameras)
    if (cameras_.count(name)) active_cameras_.insert(name), any = true;
  none_wanted_ = !cameras.empty() && !any;
}

void SimBackend::SetCameraHints(const std::map<std::string, CameraHint>& hints) {
  for (auto& [name, c] : cameras_) {
    auto it = hints.find(name);
    c.hint = it == hints.end() ? CameraHint() : it->second;
  }
}

int SimBackend::frames_rendered(const std::string& camera) const {
  auto it = cameras_.find(camera);
  return it == cameras_.end() ? 0 : static_cast<int>(it->second.frames);
}

std::optional<GroundTruth> SimBackend::Truth() const {
  GroundTruth t;
  const RobotSpec& r = scenario_.robot;
  const ValveSpec& v = scenario_.world.valve;
  const Transform T_wb = T_world_base();
  t.T_world["base"] = T_wb;
  t.T_world["neck"] = T_world_neck_root() * r.neck.T_mount();
  t.T_world["head"] = T_world_head();
  for (const char* cam : {"head_left", "head_right", "wrist_left", "wrist_right"})
    t.T_world[cam] = T_world_camera(cam);
  for (int i = 0; i < 2; ++i) {
    t.T_world[std::string("hand_") + kArm[i]] = T_world_hand(i);
    t.flags[std::string("grasped_") + kArm[i]] = grasped_[i] >= 0;
    t.scalars[std::string("grasped_handle_") + kArm[i]] = grasped_[i];
    t.scalars[std::string("gripper_opening_") + kArm[i]] = gripper_opening_[i];
    t.scalars[std::string("contact_force_") + kArm[i]] = wrench_[i].head<3>().norm();
  }
  t.T_world["valve"] = v.T_world_valve;
  t.T_world["wheel"] = T_world_wheel();
  t.T_world["red_mark"] = v.T_world_valve * Translation(0, 0, v.mark_standoff + 0.8);
  for (int j = 0; j < 2; ++j) {
    const std::string id = std::to_string(j);
    t.T_world["handle_" + id] = T_world_handle(j);
    // Where a hand holds the handle: the palm 10 mm off the wheel (or 20 mm from
    // the handle's tip on a short handle), hand z into the valve.
    const double depth = std::min(v.handle_length - 20, scenario_.robot.gripper.finger_length + 10);
    t.T_world["handle_" + id + "_grasp"] =
        T_world_handle(j) * Translation(0, 0, depth) * Rotation(RotX(M_PI));
    t.T_world["green_mark_" + id] = T_world_handle(j) * Translation(0, 0, 0.8);
  }
  for (const auto& b : scenario_.world.boards) t.T_world[b.name] = b.T_world_board;
  t.scalars["valve_angle_rad"] = valve_angle_;
  t.scalars["valve_velocity_rad_s"] = valve_velocity_;
  t.scalars["base_x"] = base_pose_.x();
  t.scalars["base_y"] = base_pose_.y();
  t.scalars["base_yaw"] = base_pose_.z();
  t.scalars["grasp_slips"] = slips_;
  return t;
}

// ---------------------------------------------------------------- scene

Scene SimBackend::BuildScene() const {
  Scene s;
  const WorldSpec& w = scenario_.world;
  const RobotSpec& r = scenario_.robot;
  s.light = w.light;
  // Room.
  const double R = w.room_half_size;
  s.AddRect("floor", Transform::Identity(), R, R, w.floor);
  if (w.has_walls) {
    Eigen::Matrix3d Rx, Ry;
    Rx << 0, 0, 1, 1, 0, 0, 0, 1, 0;  // normal x; in-plane y, z
    Ry << 1, 0, 0, 0, 0, -1, 0, 1, 0;  // in-plane x, z; normal -y
    for (double sgn : {-1.0, 1.0}) {
      s.AddRect("wall_x", MakeTransform(Rx, {sgn * R, 0, w.wall_height / 2}), R, w.wall_height / 2, w.walls);
      s.AddRect("wall_y", MakeTransform(Ry, {0, sgn * R, w.wall_height / 2}), R, w.wall_height / 2, w.walls);
    }
  }
  // Valve: body, stand, wheel, hub with the red mark, handles with green marks.
  const ValveSpec& v = w.valve;
  const Material body = Material::Solid(v.body_color);
  const double body_half = v.wheel_radius + 40;
  const Transform T_body = v.T_world_valve * Translation(0, 0, -70);
  s.AddBox("valve/body", T_body, {2 * body_half, 2 * body_half, 80}, body);
  if (v.mount == "stand") {
    const Eigen::Vector3d c = T_body.translation();
    const double top = c.z() - body_half;
    if (top > 1) {
      const Eigen::Vector3d xv = v.T_world_valve.linear().col(0);
      const double yaw = std::atan2(xv.y(), xv.x());
      s.AddBox("valve/stand", MakeTransform(RotZ(yaw), {c.x(), c.y(), top / 2}), {220, 220, top}, body);
    }
  }
  s.AddCylinder("valve/stem", v.T_world_valve * Translation(0, 0, -10), 25, v.mark_standoff + 8,
                Material::Solid(v.wheel_color), false);
  const Transform T_wheel = T_world_wheel();
  s.AddCylinder("valve/wheel", T_wheel * Translation(0, 0, -20), v.wheel_radius, 20, Material::Solid(v.wheel_color));
  const double hub = 0.5 * std::max(v.mark_size.x(), v.mark_size.y()) + 20;
  s.AddRect("valve/hub", v.T_world_valve * Translation(0, 0, v.mark_standoff), hub, hub,
            Material::Solid(v.mark_border_color));
  s.AddRect("valve/red_mark", v.T_world_valve * Translation(0, 0, v.mark_standoff + 0.8), v.mark_size.x() / 2,
            v.mark_size.y() / 2, Material::Solid(v.mark_color));
  for (int j = 0; j < 2; ++j) {
    const Transform T_h = T_world_handle(j);
    s.AddRect("valve/green_mark_" + std::to_string(j), T_h * Translation(0, 0, 0.8), v.green_size.x() / 2,
              v.green_size.y() / 2, Material::Solid(v.green_color));
    s.AddCylinder("valve/handle_" + std::to_string(j), T_h, v.handle_radius, v.handle_length,
                  Material::Solid({0.18f, 0.18f, 0.2f}));
  }
  // Distractors and calibration boards.
  for (const auto& d : w.distractors) {
    if (d.shape == "box") s.AddBox(d.name, d.T_world, d.size, d.material);
    if (d.shape == "cylinder")
      s.AddCylinder(d.name, d.T_world * Translation(0, 0, -d.size.z() / 2), d.size.x() / 2, d.size.z(), d.material);
    if (d.shape == "sphere") s.AddSphere(d.name, d.T_world, d.size.x() / 2, d.material);
  }
  for (const auto& b : w.boards) {
    const double q = b.square;
    const Transform T_c = b.T_world_board * Translation((b.cols - 1) * q / 2, (b.rows - 1) * q / 2, 0);
    const double hx = (b.cols + 1) * q / 2, hy = (b.rows + 1) * q / 2;
    s.AddRect(b.name + "/squares", T_c, hx, hy,
              Material::Checker({0.05f, 0.05f, 0.05f}, {0.95f, 0.95f, 0.95f}, static_cast<float>(q)));
    s.AddRect(b.name + "/margin", T_c * Translation(0, 0, -0.8), hx + b.margin, hy + b.margin,
              Material::Solid({0.95f, 0.95f, 0.95f}));
  }
  // The robot itself: torso, arm links, grippers (the head cameras see their
  // own hands; the wrist cameras see their fingers).
  const Transform T_wb = T_world_base();
  const Material robot = Material::Solid({0.82f, 0.82f, 0.85f});
  const Material dark = Material::Solid({0.2f, 0.2f, 0.22f});
  s.AddBox("robot/torso", T_wb * Translation(-40, 0, -250), {220, 360, 700}, robot);
  for (int i = 0; i < 2; ++i) {
    const std::vector<Transform> frames = r.arms[i].LinkFrames(arm_q_[i]);
    for (size_t k = 1; k < frames.size(); ++k) {
      const Eigen::Vector3d a = (T_wb * frames[k - 1]).translation(), b = (T_wb * frames[k]).translation();
      if ((b - a).norm() < 5) continue;
      s.AddCylinder("robot/" + std::string(kArm[i]) + "_link" + std::to_string(k), FrameAlong(a, b), 38,
                    (b - a).norm(), robot);
    }
    const Transform T_h = T_world_hand(i);
    const double fl = r.gripper.finger_length, op = gripper_opening_[i];
    s.AddBox("robot/" + std::string(kArm[i]) + "_palm", T_h * Translation(0, 0, -fl - 20),
             {50, r.gripper.max_opening + 24, 40}, dark);
    for (double sgn : {-1.0, 1.0})
      s.AddBox("robot/" + std::string(kArm[i]) + "_finger", T_h * Translation(0, sgn * (op / 2 + 4), -fl / 2),
               {16, 8, fl}, dark);
  }
  return s;
}

}  // namespace vgrasp::sim
