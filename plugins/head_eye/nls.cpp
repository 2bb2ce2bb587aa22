// The Ceres parts of the head_eye plugin (kept in one translation unit):
// shen2007's Z-Y-Z refinement (eq. 21-23) and `refined`, the joint nonlinear
// least squares over T_head_cam and T_base_pattern.
#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "methods.h"
#include "variance_components.h"
#include "vgrasp/calib/head_eye_diagnostics.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/math/statistics.h"

namespace vgrasp::head_eye {
namespace {

template <typename T>
Eigen::Matrix<T, 3, 3> ZyzRotation(const T* zyz) {
  // eq. 21: R = Rot(z, α) · Rot(y, β) · Rot(z, γ).
  using std::cos;
  using std::sin;
  auto rz = [](const T& a) {
    Eigen::Matrix<T, 3, 3> R;
    R << cos(a), -sin(a), T(0), sin(a), cos(a), T(0), T(0), T(0), T(1);
    return R;
  };
  Eigen::Matrix<T, 3, 3> Ry;
  Ry << cos(zyz[1]), T(0), sin(zyz[1]), T(0), T(1), T(0), -sin(zyz[1]), T(0), cos(zyz[1]);
  return rz(zyz[0]) * Ry * rz(zyz[2]);
}

// One term of J (eq. 22): ω_L − R(α, β, γ) ω_R.
struct AxisResidual {
  Eigen::Vector3d w_L, w_R;
  template <typename T>
  bool operator()(const T* zyz, T* r) const {
    const Eigen::Matrix<T, 3, 1> d = w_L.cast<T>() - ZyzRotation(zyz) * w_R.cast<T>();
    r[0] = d[0];
    r[1] = d[1];
    r[2] = d[2];
    return true;
  }
};

void TightOptions(ceres::Solver::Options* o, int max_iterations) {
  o->linear_solver_type = ceres::DENSE_QR;
  o->max_num_iterations = max_iterations;
  o->function_tolerance = 1e-16;
  o->gradient_tolerance = 1e-16;
  o->parameter_tolerance = 1e-14;
  o->logging_type = ceres::SILENT;
  o->num_threads = 1;
}

// Sample i of `refined`: the predicted pattern pose in the camera,
// X⁻¹ · T_base_head_i⁻¹ · Y, against the measured T_cam_pattern_i, whitened by
// the estimated noise (rotation σ in rad; translation σ per camera axis, mm).
// X = X0 · [Exp(δω_X), δv_X], Y likewise: parameters are local corrections.
struct SampleResidual {
  Eigen::Matrix3d R_A, R_X0, R_Y0, R_meas;
  Eigen::Vector3d t_A, t_X0, t_Y0, t_meas;
  double inv_sigma_rot;
  Eigen::Vector3d inv_sigma_t;
  bool base_frame;  // residual of T_base_pattern_i vs Y (base axes) instead of T_cam_pattern_i
  // Covariance weighting (camera frame only): r = L⁻¹·[rot; t] with L Lᵀ the
  // sample's residual covariance; inv_sigma_* are then unused.
  bool full_whitening = false;
  Eigen::Matrix<double, 6, 6> L_inv = Eigen::Matrix<double, 6, 6>::Identity();

