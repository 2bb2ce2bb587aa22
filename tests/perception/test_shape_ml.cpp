// The maximum-likelihood rectangle estimators shape_ml_stereo and shape_ml on
// exact synthetic measurements: edge samples on the true projected sides (ideal
// px) and corners through the chapter rig's lens, optionally with a common
// outward edge offset and Gaussian noise. Ground truth is exact; the noise
// tolerances are multiples of the Cramér–Rao bound of the measurement each
// estimator uses (computed here, independently of the plugin).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <random>

#include "perception_fixtures.h"
#include "plugin_loader.h"
#include "vgrasp/error.h"
#include "vgrasp/io/yaml.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/perception/feature_detector.h"
#include "vgrasp/perception/pose_estimator.h"

namespace vgrasp {
namespace {

using namespace vgrasp::testing;

struct Rig {
  std::unique_ptr<CameraModel> left = ChapterLeft(), right = ChapterRight();
  Transform T_rl = ChapterTRightLeft();
};

constexpr int kSamplesPerSide = 40;

// Ideal pixels of a camera-frame point.
Eigen::Vector2d Ideal(const CameraModel& cam, const Eigen::Vector3d& p) {
  const Eigen::Vector4d k = cam.intrinsics();
  return {k[0] * p.x() / p.z() + k[2], k[1] * p.y() / p.z() + k[3]};
}

// Sample j of side s (corner s → s+1) of the rectangle at T_cam_rect, ideal px.
Eigen::Vector2d SidePoint(const CameraModel& cam, const Transform& T, double w, double h, int s, int j) {
  const auto X = RectangleCorners(w, h);
  const double t = (j + 0.5) / kSamplesPerSide * 0.8 + 0.1;  // away from the corners, as the detector
  return Ideal(cam, T * (X[s] + t * (X[(s + 1) % 4] - X[s])));
}

// The outward unit normal of side s in ideal px (canonical order: positive area).
Eigen::Vector2d OutwardNormal(const CameraModel& cam, const Transform& T, double w, double h, int s) {
  const auto X = RectangleCorners(w, h);
  const Eigen::Vector2d d = Ideal(cam, T * X[(s + 1) % 4]) - Ideal(cam, T * X[s]);
  return Eigen::Vector2d(d.y(), -d.x()).normalized();
}

// A detector's quad: edge samples moved `offset_px` outward plus noise σ, the
// corners as the intersections of the sides' least-squares lines (as
// rect_vertices makes them), starting at vertex `shift`.
Quad MakeQuad(const CameraModel& cam, const Transform& T, double w, double h, double offset_px, double sigma,
              std::mt19937* rng, int shift) {
  std::normal_distribution<double> N(0, 1);
  std::array<std::vector<Eigen::Vector2d>, 4> pts;
  std::array<Eigen::Vector3d, 4> lines;  // homogeneous, ideal px
  for (int s = 0; s < 4; ++s) {
    const Eigen::Vector2d n = OutwardNormal(cam, T, w, h, s);
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (int j = 0; j < kSamplesPerSide; ++j) {
      pts[s].push_back(SidePoint(cam, T, w, h, s, j) + (offset_px + (sigma > 0 ? sigma * N(*rng) : 0)) * n);
      c += pts[s].back() / kSamplesPerSide;
    }
    Eigen::Matrix2d S = Eigen::Matrix2d::Zero();
    for (const auto& p : pts[s]) S += (p - c) * (p - c).transpose();
    const Eigen::Vector2d nl = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(S).eigenvectors().col(0);
    lines[s] = Eigen::Vector3d(nl.x(), nl.y(), -nl.dot(c));
  }
  Quad q;
  for (int i = 0; i < 4; ++i) {
    const int k = (i + shift) % 4;
    const Eigen::Vector3d x = lines[(k + 3) % 4].cross(lines[k]);
    q.ideal_corners[i] = x.head<2>() / x.z();
    q.corners[i] = cam.DistortPixel(q.ideal_corners[i]);
    q.side_points[i] = pts[k];
  }
  return q;
}

RectangleObservation Observe(const Rig& rig, const Transform& T, double w, double h, double offset_px,
                             double sigma, std::mt19937* rng, bool edges = true, int shift = 0) {
  RectangleObservation o;
  o.width_mm = w;
  o.height_mm = h;
  o.left = rig.left.get();
  o.right = rig.right.get();
  o.T_right_left = rig.T_rl;
  o.left_quad = MakeQuad(*rig.left, T, w, h, offset_px, sigma, rng, shift);
  o.right_quad = MakeQuad(*rig.right, rig.T_rl * T, w, h, offset_px, sigma, rng, (shift + 1) % 4);
  if (!edges)
    for (auto* q : {&*o.left_quad, &*o.right_quad})
      for (auto& s : q->side_points) s.clear();
  return o;
}

std::unique_ptr<PoseEstimator> Estimator(const std::string& name, const Value& p = Value::Map()) {
  return PerceptionRegistry().Create<PoseEstimator>(name, p);
}

// The Cramér–Rao bound of the edge-sample measurement: every sample's distance
// to its projected side (noise σ along the normal), parameters the right
// perturbation [v; ω] of T and, when `offset`, the common edge offset δ.
// Returns the covariance's pose block (mm², rad²).
Matrix6d EdgeCrb(const Rig& rig, const Transform& T, double w, double h, double sigma, bool stereo, bool offset) {
  const int np = offset ? 7 : 6;
  auto distances = [&](const Eigen::VectorXd& x) {
    const Transform Tx = T * ExpSe3(x.head<6>());
    std::vector<double> d;
    for (int c = 0; c < (stereo ? 2 : 1); ++c) {
      const CameraModel& cam = c ? *rig.right : *rig.left;
      const Transform Tc = c ? rig.T_rl * Tx : Tx, Tt = c ? rig.T_rl * T : T;
      const auto X = RectangleCorners(w, h);
      for (int s = 0; s < 4; ++s) {
        const Eigen::Vector2d a = Ideal(cam, Tc * X[s]), n = OutwardNormal(cam, Tc, w, h, s);
        for (int j = 0; j < kSamplesPerSide; ++j)
          d.push_back(n.dot(SidePoint(cam, Tt, w, h, s, j) - a) - (offset ? x(6) : 0));
      }
    }
    return Eigen::Map<Eigen::VectorXd>(d.data(), d.size()).eval();
  };
  const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(np);
  Eigen::MatrixXd J(distances(x0).size(), np);
  for (int k = 0; k < np; ++k) {
    Eigen::VectorXd e = x0;
    const double step = k < 3 ? 1e-4 : (k < 6 ? 1e-6 : 1e-6);
    e(k) = step;
    J.col(k) = (distances(e) - distances(-e)) / (2 * step);
  }
  const Eigen::MatrixXd C = sigma * sigma * (J.transpose() * J).inverse();
  return C.topLeftCorner<6, 6>();
}

double RmsRotationBound(const Matrix6d& C) { return std::sqrt(C.block<3, 3>(3, 3).trace()); }
double RmsTranslationBound(const Matrix6d& C) { return std::sqrt(C.block<3, 3>(0, 0).trace()); }

Value WithOffset() {
  Value p = Value::Map();
  p.Set("estimate_edge_offset", true);
  return p;
}

TEST(ShapeMlStereo, ExactFromExactEdgesOrCornersAnyStartingVertex) {
  Rig rig;
  auto est = Estimator("shape_ml_stereo", WithOffset());
  for (const Transform& T : {MarkPose(900, RadFromDeg(30), RadFromDeg(40), RadFromDeg(5), {20, 10}),
                             MarkPose(1800, RadFromDeg(55), RadFromDeg(100), RadFromDeg(-15), {-60, 40}),
                             MarkPose(600, 0, 0, 0)}) {
    for (bool edges : {true, false}) {
      for (int shift = 0; shift < 4; ++shift) {
        const PoseEstimate e = est->Estimate(Observe(rig, T, 140, 100, 0, 0, nullptr, edges, shift));
        ASSERT_TRUE(e.ok) << e.message;
        const PoseDifference d = CompareRectanglePoses(T, e.T_cam_rect, 140, 100);
        // Exact data: only the lens's Newton inverse (1e-12 px) and the solver's
        // tolerances (1e-12) separate the answer from the truth.
        EXPECT_LT(d.rotation_rad, 1e-7) << "edges " << edges << " shift " << shift;
        EXPECT_LT(d.translation_mm, 1e-5) << "edges " << edges << " shift " << shift;
        EXPECT_LT(e.rms_px, 1e-5);
        EXPECT_EQ(e.edge_offset_px.has_value(), edges);
        if (edges) EXPECT_NEAR(*e.edge_offset_px, 0, 1e-7);
      }
    }
  }
}

TEST(ShapeMlStereo, EstimatesAnEdgeOffsetThatAFixedSizeFitReadsAsDepth) {
  // Every detected edge 0.05 px outside the true one (e.g. a blur the detector
  // does not model). With the offset in the model the pose stays exact; the
  // fixed-size edge fit of shape_constraint_stereo sees a larger rectangle,
  // i.e. a nearer one: Δz ≈ z·δ/(half the side in px) ≈ 1.7 mm here.
  Rig rig;
  const Transform T = MarkPose(1500, RadFromDeg(35), RadFromDeg(60), RadFromDeg(5), {30, -20});
  const RectangleObservation obs = Observe(rig, T, 100, 100, 0.05, 0, nullptr);
  const PoseEstimate e = Estimator("shape_ml_stereo", WithOffset())->Estimate(obs);
  ASSERT_TRUE(e.ok) << e.message;
  ASSERT_TRUE(e.edge_offset_px.has_value());
  EXPECT_NEAR(*e.edge_offset_px, 0.05, 1e-6);
  EXPECT_LT(CompareRectanglePoses(T, e.T_cam_rect, 100, 100).translation_mm, 1e-4);
  EXPECT_LT(CompareRectanglePoses(T, e.T_cam_rect, 100, 100).rotation_rad, 1e-7);
  const PoseEstimate b = Estimator("shape_constraint_stereo")->Estimate(obs);
  ASSERT_TRUE(b.ok);
  EXPECT_GT(CompareRectanglePoses(T, b.T_cam_rect, 100, 100).translation_mm, 0.5);
  // Told there is no offset (the default), shape_ml_stereo is biased the same way.
  const PoseEstimate c = Estimator("shape_ml_stereo")->Estimate(obs);
  ASSERT_TRUE(c.ok);
  EXPECT_GT(CompareRectanglePoses(T, c.T_cam_rect, 100, 100).translation_mm, 0.5);
}

TEST(ShapeMlStereo, NoisyEdgesReachTheCramerRaoBoundOfTheEdgeModel) {
  // σ = 0.1 px per edge sample, 40 samples a side. The bound is that of the
  // measurement the estimator uses: both images' edge samples, pose + offset.
  // 300 trials: an RMS is uncertain by ~4 %; 1.15x leaves room for that and
  // for the non-linearity. (Measured: ~1.0x.)
  Rig rig;
  const Transform T = MarkPose(1200, RadFromDeg(30), RadFromDeg(70), RadFromDeg(5), {30, -20});
  const double sigma = 0.1;
  const Matrix6d crb = EdgeCrb(rig, T, 100, 100, sigma, true, true);
  auto est = Estimator("shape_ml_stereo", WithOffset());
  std::mt19937 rng(7);
  double ss_r = 0, ss_p = 0;
  const int trials = 300;
  for (int k = 0; k < trials; ++k) {
    RectangleObservation obs = Observe(rig, T, 100, 100, 0, sigma, &rng);
    obs.prior_T_cam_rect = T;
    const PoseEstimate e = est->Estimate(obs);
    ASSERT_TRUE(e.ok) << e.message;
    const PoseDifference d = ComparePoses(T, e.T_cam_rect);
    ss_r += d.rotation_rad * d.rotation_rad;
    ss_p += d.translation_mm * d.translation_mm;
  }
  const double rr = std::sqrt(ss_r / trials), rp = std::sqrt(ss_p / trials);
  std::cout << "shape_ml_stereo: rot " << rr / RmsRotationBound(crb) << "x CRB, pos " << rp / RmsTranslationBound(crb)
            << "x CRB\n";
  EXPECT_LT(rr, 1.15 * RmsRotationBound(crb));
  EXPECT_LT(rp, 1.15 * RmsTranslationBound(crb));
  // The default (no offset: the size informs the depth) against its own bound,
  // which is lower: estimating δ costs precision when there is no bias.
  const Matrix6d crb0 = EdgeCrb(rig, T, 100, 100, sigma, true, false);
  EXPECT_LT(RmsTranslationBound(crb0), RmsTranslationBound(crb));
  auto fixed = Estimator("shape_ml_stereo");
  std::mt19937 rng0(7);
  ss_p = ss_r = 0;
  for (int k = 0; k < trials; ++k) {
    RectangleObservation obs = Observe(rig, T, 100, 100, 0, sigma, &rng0);
    obs.prior_T_cam_rect = T;
    const PoseEstimate e = fixed->Estimate(obs);
    ASSERT_TRUE(e.ok) << e.message;
    const PoseDifference d = ComparePoses(T, e.T_cam_rect);
    ss_r += d.rotation_rad * d.rotation_rad;
    ss_p += d.translation_mm * d.translation_mm;
  }
  EXPECT_LT(std::sqrt(ss_r / trials), 1.15 * RmsRotationBound(crb0));
  EXPECT_LT(std::sqrt(ss_p / trials), 1.15 * RmsTranslationBound(crb0));
}

TEST(ShapeMl, ExactFromExactDataWithBothPlanarSolutions) {
  Rig rig;
  auto est = Estimator("shape_ml");
  for (const Transform& T : {MarkPose(900, RadFromDeg(30), RadFromDeg(40), RadFromDeg(5), {20, 10}),
                             MarkPose(2000, RadFromDeg(12), RadFromDeg(100), RadFromDeg(-15), {-60, 40})}) {
    for (bool edges : {true, false}) {
      RectangleObservation obs = Observe(rig, T, 140, 100, 0, 0, nullptr, edges, 1);
      obs.right = nullptr;
      obs.right_quad.reset();
      const PoseEstimate e = est->Estimate(obs);
      ASSERT_TRUE(e.ok) << e.message;
      const PoseDifference d = CompareRectanglePoses(T, e.T_cam_rect, 140, 100);
      EXPECT_LT(d.rotation_rad, 1e-7) << "edges " << edges;
      EXPECT_LT(d.translation_mm, 1e-5) << "edges " << edges;
      // The other planar solution is reported when it is a minimum of its own
      // (always under weak perspective: far and little tilted), tilted the other way...
      if (T.translation().z() > 1500) ASSERT_TRUE(e.alternative.has_value());
      if (!e.alternative) continue;
      EXPECT_GT(CompareRectanglePoses(T, *e.alternative, 140, 100).rotation_rad, RadFromDeg(5));
      // ...and flagged ambiguous exactly when it reprojects within ambiguity_px (0.3).
      double ss = 0;
      for (double r : CornerResidualsPx(*e.alternative, 140, 100, *rig.left, *e.left_corners)) ss += r * r;
      const bool close = std::sqrt(ss / 4) < 0.3;
      const bool flagged = std::find(e.flags.begin(), e.flags.end(), "ambiguous") != e.flags.end();
      EXPECT_EQ(flagged, close) << "alternative corner rms " << std::sqrt(ss / 4);
    }
  }
}

TEST(ShapeMl, CornerNoiseAtTheBoundAndNoWorseThanIppe) {
  // Corners with independent noise σ = 0.3 px (no edge samples): the ML fit of
  // the corners reaches the corner model's bound (1.15x allows the ~4 % of 300
  // trials); IPPE on the same trials is the peer (paired, so 5 % is a margin
  // for the remaining differences, not for sampling).
  Rig rig;
  const Transform T = MarkPose(900, RadFromDeg(35), RadFromDeg(60), RadFromDeg(5), {30, -20});
  const double sigma = 0.3;
  const Matrix6d crb = CornerPoseCovariance(T, 100, 100, *rig.left, nullptr, nullptr, sigma);
  auto ml = Estimator("shape_ml"), ippe = Estimator("ippe");
  std::mt19937 rng(5);
  std::normal_distribution<double> N(0, sigma);
  double ml_r = 0, ml_p = 0, ip_r = 0, ip_p = 0;
  const int trials = 300;
  for (int k = 0; k < trials; ++k) {
    RectangleObservation obs;
    obs.left = rig.left.get();
    obs.prior_T_cam_rect = T;
    Quad q;
    const auto c = TrueCorners(*rig.left, T, 100, 100);
    for (int i = 0; i < 4; ++i) {
      q.corners[i] = c[i] + Eigen::Vector2d(N(rng), N(rng));
      q.ideal_corners[i] = rig.left->UndistortPixel(q.corners[i]);
    }
    obs.left_quad = q;
    const PoseEstimate a = ml->Estimate(obs), b = ippe->Estimate(obs);
    ASSERT_TRUE(a.ok && b.ok);
    const PoseDifference da = ComparePoses(T, a.T_cam_rect), db = ComparePoses(T, b.T_cam_rect);
    ml_r += da.rotation_rad * da.rotation_rad, ml_p += da.translation_mm * da.translation_mm;
    ip_r += db.rotation_rad * db.rotation_rad, ip_p += db.translation_mm * db.translation_mm;
  }
  const double rr = std::sqrt(ml_r / trials), rp = std::sqrt(ml_p / trials);
  std::cout << "shape_ml: rot " << rr / RmsRotationBound(crb) << "x CRB (ippe " << std::sqrt(ip_r / trials) / RmsRotationBound(crb)
            << "x), pos " << rp / RmsTranslationBound(crb) << "x CRB (ippe "
            << std::sqrt(ip_p / trials) / RmsTranslationBound(crb) << "x)\n";
  EXPECT_LT(rr, 1.15 * RmsRotationBound(crb));
  EXPECT_LT(rp, 1.15 * RmsTranslationBound(crb));
  EXPECT_LT(ml_r, 1.05 * 1.05 * ip_r);
  EXPECT_LT(ml_p, 1.05 * 1.05 * ip_p);
}

TEST(ShapeMl, EdgesBeatCornersOnTheSameMeasurements) {
  // One camera, noisy edge samples (σ = 0.15 px): fitting the samples is the
  // ML answer; fitting the corners made from them (the same data) ignores that
  // adjacent corners share a side and that long sides are better measured.
  // Its error must be within 1.15x of the edge model's bound (300 trials).
  Rig rig;
  const Transform T = MarkPose(800, RadFromDeg(40), RadFromDeg(20), RadFromDeg(5), {30, -20});
  const double sigma = 0.15;
  const Matrix6d crb = EdgeCrb(rig, T, 140, 100, sigma, false, false);
  Value corners_only = Value::Map();
  corners_only.Set("use_edges", false);
  auto edges = Estimator("shape_ml"), corners = Estimator("shape_ml", corners_only);
  std::mt19937 rng(11);
  double e_r = 0, e_p = 0, c_r = 0;
  const int trials = 300;
  for (int k = 0; k < trials; ++k) {
    RectangleObservation obs = Observe(rig, T, 140, 100, 0, sigma, &rng);
    obs.right = nullptr;
    obs.right_quad.reset();
    obs.prior_T_cam_rect = T;
    const PoseEstimate a = edges->Estimate(obs), b = corners->Estimate(obs);
    ASSERT_TRUE(a.ok && b.ok);
    const PoseDifference da = ComparePoses(T, a.T_cam_rect), db = ComparePoses(T, b.T_cam_rect);
    e_r += da.rotation_rad * da.rotation_rad, e_p += da.translation_mm * da.translation_mm;
    c_r += db.rotation_rad * db.rotation_rad;
  }
  EXPECT_LT(std::sqrt(e_r / trials), 1.15 * RmsRotationBound(crb));
  EXPECT_LT(std::sqrt(e_p / trials), 1.15 * RmsTranslationBound(crb));
  EXPECT_LE(e_r, c_r);
}

std::string CreateError(const std::string& kind, const std::string& name, const std::string& yaml) {
  try {
    const Value p = ParseYaml(yaml, "p.yaml");
    if (kind == "pose_estimator") PerceptionRegistry().Create<PoseEstimator>(name, p);
    else PerceptionRegistry().Create<FeatureDetector>(name, p);
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kConfig) << e.what();
    return e.what();
  }
  return "";
}

TEST(PerceptionOptions, BadValuesAreConfigErrorsNamingTheKey) {
  using ::testing::HasSubstr;
  EXPECT_THAT(CreateError("pose_estimator", "shape_ml_stereo", "max_iterations: 0\n"),
              HasSubstr("'max_iterations' must be in [1,"));
  EXPECT_THAT(CreateError("pose_estimator", "shape_ml_stereo", "pixel_sigma: .nan\n"),
              HasSubstr("'pixel_sigma' must be a finite number"));
  EXPECT_THAT(CreateError("pose_estimator", "shape_ml", "ambiguity_px: -1\n"), HasSubstr("'ambiguity_px' must be >= 0"));
  EXPECT_THAT(CreateError("pose_estimator", "shape_ml", "use_edge: true\n"), HasSubstr("unknown parameter 'use_edge'"));
  EXPECT_THAT(CreateError("pose_estimator", "ippe", "fronto_parallel_deg: 95\n"),
              HasSubstr("'fronto_parallel_deg' must be in [0, 90]"));
  EXPECT_THAT(CreateError("pose_estimator", "shape_constraint_stereo", "refine: yes please\n"),
              HasSubstr("'refine' must be"));
  EXPECT_THAT(CreateError("feature_detector", "rect_vertices", "min_boundary_fraction: 1.5\n"),
              HasSubstr("'min_boundary_fraction' must be in (0, 1]"));
  EXPECT_THAT(CreateError("feature_detector", "rect_vertices", "color: custom\n"),
              HasSubstr("custom needs hue_deg"));
  EXPECT_THAT(CreateError("feature_detector", "color_marks", "hue_deg: [10, 20, 30]\n"), HasSubstr("'hue_deg'"));
  EXPECT_THAT(CreateError("feature_detector", "color_marks", "sat_min: 300\n"),
              HasSubstr("'sat_min' must be in [0, 255]"));
  EXPECT_THAT(CreateError("pose_estimator", "shape_ml_stereo", "max_iterations: 0\n"), HasSubstr("p.yaml:1"));
}

}  // namespace
}  // namespace vgrasp
