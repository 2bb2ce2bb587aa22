// Head-eye diagnostics (see head_eye_diagnostics.h, docs/algorithms.md).
#include "vgrasp/calib/head_eye_diagnostics.h"

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "vgrasp/math/rotation.h"
#include "vgrasp/math/statistics.h"

namespace vgrasp {
namespace {

double Condition(const Eigen::MatrixXd& A) {
  if (A.rows() < A.cols()) return std::numeric_limits<double>::infinity();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A);
  const auto& s = svd.singularValues();
  if (s.size() == 0 || s(0) == 0) return std::numeric_limits<double>::infinity();
  const double smin = s(s.size() - 1);
  return smin > 0 ? s(0) / smin : std::numeric_limits<double>::infinity();
}

std::string Fmt(const char* fmt, double a, double b = 0, double c = 0) {
  char buf[512];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

Transform Mean(const std::vector<Transform>& T, const std::vector<int>& use) {
  Eigen::Matrix3d Rsum = Eigen::Matrix3d::Zero();
  Eigen::Vector3d tsum = Eigen::Vector3d::Zero();
  for (int i : use) {
    Rsum += T[i].rotation();
    tsum += T[i].translation();
  }
  return MakeTransform(Orthonormalize(Rsum), tsum / static_cast<double>(use.size()));
}

}  // namespace

std::string CalibrationStatusName(CalibrationStatus s) {
  switch (s) {
    case CalibrationStatus::kOk: return "ok";
    case CalibrationStatus::kDegenerate: return "degenerate";
    case CalibrationStatus::kFailed: return "failed";
  }
  return "?";
}

std::vector<HeadEyeMotion> MakeHeadEyeMotions(const std::vector<HeadEyeSample>& samples,
                                              MotionPairing pairing) {
  std::vector<HeadEyeMotion> out;
  const int n = static_cast<int>(samples.size());
  auto add = [&](int i, int j) {
    HeadEyeMotion m;
    m.from = i;
    m.to = j;
    m.T_L = samples[i].T_base_head.inverse() * samples[j].T_base_head;       // eq. 11
    m.T_R = samples[i].T_cam_pattern * samples[j].T_cam_pattern.inverse();
    out.push_back(m);
  };
  if (pairing == MotionPairing::kConsecutive) {
    for (int i = 1; i < n; ++i) add(i - 1, i);
  } else {
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) add(i, j);
  }
  return out;
}

HeadEyeDiagnostics DiagnoseHeadEyeData(const std::vector<HeadEyeSample>& samples,
                                       const HeadEyeOptions& options, const HeadEyeCheckLimits& limits) {
  HeadEyeDiagnostics d;
  d.num_samples = static_cast<int>(samples.size());
  const std::vector<HeadEyeMotion> motions = MakeHeadEyeMotions(samples, options.pairing);
  d.num_motions = static_cast<int>(motions.size());
  if (motions.empty()) return d;

  std::vector<Eigen::Vector3d> axes;
  std::vector<int> axis_motion;
  d.min_motion_angle_deg = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd Omega(motions.size(), 3);
  Eigen::MatrixXd Rt(3 * motions.size(), 3);
  for (size_t k = 0; k < motions.size(); ++k) {
    const Eigen::Vector3d wL = AxisAngleFromRotation(motions[k].T_L.rotation());
    const Eigen::Vector3d wR = AxisAngleFromRotation(motions[k].T_R.rotation());
    const double angle_deg = DegFromRad(wL.norm());
    if (angle_deg < d.min_motion_angle_deg) {
      d.min_motion_angle_deg = angle_deg;
      d.min_motion_index = static_cast<int>(k);
    }
    d.max_motion_angle_deg = std::max(d.max_motion_angle_deg, angle_deg);
    Omega.row(k) = wR.norm() > 0 ? Eigen::RowVector3d(wR.normalized().transpose()) : Eigen::RowVector3d::Zero();
    Rt.block<3, 3>(3 * k, 0) = motions[k].T_L.rotation() - Eigen::Matrix3d::Identity();  // eq. 26
    if (angle_deg >= limits.tiny_motion_deg) {
      axes.push_back(wL.normalized());
      axis_motion.push_back(static_cast<int>(k));
    }
  }
  // eq. 20's 3n x 9 matrix is Ω_R ⊗ I3: its singular values are Ω_R's, thrice.
  d.rotation_condition = Condition(Omega);
  d.translation_condition = Condition(Rt);

  d.min_axis_angle_deg = axes.size() >= 2 ? 90.0 : 0.0;
  d.max_axis_angle_deg = 0;
  for (size_t a = 0; a < axes.size(); ++a) {
    for (size_t b = a + 1; b < axes.size(); ++b) {
      const double c = std::min(1.0, std::abs(axes[a].dot(axes[b])));
      const double ang = DegFromRad(std::acos(c));
      if (ang < d.min_axis_angle_deg) {
        d.min_axis_angle_deg = ang;
        d.min_axis_motions[0] = axis_motion[a];
        d.min_axis_motions[1] = axis_motion[b];
      }
      d.max_axis_angle_deg = std::max(d.max_axis_angle_deg, ang);
    }
  }

  d.degenerate = d.max_axis_angle_deg < limits.weak_axes_deg || d.rotation_condition > limits.ill_conditioned ||
                 d.translation_condition > limits.ill_conditioned;
  if (d.max_axis_angle_deg < limits.weak_axes_deg)
    d.warnings.push_back(Fmt("WARNING: the motions' rotation axes span only %.2f deg; rotate the head about "
                             "clearly different axes (ideally > 30 deg apart)",
                             d.max_axis_angle_deg));
  if (d.min_motion_angle_deg < limits.small_motion_deg) {
    const auto& m = motions[d.min_motion_index];
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "WARNING: motion %d (samples %d -> %d) rotates only %.2f deg; small rotations carry little "
                  "axis information",
                  d.min_motion_index, m.from, m.to, d.min_motion_angle_deg);
    d.warnings.push_back(buf);
  }
  if (d.rotation_condition > limits.ill_conditioned || d.translation_condition > limits.ill_conditioned)
    d.warnings.push_back(Fmt("WARNING: ill-conditioned system (rotation eq. 20: %.3g, translation eq. 26: %.3g); "
                             "the result is poorly determined in some direction",
                             d.rotation_condition, d.translation_condition));
  return d;
}

