#include "sim_scenario.h"

#include <set>

#include "vgrasp/camera/rig_file.h"
#include "vgrasp/camera/stereo_rig.h"
#include "vgrasp/io/pose_value.h"
#include "vgrasp/io/yaml.h"
#include "vgrasp/math/rotation.h"

namespace vgrasp::sim {
namespace {

// Collects problems from each reader so a user sees every mistake at once.
class Reader {
 public:
  template <typename Fn>
  void Try(Fn&& fn) {
    try {
      fn();
    } catch (const Error& e) {
      for (const auto& p : e.problems()) problems_.Add(p.message, p.where);
    }
  }
  void Add(const std::string& msg, const ErrorContext& where) { problems_.Add(msg, where); }
  // Unknown keys in a map we own are reported with the valid ones.
  void CheckKeys(const Value& m, const std::set<std::string>& valid) {
    if (!m.IsMap()) {
      Add("expected a map", m.where());
      return;
    }
    for (const auto& k : m.Keys()) {
      if (valid.count(k)) continue;
      std::string list;
      for (const auto& v : valid) list += (list.empty() ? "" : ", ") + v;
      Add("unknown key '" + k + "' (valid: " + list + ")", m.At(k).where());
    }
  }
  void ThrowIfAny() const { problems_.ThrowIfAny(ExitCode::kConfig); }

 private:
  ProblemList problems_;
};

double Angle(const Value& m, const std::string& key, double fallback_rad) {
  if (const Value* d = m.Find(key + "_deg")) return RadFromDeg(d->AsDouble());
  if (const Value* r = m.Find(key)) return r->AsDouble();
  return fallback_rad;
}

Eigen::Vector3f Color(const Value& v) {
  const std::vector<double> c = v.AsDoubleList();
  if (c.size() != 3) v.Fail("a colour is [r, g, b] with components in 0..1");
  for (double x : c)
    if (x < 0 || x > 1) v.Fail("colour components must be in 0..1");
  return Eigen::Vector3f(static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2]));
}

Eigen::Vector3f ColorOr(const Value& m, const std::string& key, const Eigen::Vector3f& fallback) {
  const Value* v = m.Find(key);
  return v ? Color(*v) : fallback;
}

Material ReadMaterial(const Value& m, const Material& fallback) {
  Material out = fallback;
  if (const Value* c = m.Find("color")) out.albedo = Color(*c);
  if (const Value* c = m.Find("color2")) out.albedo2 = Color(*c);
  if (const Value* t = m.Find("texture")) {
    const std::string s = t->AsString();
    if (s == "solid") out.texture = TextureKind::kSolid;
    else if (s == "checker") out.texture = TextureKind::kChecker;
    else if (s == "noise") out.texture = TextureKind::kNoise;
    else t->Fail("texture must be solid, checker or noise");
  }
  out.cell_mm = static_cast<float>(m.GetDouble("texture_scale", out.cell_mm));
  out.noise_amplitude = static_cast<float>(m.GetDouble("texture_amplitude", out.noise_amplitude));
  return out;
}

Eigen::Vector3d Vec3(const Value& v) {
  const std::vector<double> x = v.AsDoubleList();
  if (x.size() != 3) v.Fail("expected 3 numbers");
  return {x[0], x[1], x[2]};
}

std::unique_ptr<CameraModel> WristCamera(const Value& w) {
  int width = 0, height = 0;
  ReadImageSize(w.At("image_size"), &width, &height);
  return CameraModelFromValue(w.At("camera"), width, height);
}

