// The independent reference for vgrasp's serial-chain kinematics: a KDL chain built
// straight from urdfdom's model (metres, urdfdom's own tree), without going through
// vgrasp's RobotDescription. Mimic joints are applied here from urdfdom's <mimic>
// elements, since KDL has none. Tests only.
#pragma once

#include <kdl/chain.hpp>
#include <kdl/jntarray.hpp>
#include <urdf_model/model.h>
#include <urdf_world/types.h>

#include <Eigen/Core>

#include <map>
#include <string>
#include <vector>

namespace vgrasp::testing {

struct KdlReference {
  urdf::ModelInterfaceSharedPtr model;
  KDL::Chain chain;
  std::vector<std::string> joint_names;  // KDL's moving joints, root to tip
  // Joint values in SI units (rad, m) by name, mimics applied → KDL's joint array.
  KDL::JntArray JointArray(const std::map<std::string, double>& si_by_name) const;
  // T_root_tip with the translation in mm.
  Eigen::Matrix4d ForwardMm(const std::map<std::string, double>& si_by_name) const;
  // 6 × (KDL joints) Jacobian, linear rows in mm per unit.
  Eigen::MatrixXd JacobianMm(const std::map<std::string, double>& si_by_name) const;
};

KdlReference KdlChainFromUrdf(const std::string& urdf_path, const std::string& root, const std::string& tip);

}  // namespace vgrasp::testing