HeadEyeSolvability CheckHeadEyeSolvable(const std::vector<HeadEyeSample>& samples, const HeadEyeOptions& options,
                                        const HeadEyeCheckLimits& limits) {
  if (static_cast<int>(samples.size()) < limits.min_samples) {
    return {false, "need at least " + std::to_string(limits.min_samples) + " samples (two motions with different "
                   "rotation axes), found " + std::to_string(samples.size())};
  }
  const HeadEyeDiagnostics d = DiagnoseHeadEyeData(samples, options, limits);
  if (d.max_motion_angle_deg < limits.tiny_motion_deg) {
    return {false, Fmt("no motion rotates the head by more than %.2f deg (largest %.3g deg): the rotation axes, and "
                       "so T_head_cam, are undetermined",
                       limits.tiny_motion_deg, d.max_motion_angle_deg)};
  }
  if (d.max_axis_angle_deg < limits.parallel_axes_deg) {
    return {false, Fmt("all motion rotation axes are parallel (largest angle between two axes %.3g deg, need > %.2g "
                       "deg): the rotation about that axis and the translation along it are undetermined; add "
                       "motions about other axes",
                       d.max_axis_angle_deg, limits.parallel_axes_deg)};
  }
  return {};
}

std::vector<HeadEyeSampleResidual> HeadEyeResiduals(const std::vector<HeadEyeSample>& samples,
                                                    const Transform& T_head_cam, const Transform& T_base_pattern) {
  std::vector<HeadEyeSampleResidual> out;
  for (size_t i = 0; i < samples.size(); ++i) {
    const Transform T_i = samples[i].T_base_head * T_head_cam * samples[i].T_cam_pattern;  // eq. 8
    HeadEyeSampleResidual r;
    r.sample = static_cast<int>(i);
    r.rotation_deg = DegFromRad(RotationDistance(T_base_pattern.rotation(), T_i.rotation()));
    r.rotation_error_deg = DegFromRad(1.0) * AxisAngleFromRotation(T_i.rotation() * T_base_pattern.rotation().transpose());
    r.translation_error_mm = T_i.translation() - T_base_pattern.translation();
    r.translation_mm = r.translation_error_mm.norm();
    out.push_back(r);
  }
  return out;
}

