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
#include "estimator_common.h"
#include "stereo_refine.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/perception/rectangle_pose.h"

namespace vgrasp::perception {

namespace {

class ShapeConstraint : public PoseEstimator {
 public:
  explicit ShapeConstraint(const PlainEstimatorOptions& o) : cp_(o.common) {}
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
  CommonEstimatorOptions cp_;
};

class ShapeConstraintStereo : public PoseEstimator {
 public:
  explicit ShapeConstraintStereo(const ShapeConstraintStereoOptions& o)
      : cp_(o.common),
        fallback_(o.monocular_fallback),
        refine_(o.refine),
        edges_(o.refine_edges),
        max_iterations_(o.max_iterations) {}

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
          P[i] = TriangulatePixels(obs, (*est.left_corners)[i], rc[i]);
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
        const std::array<Eigen::Vector2d, 4> L1 = ShiftCorners(L0, 1), R1 = ShiftCorners(rc, 1);
        const auto model = RectangleCorners(w, h);
        std::vector<Eigen::Vector3d> M(model.begin(), model.end()), P(4);
        for (int i = 0; i < 4; ++i)
          P[i] = TriangulatePixels(obs, L1[i], R1[i]);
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
  CommonEstimatorOptions cp_;
  bool fallback_, refine_, edges_;
  int max_iterations_;
};

class StereoTriangulation : public PoseEstimator {
 public:
  explicit StereoTriangulation(const PlainEstimatorOptions& o) : cp_(o.common) {}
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
      const auto rs = ShiftCorners(rq0, s);
      std::vector<Eigen::Vector3d> Ps(4);
      double e = 0;
      for (int i = 0; i < 4; ++i) {
        Ps[i] = TriangulatePixels(obs, lq[i], rs[i]);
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
    est.left_corners = ReorderForSymmetry(ShiftCorners(lq, bt), S, w, h);
    est.right_corners = ReorderForSymmetry(ShiftCorners(rq, bt), S, w, h);
    FinishEstimate(obs, cp_, margin, &est);
    return est;
  }

 private:
  CommonEstimatorOptions cp_;
};

}  // namespace

ParamSchema ShapeConstraintSchema() { return SchemaFor<PlainEstimatorOptions>(); }
std::unique_ptr<PoseEstimator> MakeShapeConstraint(const Value& p) {
  return std::make_unique<ShapeConstraint>(OptionsFromValue<PlainEstimatorOptions>(p, "pose_estimator/shape_constraint"));
}

ParamSchema ShapeConstraintStereoSchema() { return SchemaFor<ShapeConstraintStereoOptions>(); }
std::unique_ptr<PoseEstimator> MakeShapeConstraintStereo(const Value& p) {
  return std::make_unique<ShapeConstraintStereo>(
      OptionsFromValue<ShapeConstraintStereoOptions>(p, "pose_estimator/shape_constraint_stereo"));
}

ParamSchema StereoTriangulationSchema() { return SchemaFor<PlainEstimatorOptions>(); }
std::unique_ptr<PoseEstimator> MakeStereoTriangulation(const Value& p) {
  return std::make_unique<StereoTriangulation>(
      OptionsFromValue<PlainEstimatorOptions>(p, "pose_estimator/stereo_triangulation"));
}

}  // namespace vgrasp::perception