  template <typename T>
  bool operator()(const T* dX, const T* dY, T* r) const {
    using M3 = Eigen::Matrix<T, 3, 3>;
    using V3 = Eigen::Matrix<T, 3, 1>;
    M3 dRX, dRY;
    ceres::AngleAxisToRotationMatrix(dX, dRX.data());  // column-major, as Eigen
    ceres::AngleAxisToRotationMatrix(dY, dRY.data());
    const M3 R_X = R_X0.cast<T>() * dRX;
    const M3 R_Y = R_Y0.cast<T>() * dRY;
    const V3 t_X = t_X0.cast<T>() + V3(dX[3], dX[4], dX[5]);
    const V3 t_Y = t_Y0.cast<T>() + V3(dY[3], dY[4], dY[5]);
    if (base_frame) {
      // T_base_head · X · T_cam_pattern_i against Y; T_base_head = A⁻¹.
      const M3 R_B = R_A.transpose().cast<T>();
      const V3 t_B = -(R_A.transpose() * t_A).cast<T>();
      const M3 R_E = R_B * R_X * R_meas.cast<T>();
      const V3 t_E = R_B * (R_X * t_meas.cast<T>() + t_X) + t_B;
      const M3 R_err = R_Y.transpose() * R_E;
      T w[3];
      ceres::RotationMatrixToAngleAxis(R_err.data(), w);
      for (int k = 0; k < 3; ++k) r[k] = w[k] * T(inv_sigma_rot);
      const V3 dt = t_E - t_Y;
      for (int k = 0; k < 3; ++k) r[3 + k] = dt[k] * T(inv_sigma_t[k]);
      return true;
    }
    const M3 R_pred = R_X.transpose() * R_A.cast<T>() * R_Y;
    const V3 t_pred = R_X.transpose() * (R_A.cast<T>() * t_Y + t_A.cast<T>() - t_X);
    const M3 R_err = R_meas.transpose().cast<T>() * R_pred;
    T w[3];
    ceres::RotationMatrixToAngleAxis(R_err.data(), w);
    const V3 dt = t_pred - t_meas.cast<T>();
    if (full_whitening) {
      Eigen::Matrix<T, 6, 1> raw;
      raw << w[0], w[1], w[2], dt[0], dt[1], dt[2];
      const Eigen::Matrix<T, 6, 1> white = L_inv.cast<T>() * raw;
      for (int k = 0; k < 6; ++k) r[k] = white[k];
      return true;
    }
    for (int k = 0; k < 3; ++k) r[k] = w[k] * T(inv_sigma_rot);
    for (int k = 0; k < 3; ++k) r[3 + k] = dt[k] * T(inv_sigma_t[k]);
    return true;
  }
};

struct Residual6 {
  Eigen::Vector3d rot;  // rad
  Eigen::Vector3d t;    // mm, camera axes
};

// The camera-frame residual of one sample (what SampleResidual computes):
// the predicted pattern pose X⁻¹ · T_base_head⁻¹ · Y against the measured one.
Residual6 PatternInCameraResidual(const Transform& T_base_head, const Transform& T_cam_pattern, const Transform& X,
                                  const Transform& Y) {
  const Transform pred = X.inverse() * T_base_head.inverse() * Y;
  Residual6 r;
  r.rot = AxisAngleFromRotation(T_cam_pattern.rotation().transpose() * pred.rotation());
  r.t = pred.translation() - T_cam_pattern.translation();
  return r;
}

std::vector<Residual6> CameraResiduals(const std::vector<HeadEyeSample>& samples, const Transform& X,
                                       const Transform& Y, bool base_frame) {
  std::vector<Residual6> out;
  for (const auto& s : samples) {
    if (base_frame) {
      const Transform E = s.T_base_head * X * s.T_cam_pattern;
      Residual6 r;
      r.rot = AxisAngleFromRotation(Y.rotation().transpose() * E.rotation());
      r.t = E.translation() - Y.translation();
      out.push_back(r);
      continue;
    }
    out.push_back(PatternInCameraResidual(s.T_base_head, s.T_cam_pattern, X, Y));
  }
  return out;
}

}  // namespace

Eigen::Vector3d RefineZyz(const std::vector<AxisPair>& axes, const Eigen::Vector3d& zyz0, int* iterations) {
  Eigen::Vector3d zyz = zyz0;
  ceres::Problem problem;
  for (const auto& a : axes) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<AxisResidual, 3, 3>(new AxisResidual{a.w_L, a.w_R}),
                             nullptr, zyz.data());
  }
  ceres::Solver::Options options;
  TightOptions(&options, 200);
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  if (iterations) *iterations = static_cast<int>(summary.iterations.size());
  return zyz;
}

