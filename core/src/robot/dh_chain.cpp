// Standard Denavit–Hartenberg chains: forward kinematics, geometric Jacobian,
// damped-least-squares IK with joint limits. See docs/algorithms.md "Kinematics".
#include "vgrasp/robot/dh_chain.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <random>
#include <set>

#include "vgrasp/error.h"
#include "vgrasp/io/yaml.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/robot/robot_description.h"

namespace vgrasp {
namespace {

// Reads `key` (radians) or `key_deg` (degrees); both given is an error.
double ReadAngle(const Value& link, const std::string& key, double fallback, ProblemList& problems) {
  const Value* rad = link.Find(key);
  const Value* deg = link.Find(key + "_deg");
  if (rad && deg) {
    problems.Add("give either '" + key + "' (rad) or '" + key + "_deg', not both", deg->where());
    return fallback;
  }
  try {
    if (rad) return rad->AsDouble();
    if (deg) return RadFromDeg(deg->AsDouble());
  } catch (const Error& e) {
    for (const auto& p : e.problems()) problems.Add(p.message, p.where);
  }
  return fallback;
}

// Pose error as a 6-vector [Δp (mm); Δω (rad)] in the root frame, goal minus current.
Eigen::Matrix<double, 6, 1> PoseError(const Transform& T_goal, const Transform& T) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = T_goal.translation() - T.translation();
  e.tail<3>() = AxisAngleFromRotation(T_goal.linear() * T.linear().transpose());
  return e;
}

}  // namespace

DhChain::DhChain(std::vector<DhLink> links, Transform T_mount, Transform T_flange_tool)
    : links_(std::move(links)), T_mount_(T_mount), T_flange_tool_(T_flange_tool) {}

DhChain DhChain::FromValue(const Value& v) {
  if (!v.IsMap()) v.Fail("expected a kinematic chain map {mount, tool, links: [...]}");
  ProblemList problems;
  static const std::set<std::string> kTop = {"mount", "tool", "links"};
  for (const auto& k : v.Keys())
    if (!kTop.count(k))
      problems.Add("unknown key '" + k + "' (valid: mount, tool, links)", v.At(k).where());
  Transform T_mount = Transform::Identity(), T_tool = Transform::Identity();
  try {
    if (const Value* m = v.Find("mount")) T_mount = ReadTransform(*m);
  } catch (const Error& e) {
    for (const auto& p : e.problems()) problems.Add(p.message, p.where);
  }
  try {
    if (const Value* t = v.Find("tool")) T_tool = ReadTransform(*t);
  } catch (const Error& e) {
    for (const auto& p : e.problems()) problems.Add(p.message, p.where);
  }
  std::vector<DhLink> links;
  const Value* lv = v.Find("links");
  if (!lv || !lv->IsList() || lv->size() == 0) {
    problems.Add("'links' must be a non-empty list of D-H links {a, alpha, d, offset, q_min, q_max, q_dot_max}",
                 lv ? lv->where() : v.where());
  } else {
    static const std::set<std::string> kLink = {
        "a", "d", "alpha", "alpha_deg", "offset", "offset_deg", "q_min", "q_min_deg",
        "q_max", "q_max_deg", "q_dot_max", "q_dot_max_deg", "name"};
    for (size_t i = 0; i < lv->size(); ++i) {
      const Value& l = (*lv)[i];
      if (!l.IsMap()) {
        problems.Add("a D-H link must be a map", l.where());
        continue;
      }
      for (const auto& k : l.Keys())
        if (!kLink.count(k))
          problems.Add("unknown D-H key '" + k +
                           "' (valid: a, d (mm), alpha, offset, q_min, q_max (rad, or *_deg), q_dot_max)",
                       l.At(k).where());
      DhLink link;
      try {
        link.a = l.GetDouble("a", 0);
        link.d = l.GetDouble("d", 0);
      } catch (const Error& e) {
        for (const auto& p : e.problems()) problems.Add(p.message, p.where);
      }
      link.alpha = ReadAngle(l, "alpha", 0, problems);
      link.offset = ReadAngle(l, "offset", 0, problems);
      link.q_min = ReadAngle(l, "q_min", -M_PI, problems);
      link.q_max = ReadAngle(l, "q_max", M_PI, problems);
      link.q_dot_max = ReadAngle(l, "q_dot_max", 1.0, problems);
      if (!(link.q_min < link.q_max))
        problems.Add("joint limits need q_min < q_max", l.where());
      if (!(link.q_dot_max > 0)) problems.Add("q_dot_max must be positive", l.where());
      links.push_back(link);
    }
  }
  problems.ThrowIfAny(ExitCode::kConfig);
  return DhChain(std::move(links), T_mount, T_tool);
}

Value DhChain::ToValue() const {
  Value v = Value::Map();
  v.Set("mount", TransformToValue(T_mount_));
  v.Set("tool", TransformToValue(T_flange_tool_));
  Value list = Value::List();
  for (const auto& l : links_) {
    Value m = Value::Map();
    m.Set("a", l.a);
    m.Set("alpha", l.alpha);
    m.Set("d", l.d);
    m.Set("offset", l.offset);
    m.Set("q_min", l.q_min);
    m.Set("q_max", l.q_max);
    m.Set("q_dot_max", l.q_dot_max);
    list.Append(m);
  }
  v.Set("links", list);
  return v;
}

