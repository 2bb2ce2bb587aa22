// The noise models of `refined` (noise_models.h, docs/algorithms.md).
#include "noise_models.h"

#include <Eigen/Cholesky>
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "variance_components.h"
#include "vgrasp/calib/head_eye_diagnostics.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/math/statistics.h"

namespace vgrasp::head_eye {

// Robust start (and the whole estimate for noise: mad). Scaling the input
// translations scales σ_t alike: the solution does not depend on units.
IsotropicSigma MadNoise(const std::vector<Residual6>& res, bool per_axis, double scale_mm) {
  std::vector<double> rot_abs, t_abs[3], all;
  for (const auto& r : res) {
    for (int k = 0; k < 3; ++k) {
      rot_abs.push_back(std::abs(r.rot[k]));
      t_abs[k].push_back(std::abs(r.t[k]));
      all.push_back(std::abs(r.t[k]));
    }
  }
  IsotropicSigma s;
  s.rot = std::max(1.4826 * Median(rot_abs), 1e-12);
  for (int k = 0; k < 3; ++k)
    s.t[k] = per_axis ? std::max(1.4826 * Median(t_abs[k]), 1e-12 * scale_mm)
                      : std::max(1.4826 * Median(all), 1e-12 * scale_mm);
  return s;
}

// Only gross outliers are left out (4x the χ² bound in variance, as the robust
// start of FindOutlierSamples): dropping clean samples would bias σ low. A
// sample's squared rotation and translation residual norms are compared with
// the median of those norms over the samples (the median of χ²₃ is 2.366):
// scale-free per group, and not fooled by anisotropic noise — depth noise ≫
// lateral would inflate every sample's z against a MAD pooled over the
// components (that test dropped 2-4 of 9 clean simulated samples). Once out,
// a sample stays out, so the fixed point cannot cycle through the mask (it
// did, with period 3).
std::vector<bool> GrossOutlierScreen::Screen(const std::vector<Residual6>& res) {
  const int n = static_cast<int>(excluded_.size());
  const double bound = 4 * ChiSquareQuantile(1.0 - 0.01 / std::max(1, n), 3);
  std::vector<double> rot2(n), t2(n);
  for (int i = 0; i < n; ++i) {
    rot2[i] = res[i].rot.squaredNorm();
    t2[i] = res[i].t.squaredNorm();
  }
  const double med_rot2 = std::max(Median(rot2), 1e-300), med_t2 = std::max(Median(t2), 1e-300);
  constexpr double kChi2_3Median = 2.36597;
  std::vector<bool> use(n, true);
  for (int i = 0; i < n; ++i) {
    if (rot2[i] / med_rot2 * kChi2_3Median > bound || t2[i] / med_t2 * kChi2_3Median > bound) excluded_[i] = true;
    use[i] = !excluded_[i];
  }
  return use;
}

namespace {

// σ_r and σ_t: fixed as given, the MAD of every round (mad), or variance
// components after a MAD start (vce).
class IsotropicNoise final : public NoiseModel {
 public:
  IsotropicNoise(int samples, const RefinedOptions& o, double scale_mm)
      : o_(o), scale_mm_(scale_mm), screen_(samples) {}

  bool Update(int round, const NoiseContext& at) override {
    if (o_.noise == "fixed") {
      sigma_.rot = RadFromDeg(o_.sigma_rot_deg);
      sigma_.t.setConstant(o_.sigma_t_mm);
    } else if (round == 0 || !o_.vce()) {
      sigma_ = MadNoise(at.residuals, o_.per_axis_noise, scale_mm_);
    } else {
      VarianceComponents(at);
    }
    const bool converged = o_.vce() && round >= 2 && std::abs(sigma_.rot / prev_.rot - 1) < 1e-3 &&
                           (sigma_.t.cwiseQuotient(prev_.t) - Eigen::Vector3d::Ones()).cwiseAbs().maxCoeff() < 1e-3;
    prev_ = sigma_;
    return converged;
  }

  Whitening WhiteningOf(int) const override {
    Whitening w;
    w.inv_sigma_rot = 1.0 / sigma_.rot;
    w.inv_sigma_t = sigma_.t.cwiseInverse();
    return w;
  }

