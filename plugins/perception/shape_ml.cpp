// pose_estimator `shape_ml` (the monocular default) and `shape_ml_stereo` (the
// stereo default): the chapter's closed form (and, in stereo, the triangulated
// corners' rigid fit) as the start, then the maximum-likelihood pose on the
// measurements the detector made — the sides' sub-pixel edge samples — with the
// rectangle's size fixed (rectangle_fit.h). In stereo, a common offset of the
// detected edges along their normals can be estimated with the pose
// (estimate_edge_offset): a detector's edge bias would otherwise be read as a
// change of size, i.e. of depth — off by default, rect_vertices being unbiased.
// docs/algorithms.md, "shape_ml_stereo" and "shape_ml".
#include <cmath>
#include <limits>

#include "components.h"
#include "estimator_common.h"
#include "rectangle_fit.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/perception/rectangle_pose.h"

namespace vgrasp::perception {
namespace {

// The seed of the second planar solution: the plane's normal mirrored about the
// line of sight to its centre (Rot(v, π) · R · Rz(π) maps every corner to the
// mirror image, along v, of the first solution's: the same image under weak
// perspective, so the same corner order).
Transform MirrorSeed(const Transform& T) {
  const Eigen::Vector3d v = T.translation().normalized();
  const Eigen::Matrix3d Rv = 2 * v * v.transpose() - Eigen::Matrix3d::Identity();
  return MakeTransform(Rv * T.linear() * RotZ(M_PI), T.translation());
}

// Fills v->sides from the quad's edge samples, sides associated under T_cam_rect.
bool SetSides(const Quad& q, const Transform& T_cam_rect, double w, double h, FitView* v) {
  std::array<int, 4> m;
  if (!AssociateSides(q, *v->camera, T_cam_rect, w, h, &m)) return false;
  for (int k = 0; k < 4; ++k) v->sides[k] = SideStatistics(q.side_points[m[k]]);
  return true;
}

double CornerRms(const std::vector<FitView>& views, double w, double h, const Transform& T) {
  return std::sqrt(CornerCost(views, w, h, T) / (4.0 * views.size()));
}

class ShapeMl : public PoseEstimator {
 public:
  explicit ShapeMl(const ShapeMlOptions& o) : o_(o) {}

  PoseEstimate Estimate(const RectangleObservation& obs) const override {
    PoseEstimate est;
    if (!CheckObservation(obs, false, &est)) return est;
    const double w = obs.width_mm, h = obs.height_mm;
    const ResolvedRectangle r = ResolveRectangle(obs.left_quad->corners, *obs.left, w, h, obs.prior_T_cam_rect);
    if (!r.ok) {
      est.message = r.message;
      return est;
    }
    std::vector<FitView> views(1);
    views[0].camera = obs.left;
    views[0].corners = r.corners;
    const bool edges = o_.use_edges && SetSides(*obs.left_quad, r.T_cam_rect, w, h, &views[0]);
    const FitMeasurement m = edges ? FitMeasurement::kEdges : FitMeasurement::kCorners;
    // Both planar solutions, each refined from its own seed.
    RectangleFitResult a = FitRectangle(views, w, h, m, false, r.T_cam_rect, o_.max_iterations);
    RectangleFitResult b = FitRectangle(views, w, h, m, false, MirrorSeed(r.T_cam_rect), o_.max_iterations);
    if (!a.ok || (b.ok && b.cost < a.cost)) std::swap(a, b);
    Transform T = r.T_cam_rect;
    if (a.ok) T = a.T_left_rect;
    else AddFlag(&est, "refinement_failed");
    double margin = 0;
    const Transform Tc = CanonicalRectanglePose(T, w, h, obs.prior_T_cam_rect, &margin);
    est.left_corners = ReorderForSymmetry(r.corners, T.inverse() * Tc, w, h);
    est.T_cam_rect = Tc;
    // A second solution only if it is a different minimum (near fronto-parallel
    // both seeds end in the same one).
    if (a.ok && b.ok && RotationDistance(a.T_left_rect.linear(), b.T_left_rect.linear()) > 1e-3) {
      est.alternative = CanonicalRectanglePose(b.T_left_rect, w, h, Tc);
      if (CornerRms(views, w, h, b.T_left_rect) - CornerRms(views, w, h, a.T_left_rect) < o_.ambiguity_px)
        AddFlag(&est, "ambiguous");
    }
    if (std::abs(w - h) > 1e-6 && r.side_assignment_ratio < 1.5) AddFlag(&est, "side_assignment_uncertain");
    FinishEstimate(obs, o_.common, margin, &est);
    return est;
  }