Transform DhChain::LinkTransform(const DhLink& l, double q) {
  // Rot(z, θ) · Trans(z, d) · Trans(x, a) · Rot(x, α), written out.
  const double th = q + l.offset;
  const double ct = std::cos(th), st = std::sin(th);
  const double ca = std::cos(l.alpha), sa = std::sin(l.alpha);
  Eigen::Matrix3d R;
  R << ct, -st * ca, st * sa,
       st, ct * ca, -ct * sa,
       0, sa, ca;
  return MakeTransform(R, {l.a * ct, l.a * st, l.d});
}

std::vector<Transform> DhChain::LinkFrames(const Eigen::VectorXd& q) const {
  VGRASP_CHECK(q.size() == dof());
  std::vector<Transform> frames;
  frames.reserve(links_.size() + 1);
  frames.push_back(T_mount_);
  for (int i = 0; i < dof(); ++i) frames.push_back(frames.back() * LinkTransform(links_[i], q[i]));
  return frames;
}

Transform DhChain::Forward(const Eigen::VectorXd& q) const {
  VGRASP_CHECK(q.size() == dof());
  Transform T = T_mount_;
  for (int i = 0; i < dof(); ++i) T = T * LinkTransform(links_[i], q[i]);
  return T * T_flange_tool_;
}

Eigen::MatrixXd DhChain::Jacobian(const Eigen::VectorXd& q) const {
  const std::vector<Transform> frames = LinkFrames(q);
  const Eigen::Vector3d p_tool = (frames.back() * T_flange_tool_).translation();
  Eigen::MatrixXd J(6, dof());
  for (int i = 0; i < dof(); ++i) {
    // Joint i turns about z of frame i-1 (index i in `frames`, which starts at the mount).
    const Eigen::Vector3d z = frames[i].linear().col(2);
    const Eigen::Vector3d o = frames[i].translation();
    J.block<3, 1>(0, i) = z.cross(p_tool - o);
    J.block<3, 1>(3, i) = z;
  }
  return J;
}

Eigen::VectorXd DhChain::ClampToLimits(const Eigen::VectorXd& q) const {
  VGRASP_CHECK(q.size() == dof());
  Eigen::VectorXd out = q;
  for (int i = 0; i < dof(); ++i) out[i] = std::clamp(q[i], links_[i].q_min, links_[i].q_max);
  return out;
}

bool DhChain::WithinLimits(const Eigen::VectorXd& q, double tol) const {
  if (q.size() != dof()) return false;
  for (int i = 0; i < dof(); ++i)
    if (q[i] < links_[i].q_min - tol || q[i] > links_[i].q_max + tol) return false;
  return true;
}

Eigen::VectorXd DhChain::ResolveTwist(const Eigen::VectorXd& q, const Twist& twist,
                                      double damping) const {
  // q̇ = Jᵀ (J Jᵀ + λ² I)⁻¹ ξ. λ is scaled by the chain's reach so the same
  // number damps an arm in mm sensibly.
  const Eigen::MatrixXd J = Jacobian(q);
  const double lambda = damping * 100.0;
  const Eigen::Matrix<double, 6, 6> A =
      J * J.transpose() + lambda * lambda * Eigen::Matrix<double, 6, 6>::Identity();
  return J.transpose() * A.ldlt().solve(twist);
}