Transform MeanBasePattern(const std::vector<HeadEyeSample>& samples, const Transform& T_head_cam) {
  std::vector<Transform> T;
  std::vector<int> all;
  for (size_t i = 0; i < samples.size(); ++i) {
    T.push_back(samples[i].T_base_head * T_head_cam * samples[i].T_cam_pattern);
    all.push_back(static_cast<int>(i));
  }
  if (T.empty()) return Transform::Identity();
  const Transform first = Mean(T, all);
  const auto res = HeadEyeResiduals(samples, T_head_cam, first);
  std::vector<double> rot, tr;
  for (const auto& r : res) {
    rot.push_back(r.rotation_deg);
    tr.push_back(r.translation_mm);
  }
  const double mr = Median(rot), mt = Median(tr);
  std::vector<int> inliers;
  for (const auto& r : res)
    if (r.rotation_deg <= 3 * mr + 1e-12 && r.translation_mm <= 3 * mt + 1e-12) inliers.push_back(r.sample);
  if (inliers.size() * 2 < T.size() || inliers.size() == T.size()) return first;
  return Mean(T, inliers);
}

void FinishHeadEyeResult(const std::vector<HeadEyeSample>& samples, HeadEyeResult* result,
                         bool keep_base_pattern) {
  if (!keep_base_pattern) result->T_base_pattern = MeanBasePattern(samples, result->T_head_cam);
  result->residuals = HeadEyeResiduals(samples, result->T_head_cam, result->T_base_pattern);
  double sr = 0, st = 0;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (size_t i = 0; i < samples.size(); ++i) {
    const auto& r = result->residuals[i];
    sr += r.rotation_deg * r.rotation_deg;
    st += r.translation_mm * r.translation_mm;
    const Eigen::Vector3d p =
        (samples[i].T_base_head * result->T_head_cam * samples[i].T_cam_pattern).translation();
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double n = std::max<size_t>(1, samples.size());
  result->rms_rotation_deg = std::sqrt(sr / n);
  result->rms_translation_mm = std::sqrt(st / n);
  result->spread_mm = samples.empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(hi - lo);
}

namespace {

// Regularised lower incomplete gamma P(a, x): series below a + 1, Lentz's
// continued fraction for Q = 1 − P above.
double GammaP(double a, double x) {
  if (x <= 0) return 0;
  const double log_front = a * std::log(x) - x - std::lgamma(a);
  if (x < a + 1) {
    double term = 1.0 / a, sum = term;
    for (int k = 1; k < 1000 && std::abs(term) > 1e-16 * std::abs(sum); ++k) {
      term *= x / (a + k);
      sum += term;
    }
    return std::min(1.0, sum * std::exp(log_front));
  }
  constexpr double kTiny = 1e-300;
  double b = x + 1 - a, c = 1 / kTiny, d = 1 / b, h = d;
  for (int k = 1; k < 1000; ++k) {
    const double an = -k * (k - a);
    b += 2;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1 / d;
    const double step = d * c;
    h *= step;
    if (std::abs(step - 1) < 1e-16) break;
  }
  return std::max(0.0, 1.0 - std::exp(log_front) * h);
}

// Regularised incomplete beta I_x(a, b) (continued fraction, Lentz).
double BetaCf(double a, double b, double x) {
  constexpr double kTiny = 1e-300;
  double c = 1, d = 1 - (a + b) * x / (a + 1);
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1 / d;
  double h = d;
  for (int m = 1; m < 1000; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((a + m2 - 1) * (a + m2));
    d = 1 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1 / d;
    h *= d * c;
    aa = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1));
    d = 1 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1 / d;
    const double step = d * c;
    h *= step;
    if (std::abs(step - 1) < 1e-16) break;
  }
  return h;
}

double BetaI(double a, double b, double x) {
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  const double front = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) +
                                b * std::log1p(-x));
  if (x < (a + 1) / (a + b + 2)) return front * BetaCf(a, b, x) / a;
  return 1 - front * BetaCf(b, a, 1 - x) / b;
}

// Quantile of F(d1, d2) through the beta distribution.
double FQuantile(double p, double d1, double d2) {
  double lo = 0, hi = 1;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (BetaI(0.5 * d1, 0.5 * d2, mid) < p ? lo : hi) = mid;
  }
  const double x = 0.5 * (lo + hi);
  return (d2 / d1) * x / std::max(1e-300, 1 - x);
}

}  // namespace

