// pose_estimator `shape_constraint` (the chapter's monocular method),
// `shape_constraint_stereo` (our default: both cameras' chapter estimates,
// fused, refined on both images — the Ceres part is stereo_refine.cpp) and
// `stereo_triangulation` (the chapter's baseline), plus what they share:
// flags, residuals and covariance. No OpenCV or Ceres headers here.
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

#include "components.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/perception/rectangle_pose.h"

namespace vgrasp::perception {

void CommonEstimatorParams::AddTo(ParamSchema& s) {
  s.Number("pixel_sigma", 0.3, "corner noise σ (px) assumed for the covariance")
      .Number("fronto_parallel_deg", 5,
              "flag near_fronto_parallel when the mark's normal is within this angle of the line of sight")
      .Number("symmetry_margin_deg", 10,
              "flag symmetry_ambiguous when the runner-up symmetric equivalent is this close to the choice");
}

CommonEstimatorParams CommonEstimatorParams::From(const Value& p) {
  CommonEstimatorParams c;
  c.pixel_sigma = p.GetDouble("pixel_sigma", c.pixel_sigma);
  c.fronto_parallel_deg = p.GetDouble("fronto_parallel_deg", c.fronto_parallel_deg);
  c.symmetry_margin_deg = p.GetDouble("symmetry_margin_deg", c.symmetry_margin_deg);
  if (!(c.pixel_sigma > 0)) p.At("pixel_sigma").Fail("pixel_sigma must be > 0");
  return c;
}

namespace {

std::array<Eigen::Vector2d, 4> PositiveOrder(const std::array<Eigen::Vector2d, 4>& c) {
  std::array<Eigen::Vector2d, 4> q = c;
  if (SignedArea(q) < 0) std::swap(q[1], q[3]);
  return q;
}

std::array<Eigen::Vector2d, 4> Shift(const std::array<Eigen::Vector2d, 4>& c, int s) {
  std::array<Eigen::Vector2d, 4> q;
  for (int i = 0; i < 4; ++i) q[i] = c[(i + s) % 4];
  return q;
}

void AddFlag(PoseEstimate* est, const std::string& f) {
  for (const auto& x : est->flags)
    if (x == f) return;
  est->flags.push_back(f);
}

}  // namespace

bool CheckObservation(const RectangleObservation& obs, bool stereo, PoseEstimate* est) {
  if (!(obs.width_mm > 0) || !(obs.height_mm > 0)) {
    est->message = "rectangle size must be positive";
    return false;
  }
  if (!obs.left || !obs.left_quad) {
    est->message = "no left camera or no left quadrilateral";
    return false;
  }
  if (stereo && (!obs.right || !obs.right_quad)) {
    est->message = "no right camera or no right quadrilateral";
    return false;
  }
  return true;
}

std::array<Eigen::Vector2d, 4> MatchRightCorners(const RectangleObservation& obs,
                                                 const Transform& T_left_rect) {
  // The right quad's cyclic shift whose corners, triangulated with the left
  // ones, reproject best: pure stereo geometry, so a poor monocular estimate
  // cannot mismatch the corners. T_left_rect only orders the left corners.
  const auto q = PositiveOrder(obs.right_quad->corners);
  const auto model = RectangleCorners(obs.width_mm, obs.height_mm);
  std::array<Eigen::Vector2d, 4> left;
  for (int i = 0; i < 4; ++i) {
    const auto px = obs.left->Project(T_left_rect * model[i]);
    left[i] = px ? *px : Eigen::Vector2d::Zero();
  }
  // Snap the projected left corners to the observed ones (same order).
  const auto lq = PositiveOrder(obs.left_quad->corners);
  for (auto& l : left) {
    int bi = 0;
    for (int j = 1; j < 4; ++j)
      if ((lq[j] - l).squaredNorm() < (lq[bi] - l).squaredNorm()) bi = j;
    l = lq[bi];
  }
  double best = std::numeric_limits<double>::infinity();
  int bs = 0;
  for (int s = 0; s < 4; ++s) {
    double e = 0;
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector2d& r = q[(i + s) % 4];
      const Eigen::Vector3d P = TriangulateMidpoint(obs.left->Unproject(left[i]), obs.right->Unproject(r), obs.T_right_left);
      const auto pl = obs.left->Project(P);
      const auto pr = obs.right->Project(obs.T_right_left * P);
      e += (pl && pr) ? (*pl - left[i]).squaredNorm() + (*pr - r).squaredNorm() : 1e12;
    }
    if (e < best) best = e, bs = s;
  }
  return Shift(q, bs);
}

