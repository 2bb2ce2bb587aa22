#include "kdl_reference.h"

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <stdexcept>

namespace vgrasp::testing {
namespace {

KDL::Frame FrameOf(const urdf::Pose& p) {
  return KDL::Frame(KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w),
                    KDL::Vector(p.position.x, p.position.y, p.position.z));
}

// A joint in KDL's convention: origin and axis in the parent link's frame.
KDL::Joint JointOf(const urdf::Joint& j) {
  const KDL::Frame F = FrameOf(j.parent_to_joint_origin_transform);
  const KDL::Vector axis(j.axis.x, j.axis.y, j.axis.z);
  switch (j.type) {
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::CONTINUOUS: return KDL::Joint(j.name, F.p, F.M * axis, KDL::Joint::RotAxis);
    case urdf::Joint::PRISMATIC: return KDL::Joint(j.name, F.p, F.M * axis, KDL::Joint::TransAxis);
    default: return KDL::Joint(j.name, KDL::Joint::None);
  }
}

double ValueOf(const urdf::ModelInterface& model, const std::string& joint,
               const std::map<std::string, double>& si_by_name) {
  const auto j = model.getJoint(joint);
  if (j && j->mimic) return j->mimic->multiplier * ValueOf(model, j->mimic->joint_name, si_by_name) + j->mimic->offset;
  auto it = si_by_name.find(joint);
  return it == si_by_name.end() ? 0.0 : it->second;
}

}  // namespace

KdlReference KdlChainFromUrdf(const std::string& path, const std::string& root, const std::string& tip) {
  KdlReference ref;
  ref.model = urdf::parseURDFFile(path);
  if (!ref.model) throw std::runtime_error("urdfdom could not read " + path);
  std::vector<urdf::JointConstSharedPtr> up;
  for (auto link = ref.model->getLink(tip); link && link->name != root; link = link->getParent()) {
    if (!link->parent_joint) throw std::runtime_error(root + " is not above " + tip);
    up.push_back(link->parent_joint);
  }
  std::reverse(up.begin(), up.end());
  for (const auto& j : up) {
    ref.chain.addSegment(KDL::Segment(j->child_link_name, JointOf(*j), FrameOf(j->parent_to_joint_origin_transform)));
    if (JointOf(*j).getType() != KDL::Joint::None) ref.joint_names.push_back(j->name);
  }
  return ref;
}

KDL::JntArray KdlReference::JointArray(const std::map<std::string, double>& si_by_name) const {
  KDL::JntArray q(chain.getNrOfJoints());
  for (size_t i = 0; i < joint_names.size(); ++i) q(i) = ValueOf(*model, joint_names[i], si_by_name);
  return q;
}

Eigen::Matrix4d KdlReference::ForwardMm(const std::map<std::string, double>& si_by_name) const {
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::Frame F;
  if (fk.JntToCart(JointArray(si_by_name), F) < 0) throw std::runtime_error("KDL FK failed");
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T(r, c) = F.M(r, c);
    T(r, 3) = 1000.0 * F.p(r);
  }
  return T;
}

Eigen::MatrixXd KdlReference::JacobianMm(const std::map<std::string, double>& si_by_name) const {
  KDL::ChainJntToJacSolver solver(chain);
  KDL::Jacobian J(chain.getNrOfJoints());
  if (solver.JntToJac(JointArray(si_by_name), J) < 0) throw std::runtime_error("KDL Jacobian failed");
  Eigen::MatrixXd out = J.data;
  out.topRows(3) *= 1000.0;
  return out;
}

}  // namespace vgrasp::testing
