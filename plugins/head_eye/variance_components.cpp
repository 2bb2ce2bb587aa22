#include "variance_components.h"

#include <Eigen/Dense>

#include <algorithm>

namespace vgrasp::head_eye {

Eigen::VectorXd ForstnerUpdate(const VarianceComponentProblem& p, const Eigen::VectorXd& theta,
                               const Eigen::VectorXd& floor, Eigen::VectorXd* share) {
  const int blocks = static_cast<int>(p.Q.size());
  const int components = static_cast<int>(theta.size());
  const int b = blocks > 0 ? static_cast<int>(p.Q[0][0].rows()) : 0;
  std::vector<Eigen::MatrixXd> W(blocks);
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(p.J.cols(), p.J.cols());
  for (int i = 0; i < blocks; ++i) {
    Eigen::MatrixXd S = Eigen::MatrixXd::Zero(b, b);
    for (int k = 0; k < components; ++k) S += theta[k] * p.Q[i][k];
    W[i] = S.inverse();
    const auto Ji = p.J.middleRows(b * i, b);
    N += Ji.transpose() * W[i] * Ji;
  }
  const Eigen::MatrixXd Ninv = N.completeOrthogonalDecomposition().pseudoInverse();
  Eigen::VectorXd q = Eigen::VectorXd::Zero(components), t = Eigen::VectorXd::Zero(components);
  Eigen::VectorXd s = Eigen::VectorXd::Zero(components);
  for (int i = 0; i < blocks; ++i) {
    const auto Ji = p.J.middleRows(b * i, b);
    const Eigen::MatrixXd P = W[i] - W[i] * Ji * Ninv * Ji.transpose() * W[i];
    const Eigen::VectorXd we = W[i] * p.e.segment(b * i, b);
    const bool used = p.use.empty() || p.use[i];
    for (int k = 0; k < components; ++k) {
      s[k] += theta[k] * (W[i] * p.Q[i][k]).trace() / (static_cast<double>(b) * blocks);
      if (!used) continue;
      q[k] += we.dot(p.Q[i][k] * we);
      t[k] += (P * p.Q[i][k]).trace();
    }
  }
  Eigen::VectorXd out = theta;
  for (int k = 0; k < components; ++k)
    if (t[k] > 1e-12 && q[k] > 0) out[k] = std::max(theta[k] * q[k] / t[k], floor[k]);
  if (share) *share = s;
  return out;
}

}  // namespace vgrasp::head_eye