void FinishEstimate(const RectangleObservation& obs, const CommonEstimatorParams& cp,
                    double symmetry_margin_rad, PoseEstimate* est) {
  const double w = obs.width_mm, h = obs.height_mm;
  est->residuals_px.clear();
  if (est->left_corners) {
    for (double r : CornerResidualsPx(est->T_cam_rect, w, h, *obs.left, *est->left_corners))
      est->residuals_px.push_back(r);
  }
  const bool stereo = est->right_corners && obs.right;
  if (stereo) {
    for (double r : CornerResidualsPx(obs.T_right_left * est->T_cam_rect, w, h, *obs.right, *est->right_corners))
      est->residuals_px.push_back(r);
  }
  double ss = 0;
  for (double r : est->residuals_px) ss += r * r;
  est->rms_px = est->residuals_px.empty() ? 0 : std::sqrt(ss / est->residuals_px.size());
  est->covariance = CornerPoseCovariance(est->T_cam_rect, w, h, *obs.left, stereo ? obs.right : nullptr,
                                         stereo ? &obs.T_right_left : nullptr, cp.pixel_sigma);
  const Eigen::Vector3d a = est->T_cam_rect.linear().col(2);
  const Eigen::Vector3d p = est->T_cam_rect.translation();
  const double tilt = std::acos(std::clamp(a.dot(p.normalized()), -1.0, 1.0));
  if (tilt < RadFromDeg(cp.fronto_parallel_deg)) AddFlag(est, "near_fronto_parallel");
  if (symmetry_margin_rad < RadFromDeg(cp.symmetry_margin_deg)) AddFlag(est, "symmetry_ambiguous");
  if ((obs.left_quad && obs.left_quad->occluded_corner) || (obs.right_quad && obs.right_quad->occluded_corner))
    AddFlag(est, "occluded_corner");
  est->ok = true;
}

namespace {

class ShapeConstraint : public PoseEstimator {
 public:
  explicit ShapeConstraint(const Value& p) : cp_(CommonEstimatorParams::From(p)) {}
  PoseEstimate Estimate(const RectangleObservation& obs) const override {
    PoseEstimate est;
    if (!CheckObservation(obs, false, &est)) return est;
    const ResolvedRectangle r =
        ResolveRectangle(obs.left_quad->corners, *obs.left, obs.width_mm, obs.height_mm, obs.prior_T_cam_rect);
    if (!r.ok) {
      est.message = r.message;
      return est;
    }
    est.T_cam_rect = r.T_cam_rect;
    est.left_corners = r.corners;
    if (std::abs(obs.width_mm - obs.height_mm) > 1e-6 && r.side_assignment_ratio < 1.5)
      AddFlag(&est, "side_assignment_uncertain");
    FinishEstimate(obs, cp_, r.symmetry_margin_rad, &est);
    return est;
  }

 private:
  CommonEstimatorParams cp_;
};

class ShapeConstraintStereo : public PoseEstimator {
 public:
  explicit ShapeConstraintStereo(const Value& p)
      : cp_(CommonEstimatorParams::From(p)),
        fallback_(p.GetBool("monocular_fallback", true)),
        refine_(p.GetBool("refine", true)),
        max_iterations_(static_cast<int>(p.GetInt("max_iterations", 20))) {}