 private:
  ShapeMlOptions o_;
};

class ShapeMlStereo : public PoseEstimator {
 public:
  explicit ShapeMlStereo(const ShapeMlStereoOptions& o) : o_(o), mono_(MonoOptions(o)) {}

  PoseEstimate Estimate(const RectangleObservation& obs) const override {
    PoseEstimate est;
    if (!CheckObservation(obs, false, &est)) return est;
    if (!obs.right || !obs.right_quad) {
      if (!o_.monocular_fallback) {
        est.message = "no right camera or no right quadrilateral (monocular_fallback is off)";
        return est;
      }
      est = mono_.Estimate(obs);
      if (est.ok) AddFlag(&est, "monocular_fallback");
      return est;
    }
    const double w = obs.width_mm, h = obs.height_mm;
    const ResolvedRectangle rl = ResolveRectangle(obs.left_quad->corners, *obs.left, w, h, obs.prior_T_cam_rect);
    if (!rl.ok) {
      est.message = "left: " + rl.message;
      return est;
    }
    // One hypothesis per side assignment (which pair of sides is the width):
    // the corners in that order, and its starting poses.
    const Corners R0 = MatchRightCorners(obs, rl.T_cam_rect);
    std::vector<Hypothesis> hyp;
    for (int a = 0; a < (std::abs(w - h) > 1e-6 ? 2 : 1); ++a) hyp.push_back(Start(obs, rl, R0, a));
    if (hyp.size() == 2 && hyp[1].init_cost < hyp[0].init_cost) std::swap(hyp[0], hyp[1]);
    Refine(obs, &hyp[0]);
    // The other assignment is refined only when its start is competitive: with
    // two cameras a wrong width/height assignment does not fit the triangulated
    // corners (its start is far worse).
    if (hyp.size() == 2 && hyp[1].init_cost < 4 * hyp[0].init_cost) {
      Refine(obs, &hyp[1]);
      if (hyp[1].cost < hyp[0].cost) std::swap(hyp[0], hyp[1]);
      if (hyp[1].cost < 1.5 * hyp[0].cost) AddFlag(&est, "side_assignment_uncertain");
    }
    const Hypothesis& best = hyp[0];
    if (!best.fit.ok) {
      est.message = "the maximum-likelihood fit failed from every start";
      return est;
    }
    double margin = 0;
    const Transform& T = best.fit.T_left_rect;
    const Transform Tc = CanonicalRectanglePose(T, w, h, obs.prior_T_cam_rect, &margin);
    const Transform S = T.inverse() * Tc;
    est.T_cam_rect = Tc;
    est.left_corners = ReorderForSymmetry(best.views[0].corners, S, w, h);
    est.right_corners = ReorderForSymmetry(best.views[1].corners, S, w, h);
    if (best.used_edges && o_.estimate_edge_offset) est.edge_offset_px = best.fit.edge_offset_px;
    FinishEstimate(obs, o_.common, margin, &est);
    return est;
  }

 private:
  struct Hypothesis {
    std::vector<FitView> views;    // left, right: corners in this assignment's order
    std::vector<Transform> inits;  // best start first
    double init_cost = std::numeric_limits<double>::infinity();
    RectangleFitResult fit;
    double cost = std::numeric_limits<double>::infinity();  // corner cost of fit (px²)
    bool used_edges = false;
  };

  static ShapeMlOptions MonoOptions(const ShapeMlStereoOptions& o) {
    ShapeMlOptions m;
    m.common = o.common;
    m.use_edges = o.use_edges;
    m.max_iterations = o.max_iterations;
    return m;
  }