void ReadRobot(const Value& doc, Reader& r, RobotSpec& robot) {
  const Value& rv = doc.At("robot");
  r.CheckKeys(rv, {"base", "neck", "neck_q0_deg", "T_head_cam", "arms", "arm_q0_deg",
                   "wrist_cameras", "gripper", "head_carrier", "head_carrier_q0_deg"});
  if (const Value* b = rv.Find("base")) {
    r.CheckKeys(*b, {"initial_pose", "chest_height", "v_max", "w_max_deg", "w_max", "a_max",
                     "alpha_max_deg", "alpha_max", "odometry_drift"});
    r.Try([&] {
      BaseSpec& s = robot.base;
      if (const Value* p = b->Find("initial_pose")) {
        r.CheckKeys(*p, {"x", "y", "yaw_deg", "yaw"});
        s.initial_pose = {p->GetDouble("x", 0), p->GetDouble("y", 0), Angle(*p, "yaw", 0)};
      }
      s.chest_height = b->GetDouble("chest_height", s.chest_height);
      s.v_max = b->GetDouble("v_max", s.v_max);
      s.w_max = Angle(*b, "w_max", s.w_max);
      s.a_max = b->GetDouble("a_max", s.a_max);
      s.alpha_max = Angle(*b, "alpha_max", s.alpha_max);
      s.odometry_drift = b->GetDouble("odometry_drift", s.odometry_drift);
      if (!(s.v_max > 0 && s.w_max > 0 && s.a_max > 0 && s.alpha_max > 0))
        b->Fail("base velocity and acceleration limits must be positive");
    });
  }
  r.Try([&] {
    robot.neck = DhChain::FromValue(rv.At("neck"));
    if (robot.neck.dof() != 2) rv.At("neck").Fail("the neck must have 2 joints (yaw, then pitch)");
  });
  r.Try([&] {
    if (const Value* q = rv.Find("neck_q0_deg")) {
      const auto v = q->AsDoubleList();
      if (v.size() != 2) q->Fail("neck_q0_deg: [yaw, pitch]");
      robot.neck_q0 = {RadFromDeg(v[0]), RadFromDeg(v[1])};
    }
  });
  r.Try([&] {
    if (const Value* c = rv.Find("head_carrier")) {
      robot.head_carrier = DhChain::FromValue(*c);
      if (robot.head_carrier.dof() == 0) c->Fail("head_carrier: at least one joint");
    }
    robot.carrier_q0 = Eigen::VectorXd::Zero(robot.head_carrier.dof());
    if (const Value* q = rv.Find("head_carrier_q0_deg")) {
      const auto v = q->AsDoubleList();
      if (static_cast<int>(v.size()) != robot.head_carrier.dof())
        q->Fail("head_carrier_q0_deg: one angle per head_carrier joint (" + std::to_string(robot.head_carrier.dof()) +
                ")");
      for (size_t k = 0; k < v.size(); ++k) robot.carrier_q0[k] = RadFromDeg(v[k]);
      if (!robot.head_carrier.WithinLimits(robot.carrier_q0, 1e-9))
        q->Fail("initial head carrier pose outside its joint limits");
    }
  });
  r.Try([&] { robot.T_head_cam = ReadTransform(rv.At("T_head_cam")); });
  static const std::array<const char*, 2> kArms = {"left", "right"};
  for (int i = 0; i < 2; ++i) {
    r.Try([&] { robot.arms[i] = DhChain::FromValue(rv.At("arms").At(kArms[i])); });
    robot.arm_q0[i] = Eigen::VectorXd::Zero(std::max(robot.arms[i].dof(), 1));
    r.Try([&] {
      if (const Value* q0 = rv.Find("arm_q0_deg")) {
        const Value& q = q0->At(kArms[i]);
        const auto v = q.AsDoubleList();
        if (static_cast<int>(v.size()) != robot.arms[i].dof())
          q.Fail("arm_q0_deg." + std::string(kArms[i]) + ": one angle per arm joint");
        robot.arm_q0[i].resize(v.size());
        for (size_t k = 0; k < v.size(); ++k) robot.arm_q0[i][k] = RadFromDeg(v[k]);
        if (!robot.arms[i].WithinLimits(robot.arm_q0[i], 1e-9)) q.Fail("initial arm pose outside the joint limits");
      }
    });
    r.Try([&] {
      const Value& w = rv.At("wrist_cameras").At(kArms[i]);
      r.CheckKeys(w, {"image_size", "camera", "T_hand_cam"});
      robot.wrist[i].camera = WristCamera(w);
      robot.wrist[i].T_hand_cam = ReadTransform(w.At("T_hand_cam"));
    });
  }
  if (const Value* g = rv.Find("gripper")) {
    r.CheckKeys(*g, {"max_opening", "speed", "finger_length", "grasp_position_tolerance",
                     "grasp_angle_tolerance_deg"});
    r.Try([&] {
      GripperSpec& s = robot.gripper;
      s.max_opening = g->GetDouble("max_opening", s.max_opening);
      s.speed = g->GetDouble("speed", s.speed);
      s.finger_length = g->GetDouble("finger_length", s.finger_length);
      s.grasp_position_tolerance = g->GetDouble("grasp_position_tolerance", s.grasp_position_tolerance);
      s.grasp_angle_tolerance = Angle(*g, "grasp_angle_tolerance", s.grasp_angle_tolerance);
    });
  }
  r.Try([&] {
    const Value& rig = doc.At("rig");
    StereoRig sr = rig.IsString() ? LoadStereoRig(rig.AsString()) : StereoRigFromValue(rig);
    robot.head_left = sr.left().Clone();
    robot.head_right = sr.right().Clone();
    robot.T_right_left = sr.T_right_left();
  });
}