  std::string Summary(int rounds, int iterations) const override {
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  "%s NLS over T_head_cam and T_base_pattern from shen2007, %s loss, %s noise, %d rounds, %d iterations; "
                  "noise estimate %.3g deg, [%.3g %.3g %.3g] mm",
                  o_.separable() ? "separable" : "joint", o_.loss.c_str(), o_.noise.c_str(), rounds, iterations,
                  DegFromRad(sigma_.rot), sigma_.t[0], sigma_.t[1], sigma_.t[2]);
    return buf;
  }

 private:
  // Variance components (Helmert / Förstner): σ_g² = Σ_{rows in g} e² / r_g,
  // with r_g = Σ_{rows in g} (1 − h_jj) the group's share of the redundancy
  // 6n − 12 (h = diagonal of the hat matrix of the whitened Jacobian at the
  // solution). This is the unbiased (REML-type) estimate: fitted residuals
  // are smaller than the noise by exactly the part the 12 unknowns absorb,
  // and how that part splits between rotation and translation rows depends
  // on the geometry — a plain MAD or rms of the residuals (the ML estimate)
  // under-estimates the group that absorbs more. Gross outliers are left
  // out of the sums (GrossOutlierScreen).
  void VarianceComponents(const NoiseContext& at) {
    const std::vector<Residual6>& res = at.residuals;
    const IsotropicSigma mad = MadNoise(res, o_.per_axis_noise, scale_mm_);
    const std::vector<bool> use = screen_.Screen(res);
    std::vector<double> e;
    const Eigen::MatrixXd J = at.linearize([this](int i) { return WhiteningOf(i); }, &e);
    const Eigen::MatrixXd N = J.transpose() * J;
    const Eigen::MatrixXd Ninv = N.completeOrthogonalDecomposition().pseudoInverse();
    const int n = static_cast<int>(res.size());
    double num_r = 0, red_r = 0;
    Eigen::Vector3d num_t = Eigen::Vector3d::Zero(), red_t = Eigen::Vector3d::Zero();
    for (int i = 0; i < n; ++i) {
      if (!use[i]) continue;
      for (int k = 0; k < 6; ++k) {
        const int row = 6 * i + k;
        const double h = J.row(row) * Ninv * J.row(row).transpose();
        const double raw2 = k < 3 ? res[i].rot[k] * res[i].rot[k] : res[i].t[k - 3] * res[i].t[k - 3];
        if (k < 3) {
          num_r += raw2;
          red_r += 1 - h;
        } else {
          num_t[k - 3] += raw2;
          red_t[k - 3] += 1 - h;
        }
      }
    }
    // Too little redundancy in a group (e.g. 3 samples): keep the robust scale.
    const double min_red = 1.0;
    sigma_.rot = red_r >= min_red ? std::max(std::sqrt(num_r / red_r), 1e-12) : mad.rot;
    if (o_.per_axis_noise) {
      for (int k = 0; k < 3; ++k)
        sigma_.t[k] = red_t[k] >= min_red ? std::max(std::sqrt(num_t[k] / red_t[k]), 1e-12 * scale_mm_) : mad.t[k];
    } else {
      const double rt = red_t.sum();
      sigma_.t.setConstant(rt >= min_red ? std::max(std::sqrt(num_t.sum() / rt), 1e-12 * scale_mm_) : mad.t[0]);
    }
  }

  RefinedOptions o_;
  double scale_mm_;
  GrossOutlierScreen screen_;
  IsotropicSigma sigma_;
  IsotropicSigma prev_{-1, Eigen::Vector3d::Constant(-1)};
};

// The residual covariance of sample i is κ·C_i + σ_r²·D_rot + σ_t²·D_t: the
// measured covariance up to a factor, plus isotropic noise the measurement
// does not know about (robot kinematics, unmodelled effects). With the robot
// pose's covariance A_i too, a fourth term κ_r·G_i·A_i·G_iᵀ: A_i carried into
// the residual by G_i, the residual's derivative with respect to the robot
// pose (numerical, at the current X, Y; a rotation error at the head moves
// the predicted pattern by the lever arm, which no isotropic term can say).
class CovarianceNoise final : public NoiseModel {
 public:
  CovarianceNoise(const std::vector<HeadEyeSample>& samples, bool with_robot, const RefinedOptions& o,
                  double scale_mm)
      : samples_(samples),
        with_robot_(with_robot),
        o_(o),
        scale_mm_(scale_mm),
        screen_(static_cast<int>(samples.size())),
        L_inv_(samples.size(), Matrix6d::Identity()),
        Q_robot_(with_robot ? samples.size() : 0, Matrix6d::Zero()) {}

