// Serial-chain kinematics over a RobotDescription. See serial_chain.h; the IK is
// the D-H chains' (docs/algorithms.md "Kinematics"), generalised to any number of
// joints, to position-only targets and to a null-space posture for redundant arms.
#include "vgrasp/robot/serial_chain.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <random>

#include "vgrasp/math/rotation.h"

namespace vgrasp {
namespace {

Transform MotionOf(const SerialChain::Step& s, double q) {
  const double c = s.multiplier * q + s.offset;
  Transform M = Transform::Identity();
  if (s.type == JointType::kPrismatic)
    M.translation() = c * s.axis;
  else
    M.linear() = Eigen::AngleAxisd(c, s.axis).toRotationMatrix();
  return M;
}

// Bounds on q that keep a joint with coordinate m·q + o within [lo, hi].
void Tighten(double m, double o, double lo, double hi, double& q_lo, double& q_hi) {
  if (m == 0) return;
  double a = (lo - o) / m, b = (hi - o) / m;
  if (m < 0) std::swap(a, b);
  q_lo = std::max(q_lo, a);
  q_hi = std::min(q_hi, b);
}

// A sampling range for restarts: the limits, or one turn when unlimited.
double SampleLow(double lo) { return std::isfinite(lo) ? lo : -M_PI; }
double SampleHigh(double hi) { return std::isfinite(hi) ? hi : M_PI; }

}  // namespace

SerialChain SerialChain::FromDescription(const RobotDescription& robot, const std::string& root,
                                         const std::string& tip, Transform T_tip_tool) {
  for (const std::string& l : {root, tip})
    if (!robot.FindLink(l))
      throw Error(ExitCode::kBadInput, "no link '" + l + "' in robot '" + robot.name + "'", {.file = robot.source.file});
  const auto path = robot.PathDown(root, tip);
  if (!path)
    throw Error(ExitCode::kBadInput,
                "link '" + root + "' is not an ancestor of link '" + tip + "': a chain runs from a link down to one of its descendants",
                robot.Where("link", tip));
  SerialChain chain;
  chain.root_ = root;
  chain.tip_ = tip;
  std::map<std::string, int> variable_of;
  std::vector<double> lo, hi, vel;
  Transform pending = Transform::Identity();  // fixed joints since the last moving one
  for (const JointDescription* j : *path) {
    pending = pending * j->T_parent_joint;
    if (j->type == JointType::kFixed) continue;
    if (!IsOneDof(j->type))
      throw Error(ExitCode::kBadInput,
                  std::string("a ") + JointTypeName(j->type) + " joint is on the chain from '" + root + "' to '" + tip +
                      "': serial chains have 1-DOF joints only",
                  robot.Where("joint", j->name));
    const Mimic m = robot.ResolveMimic(*j);
    const JointDescription& master = *robot.FindJoint(m.master_joint);
    auto [it, fresh] = variable_of.emplace(master.name, static_cast<int>(variable_of.size()));
    if (fresh) {
      chain.variables_.push_back(master.name);
      lo.push_back(master.limits.lower);
      hi.push_back(master.limits.upper);
      vel.push_back(master.limits.velocity);
    }
    const int v = it->second;
    if (j->mimic) {
      Tighten(m.multiplier, m.offset, j->limits.lower, j->limits.upper, lo[v], hi[v]);
      if (m.multiplier != 0) vel[v] = std::min(vel[v], j->limits.velocity / std::abs(m.multiplier));
    }
    chain.steps_.push_back({j->name, j->type, pending, j->axis, v, m.multiplier, m.offset});
    pending = Transform::Identity();
  }
  chain.T_last_tool_ = pending * T_tip_tool;
  const int n = chain.dof();
  chain.lower_ = Eigen::Map<Eigen::VectorXd>(lo.data(), n);
  chain.upper_ = Eigen::Map<Eigen::VectorXd>(hi.data(), n);
  chain.velocity_ = Eigen::Map<Eigen::VectorXd>(vel.data(), n);
  return chain;
}

SerialChain SerialChain::FromDhChain(const DhChain& dh) {
  const RobotDescription robot = DescriptionFromDhChain(dh);
  return FromDescription(robot, robot.root_link(), "tool");
}

Eigen::VectorXd SerialChain::Gather(const std::map<std::string, double>& q_by_name) const {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(dof());
  for (int i = 0; i < dof(); ++i)
    if (auto it = q_by_name.find(variables_[i]); it != q_by_name.end()) q[i] = it->second;
  return q;
}

std::vector<Transform> SerialChain::JointFrames(const Eigen::VectorXd& q) const {
  VGRASP_CHECK(q.size() == dof());
  std::vector<Transform> frames;
  frames.reserve(steps_.size());
  Transform T = Transform::Identity();
  for (const Step& s : steps_) {
    T = T * s.T_prev_joint;
    frames.push_back(T);
    T = T * MotionOf(s, q[s.variable]);
  }
  return frames;
}

Transform SerialChain::Forward(const Eigen::VectorXd& q) const {
  VGRASP_CHECK(q.size() == dof());
  Transform T = Transform::Identity();
  for (const Step& s : steps_) T = T * s.T_prev_joint * MotionOf(s, q[s.variable]);
  return T * T_last_tool_;
}

Eigen::MatrixXd SerialChain::Jacobian(const Eigen::VectorXd& q) const {
  const std::vector<Transform> frames = JointFrames(q);
  const Eigen::Vector3d p_tool = Forward(q).translation();
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(6, dof());
  for (size_t i = 0; i < steps_.size(); ++i) {
    const Step& s = steps_[i];
    // The joint frame does not move with its own coordinate, so its axis in the
    // root frame is the same before and after the motion.
    const Eigen::Vector3d axis = frames[i].linear() * s.axis;
    if (s.type == JointType::kPrismatic) {
      J.block<3, 1>(0, s.variable) += s.multiplier * axis;
    } else {
      J.block<3, 1>(0, s.variable) += s.multiplier * axis.cross(p_tool - frames[i].translation());
      J.block<3, 1>(3, s.variable) += s.multiplier * axis;
    }
  }
  return J;
}

Eigen::VectorXd SerialChain::ClampToLimits(const Eigen::VectorXd& q) const {
  VGRASP_CHECK(q.size() == dof());
  return q.cwiseMax(lower_).cwiseMin(upper_);
}

bool SerialChain::WithinLimits(const Eigen::VectorXd& q, double tol) const {
  if (q.size() != dof()) return false;
  for (int i = 0; i < dof(); ++i)
    if (q[i] < lower_[i] - tol || q[i] > upper_[i] + tol) return false;
  return true;
}

Eigen::VectorXd SerialChain::ResolveTwist(const Eigen::VectorXd& q, const Twist& twist,
                                          const TwistResolutionOptions& o) const {
  const int n = dof();
  Eigen::MatrixXd J = Jacobian(q);
  Twist xi = twist;
  J.bottomRows(3) *= o.rotation_weight_mm;
  xi.tail<3>() *= o.rotation_weight_mm;
  // A joint at (or within near_limit of) a limit and asked to go further is
  // taken out and the rest re-solved, so the others make up for it.
  std::vector<bool> active(n, true);
  Eigen::VectorXd q_dot = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd Ja;
  for (int iter = 0; iter <= n; ++iter) {
    Ja = J;
    for (int j = 0; j < n; ++j)
      if (!active[j]) Ja.col(j).setZero();
    const Matrix6d A = Ja * Ja.transpose() + o.damping_mm * o.damping_mm * Matrix6d::Identity();
    q_dot = Ja.transpose() * A.ldlt().solve(xi);
    bool changed = false;
    for (int j = 0; j < n; ++j) {
      if (active[j] && ((q[j] >= upper_[j] - o.near_limit && q_dot[j] > 0) ||
                        (q[j] <= lower_[j] + o.near_limit && q_dot[j] < 0))) {
        active[j] = false;
        changed = true;
      }
    }
    if (!changed) break;
  }
  if (o.centring_gain > 0 && n > 6) {
    Eigen::VectorXd centre = Eigen::VectorXd::Zero(n);
    for (int j = 0; j < n; ++j)
      if (active[j] && std::isfinite(lower_[j]) && std::isfinite(upper_[j]))
        centre[j] = o.centring_gain * (0.5 * (lower_[j] + upper_[j]) - q[j]);
    const Eigen::MatrixXd N = Eigen::MatrixXd::Identity(n, n) - Ja.completeOrthogonalDecomposition().pseudoInverse() * Ja;
    q_dot += N * centre;
  }
  for (int j = 0; j < n; ++j)
    if (!active[j]) q_dot[j] = 0;
  return q_dot;
}

IkResult SerialChain::SolveIk(const Transform& T_goal, const Eigen::VectorXd& q_start, const IkOptions& opt,
                              IkTarget target) const {
  VGRASP_CHECK(q_start.size() == dof());
  const int n = dof();
  const int rows = target == IkTarget::kPose ? 6 : 3;
  Eigen::VectorXd W = Eigen::VectorXd::Ones(rows);
  if (rows == 6) W.tail<3>().setConstant(opt.rotation_weight_mm);

  // Pose error [Δp (mm); Δω (rad)] in the root frame, goal minus current.
  auto error_of = [&](const Eigen::VectorXd& q) {
    const Transform T = Forward(q);
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = T_goal.translation() - T.translation();
    e.tail<3>() = AxisAngleFromRotation(T_goal.linear() * T.linear().transpose());
    return e;
  };
  auto cost_of = [&](const Eigen::Matrix<double, 6, 1>& e) { return W.cwiseProduct(e.head(rows)).squaredNorm(); };
  auto converged = [&](const Eigen::Matrix<double, 6, 1>& e) {
    return e.head<3>().norm() <= opt.position_tolerance_mm &&
           (rows == 3 || e.tail<3>().norm() <= opt.rotation_tolerance_rad);
  };
  // Posture for redundant chains: towards the middle of each limited range, in the
  // task's null space, so the task's convergence is not disturbed to first order.
  auto centring = [&](const Eigen::VectorXd& q, const Eigen::MatrixXd& J) -> Eigen::VectorXd {
    Eigen::VectorXd c = Eigen::VectorXd::Zero(n);
    if (n <= rows) return c;
    for (int i = 0; i < n; ++i)
      if (std::isfinite(lower_[i]) && std::isfinite(upper_[i]) && J.col(i).squaredNorm() > 0)
        c[i] = 0.1 * (0.5 * (lower_[i] + upper_[i]) - q[i]);
    return c - J.completeOrthogonalDecomposition().pseudoInverse() * (J * c);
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
        std::uniform_real_distribution<double> u(SampleLow(lower_[i]), SampleHigh(upper_[i]));
        q[i] = u(rng);
      }
    }
    Eigen::Matrix<double, 6, 1> e = error_of(q);
    double cost = cost_of(e);
    // Levenberg–Marquardt style damping: λ shrinks on success, grows on failure.
    double lambda = opt.damping * 100.0;
    for (int it = 0; it < opt.max_iterations && !converged(e); ++it) {
      ++total_iterations;
      Eigen::MatrixXd J = W.asDiagonal() * Jacobian(q).topRows(rows);
      const Eigen::VectorXd we = W.cwiseProduct(e.head(rows));
      // Joints at a limit that the unconstrained step would push further are frozen
      // for this step (their column removed), so the others take up the motion.
      for (int pass = 0; pass < 2; ++pass) {
        const Eigen::MatrixXd A = J * J.transpose() + lambda * lambda * Eigen::MatrixXd::Identity(rows, rows);
        const Eigen::VectorXd dq = J.transpose() * A.ldlt().solve(we);
        bool froze = false;
        for (int i = 0; i < n; ++i) {
          const bool at_min = q[i] <= lower_[i] + 1e-12 && dq[i] < 0;
          const bool at_max = q[i] >= upper_[i] - 1e-12 && dq[i] > 0;
          if ((at_min || at_max) && J.col(i).squaredNorm() > 0) {
            J.col(i).setZero();
            froze = true;
          }
        }
        if (froze && pass == 0) continue;
        // The task step with the posture term, then (if that does not descend) without.
        bool accepted = false;
        for (const Eigen::VectorXd& step : {Eigen::VectorXd(dq + centring(q, J)), dq}) {
          // Limit the step so the linearisation stays valid.
          const double max_step = step.cwiseAbs().maxCoeff();
          const double scale = max_step > 0.5 ? 0.5 / max_step : 1.0;
          const Eigen::VectorXd q_new = ClampToLimits(q + scale * step);
          const Eigen::Matrix<double, 6, 1> e_new = error_of(q_new);
          const double cost_new = cost_of(e_new);
          if (cost_new < cost) {
            q = q_new;
            e = e_new;
            cost = cost_new;
            accepted = true;
            break;
          }
          if (n <= rows) break;  // no posture term: the two steps are the same
        }
        lambda = accepted ? std::max(lambda * 0.3, 1e-6) : std::min(lambda * 4.0, 1e6);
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
  if (best.reachable)
    std::snprintf(buf, sizeof buf, "reached: %.4f mm, %.5f deg", best.position_error_mm,
                  DegFromRad(best.rotation_error_rad));
  else
    std::snprintf(buf, sizeof buf,
                  "unreachable within joint limits: best residual %.2f mm, %.3f deg after %d iterations",
                  best.position_error_mm, DegFromRad(best.rotation_error_rad), total_iterations);
  best.message = buf;
  return best;
}

}  // namespace vgrasp