void ReadValve(const Value& v, Reader& r, ValveSpec& s) {
  r.CheckKeys(v, {"pose", "wheel_radius", "mark_size", "mark_color", "mark_border_color",
                  "mark_standoff", "handle_radius", "handle_length", "handle_offset", "green_size",
                  "green_color", "wheel_color", "body_color", "initial_angle_deg", "static_friction",
                  "viscous_friction", "contact_stiffness", "contact_damping", "grasp_stiffness",
                  "grasp_slip_distance", "mount"});
  r.Try([&] { s.T_world_valve = ReadPose(v.At("pose")); });
  r.Try([&] {
    s.wheel_radius = v.GetDouble("wheel_radius", s.wheel_radius);
    if (const Value* m = v.Find("mark_size")) {
      const auto x = m->AsDoubleList();
      if (x.size() != 2 || !(x[0] > 0 && x[1] > 0)) m->Fail("mark_size: [width, height] in mm, positive");
      s.mark_size = {x[0], x[1]};
    }
    if (const Value* m = v.Find("green_size")) {
      const auto x = m->AsDoubleList();
      if (x.size() != 2 || !(x[0] > 0 && x[1] > 0)) m->Fail("green_size: [length, width] in mm, positive");
      s.green_size = {x[0], x[1]};
    }
    s.mark_color = ColorOr(v, "mark_color", s.mark_color);
    s.mark_border_color = ColorOr(v, "mark_border_color", s.mark_border_color);
    s.green_color = ColorOr(v, "green_color", s.green_color);
    s.wheel_color = ColorOr(v, "wheel_color", s.wheel_color);
    s.body_color = ColorOr(v, "body_color", s.body_color);
    s.mark_standoff = v.GetDouble("mark_standoff", s.mark_standoff);
    s.handle_radius = v.GetDouble("handle_radius", s.handle_radius);
    s.handle_length = v.GetDouble("handle_length", s.handle_length);
    s.handle_offset = v.GetDouble("handle_offset", s.handle_offset);
    s.initial_angle = Angle(v, "initial_angle", s.initial_angle);
    s.static_friction = v.GetDouble("static_friction", s.static_friction);
    s.viscous_friction = v.GetDouble("viscous_friction", s.viscous_friction);
    s.contact_stiffness = v.GetDouble("contact_stiffness", s.contact_stiffness);
    s.contact_damping = v.GetDouble("contact_damping", s.contact_damping);
    s.grasp_stiffness = v.GetDouble("grasp_stiffness", s.grasp_stiffness);
    s.grasp_slip_distance = v.GetDouble("grasp_slip_distance", s.grasp_slip_distance);
    if (!(s.grasp_stiffness > 0 && s.contact_stiffness > 0))
      v.Fail("contact_stiffness and grasp_stiffness must be positive (N/mm)");
    s.mount = v.GetString("mount", s.mount);
    if (s.mount != "stand" && s.mount != "wall") v.At("mount").Fail("mount must be 'stand' or 'wall'");
    if (!(s.viscous_friction > 0)) v.At("viscous_friction").Fail("viscous_friction must be positive");
    if (s.handle_offset + s.handle_radius > s.wheel_radius)
      v.Fail("handles (handle_offset + handle_radius) must lie on the wheel (wheel_radius)");
    const double mark_half_diag = 0.5 * s.mark_size.norm() + 20;
    if (mark_half_diag > s.handle_offset - s.handle_radius)
      v.Fail("the red mark (with its 20 mm border) must fit between the handles");
  });
}

