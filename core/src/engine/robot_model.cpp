#include "vgrasp/engine/robot_model.h"

#include "vgrasp/camera/rig_file.h"
#include "vgrasp/io/resources.h"
#include "vgrasp/io/yaml.h"
#include "vgrasp/math/rotation.h"

namespace vgrasp {
namespace {

// Follows a dotted path ("believed.neck") through maps; nullptr when absent.
const Value* FindPath(const Value& root, const std::string& path) {
  const Value* v = &root;
  size_t start = 0;
  while (start <= path.size()) {
    size_t end = path.find('.', start);
    if (end == std::string::npos) end = path.size();
    if (!v->IsMap()) return nullptr;
    v = v->Find(path.substr(start, end - start));
    if (!v) return nullptr;
    start = end + 1;
  }
  return v;
}

// The believed value wins over the nominal robot description.
const Value* FindBelieved(const Value& scenario, const std::vector<std::string>& paths) {
  for (const auto& p : paths)
    if (const Value* v = FindPath(scenario, p)) return v;
  return nullptr;
}

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : " or ") + x;
  return s;
}

}  // namespace

const CameraModel* RobotModel::camera(const std::string& name) const {
  auto it = cameras.find(name);
  return it == cameras.end() ? nullptr : it->second.get();
}

RobotModel RobotModel::FromScenario(const Value& scenario) {
  RobotModel m;
  ProblemList problems;
  auto attempt = [&](auto&& fn) {
    try {
      fn();
    } catch (const Error& e) {
      for (const auto& p : e.problems()) problems.Add(p.message, p.where);
    }
  };
  auto need = [&](const std::vector<std::string>& paths) -> const Value* {
    const Value* v = FindBelieved(scenario, paths);
    if (!v) {
      ErrorContext where = scenario.where();
      where.key = paths.front();
      problems.Add("missing (looked for " + Join(paths) + ")", where);
    }
    return v;
  };

  if (const Value* neck = need({"believed.neck", "robot.neck"})) attempt([&] { m.neck = DhChain::FromValue(*neck); });
  if (m.neck.dof() != 0 && m.neck.dof() != 2) problems.Add("the neck must have 2 joints (yaw, pitch)");
  if (const Value* c = FindBelieved(scenario, {"believed.head_carrier", "robot.head_carrier"}))
    attempt([&] { m.head_carrier = DhChain::FromValue(*c); });
  for (int i = 0; i < 2; ++i) {
    const std::string arm = kArmNames[i];
    if (const Value* a = need({"believed.arms." + arm, "robot.arms." + arm}))
      attempt([&] { m.arms[i] = DhChain::FromValue(*a); });
    if (const Value* w = FindBelieved(scenario, {"believed.wrist_cameras." + arm + ".T_hand_cam",
                                                 "robot.wrist_cameras." + arm + ".T_hand_cam"}))
      attempt([&] { m.T_hand_wrist[i] = ReadTransform(*w); });
    if (const Value* wc = FindBelieved(scenario, {"believed.wrist_cameras." + arm, "robot.wrist_cameras." + arm})) {
      attempt([&] {
        int w = 0, h = 0;
        ReadImageSize(wc->At("image_size"), &w, &h);
        m.cameras["wrist_" + arm] = CameraModelFromValue(wc->At("camera"), w, h);
      });
    }
  }
  if (const Value* he = need({"believed.T_head_cam", "robot.T_head_cam"}))
    attempt([&] { m.T_head_cam = ReadTransform(*he); });
  if (const Value* rig = need({"believed.rig", "rig"})) {
    attempt([&] {
      StereoRig r = rig->IsString() ? LoadStereoRig(rig->AsString()) : StereoRigFromValue(*rig);
      m.T_right_left = r.T_right_left();
      m.cameras["head_left"] = std::shared_ptr<CameraModel>(r.left().Clone());
      m.cameras["head_right"] = std::shared_ptr<CameraModel>(r.right().Clone());
    });
  }
  problems.ThrowIfAny(ExitCode::kConfig);
  return m;
}

Transform RobotModel::T_base_head(const Eigen::Vector2d& neck_q, const Eigen::VectorXd& carrier_q) const {
  if (head_carrier.dof() == 0) return neck.Forward(neck_q);
  if (carrier_q.size() != head_carrier.dof())
    throw Error(ExitCode::kInternal, "head carrier: " + std::to_string(carrier_q.size()) + " joint angles for " +
                                         std::to_string(head_carrier.dof()) + " joints");
  return head_carrier.Forward(carrier_q) * neck.Forward(neck_q);
}

Matrix6d RobotModel::HeadPoseCovariance(const Eigen::Vector2d& neck_q, const Eigen::VectorXd& carrier_q,
                                        double sigma_q_rad) const {
  const Transform T0 = T_base_head(neck_q, carrier_q);
  Matrix6d C = Matrix6d::Zero();
  const int joints = 2 + static_cast<int>(carrier_q.size());
  const double h = 1e-6;  // rad
  for (int j = 0; j < joints; ++j) {
    Eigen::Vector2d qn = neck_q;
    Eigen::VectorXd qc = carrier_q;
    if (j < 2) qn[j] += h;
    else qc[j - 2] += h;
    const Transform T = T_base_head(qn, qc);
    Twist g;
    g << AxisAngleFromRotation(T0.rotation().transpose() * T.rotation()) / h, (T.translation() - T0.translation()) / h;
    C += sigma_q_rad * sigma_q_rad * g * g.transpose();
  }
  return C;
}

}  // namespace vgrasp