HeadEyeResult SolveRefined(const std::vector<HeadEyeSample>& samples, const HeadEyeOptions& options,
                           const RefinedParams& params) {
  HeadEyeResult init = SolveShen2007(samples, options, Shen2007Params{});
  HeadEyeResult result = init;
  result.method = "refined";
  if (init.status == CalibrationStatus::kFailed) return result;

  // The motion pairing does not enter: the unknowns are tied to the samples
  // directly, so every pair is implicitly used (and no pair is counted twice).
  Transform X = init.T_head_cam;
  Transform Y = init.T_base_pattern;
  const int n = static_cast<int>(samples.size());
  double scale_mm = 0;  // typical magnitude of the camera translations (for noise floors)
  for (const auto& s : samples) scale_mm += s.T_cam_pattern.translation().norm() / n;
  scale_mm = std::max(scale_mm, 1e-12);
  const bool vce = params.noise == "vce";
  // Covariance weighting: every sample has cov_cam_pattern (camera-frame
  // residuals, joint mode, variance components). The residual covariance of
  // sample i is κ·C_i + σ_r²·D_rot + σ_t²·D_t: the measured covariance up to a
  // factor, plus isotropic noise the measurement does not know about (robot
  // kinematics, unmodelled effects).
  const bool use_cov = params.covariance != "ignore" && vce && !params.base_frame && !params.separable && n > 0 &&
                       std::all_of(samples.begin(), samples.end(),
                                   [](const HeadEyeSample& s) { return s.cov_cam_pattern.has_value(); });
  // With cov_base_head on every sample too, a fourth term κ_r·G_i·A_i·G_iᵀ:
  // the robot pose's covariance A_i carried into the residual by G_i, the
  // residual's derivative with respect to the robot pose (numerical, at the
  // current X, Y; a rotation error at the head moves the predicted pattern by
  // the lever arm, which no isotropic term can say).
  const bool use_robot_cov =
      use_cov && std::all_of(samples.begin(), samples.end(),
                             [](const HeadEyeSample& s) { return s.cov_base_head.has_value(); });
  using Matrix6d = Eigen::Matrix<double, 6, 6>;
  using Vector6d = Eigen::Matrix<double, 6, 1>;
  double kappa = 1, kappa_r = 0, var_r = 0, var_t = 0;
  std::vector<Matrix6d> L_inv(use_cov ? n : 0, Matrix6d::Identity());
  std::vector<Matrix6d> Q_robot(use_robot_cov ? n : 0, Matrix6d::Zero());
  auto update_robot_cofactors = [&] {
    auto raw = [&](const Transform& T_base_head, const Transform& T_cam_pattern) {
      const Residual6 r6 = PatternInCameraResidual(T_base_head, T_cam_pattern, X, Y);
      Vector6d r;
      r << r6.rot, r6.t;
      return r;
    };
    for (int i = 0; i < n && use_robot_cov; ++i) {
      const Transform& A = samples[i].T_base_head;
      Matrix6d G;
      for (int k = 0; k < 6; ++k) {
        const double h = k < 3 ? 1e-6 : 1e-6 * scale_mm;
        Eigen::Vector3d d = Eigen::Vector3d::Zero();
        d[k % 3] = h;
        const Transform plus = k < 3 ? MakeTransform(A.rotation() * RotationFromAxisAngle(d), A.translation())
                                     : MakeTransform(A.rotation(), A.translation() + d);
        const Transform minus = k < 3 ? MakeTransform(A.rotation() * RotationFromAxisAngle(-d), A.translation())
                                      : MakeTransform(A.rotation(), A.translation() - d);
        G.col(k) = (raw(plus, samples[i].T_cam_pattern) - raw(minus, samples[i].T_cam_pattern)) / (2 * h);
      }
      Q_robot[i] = G * *samples[i].cov_base_head * G.transpose();
    }
  };
  auto sample_cov = [&](int i) {
    Matrix6d S = kappa * *samples[i].cov_cam_pattern;
    if (use_robot_cov) S += kappa_r * Q_robot[i];
    S.diagonal().head<3>().array() += var_r;
    S.diagonal().tail<3>().array() += var_t;
    return S;
  };
  auto update_whitening = [&] {
    for (int i = 0; i < n; ++i) {
      const Eigen::LLT<Matrix6d> llt(sample_cov(i));
      L_inv[i] = llt.matrixL().solve(Matrix6d::Identity());
    }
  };

  // Residual blocks of one problem at the current X, Y, whitened by σ.
  // stage 0: joint; 1: rotations only; 2: translations only (rotations fixed).
  double sigma_rot = 0;
  Eigen::Vector3d sigma_t = Eigen::Vector3d::Zero();
  double dX[6], dY[6];
  auto build = [&](ceres::Problem* problem, int stage, bool with_loss, bool raw = false) {
    std::fill(dX, dX + 6, 0.0);
    std::fill(dY, dY + 6, 0.0);
    for (int i = 0; i < n; ++i) {
      const HeadEyeSample& s = samples[i];
      const Transform A = s.T_base_head.inverse();
      auto* f = new SampleResidual{A.rotation(),
                                   X.rotation(),
                                   Y.rotation(),
                                   s.T_cam_pattern.rotation(),
                                   A.translation(),
                                   X.translation(),
                                   Y.translation(),
                                   s.T_cam_pattern.translation(),
                                   1.0 / sigma_rot,
                                   stage == 1 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(sigma_t.cwiseInverse()),
                                   params.base_frame};
      if (use_cov) {
        f->full_whitening = true;
        f->L_inv = raw ? Matrix6d::Identity() : L_inv[i];
      }
      ceres::LossFunction* loss = nullptr;
      const double a = params.loss_scale;
      if (with_loss && params.loss == "huber") loss = new ceres::HuberLoss(a);
      else if (with_loss && params.loss == "cauchy") loss = new ceres::CauchyLoss(a);
      problem->AddResidualBlock(new ceres::AutoDiffCostFunction<SampleResidual, 6, 6, 6>(f), loss, dX, dY);
    }
  };

  // Robust start (and the whole estimate for noise: mad): 1.4826·MAD about 0
  // of the residual components, with floors so noise-free data stay well
  // posed. Scaling the input translations scales σ_t alike: the solution does
  // not depend on units.
  auto mad_noise = [&](const std::vector<Residual6>& res) {
    std::vector<double> rot_abs, t_abs[3], all;
    for (const auto& r : res) {
      for (int k = 0; k < 3; ++k) {
        rot_abs.push_back(std::abs(r.rot[k]));
        t_abs[k].push_back(std::abs(r.t[k]));
        all.push_back(std::abs(r.t[k]));
      }
    }
    sigma_rot = std::max(1.4826 * Median(rot_abs), 1e-12);
    for (int k = 0; k < 3; ++k)
      sigma_t[k] = params.per_axis_noise ? std::max(1.4826 * Median(t_abs[k]), 1e-12 * scale_mm)
                                         : std::max(1.4826 * Median(all), 1e-12 * scale_mm);
  };

  // Variance components (Helmert / Förstner): σ_g² = Σ_{rows in g} e² / r_g,
  // with r_g = Σ_{rows in g} (1 − h_jj) the group's share of the redundancy
  // 6n − 12 (h = diagonal of the hat matrix of the whitened Jacobian at the
  // solution). This is the unbiased (REML-type) estimate: fitted residuals
  // are smaller than the noise by exactly the part the 12 unknowns absorb,
  // and how that part splits between rotation and translation rows depends
  // on the geometry — a plain MAD or rms of the residuals (the ML estimate)
  // under-estimates the group that absorbs more. Gross outliers are left
  // out of the sums (below).
  std::vector<bool> excluded(n, false);  // gross outliers, kept out of the variance sums
  // Marks gross outliers in `excluded` and returns which samples the variance
  // sums use (see the comment in vce_noise).
  auto screen_gross_outliers = [&](const std::vector<Residual6>& res) {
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
      if (rot2[i] / med_rot2 * kChi2_3Median > bound || t2[i] / med_t2 * kChi2_3Median > bound) excluded[i] = true;
      use[i] = !excluded[i];
    }
    return use;
  };
  auto vce_noise = [&](const std::vector<Residual6>& res) {
    double mad_rot = 0;
    Eigen::Vector3d mad_t;
    {
      const double keep_r = sigma_rot;
      const Eigen::Vector3d keep_t = sigma_t;
      mad_noise(res);
      mad_rot = sigma_rot;
      mad_t = sigma_t;
      sigma_rot = keep_r;
      sigma_t = keep_t;
    }
    // Only gross outliers are left out (4x the χ² bound in variance, as the
    // robust start of FindOutlierSamples): dropping clean samples would bias
    // σ low. A sample's squared rotation and translation residual norms are
    // compared with the median of those norms over the samples (the median of
    // χ²₃ is 2.366): scale-free per group, and not fooled by anisotropic
    // noise — depth noise ≫ lateral would inflate every sample's z against a
    // MAD pooled over the components (that test dropped 2-4 of 9 clean
    // simulated samples). Once out, a sample stays out, so the fixed point
    // cannot cycle through the mask (it did, with period 3).
    const std::vector<bool> use = screen_gross_outliers(res);
    ceres::Problem problem;
    build(&problem, 0, /*with_loss=*/false);
    ceres::Problem::EvaluateOptions eo;
    eo.apply_loss_function = false;
    ceres::CRSMatrix crs;
    std::vector<double> e;
    problem.Evaluate(eo, nullptr, &e, nullptr, &crs);
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
    for (int r = 0; r < crs.num_rows; ++r)
      for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) J(r, crs.cols[k]) = crs.values[k];
    const Eigen::MatrixXd N = J.transpose() * J;
    const Eigen::MatrixXd Ninv = N.completeOrthogonalDecomposition().pseudoInverse();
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
    sigma_rot = red_r >= min_red ? std::max(std::sqrt(num_r / red_r), 1e-12) : mad_rot;
    if (params.per_axis_noise) {
      for (int k = 0; k < 3; ++k)
        sigma_t[k] = red_t[k] >= min_red ? std::max(std::sqrt(num_t[k] / red_t[k]), 1e-12 * scale_mm) : mad_t[k];
    } else {
      const double rt = red_t.sum();
      sigma_t.setConstant(rt >= min_red ? std::max(std::sqrt(num_t.sum() / rt), 1e-12 * scale_mm) : mad_t[0]);
    }
  };

  // Covariance weighting, the three scales (κ, σ_r², σ_t²) by variance
  // components in Förstner's general form (variance_components.h), from the
  // raw residuals and Jacobian at the current solution. Returns each
  // component's share of the total variance (for the convergence test).
  auto cov_components = [&](const std::vector<Residual6>& res) {
    VarianceComponentProblem vc;
    vc.use = screen_gross_outliers(res);
    ceres::Problem problem;
    build(&problem, 0, /*with_loss=*/false, /*raw=*/true);
    ceres::Problem::EvaluateOptions eo;
    eo.apply_loss_function = false;
    ceres::CRSMatrix crs;
    std::vector<double> e;
    problem.Evaluate(eo, nullptr, &e, nullptr, &crs);
    vc.J = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
    for (int r = 0; r < crs.num_rows; ++r)
      for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) vc.J(r, crs.cols[k]) = crs.values[k];
    vc.e = Eigen::Map<const Eigen::VectorXd>(e.data(), static_cast<Eigen::Index>(e.size()));
    Matrix6d D_rot = Matrix6d::Zero(), D_t = Matrix6d::Zero();
    D_rot.diagonal().head<3>().setOnes();
    D_t.diagonal().tail<3>().setOnes();
    for (int i = 0; i < n; ++i) {
      vc.Q.push_back({*samples[i].cov_cam_pattern, D_rot, D_t});
      if (use_robot_cov) vc.Q.back().push_back(Q_robot[i]);
    }
    Eigen::VectorXd theta(use_robot_cov ? 4 : 3), floor(theta.size());
    theta.head<3>() << kappa, var_r, var_t;
    floor.head<3>() << 1e-12, 1e-18, 1e-18 * scale_mm * scale_mm;
    if (use_robot_cov) theta[3] = kappa_r, floor[3] = 1e-12;
    Eigen::VectorXd share;
    theta = ForstnerUpdate(vc, theta, floor, &share);
    kappa = theta[0];
    var_r = theta[1];
    var_t = theta[2];
    if (use_robot_cov) kappa_r = theta[3];
    return share;
  };

  int total_iterations = 0;
  auto solve_stage = [&](int stage) {
    ceres::Problem problem;
    build(&problem, stage, /*with_loss=*/true);
    if (stage != 0) {
      const std::vector<int> fixed = stage == 1 ? std::vector<int>{3, 4, 5} : std::vector<int>{0, 1, 2};
      problem.SetManifold(dX, new ceres::SubsetManifold(6, fixed));
      problem.SetManifold(dY, new ceres::SubsetManifold(6, fixed));
    }
    ceres::Solver::Options opts;
    TightOptions(&opts, params.max_iterations);
    ceres::Solver::Summary summary;
    ceres::Solve(opts, &problem, &summary);
    total_iterations += static_cast<int>(summary.iterations.size());
    X = MakeTransform(X.rotation() * RotationFromAxisAngle(Eigen::Vector3d(dX[0], dX[1], dX[2])),
                      X.translation() + Eigen::Vector3d(dX[3], dX[4], dX[5]));
    Y = MakeTransform(Y.rotation() * RotationFromAxisAngle(Eigen::Vector3d(dY[0], dY[1], dY[2])),
                      Y.translation() + Eigen::Vector3d(dY[3], dY[4], dY[5]));
  };

  // Rounds: noise estimate, then a solve with it. Variance components are a
  // fixed-point iteration; it stops once σ changes by less than 0.1 %
  // (typically 3-8 rounds; `rounds` is the maximum; 0: 20 for vce, 3 else).
  const int max_rounds = params.rounds > 0 ? params.rounds : (vce ? 20 : 3);  // 0: automatic
  int rounds = 0;
  double prev_rot = -1;
  Eigen::Vector3d prev_t = Eigen::Vector3d::Constant(-1);
  for (int round = 0; round < max_rounds; ++round) {
    ++rounds;
    const std::vector<Residual6> res = CameraResiduals(samples, X, Y, params.base_frame);
    bool converged = false;
    if (use_cov) {
      update_robot_cofactors();
      if (round == 0) {
        // Start: κ (and κ_r) from the median whitened norm (χ²₆ has median
        // 5.348), the isotropic part at a tenth of the robust scale in variance.
        mad_noise(res);
        std::vector<double> chi2(n);
        for (int i = 0; i < n; ++i) {
          Vector6d e;
          e << res[i].rot, res[i].t;
          Matrix6d S = *samples[i].cov_cam_pattern;
          if (use_robot_cov) S += Q_robot[i];
          chi2[i] = e.dot(S.ldlt().solve(e));
        }
        kappa = std::max(Median(chi2) / 5.348, 1e-12);
        if (use_robot_cov) kappa_r = kappa;
        var_r = 0.1 * sigma_rot * sigma_rot;
        var_t = 0.1 * sigma_t[0] * sigma_t[0];
      } else {
        const double before[4] = {kappa, var_r, var_t, kappa_r};
        const Eigen::VectorXd share = cov_components(res);
        const double after[4] = {kappa, var_r, var_t, kappa_r};
        double change = 0;
        for (int k = 0; k < share.size(); ++k) change = std::max(change, share[k] * std::abs(after[k] / before[k] - 1));
        converged = round >= 2 && change < 1e-3;
      }
      update_whitening();
    } else if (params.noise == "fixed") {
      sigma_rot = RadFromDeg(params.sigma_rot_deg);
      sigma_t.setConstant(params.sigma_t_mm);
    } else if (round == 0 || !vce) {
      mad_noise(res);
    } else {
      vce_noise(res);
    }
    if (!use_cov)
      converged = vce && round >= 2 && std::abs(sigma_rot / prev_rot - 1) < 1e-3 &&
                  (sigma_t.cwiseQuotient(prev_t) - Eigen::Vector3d::Ones()).cwiseAbs().maxCoeff() < 1e-3;
    prev_rot = sigma_rot;
    prev_t = sigma_t;
    if (params.separable) {
      solve_stage(1);
      solve_stage(2);
    } else {
      solve_stage(0);
    }
    if (converged) break;
  }
  result.T_head_cam = X;
  result.T_base_pattern = Y;
  FinishHeadEyeResult(samples, &result, /*keep_base_pattern=*/true);
  char buf[400];
  if (use_robot_cov) {
    std::snprintf(buf, sizeof buf,
                  "joint NLS over T_head_cam and T_base_pattern from shen2007, %s loss, weighted by the samples' "
                  "cov_cam_pattern and cov_base_head, %d rounds, %d iterations; noise estimate: %.3g x the given "
                  "covariance (%.3g x its σ), %.3g x the robot's (%.3g x its σ), plus %.3g deg, %.3g mm isotropic",
                  params.loss.c_str(), rounds, total_iterations, kappa, std::sqrt(kappa), kappa_r, std::sqrt(kappa_r),
                  DegFromRad(std::sqrt(var_r)), std::sqrt(var_t));
  } else if (use_cov) {
    std::snprintf(buf, sizeof buf,
                  "joint NLS over T_head_cam and T_base_pattern from shen2007, %s loss, weighted by the samples' "
                  "cov_cam_pattern, %d rounds, %d iterations; noise estimate: %.3g x the given covariance "
                  "(%.3g x its σ), plus %.3g deg, %.3g mm isotropic",
                  params.loss.c_str(), rounds, total_iterations, kappa, std::sqrt(kappa), DegFromRad(std::sqrt(var_r)),
                  std::sqrt(var_t));
  } else {
    std::snprintf(buf, sizeof buf,
                  "%s NLS over T_head_cam and T_base_pattern from shen2007, %s loss, %s noise, %d rounds, %d iterations; "
                  "noise estimate %.3g deg, [%.3g %.3g %.3g] mm",
                  params.separable ? "separable" : "joint", params.loss.c_str(), params.noise.c_str(), rounds,
                  total_iterations, DegFromRad(sigma_rot), sigma_t[0], sigma_t[1], sigma_t[2]);
  }
  result.message = buf;
  return result;
}

}  // namespace vgrasp::head_eye