void ReadWorld(const Value& doc, Reader& r, WorldSpec& w) {
  const Value& wv = doc.At("world");
  r.CheckKeys(wv, {"valve", "distractors", "boards", "floor", "walls", "light", "room_half_size",
                   "wall_height"});
  w.floor = Material::Noise({0.55f, 0.5f, 0.42f}, 400, 0.35f);
  w.walls = Material::Noise({0.75f, 0.76f, 0.72f}, 900, 0.15f);
  r.Try([&] { ReadValve(wv.At("valve"), r, w.valve); });
  r.Try([&] {
    w.room_half_size = wv.GetDouble("room_half_size", w.room_half_size);
    w.wall_height = wv.GetDouble("wall_height", w.wall_height);
    if (const Value* f = wv.Find("floor")) {
      r.CheckKeys(*f, {"color", "color2", "texture", "texture_scale", "texture_amplitude"});
      w.floor = ReadMaterial(*f, w.floor);
    }
    if (const Value* f = wv.Find("walls")) {
      if (f->IsBool()) {
        w.has_walls = f->AsBool();
      } else {
        r.CheckKeys(*f, {"color", "color2", "texture", "texture_scale", "texture_amplitude"});
        w.walls = ReadMaterial(*f, w.walls);
      }
    }
    if (const Value* l = wv.Find("light")) {
      r.CheckKeys(*l, {"direction", "ambient", "diffuse"});
      if (const Value* d = l->Find("direction")) w.light.direction_to_light_in_world = Vec3(*d);
      w.light.ambient = l->GetDouble("ambient", w.light.ambient);
      w.light.diffuse = l->GetDouble("diffuse", w.light.diffuse);
    }
  });
  if (const Value* ds = wv.Find("distractors")) {
    for (size_t i = 0; i < ds->size(); ++i) {
      const Value& d = (*ds)[i];
      r.CheckKeys(d, {"name", "shape", "pose", "size", "color", "color2", "texture", "texture_scale",
                      "texture_amplitude"});
      r.Try([&] {
        BoxSpec b;
        b.name = d.GetString("name", "distractor_" + std::to_string(i));
        b.shape = d.GetString("shape", "box");
        if (b.shape != "box" && b.shape != "cylinder" && b.shape != "sphere")
          d.At("shape").Fail("shape must be box, cylinder or sphere");
        b.T_world = ReadPose(d.At("pose"));
        b.size = Vec3(d.At("size"));
        b.material = ReadMaterial(d, Material::Solid({0.6f, 0.6f, 0.6f}));
        w.distractors.push_back(b);
      });
    }
  }
  if (const Value* bs = wv.Find("boards")) {
    for (size_t i = 0; i < bs->size(); ++i) {
      const Value& d = (*bs)[i];
      r.CheckKeys(d, {"name", "pose", "rows", "cols", "square", "margin"});
      r.Try([&] {
        BoardSpec b;
        b.name = d.GetString("name", "board_" + std::to_string(i));
        b.T_world_board = ReadPose(d.At("pose"));
        b.rows = static_cast<int>(d.GetInt("rows", b.rows));
        b.cols = static_cast<int>(d.GetInt("cols", b.cols));
        b.square = d.GetDouble("square", b.square);
        b.margin = d.GetDouble("margin", b.margin);
        if (b.rows < 2 || b.cols < 2 || !(b.square > 0)) d.Fail("a board needs rows, cols >= 2 and square > 0");
        w.boards.push_back(b);
      });
    }
  }
}