  bool Update(int round, const NoiseContext& at) override {
    if (with_robot_) UpdateRobotCofactors(at.X, at.Y);
    bool converged = false;
    if (round == 0) {
      Start(at.residuals);
    } else {
      const double before[4] = {kappa_, var_r_, var_t_, kappa_r_};
      const Eigen::VectorXd share = VarianceComponents(at);
      const double after[4] = {kappa_, var_r_, var_t_, kappa_r_};
      double change = 0;
      for (int k = 0; k < share.size(); ++k) change = std::max(change, share[k] * std::abs(after[k] / before[k] - 1));
      converged = round >= 2 && change < 1e-3;
    }
    UpdateWhitening();
    return converged;
  }

  Whitening WhiteningOf(int sample) const override {
    Whitening w;
    w.L_inv = L_inv_[sample];
    return w;
  }

  std::string Summary(int rounds, int iterations) const override {
    char buf[400];
    if (with_robot_) {
      std::snprintf(buf, sizeof buf,
                    "joint NLS over T_head_cam and T_base_pattern from shen2007, %s loss, weighted by the samples' "
                    "cov_cam_pattern and cov_base_head, %d rounds, %d iterations; noise estimate: %.3g x the given "
                    "covariance (%.3g x its σ), %.3g x the robot's (%.3g x its σ), plus %.3g deg, %.3g mm isotropic",
                    o_.loss.c_str(), rounds, iterations, kappa_, std::sqrt(kappa_), kappa_r_, std::sqrt(kappa_r_),
                    DegFromRad(std::sqrt(var_r_)), std::sqrt(var_t_));
    } else {
      std::snprintf(buf, sizeof buf,
                    "joint NLS over T_head_cam and T_base_pattern from shen2007, %s loss, weighted by the samples' "
                    "cov_cam_pattern, %d rounds, %d iterations; noise estimate: %.3g x the given covariance "
                    "(%.3g x its σ), plus %.3g deg, %.3g mm isotropic",
                    o_.loss.c_str(), rounds, iterations, kappa_, std::sqrt(kappa_), DegFromRad(std::sqrt(var_r_)),
                    std::sqrt(var_t_));
    }
    return buf;
  }

 private:
  // Start: κ (and κ_r) from the median whitened norm (χ²₆ has median 5.348),
  // the isotropic part at a tenth of the robust scale in variance.
  void Start(const std::vector<Residual6>& res) {
    const IsotropicSigma mad = MadNoise(res, o_.per_axis_noise, scale_mm_);
    const int n = static_cast<int>(samples_.size());
    std::vector<double> chi2(n);
    for (int i = 0; i < n; ++i) {
      Vector6d e;
      e << res[i].rot, res[i].t;
      Matrix6d S = *samples_[i].cov_cam_pattern;
      if (with_robot_) S += Q_robot_[i];
      chi2[i] = e.dot(S.ldlt().solve(e));
    }
    kappa_ = std::max(Median(chi2) / 5.348, 1e-12);
    if (with_robot_) kappa_r_ = kappa_;
    var_r_ = 0.1 * mad.rot * mad.rot;
    var_t_ = 0.1 * mad.t[0] * mad.t[0];
  }

  // G_i by central differences of the camera-frame residual over the robot
  // pose [δθ; δt] (as cov_base_head is defined), then Q_i = G_i A_i G_iᵀ.
  void UpdateRobotCofactors(const Transform& X, const Transform& Y) {
    auto raw = [&](const Transform& T_base_head, const Transform& T_cam_pattern) {
      const Residual6 r6 = PatternInCameraResidual(T_base_head, T_cam_pattern, X, Y);
      Vector6d r;
      r << r6.rot, r6.t;
      return r;
    };
    for (size_t i = 0; i < samples_.size(); ++i) {
      const Transform& A = samples_[i].T_base_head;
      Matrix6d G;
      for (int k = 0; k < 6; ++k) {
        const double h = k < 3 ? 1e-6 : 1e-6 * scale_mm_;
        Eigen::Vector3d d = Eigen::Vector3d::Zero();
        d[k % 3] = h;
        const Transform plus = k < 3 ? MakeTransform(A.rotation() * RotationFromAxisAngle(d), A.translation())
                                     : MakeTransform(A.rotation(), A.translation() + d);
        const Transform minus = k < 3 ? MakeTransform(A.rotation() * RotationFromAxisAngle(-d), A.translation())
                                      : MakeTransform(A.rotation(), A.translation() - d);
        G.col(k) = (raw(plus, samples_[i].T_cam_pattern) - raw(minus, samples_[i].T_cam_pattern)) / (2 * h);
      }
      Q_robot_[i] = G * *samples_[i].cov_base_head * G.transpose();
    }
  }