IkResult DhChain::SolveIk(const Transform& T_goal, const Eigen::VectorXd& q_start,
                          const IkOptions& opt) const {
  VGRASP_CHECK(q_start.size() == dof());
  const int n = dof();
  const double w_rot = opt.rotation_weight_mm;
  Eigen::Matrix<double, 6, 1> W;
  W << 1, 1, 1, w_rot, w_rot, w_rot;

  auto cost_of = [&](const Eigen::VectorXd& q, Eigen::Matrix<double, 6, 1>* e_out) {
    const Eigen::Matrix<double, 6, 1> e = PoseError(T_goal, Forward(q));
    if (e_out) *e_out = e;
    return W.cwiseProduct(e).squaredNorm();
  };
  auto converged = [&](const Eigen::Matrix<double, 6, 1>& e) {
    return e.head<3>().norm() <= opt.position_tolerance_mm &&
           e.tail<3>().norm() <= opt.rotation_tolerance_rad;
  };

  IkResult best;
  best.q = ClampToLimits(q_start);
  double best_cost = std::numeric_limits<double>::infinity();
  int total_iterations = 0;
  std::mt19937_64 rng(opt.seed);

  for (int attempt = 0; attempt <= opt.restarts; ++attempt) {
    Eigen::VectorXd q(n);
    if (attempt == 0) {
      q = ClampToLimits(q_start);
    } else {
      for (int i = 0; i < n; ++i) {
        std::uniform_real_distribution<double> u(links_[i].q_min, links_[i].q_max);
        q[i] = u(rng);
      }
    }
    Eigen::Matrix<double, 6, 1> e;
    double cost = cost_of(q, &e);
    // Levenberg–Marquardt style damping: λ shrinks on success, grows on failure.
    double lambda = opt.damping * 100.0;
    for (int it = 0; it < opt.max_iterations && !converged(e); ++it) {
      ++total_iterations;
      Eigen::MatrixXd J = W.asDiagonal() * Jacobian(q);
      // Joints at a limit that the unconstrained step would push further are frozen
      // for this step (their column removed), so the others take up the motion.
      for (int pass = 0; pass < 2; ++pass) {
        const Eigen::Matrix<double, 6, 6> A =
            J * J.transpose() + lambda * lambda * Eigen::Matrix<double, 6, 6>::Identity();
        const Eigen::VectorXd dq = J.transpose() * A.ldlt().solve(W.cwiseProduct(e));
        bool froze = false;
        for (int i = 0; i < n; ++i) {
          const bool at_min = q[i] <= links_[i].q_min + 1e-12 && dq[i] < 0;
          const bool at_max = q[i] >= links_[i].q_max - 1e-12 && dq[i] > 0;
          if ((at_min || at_max) && J.col(i).squaredNorm() > 0) {
            J.col(i).setZero();
            froze = true;
          }
        }
        if (froze && pass == 0) continue;
        // Limit the step so the linearisation stays valid.
        double scale = 1.0;
        const double max_step = dq.cwiseAbs().maxCoeff();
        if (max_step > 0.5) scale = 0.5 / max_step;
        const Eigen::VectorXd q_new = ClampToLimits(q + scale * dq);
        Eigen::Matrix<double, 6, 1> e_new;
        const double cost_new = cost_of(q_new, &e_new);
        if (cost_new < cost) {
          q = q_new;
          e = e_new;
          cost = cost_new;
          lambda = std::max(lambda * 0.3, 1e-6);
        } else {
          lambda = std::min(lambda * 4.0, 1e6);
        }
        break;
      }
      if (lambda >= 1e6) break;  // stalled: no descent direction left
    }
    if (cost < best_cost) {
      best_cost = cost;
      best.q = q;
      best.position_error_mm = e.head<3>().norm();
      best.rotation_error_rad = e.tail<3>().norm();
    }
    if (converged(e)) {
      best.reachable = true;
      break;
    }
  }
  best.iterations = total_iterations;
  char buf[200];
  if (best.reachable) {
    std::snprintf(buf, sizeof buf, "reached: %.4f mm, %.5f deg", best.position_error_mm,
                  DegFromRad(best.rotation_error_rad));
  } else {
    std::snprintf(buf, sizeof buf,
                  "unreachable within joint limits: best residual %.2f mm, %.3f deg after %d "
                  "iterations",
                  best.position_error_mm, DegFromRad(best.rotation_error_rad), total_iterations);
  }
  best.message = buf;
  return best;
}

RobotDescription DescriptionFromDhChain(const DhChain& chain, const std::string& prefix,
                                        const std::string& root_link) {
  RobotDescription robot;
  robot.name = prefix + "dh_chain";
  auto add_link = [&](const std::string& name) { robot.links.push_back(LinkDescription{name, {}, {}, {}}); };
  auto add_joint = [&](const std::string& name, JointType type, const std::string& parent,
                       const std::string& child, const Transform& origin) {
    JointDescription j;
    j.name = name;
    j.type = type;
    j.parent_link = parent;
    j.child_link = child;
    j.T_parent_joint = origin;
    j.axis = Eigen::Vector3d::UnitZ();
    robot.joints.push_back(j);
    return &robot.joints.back();
  };
  add_link(root_link);
  add_link(prefix + "0");
  add_joint(prefix + "mount", JointType::kFixed, root_link, prefix + "0", chain.T_mount());
  for (int i = 1; i <= chain.dof(); ++i) {
    // T_{i-1}_i = Rot(z, q + offset) · A_i with A_i = Trans(z, d) · Trans(x, a) · Rot(x, α):
    // the joint turns the rotor link about z after a fixed Rot(z, offset); A_i is
    // the fixed joint from the rotor to the D-H frame i.
    const DhLink& l = chain.links()[i - 1];
    const std::string frame = prefix + std::to_string(i), rotor = frame + "_rotor";
    add_link(rotor);
    add_link(frame);
    JointDescription* joint = add_joint(prefix + "joint" + std::to_string(i), JointType::kRevolute,
                                        prefix + std::to_string(i - 1), rotor,
                                        MakeTransform(RotZ(l.offset), Eigen::Vector3d::Zero()));
    joint->limits.lower = l.q_min;
    joint->limits.upper = l.q_max;
    joint->limits.velocity = l.q_dot_max;
    DhLink fixed_part = l;
    fixed_part.offset = 0;
    add_joint(prefix + "link" + std::to_string(i), JointType::kFixed, rotor, frame,
              DhChain::LinkTransform(fixed_part, 0));
  }
  add_link(prefix + "tool");
  add_joint(prefix + "tool", JointType::kFixed, prefix + std::to_string(chain.dof()), prefix + "tool",
            chain.T_flange_tool());
  robot.Validate();
  return robot;
}

}  // namespace vgrasp