void ReadSim(const Value& doc, Reader& r, SimSpec& s) {
  r.Try([&] {
    if (const Value* seed = doc.Find("seed")) s.seed = static_cast<uint64_t>(seed->AsInt());
  });
  const Value* sv = doc.Find("sim");
  if (!sv) return;
  r.CheckKeys(*sv, {"control_rate_hz", "head_camera_rate_hz", "wrist_camera_rate_hz", "physics_substeps",
                    "joint_noise_deg", "force_noise", "render", "cameras"});
  r.Try([&] {
    s.control_rate_hz = sv->GetDouble("control_rate_hz", s.control_rate_hz);
    s.head_camera_rate_hz = sv->GetDouble("head_camera_rate_hz", s.head_camera_rate_hz);
    s.wrist_camera_rate_hz = sv->GetDouble("wrist_camera_rate_hz", s.wrist_camera_rate_hz);
    s.physics_substeps = static_cast<int>(sv->GetInt("physics_substeps", s.physics_substeps));
    s.joint_noise = Angle(*sv, "joint_noise", s.joint_noise);
    s.force_noise = sv->GetDouble("force_noise", s.force_noise);
    if (!(s.control_rate_hz > 0 && s.head_camera_rate_hz > 0 && s.wrist_camera_rate_hz > 0))
      sv->Fail("rates must be positive (Hz)");
    if (s.physics_substeps < 1) sv->At("physics_substeps").Fail("physics_substeps must be >= 1");
    if (const Value* c = sv->Find("cameras")) {
      s.cameras = c->AsStringList();
      for (const auto& name : s.cameras)
        if (name != "head_left" && name != "head_right" && name != "wrist_left" && name != "wrist_right")
          c->Fail("unknown camera '" + name + "' (valid: head_left, head_right, wrist_left, wrist_right)");
    }
  });
  if (const Value* rv = sv->Find("render")) {
    r.CheckKeys(*rv, {"antialias_samples", "noise_sigma", "exposure", "motion_blur_steps"});
    r.Try([&] {
      s.render.antialias_samples = static_cast<int>(rv->GetInt("antialias_samples", s.render.antialias_samples));
      const int a = s.render.antialias_samples;
      if (a != 1 && a != 4 && a != 8 && a != 16) rv->At("antialias_samples").Fail("antialias_samples must be 1, 4, 8 or 16");
      s.render.noise_sigma = rv->GetDouble("noise_sigma", s.render.noise_sigma);
      s.render.exposure = rv->GetDouble("exposure", s.render.exposure);
      s.render.motion_blur_steps = static_cast<int>(rv->GetInt("motion_blur_steps", s.render.motion_blur_steps));
      if (s.render.noise_sigma < 0) rv->At("noise_sigma").Fail("noise_sigma must be >= 0");
      if (!(s.render.exposure > 0)) rv->At("exposure").Fail("exposure must be positive");
    });
  }
}

}  // namespace

SimScenario ParseSimScenario(const Value& doc) {
  SimScenario s;
  s.source = doc.where().file;
  Reader r;
  if (!doc.IsMap()) doc.Fail("a scenario is a map (see docs/formats.md, \"Scenario file\")");
  r.Try([&] { ReadRobot(doc, r, s.robot); });
  r.Try([&] { ReadWorld(doc, r, s.world); });
  r.Try([&] { ReadSim(doc, r, s.sim); });
  r.ThrowIfAny();
  return s;
}

}  // namespace vgrasp::sim
