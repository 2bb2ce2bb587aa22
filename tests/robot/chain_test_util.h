// Shared by the robot tests: random configurations within a chain's limits (SI
// values for the KDL reference and the chain's own q), and comparisons with KDL.
#pragma once

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <string>

#include "kdl_reference.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/robot/serial_chain.h"

namespace vgrasp::testing {

// One configuration by variable name: SI (rad, m) for KDL, and the chain's q (rad, mm).
struct Configuration {
  std::map<std::string, double> si_by_name;
  Eigen::VectorXd q;
};

inline bool IsPrismaticVariable(const RobotDescription& robot, const std::string& joint) {
  return robot.FindJoint(joint)->type == JointType::kPrismatic;
}

inline Configuration RandomConfiguration(const RobotDescription& robot, const SerialChain& chain,
                                         std::mt19937& rng, double margin = 0.0) {
  Configuration c;
  c.q.resize(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) {
    const double lo = std::isfinite(chain.lower()[i]) ? chain.lower()[i] : -M_PI;
    const double hi = std::isfinite(chain.upper()[i]) ? chain.upper()[i] : M_PI;
    const double pad = margin * (hi - lo);
    c.q[i] = std::uniform_real_distribution<double>(lo + pad, hi - pad)(rng);
    const std::string& name = chain.variables()[i];
    c.si_by_name[name] = IsPrismaticVariable(robot, name) ? c.q[i] / 1000.0 : c.q[i];
  }
  return c;
}

// Our Jacobian's column for each variable is the sum of KDL's columns of the
// joints it moves, times how fast each moves with it (the mimic multipliers, and
// mm per m for a prismatic master); that rate comes from KDL's own joint array.
inline Eigen::MatrixXd KdlJacobianPerVariable(const RobotDescription& robot, const SerialChain& chain,
                                              const KdlReference& ref, const Configuration& c) {
  const Eigen::MatrixXd J_kdl = ref.JacobianMm(c.si_by_name);
  const KDL::JntArray at_zero = ref.JointArray({});
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(6, chain.dof());
  for (int v = 0; v < chain.dof(); ++v) {
    const std::string& name = chain.variables()[v];
    const KDL::JntArray unit = ref.JointArray({{name, 1.0}});
    const double per_unit = IsPrismaticVariable(robot, name) ? 1e-3 : 1.0;  // SI per chain unit
    for (size_t k = 0; k < ref.joint_names.size(); ++k)
      J.col(v) += J_kdl.col(static_cast<long>(k)) * (unit(k) - at_zero(k)) * per_unit;
  }
  return J;
}

// Worst FK and Jacobian differences against KDL over `samples` random configurations.
struct KdlAgreement {
  double fk_mm = 0, fk_rotation = 0, jacobian = 0;
};

inline KdlAgreement CompareWithKdl(const std::string& urdf_path, const RobotDescription& robot,
                                   const std::string& root, const std::string& tip, int samples,
                                   uint32_t seed = 7) {
  const SerialChain chain = SerialChain::FromDescription(robot, root, tip);
  const KdlReference ref = KdlChainFromUrdf(urdf_path, root, tip);
  std::mt19937 rng(seed);
  KdlAgreement worst;
  for (int s = 0; s < samples; ++s) {
    const Configuration c = RandomConfiguration(robot, chain, rng);
    const Eigen::Matrix4d T_kdl = ref.ForwardMm(c.si_by_name);
    const Eigen::Matrix4d T = chain.Forward(c.q).matrix();
    worst.fk_mm = std::max(worst.fk_mm, (T.topRightCorner<3, 1>() - T_kdl.topRightCorner<3, 1>()).norm());
    worst.fk_rotation = std::max(worst.fk_rotation, (T.topLeftCorner<3, 3>() - T_kdl.topLeftCorner<3, 3>()).norm());
    const Eigen::MatrixXd dJ = chain.Jacobian(c.q) - KdlJacobianPerVariable(robot, chain, ref, c);
    worst.jacobian = std::max(worst.jacobian, dJ.cwiseAbs().maxCoeff());
  }
  return worst;
}

}  // namespace vgrasp::testing
