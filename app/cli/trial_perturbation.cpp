// See trial_perturbation.h.
#include "trial_perturbation.h"

#include "vgrasp/io/pose_value.h"

#include <random>

#include "vgrasp/io/yaml.h"
#include "vgrasp/math/rotation.h"

namespace vgrasp::cli {

const Value* FindPath(const Value& node, const std::vector<std::string>& path) {
  const Value* v = &node;
  for (const auto& k : path) {
    if (!v->IsMap() || !(v = v->Find(k))) return nullptr;
  }
  return v;
}

namespace {

void SetPath(Value& node, const std::vector<std::string>& path, size_t i, const Value& v) {
  if (i + 1 == path.size()) {
    node.Set(path[i], v);
    return;
  }
  Value child = node.Has(path[i]) && node.At(path[i]).IsMap() ? node.At(path[i]) : Value::Map();
  SetPath(child, path, i + 1, v);
  node.Set(path[i], child);
}

Value Numbers(const std::vector<double>& v) {
  Value l = Value::List();
  for (double x : v) l.Append(Value(x));
  return l;
}

// A random unit vector.
Eigen::Vector3d RandomAxis(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0, 1);
  Eigen::Vector3d a(n(rng), n(rng), n(rng));
  return a.norm() > 1e-9 ? Eigen::Vector3d(a.normalized()) : Eigen::Vector3d::UnitX();
}

}  // namespace

Value PerturbScenario(const Value& base, const TrialPerturbation& o, uint64_t trial_seed, Value* what) {
  std::mt19937_64 rng(trial_seed * 7919 + 17);
  std::uniform_real_distribution<double> u(-1, 1);
  Value s = base;
  *what = Value::Map();
  // Valve pose.
  if (const Value* pose = FindPath(s, {"world", "valve", "pose"}); pose && pose->IsMap() && pose->Has("p_mm")) {
    // The strict pose reader first: a short or empty list is a named error, not
    // an index past the end (issue 14).
    ReadPose(*pose);
    std::vector<double> p_mm = pose->At("p_mm").AsDoubleList();
    std::vector<double> rpy = pose->Has("rpy_deg") ? pose->At("rpy_deg").AsDoubleList() : std::vector<double>{0, 0, 0};
    p_mm[0] += o.valve_xy_mm * u(rng);
    p_mm[1] += o.valve_xy_mm * u(rng);
    rpy[2] += o.valve_yaw_deg * u(rng);
    Value p = *pose;
    p.Set("p_mm", Numbers(p_mm));
    p.Set("rpy_deg", Numbers(rpy));
    SetPath(s, {"world", "valve", "pose"}, 0, p);
    what->Set("valve_p_mm", Numbers(p_mm));
    what->Set("valve_rpy_deg", Numbers(rpy));
  }
  // Robot start pose.
  {
    Value ip = Value::Map();
    if (const Value* p = FindPath(s, {"robot", "base", "initial_pose"})) ip = *p;
    const double x = ip.GetDouble("x", 0) + o.start_xy_mm * u(rng);
    const double y = ip.GetDouble("y", 0) + o.start_xy_mm * u(rng);
    const double yaw = ip.GetDouble("yaw_deg", 0) + o.start_yaw_deg * u(rng);
    Value np = Value::Map();
    np.Set("x", x);
    np.Set("y", y);
    np.Set("yaw_deg", yaw);
    SetPath(s, {"robot", "base", "initial_pose"}, 0, np);
    what->Set("start", Numbers({x, y, yaw}));
  }
  // Image noise.
  const double sigma = o.noise_min + (o.noise_max - o.noise_min) * 0.5 * (u(rng) + 1);
  SetPath(s, {"sim", "render", "noise_sigma"}, 0, Value(sigma));
  what->Set("noise_sigma", sigma);
  // Head-eye error: the believed T_head_cam is the scenario's believed one moved
  // by a fixed magnitude in a random direction.
  if (o.head_eye_error_deg > 0 || o.head_eye_error_mm > 0) {
    const Value* he = FindPath(s, {"believed", "T_head_cam"});
    if (!he) he = FindPath(s, {"robot", "T_head_cam"});
    if (he) {
      const Transform T = ReadTransform(*he);
      const Transform D = MakeTransform(RotationFromAxisAngle(RadFromDeg(o.head_eye_error_deg) * RandomAxis(rng)),
                                        o.head_eye_error_mm * RandomAxis(rng));
      SetPath(s, {"believed", "T_head_cam"}, 0, TransformToValue(T * D));
    }
  }
  // Kinematic calibration error: believed joint offsets ~ N(0, σ).
  if (o.joint_offset_error_deg > 0) {
    std::normal_distribution<double> n(0, o.joint_offset_error_deg);
    for (const char* arm : {"left", "right"}) {
      const Value* chain = FindPath(s, {"believed", "arms", arm});
      if (!chain) chain = FindPath(s, {"robot", "arms", arm});
      if (!chain) continue;
      Value c = *chain;
      Value links = Value::List();
      for (const auto& l : chain->At("links").items()) {
        Value m = l;
        const bool deg = !m.Has("offset");
        const double off = deg ? m.GetDouble("offset_deg", 0) : m.At("offset").AsDouble();
        if (deg) m.Set("offset_deg", off + n(rng));
        else m.Set("offset", off + RadFromDeg(n(rng)));
        links.Append(m);
      }
      c.Set("links", links);
      SetPath(s, {"believed", "arms", arm}, 0, c);
    }
  }
  return s;
}

}  // namespace vgrasp::cli