  // Assignment a: both quads' corners shifted by a. Starts: the triangulated
  // corners' rigid fit (immune to the monocular tilt flip of far, noisy views)
  // and, for the left camera's own assignment, its chapter estimate.
  Hypothesis Start(const RectangleObservation& obs, const ResolvedRectangle& rl, const Corners& R0, int a) const {
    Hypothesis hy;
    hy.views.resize(2);
    hy.views[0].camera = obs.left;
    hy.views[0].corners = ShiftCorners(rl.corners, a);
    hy.views[1].camera = obs.right;
    hy.views[1].T_cam_left = obs.T_right_left;
    hy.views[1].corners = ShiftCorners(R0, a);
    const auto model = RectangleCorners(obs.width_mm, obs.height_mm);
    std::vector<Eigen::Vector3d> M(model.begin(), model.end()), P(4);
    for (int i = 0; i < 4; ++i) P[i] = TriangulatePixels(obs, hy.views[0].corners[i], hy.views[1].corners[i]);
    const Transform T_tri = FitRigid(M, P);
    if (T_tri.matrix().allFinite() && T_tri.translation().z() > 0) hy.inits.push_back(T_tri);
    if (a == 0) hy.inits.push_back(rl.T_cam_rect);
    std::vector<double> cost;
    for (const Transform& T : hy.inits) cost.push_back(CornerCost(hy.views, obs.width_mm, obs.height_mm, T));
    if (cost.size() == 2 && cost[1] < cost[0]) std::swap(hy.inits[0], hy.inits[1]), std::swap(cost[0], cost[1]);
    if (!cost.empty()) hy.init_cost = cost[0];
    return hy;
  }

  // The fit from the best start; the next start too if that one ends far from
  // the corners (RMS over 1 px: a local minimum).
  void Refine(const RectangleObservation& obs, Hypothesis* hy) const {
    const double w = obs.width_mm, h = obs.height_mm;
    for (const Transform& T0 : hy->inits) {
      const bool edges = o_.use_edges && SetSides(*obs.left_quad, T0, w, h, &hy->views[0]) &&
                         SetSides(*obs.right_quad, obs.T_right_left * T0, w, h, &hy->views[1]);
      RectangleFitResult f;
      if (edges) f = FitRectangle(hy->views, w, h, FitMeasurement::kEdges, o_.estimate_edge_offset, T0, o_.max_iterations);
      // (corners when there are no edge samples, or as a safety net should the
      // edge fit leave the corners — a wrong side association)
      double c = f.ok ? CornerCost(hy->views, w, h, f.T_left_rect) : std::numeric_limits<double>::infinity();
      const bool used_edges = f.ok && std::sqrt(c / 8) < 1.0 + std::sqrt(hy->init_cost / 8);
      if (!used_edges) {
        f = FitRectangle(hy->views, w, h, FitMeasurement::kCorners, false, T0, o_.max_iterations);
        c = f.ok ? CornerCost(hy->views, w, h, f.T_left_rect) : std::numeric_limits<double>::infinity();
      }
      if (f.ok && c < hy->cost) hy->fit = f, hy->cost = c, hy->used_edges = used_edges;
      if (std::sqrt(hy->cost / 8) < 1.0) return;
    }
  }

  ShapeMlStereoOptions o_;
  ShapeMl mono_;
};

}  // namespace

ParamSchema ShapeMlSchema() { return SchemaFor<ShapeMlOptions>(); }
std::unique_ptr<PoseEstimator> MakeShapeMl(const Value& p) {
  return std::make_unique<ShapeMl>(OptionsFromValue<ShapeMlOptions>(p, "pose_estimator/shape_ml"));
}

ParamSchema ShapeMlStereoSchema() { return SchemaFor<ShapeMlStereoOptions>(); }
std::unique_ptr<PoseEstimator> MakeShapeMlStereo(const Value& p) {
  return std::make_unique<ShapeMlStereo>(OptionsFromValue<ShapeMlStereoOptions>(p, "pose_estimator/shape_ml_stereo"));
}

}  // namespace vgrasp::perception