  PoseEstimate Estimate(const RectangleObservation& obs) const override {
    PoseEstimate est;
    if (!CheckObservation(obs, false, &est)) return est;
    const bool have_right = obs.right && obs.right_quad;
    if (!have_right && !fallback_) {
      est.message = "no right camera or no right quadrilateral (monocular_fallback is off)";
      return est;
    }
    const double w = obs.width_mm, h = obs.height_mm;
    const ResolvedRectangle rl = ResolveRectangle(obs.left_quad->corners, *obs.left, w, h, obs.prior_T_cam_rect);
    if (!rl.ok) {
      est.message = "left: " + rl.message;
      return est;
    }
    est.left_corners = rl.corners;
    Transform T = rl.T_cam_rect;
    if (have_right) {
      // The right camera's own chapter estimate, with corners matched to the
      // left ones (so both sit on the same symmetric branch), mapped into left.
      const auto rc = MatchRightCorners(obs, rl.T_cam_rect);
      est.right_corners = rc;
      std::array<Eigen::Vector2d, 4> xn;
      for (int i = 0; i < 4; ++i) xn[i] = obs.right->Unproject(rc[i]).head<2>();
      const ShapeConstraintSolution sr = SolveShapeConstraint(xn, w, h);
      // Starting points: the fused chapter estimates, each camera's alone, and
      // the triangulated corners' rigid fit (immune to the monocular tilt flip
      // that far, noisy views can give). The one that reprojects best is refined;
      // if the result still fits badly, the others are refined too.
      std::vector<Transform> inits;
      if (sr.ok) {
        const Transform T_r = obs.T_right_left.inverse() * sr.T_cam_rect;
        const Eigen::Quaterniond qa(rl.T_cam_rect.linear()), qb(T_r.linear());
        inits.push_back(MakeTransform(qa.slerp(0.5, qb).toRotationMatrix(),
                                      0.5 * (rl.T_cam_rect.translation() + T_r.translation())));
        inits.push_back(T_r);
      } else {
        AddFlag(&est, "right_estimate_failed");
      }
      inits.push_back(rl.T_cam_rect);
      {
        const auto model = RectangleCorners(w, h);
        std::vector<Eigen::Vector3d> M(model.begin(), model.end()), P(4);
        for (int i = 0; i < 4; ++i)
          P[i] = TriangulateMidpoint(obs.left->Unproject((*est.left_corners)[i]), obs.right->Unproject(rc[i]),
                                     obs.T_right_left);
        const Transform T_tri = FitRigid(M, P);
        if (T_tri.linear().allFinite() && T_tri.translation().z() > 0) inits.push_back(T_tri);
      }
      auto cost = [&](const Transform& Tc) {
        double c = 0;
        for (double r : CornerResidualsPx(Tc, w, h, *obs.left, *est.left_corners)) c += std::isfinite(r) ? r * r : 1e12;
        for (double r : CornerResidualsPx(obs.T_right_left * Tc, w, h, *obs.right, rc)) c += std::isfinite(r) ? r * r : 1e12;
        return c;
      };
      std::sort(inits.begin(), inits.end(), [&](const Transform& a, const Transform& b) { return cost(a) < cost(b); });
      T = inits.front();
      if (refine_) {
        double best = std::numeric_limits<double>::infinity();
        for (size_t k = 0; k < inits.size(); ++k) {
          const RefineResult rr = RefineStereo(obs, inits[k], *est.left_corners, &*est.right_corners, max_iterations_);
          if (!rr.ok) continue;
          const double c = cost(rr.T_left_rect);
          if (c < best) best = c, T = rr.T_left_rect;
          if (std::sqrt(best / 8) < 1.0) break;  // RMS under 1 px: the global minimum
        }
        if (!std::isfinite(best)) AddFlag(&est, "refinement_failed");
      }
    } else {
      AddFlag(&est, "monocular_fallback");
      if (refine_) {
        const RefineResult rr = RefineStereo(obs, T, *est.left_corners, nullptr, max_iterations_);
        if (rr.ok) T = rr.T_left_rect;
      }
    }
    est.T_cam_rect = T;
    if (std::abs(w - h) > 1e-6 && rl.side_assignment_ratio < 1.5) AddFlag(&est, "side_assignment_uncertain");
    FinishEstimate(obs, cp_, rl.symmetry_margin_rad, &est);
    return est;
  }

