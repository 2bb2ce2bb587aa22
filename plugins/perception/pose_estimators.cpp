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
              "flag symmetry_ambiguous when the runner-up symmetric equivalent is this close to the choice")
      .Bool("sigma_from_residuals", false,
            "scale the covariance by the a-posteriori corner noise (residual sum of squares over its "
            "degrees of freedom) instead of the fixed pixel_sigma");
}

CommonEstimatorParams CommonEstimatorParams::From(const Value& p) {
  CommonEstimatorParams c;
  c.pixel_sigma = p.GetDouble("pixel_sigma", c.pixel_sigma);
  c.fronto_parallel_deg = p.GetDouble("fronto_parallel_deg", c.fronto_parallel_deg);
  c.symmetry_margin_deg = p.GetDouble("symmetry_margin_deg", c.symmetry_margin_deg);
  c.sigma_from_residuals = p.GetBool("sigma_from_residuals", c.sigma_from_residuals);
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
  // The a-posteriori σ: 2 coordinates per residual, 6 pose parameters. With one
  // camera (8 coordinates, 2 degrees of freedom) it is very uncertain, so it is
  // used for stereo estimates only; the fixed pixel_sigma otherwise.
  double sigma = cp.pixel_sigma;
  const int dof = 2 * static_cast<int>(est->residuals_px.size()) - 6;
  if (cp.sigma_from_residuals && stereo && dof > 0 && std::isfinite(ss))
    sigma = std::max(1e-3, std::sqrt(ss / dof));  // (floor: exact corners are not infinitely certain)
  est->covariance = CornerPoseCovariance(est->T_cam_rect, w, h, *obs.left, stereo ? obs.right : nullptr,
                                         stereo ? &obs.T_right_left : nullptr, sigma);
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
        edges_(p.GetBool("refine_edges", true)),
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
    bool switched = false;  // stereo chose the other side assignment
    double symmetry_margin = rl.symmetry_margin_rad;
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
      auto cost_for = [&](const Transform& Tc, const std::array<Eigen::Vector2d, 4>& L,
                          const std::array<Eigen::Vector2d, 4>& R) {
        double c = 0;
        for (double r : CornerResidualsPx(Tc, w, h, *obs.left, L)) c += std::isfinite(r) ? r * r : 1e12;
        for (double r : CornerResidualsPx(obs.T_right_left * Tc, w, h, *obs.right, R)) c += std::isfinite(r) ? r * r : 1e12;
        return c;
      };
      const std::array<Eigen::Vector2d, 4> L0 = *est.left_corners;
      auto cost = [&](const Transform& Tc) { return cost_for(Tc, L0, rc); };
      std::sort(inits.begin(), inits.end(), [&](const Transform& a, const Transform& b) { return cost(a) < cost(b); });
      T = inits.front();
      double best = cost(T);
      if (refine_) {
        best = std::numeric_limits<double>::infinity();
        for (size_t k = 0; k < inits.size(); ++k) {
          const RefineResult rr = RefineStereo(obs, inits[k], L0, &rc, max_iterations_);
          if (!rr.ok) continue;
          const double c = cost(rr.T_left_rect);
          if (c < best) best = c, T = rr.T_left_rect;
          if (std::sqrt(best / 8) < 1.0) break;  // RMS under 1 px: the global minimum
        }
        if (!std::isfinite(best)) AddFlag(&est, "refinement_failed"), best = cost(T);
      }
      // The other side assignment (width along the other pair of sides): one
      // camera's shape can mistake a strongly foreshortened width for the height
      // (140 x 100 at 60 degrees), both images together cannot. Seeded by the
      // triangulated corners under that assignment; kept only if it fits better.
      if (std::abs(w - h) > 1e-6) {
        const std::array<Eigen::Vector2d, 4> L1 = Shift(L0, 1), R1 = Shift(rc, 1);
        const auto model = RectangleCorners(w, h);
        std::vector<Eigen::Vector3d> M(model.begin(), model.end()), P(4);
        for (int i = 0; i < 4; ++i)
          P[i] = TriangulateMidpoint(obs.left->Unproject(L1[i]), obs.right->Unproject(R1[i]), obs.T_right_left);
        Transform T1 = FitRigid(M, P);
        if (T1.linear().allFinite() && T1.translation().z() > 0) {
          double c1 = cost_for(T1, L1, R1);
          if (refine_) {
            const RefineResult rr = RefineStereo(obs, T1, L1, &R1, max_iterations_);
            if (rr.ok) T1 = rr.T_left_rect, c1 = cost_for(T1, L1, R1);
          }
          if (c1 < best) {
            double margin = 0;
            const Transform Tc = CanonicalRectanglePose(T1, w, h, obs.prior_T_cam_rect, &margin);
            const Transform S = T1.inverse() * Tc;
            est.left_corners = ReorderForSymmetry(L1, S, w, h);
            est.right_corners = ReorderForSymmetry(R1, S, w, h);
            symmetry_margin = margin;
            if (c1 > best / 1.5) AddFlag(&est, "side_assignment_uncertain");
            switched = true;
            T = Tc;
          } else if (best > c1 / 1.5) {
            AddFlag(&est, "side_assignment_uncertain");
          }
        }
      }
      // Final step: the same fit on the sides' sub-pixel edge samples (the
      // measurements the corners were made from): long, well-measured sides
      // count for more than short foreshortened ones, and the corner errors'
      // correlation (adjacent corners share a side) is no longer ignored.
      if (refine_ && edges_) {
        const RefineResult re = RefineStereoEdges(obs, T, max_iterations_);
        // (kept unless its corner reprojection is clearly worse: a safety net
        // against a wrong side association)
        const auto& L = *est.left_corners;
        const auto& R = *est.right_corners;
        if (re.ok && std::sqrt(cost_for(re.T_left_rect, L, R) / 8) < std::sqrt(cost_for(T, L, R) / 8) + 0.5)
          T = re.T_left_rect;
      }
    } else {
      AddFlag(&est, "monocular_fallback");
      if (refine_) {
        const RefineResult rr = RefineStereo(obs, T, *est.left_corners, nullptr, max_iterations_);
        if (rr.ok) T = rr.T_left_rect;
      }
    }
    est.T_cam_rect = T;
    if (!have_right && std::abs(w - h) > 1e-6 && rl.side_assignment_ratio < 1.5)
      AddFlag(&est, "side_assignment_uncertain");
    FinishEstimate(obs, cp_, switched ? symmetry_margin : rl.symmetry_margin_rad, &est);
    return est;
  }

 private:
  CommonEstimatorParams cp_;
  bool fallback_, refine_, edges_;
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
      .Bool("refine_edges", true,
            "finally refine on the sides' sub-pixel edge samples (point-to-line) when the detector gave them")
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