double ChiSquareQuantile(double p, int dof) {
  p = std::min(std::max(p, 1e-15), 1 - 1e-15);
  const double a = 0.5 * std::max(1, dof);
  double lo = 0, hi = std::max(10.0, 2.0 * dof);
  while (GammaP(a, hi / 2) < p) hi *= 2;
  for (int it = 0; it < 200 && hi - lo > 1e-12 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (GammaP(a, mid / 2) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::vector<int> FindOutlierSamples(const std::vector<HeadEyeSampleResidual>& residuals, double alpha) {
  // Below these floors nobody cares (and noise-free data flag nothing).
  constexpr double kFloorDeg = 0.01, kFloorMm = 0.01;
  const int n = static_cast<int>(residuals.size());
  if (n < 4) return {};
  const double p_sample = 1.0 - alpha / n;  // Bonferroni over the samples
  // The residuals of T_base_pattern are seldom isotropic (lever arms, a neck
  // with 2 joints): a full covariance is used as soon as F(3, m − 3) has 3
  // denominator degrees of freedom.
  constexpr int kMinFull = 6;
  auto flags = [&](auto vec, double floor) {
    std::vector<Eigen::Vector3d> v;
    for (const auto& r : residuals) v.push_back(vec(r));
    // 1. Robust start: 1.4826·MAD of the components about each axis's median;
    //    samples far beyond it (4x the χ² bound in variance) are set aside
    //    so that they cannot inflate the scale used to judge the others.
    Eigen::Vector3d med;
    for (int k = 0; k < 3; ++k) {
      std::vector<double> axis;
      for (const auto& x : v) axis.push_back(x[k]);
      med[k] = Median(axis);
    }
    std::vector<double> dev;
    for (const auto& x : v)
      for (int k = 0; k < 3; ++k) dev.push_back(std::abs(x[k] - med[k]));
    const double s0 = 1.4826 * Median(dev);
    const double loose = 4 * ChiSquareQuantile(p_sample, 3);
    std::vector<bool> inlier(n, true);
    for (int i = 0; i < n; ++i) inlier[i] = s0 <= 0 || (v[i] - med).squaredNorm() <= loose * s0 * s0;
    // 2. Each sample against the others' inliers (leave-one-out), so its own
    //    residual does not mask it: d = x_i − mean, and with the m others'
    //    covariance S, d S⁻¹ d follows a scaled F with the residual's 3
    //    degrees of freedom: (m+1)(m−1)·3 / (m(m−3)) · F(3, m−3). With fewer
    //    than 6 others S's shape is unknown: ‖d‖² / (tr S / 3) is compared
    //    with the bound valid for any shape, (1 + 1/m)·3 · F(1, m−1).
    // 3. And practically large: 3x the median distance from the median (for
    //    isotropic Gaussian noise that alone is p ≈ 1e-4), so that a tiny
    //    variance in one direction (a 2-joint neck confines the residuals)
    //    cannot make an ordinary-sized residual an "outlier".
    std::vector<double> dist;
    for (const auto& x : v) dist.push_back((x - med).norm());
    const double typical = Median(dist);
    std::vector<bool> out(n, false);
    for (int i = 0; i < n; ++i) {
      if (v[i].norm() <= floor || (v[i] - med).norm() <= 3 * typical) continue;
      std::vector<int> others;
      for (int j = 0; j < n; ++j)
        if (j != i && inlier[j]) others.push_back(j);
      const int m = static_cast<int>(others.size());
      if (m < 3) continue;
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (int j : others) mean += v[j] / m;
      Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
      for (int j : others) S += (v[j] - mean) * (v[j] - mean).transpose() / (m - 1);
      const Eigen::Vector3d d = v[i] - mean;
      double stat, bound;
      if (m >= kMinFull && S.determinant() > 1e-12 * std::pow(S.trace() / 3, 3)) {
        stat = d.dot(S.ldlt().solve(d));
        bound = 3.0 * (m + 1) * (m - 1) / (m * (m - 3.0)) * FQuantile(p_sample, 3, m - 3);
      } else {
        const double s2 = S.trace() / 3;
        if (s2 <= 0) {
          out[i] = true;
          continue;
        }
        // Too few samples to know the covariance's shape: the bound that holds
        // for any shape (the worst case, all variance along one direction).
        stat = d.squaredNorm() / s2;
        bound = 3.0 * (1 + 1.0 / m) * FQuantile(p_sample, 1, m - 1.0);
      }
      out[i] = stat > bound;
    }
    return out;
  };
  const auto rot = flags([](const HeadEyeSampleResidual& r) { return r.rotation_error_deg; }, kFloorDeg);
  const auto tr = flags([](const HeadEyeSampleResidual& r) { return r.translation_error_mm; }, kFloorMm);
  std::vector<int> out;
  for (int i = 0; i < n; ++i)
    if (rot[i] || tr[i]) out.push_back(residuals[i].sample);
  return out;
}

}  // namespace vgrasp