 private:
  CommonEstimatorParams cp_;
  bool fallback_, refine_;
  int max_iterations_;
};

class StereoTriangulation : public PoseEstimator {
 public:
  explicit StereoTriangulation(const Value& p) : cp_(CommonEstimatorParams::From(p)) {}
  PoseEstimate Estimate(const RectangleObservation& obs) const override {
    PoseEstimate est;
    if (!CheckObservation(obs, true, &est)) return est;
    const double w = obs.width_mm, h = obs.height_mm;
    const auto lq = PositiveOrder(obs.left_quad->corners);
    const auto rq0 = PositiveOrder(obs.right_quad->corners);
    // Correspondence: the right shift whose triangulated points reproject best.
    double best = std::numeric_limits<double>::infinity();
    std::vector<Eigen::Vector3d> P(4);
    std::array<Eigen::Vector2d, 4> rq = rq0;
    for (int s = 0; s < 4; ++s) {
      const auto rs = Shift(rq0, s);
      std::vector<Eigen::Vector3d> Ps(4);
      double e = 0;
      for (int i = 0; i < 4; ++i) {
        Ps[i] = TriangulateMidpoint(obs.left->Unproject(lq[i]), obs.right->Unproject(rs[i]), obs.T_right_left);
        const auto pl = obs.left->Project(Ps[i]);
        const auto pr = obs.right->Project(obs.T_right_left * Ps[i]);
        e += (pl && pr) ? (*pl - lq[i]).squaredNorm() + (*pr - rs[i]).squaredNorm() : 1e12;
      }
      if (e < best) best = e, P = Ps, rq = rs;
    }
    if (!(best < 1e11)) {
      est.message = "triangulated corners are behind a camera";
      return est;
    }
    // Fit the known rectangle (rigid, no scale); the shift decides which side is the width.
    const auto model = RectangleCorners(w, h);
    const std::vector<Eigen::Vector3d> M(model.begin(), model.end());
    double bf = std::numeric_limits<double>::infinity();
    int bt = 0;
    Transform T;
    for (int t = 0; t < 4; ++t) {
      std::vector<Eigen::Vector3d> Pt(4);
      for (int i = 0; i < 4; ++i) Pt[i] = P[(i + t) % 4];
      const Transform Tt = FitRigid(M, Pt);
      double e = 0;
      for (int i = 0; i < 4; ++i) e += (Tt * M[i] - Pt[i]).squaredNorm();
      if (e < bf - 1e-9) bf = e, bt = t, T = Tt;
    }
    double margin = 0;
    const Transform Tc = CanonicalRectanglePose(T, w, h, obs.prior_T_cam_rect, &margin);
    const Transform S = T.inverse() * Tc;
    est.T_cam_rect = Tc;
    est.left_corners = ReorderForSymmetry(Shift(lq, bt), S, w, h);
    est.right_corners = ReorderForSymmetry(Shift(rq, bt), S, w, h);
    FinishEstimate(obs, cp_, margin, &est);
    return est;
  }

 private:
  CommonEstimatorParams cp_;
};

}  // namespace

ParamSchema ShapeConstraintSchema() {
  ParamSchema s;
  CommonEstimatorParams::AddTo(s);
  return s;
}
std::unique_ptr<PoseEstimator> MakeShapeConstraint(const Value& p) {
  return std::make_unique<ShapeConstraint>(p);
}

ParamSchema ShapeConstraintStereoSchema() {
  ParamSchema s;
  CommonEstimatorParams::AddTo(s);
  s.Bool("monocular_fallback", true, "with no right quadrilateral, answer from the left camera (flagged)")
      .Bool("refine", true, "refine the fused estimate on both images' corner reprojection (Ceres)")
      .Integer("max_iterations", 20, "Levenberg-Marquardt iterations of the refinement");
  return s;
}
std::unique_ptr<PoseEstimator> MakeShapeConstraintStereo(const Value& p) {
  return std::make_unique<ShapeConstraintStereo>(p);
}

ParamSchema StereoTriangulationSchema() {
  ParamSchema s;
  CommonEstimatorParams::AddTo(s);
  return s;
}
std::unique_ptr<PoseEstimator> MakeStereoTriangulation(const Value& p) {
  return std::make_unique<StereoTriangulation>(p);
}

}  // namespace vgrasp::perception