  Matrix6d SampleCovariance(size_t i) const {
    Matrix6d S = kappa_ * *samples_[i].cov_cam_pattern;
    if (with_robot_) S += kappa_r_ * Q_robot_[i];
    S.diagonal().head<3>().array() += var_r_;
    S.diagonal().tail<3>().array() += var_t_;
    return S;
  }

  void UpdateWhitening() {
    for (size_t i = 0; i < samples_.size(); ++i) {
      const Eigen::LLT<Matrix6d> llt(SampleCovariance(i));
      L_inv_[i] = llt.matrixL().solve(Matrix6d::Identity());
    }
  }

  // The scales (κ, σ_r², σ_t², and κ_r) by variance components in Förstner's
  // general form (variance_components.h), from the raw residuals and Jacobian
  // at the current solution. Returns each component's share of the total
  // variance (for the convergence test).
  Eigen::VectorXd VarianceComponents(const NoiseContext& at) {
    VarianceComponentProblem vc;
    vc.use = screen_.Screen(at.residuals);
    std::vector<double> e;
    const WhiteningOfSample raw = [](int) {
      Whitening w;
      w.L_inv = Matrix6d::Identity();
      return w;
    };
    vc.J = at.linearize(raw, &e);
    vc.e = Eigen::Map<const Eigen::VectorXd>(e.data(), static_cast<Eigen::Index>(e.size()));
    Matrix6d D_rot = Matrix6d::Zero(), D_t = Matrix6d::Zero();
    D_rot.diagonal().head<3>().setOnes();
    D_t.diagonal().tail<3>().setOnes();
    for (size_t i = 0; i < samples_.size(); ++i) {
      vc.Q.push_back({*samples_[i].cov_cam_pattern, D_rot, D_t});
      if (with_robot_) vc.Q.back().push_back(Q_robot_[i]);
    }
    Eigen::VectorXd theta(with_robot_ ? 4 : 3), floor(theta.size());
    theta.head<3>() << kappa_, var_r_, var_t_;
    floor.head<3>() << 1e-12, 1e-18, 1e-18 * scale_mm_ * scale_mm_;
    if (with_robot_) theta[3] = kappa_r_, floor[3] = 1e-12;
    Eigen::VectorXd share;
    theta = ForstnerUpdate(vc, theta, floor, &share);
    kappa_ = theta[0];
    var_r_ = theta[1];
    var_t_ = theta[2];
    if (with_robot_) kappa_r_ = theta[3];
    return share;
  }

  const std::vector<HeadEyeSample>& samples_;
  bool with_robot_;
  RefinedOptions o_;
  double scale_mm_;
  GrossOutlierScreen screen_;
  double kappa_ = 1, kappa_r_ = 0, var_r_ = 0, var_t_ = 0;
  std::vector<Matrix6d> L_inv_;
  std::vector<Matrix6d> Q_robot_;
};

}  // namespace

std::unique_ptr<NoiseModel> MakeNoiseModel(const std::vector<HeadEyeSample>& samples, const RefinedOptions& options,
                                           double scale_mm) {
  auto all = [&](auto has) { return !samples.empty() && std::all_of(samples.begin(), samples.end(), has); };
  // Measured covariances need camera-frame residuals, joint mode and variance components.
  const bool use_cov = options.covariance != "ignore" && options.vce() && !options.base_frame() &&
                       !options.separable() && all([](const HeadEyeSample& s) { return s.cov_cam_pattern.has_value(); });
  if (!use_cov) return std::make_unique<IsotropicNoise>(static_cast<int>(samples.size()), options, scale_mm);
  const bool with_robot = all([](const HeadEyeSample& s) { return s.cov_base_head.has_value(); });
  return std::make_unique<CovarianceNoise>(samples, with_robot, options, scale_mm);
}

}  // namespace vgrasp::head_eye
