// vgrasp simulate head-eye --motions N --out DIR [--seed S] [--scenario S] [--force] [--json]
// A head-eye calibration data set measured from simulated images (issue 4,
// item 5). The simulator (robot_backend `sim`) moves the head over N+1 poses in
// front of the scenario's chessboard (world.boards[0]) — with the neck, or, when
// the scenario has a robot.head_carrier (scenario `headeye_carrier`), with the
// manipulator that holds the neck, as in the chapter's experiment; at each pose, with the
// head still, the head_left and head_right images are taken, the chessboard
// corners found (cv::findChessboardCorners + cv::cornerSubPix), and the pattern
// pose in the LEFT camera (= rig frame) measured from BOTH images with the
// BELIEVED rig: optimal triangulation of every matched corner, a rigid fit of
// the board to the 3-D corners (Umeyama), then Gauss–Newton on the pose
// minimising the reprojection error in both images (the maximum-likelihood
// board pose under isotropic pixel noise). T_base_head comes from the BELIEVED
// kinematics (carrier and neck) at the observed joint angles. Writes DIR/dataset.yaml (our
// format, mm) and DIR/truth.yaml (the simulator's TRUE T_head_cam and
// T_base_pattern). Units: mm, rad. docs/cli.md, "simulate head-eye".
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <random>
#include <sstream>

#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "subcommand.h"
#include "vgrasp/calib/head_eye_dataset.h"
#include "vgrasp/camera/stereo_rig.h"
#include "vgrasp/camera/triangulation.h"
#include "vgrasp/engine/robot_model.h"
#include "vgrasp/error.h"
#include "vgrasp/io/resources.h"
#include "vgrasp/io/yaml.h"
#include "vgrasp/math/rigid_transform.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/plugin/registry.h"
#include "vgrasp/robot/robot_backend.h"

namespace vgrasp::cli {
namespace {

namespace fs = std::filesystem;

struct SimulateHeadEyeOptions {
  int motions = 0;
  std::string out;
  int64_t seed = -1;
  std::string scenario = "headeye";
};

// The calibration target as the user declares it (rows x cols inner corners,
// square size); its POSE is never read from the scenario except for truth.yaml.
struct BoardGeometry {
  std::string name;
  int rows = 6, cols = 9;
  double square_mm = 30;
  std::vector<Eigen::Vector3d> points;  // index r * cols + c → (c·s, r·s, 0), board frame
};

BoardGeometry ReadBoard(const Value& scenario, const std::string& spec) {
  const Value* world = scenario.Find("world");
  const Value* boards = world ? world->Find("boards") : nullptr;
  if (!boards || !boards->IsList() || boards->size() == 0)
    throw Error(ExitCode::kConfig,
                "scenario '" + spec + "' has no calibration board (world.boards); see resources/scenarios/headeye.yaml",
                world ? world->where() : scenario.where());
  const Value& b = (*boards)[0];
  BoardGeometry g;
  // Defaults as in the simulator's BoardSpec (plugins/sim/sim_scenario.h).
  g.name = b.GetString("name", "board_0");
  g.rows = static_cast<int>(b.GetInt("rows", g.rows));
  g.cols = static_cast<int>(b.GetInt("cols", g.cols));
  g.square_mm = b.GetDouble("square", g.square_mm);
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c) g.points.emplace_back(c * g.square_mm, r * g.square_mm, 0.0);
  return g;
}

// Uniform in [0, 1) from the raw 64-bit engine (portable across standard
// libraries, unlike std::uniform_real_distribution): same seed, same poses.
double Uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// N+1 distinct neck poses on a ring around the start pose, visited in steps of
// the golden angle (137.5°): each motion is a large swing whose direction in the
// (yaw, pitch) plane turns by 137.5° from the previous one, so the motion
// rotation axes (a mix of the yaw axis and the pitch axis) are never parallel.
// Amplitudes keep the board inside both head images (±7° yaw, ±6° pitch for
// the headeye scenario's board at ~1.1 m).
std::vector<Eigen::Vector2d> NeckPoses(int count, const Eigen::Vector2d& q0, uint64_t seed) {
  constexpr double kGoldenAngle = 2.399963229728653;  // rad
  const double yaw_amp = RadFromDeg(7.0), pitch_amp = RadFromDeg(6.0);
  std::mt19937_64 rng(seed ^ 0x68656164657965ULL);  // "headeye"
  const double phase = 2 * M_PI * Uniform01(rng);
  std::vector<Eigen::Vector2d> poses;
  for (int k = 0; k < count; ++k) {
    const double frac = std::fmod(k * 0.6180339887498949, 1.0);
    const double r = 0.65 + 0.35 * frac;  // distinct radii as well as angles
    const double phi = phase + k * kGoldenAngle;
    const Eigen::Vector2d jitter(RadFromDeg(0.3) * (2 * Uniform01(rng) - 1), RadFromDeg(0.3) * (2 * Uniform01(rng) - 1));
    poses.push_back(q0 + Eigen::Vector2d(yaw_amp * r * std::cos(phi), pitch_amp * r * std::sin(phi)) + jitter);
  }
  return poses;
}

// Carrier poses (a scenario with robot.head_carrier): `count` carrier joint
// vectors. Each aims the left camera at the board's centre — located from the
// measurement at the start pose through the BELIEVED T_head_cam — from a
// position up to ±100 mm from the start in each base axis, rolled about the line
// of sight by up to ±30° and aimed up to ±4° off the centre, so the motion
// rotation axes point in every direction (the neck gives yaw/pitch only). A
// candidate is kept when the carrier's IK (believed chain) reaches it and the
// predicted board lies inside both images with a 40 px margin, facing the
// camera within 50°, and the motion from the previous pose rotates at least 8°
// (small rotations carry little axis information). Deterministic for a seed.
std::vector<Eigen::VectorXd> CarrierPoses(const RobotModel& model, const StereoRig& rig, const BoardGeometry& b,
                                          const Eigen::Vector2d& neck_q, const Eigen::VectorXd& q_start,
                                          const Transform& T_cam_pattern_start, int count, uint64_t seed) {
  const Transform T_base_cam0 = model.T_base_head(neck_q, q_start) * model.T_head_cam;
  const Transform T_base_pattern = T_base_cam0 * T_cam_pattern_start;  // believed
  const Eigen::Vector3d centre =
      T_base_pattern * Eigen::Vector3d((b.cols - 1) * b.square_mm / 2, (b.rows - 1) * b.square_mm / 2, 0);
  const Transform T_neck = model.neck.Forward(neck_q);
  std::mt19937_64 rng(seed ^ 0x63617272696572ULL);  // "carrier"
  auto uniform = [&](double half_width) { return half_width * (2 * Uniform01(rng) - 1); };
  auto board_visible = [&](const Transform& T_cam_pattern) {
    const Eigen::Vector3d normal = T_cam_pattern.linear().col(2);
    const Eigen::Vector3d sight = (T_cam_pattern * Eigen::Vector3d::Zero()).normalized();
    if (std::abs(normal.dot(sight)) < std::cos(RadFromDeg(50))) return false;
    const double margin = 40;
    for (const auto& p : b.points) {
      const Eigen::Vector3d p_l = T_cam_pattern * p;
      const auto ul = rig.left().Project(p_l), ur = rig.right().Project(rig.T_right_left() * p_l);
      if (!ul || !ur) return false;
      for (const auto& [u, cam] : {std::pair{*ul, &rig.left()}, std::pair{*ur, &rig.right()}})
        if (u.x() < margin || u.y() < margin || u.x() > cam->width() - margin || u.y() > cam->height() - margin)
          return false;
    }
    return true;
  };
  std::vector<Eigen::VectorXd> poses;
  Eigen::VectorXd q_prev = q_start;
  Transform T_base_head_prev = model.T_base_head(neck_q, q_start);
  IkOptions ik;
  ik.seed = seed;
  for (int k = 0; k < count; ++k) {
    bool found = false;
    for (int attempt = 0; attempt < 500 && !found; ++attempt) {
      const Eigen::Vector3d p_cam = T_base_cam0.translation() + Eigen::Vector3d(uniform(100), uniform(100), uniform(100));
      const Eigen::Vector3d z = (centre - p_cam).normalized();
      // x: the start camera's x made orthogonal to the line of sight, then rolled.
      Eigen::Vector3d x = T_base_cam0.linear().col(0);
      x = (x - x.dot(z) * z).normalized();
      const Eigen::Matrix3d R_aim = RotationFromAxisAngle(z * RadFromDeg(uniform(30)));
      Eigen::Matrix3d R;
      R.col(0) = R_aim * x;
      R.col(2) = z;
      R.col(1) = z.cross(R.col(0));
      const Eigen::Matrix3d R_off = RotationFromAxisAngle(R * Eigen::Vector3d(RadFromDeg(uniform(4)), RadFromDeg(uniform(4)), 0));
      const Transform T_base_cam = MakeTransform(R_off * R, p_cam);
      const Transform T_base_root = T_base_cam * model.T_head_cam.inverse() * T_neck.inverse();
      const IkResult sol = model.head_carrier.SolveIk(T_base_root, q_prev, ik);
      if (!sol.reachable) continue;
      const Transform T_base_head = model.T_base_head(neck_q, sol.q);
      const Transform T_cam_pattern = (T_base_head * model.T_head_cam).inverse() * T_base_pattern;
      if (!board_visible(T_cam_pattern)) continue;
      if (RotationDistance(T_base_head_prev.linear(), T_base_head.linear()) < RadFromDeg(8)) continue;
      poses.push_back(sol.q);
      q_prev = sol.q;
      T_base_head_prev = T_base_head;
      found = true;
    }
    if (!found)
      throw Error(ExitCode::kTaskFailed, "head carrier: no reachable pose keeps the board in both images (pose " +
                                             std::to_string(k + 1) + " of " + std::to_string(count) + ")");
  }
  return poses;
}

cv::Mat GrayOf(const Image& img) {
  cv::Mat m(img.height, img.width, img.channels == 3 ? CV_8UC3 : CV_8UC1, const_cast<uint8_t*>(img.data()));
  cv::Mat gray;
  if (img.channels == 3) cv::cvtColor(m, gray, cv::COLOR_BGR2GRAY);
  else gray = m.clone();
  return gray;
}

double MeanAround(const cv::Mat& gray, const cv::Point2f& p) {
  const int u = static_cast<int>(std::lround(p.x)), v = static_cast<int>(std::lround(p.y));
  double sum = 0;
  int n = 0;
  for (int dv = -1; dv <= 1; ++dv)
    for (int du = -1; du <= 1; ++du) {
      const int x = u + du, y = v + dv;
      if (x < 0 || y < 0 || x >= gray.cols || y >= gray.rows) continue;
      sum += gray.at<uint8_t>(y, x);
      ++n;
    }
  return n ? sum / n : 0;
}

// OpenCV returns the corners row by row, but may start at any corner of the
// grid. Reorders them to the board frame's indexing (r * cols + c): the square
// between corners (0,0) and (1,1) is black in the simulator's board (its
// checker starts with the dark colour), and the board faces the camera (board
// x → y turns clockwise in the image, whose v axis points down).
bool CanonicalOrder(const cv::Mat& gray, const BoardGeometry& b, std::vector<cv::Point2f>* corners) {
  const int R = b.rows, C = b.cols;
  const std::vector<cv::Point2f> in = *corners;
  for (int flip = 0; flip < 4; ++flip) {
    const bool flip_r = flip & 1, flip_c = flip & 2;
    auto at = [&](int r, int c) { return in[(flip_r ? R - 1 - r : r) * C + (flip_c ? C - 1 - c : c)]; };
    const cv::Point2f dx = at(0, C - 1) - at(0, 0), dy = at(R - 1, 0) - at(0, 0);
    if (dx.x * dy.y - dx.y * dy.x >= 0) continue;  // mirrored: the face would look away
    const cv::Point2f first = (at(0, 0) + at(0, 1) + at(1, 0) + at(1, 1)) * 0.25f;
    const cv::Point2f next = (at(0, 1) + at(0, 2) + at(1, 1) + at(1, 2)) * 0.25f;
    if (MeanAround(gray, first) >= MeanAround(gray, next)) continue;  // first square must be dark
    for (int r = 0; r < R; ++r)
      for (int c = 0; c < C; ++c) (*corners)[r * C + c] = at(r, c);
    return true;
  }
  return false;
}

// Corners in board order, or an empty vector when the board is not found.
std::vector<Eigen::Vector2d> FindBoardCorners(const cv::Mat& gray, const BoardGeometry& b) {
  std::vector<cv::Point2f> corners;
  if (!cv::findChessboardCorners(gray, cv::Size(b.cols, b.rows), corners,
                                 cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE))
    return {};
  cv::cornerSubPix(gray, corners, cv::Size(5, 5), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4));
  if (!CanonicalOrder(gray, b, &corners)) return {};
  std::vector<Eigen::Vector2d> out;
  for (const auto& p : corners) out.emplace_back(p.x, p.y);
  return out;
}

struct BoardPose {
  bool ok = false;
  std::string message;
  Transform T_cam_pattern = Transform::Identity();
  double rms_px = 0;  // reprojection, both images
  // Covariance of T_cam_pattern in HeadEyeSample's coordinates [δθ; δt] (rad, mm).
  Eigen::Matrix<double, 6, 6> cov = Eigen::Matrix<double, 6, 6>::Identity();
};

// Stacked reprojection residuals (left then right, projected − measured) of
// the board at T_left_board, and optionally their Jacobian with respect to a
// LEFT perturbation T ← Exp([δt; δω]) · T.
bool Reproject(const StereoRig& rig, const BoardGeometry& b, const Transform& T_left_board,
               const std::vector<Eigen::Vector2d>& px_left, const std::vector<Eigen::Vector2d>& px_right,
               Eigen::VectorXd* r, Eigen::MatrixXd* J) {
  const int n = static_cast<int>(b.points.size());
  r->resize(4 * n);
  if (J) J->setZero(4 * n, 6);
  const Eigen::Matrix3d R_rl = rig.T_right_left().linear();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p_l = T_left_board * b.points[i];
    const Eigen::Vector3d p_r = rig.T_right_left() * p_l;
    Eigen::Matrix<double, 2, 3> Jl, Jr;
    const auto ul = rig.left().ProjectWithJacobians(p_l, &Jl, nullptr);
    const auto ur = rig.right().ProjectWithJacobians(p_r, &Jr, nullptr);
    if (!ul || !ur) return false;
    r->segment<2>(2 * i) = *ul - px_left[i];
    r->segment<2>(2 * n + 2 * i) = *ur - px_right[i];
    if (J) {
      Eigen::Matrix<double, 3, 6> dp;  // ∂p_left/∂[δt; δω] = [I, −[p]×]
      dp << Eigen::Matrix3d::Identity(), -Skew(p_l);
      J->block<2, 6>(2 * i, 0) = Jl * dp;
      J->block<2, 6>(2 * n + 2 * i, 0) = Jr * R_rl * dp;
    }
  }
  return true;
}

BoardPose MeasureBoardPose(const StereoRig& rig, const BoardGeometry& b, const std::vector<Eigen::Vector2d>& px_left,
                           const std::vector<Eigen::Vector2d>& px_right) {
  BoardPose out;
  const int n = static_cast<int>(b.points.size());
  // 1. Optimal triangulation of every corner (believed rig).
  const std::vector<Triangulation> tri = TriangulateAll(rig, px_left, px_right, TriangulationMethod::kOptimal);
  Eigen::Matrix3Xd src(3, n), dst(3, n);
  for (int i = 0; i < n; ++i) {
    if (!tri[i].ok) {
      out.message = "corner " + std::to_string(i) + " not triangulated: " + tri[i].message;
      return out;
    }
    src.col(i) = b.points[i];
    dst.col(i) = tri[i].p_left;
  }
  // 2. Rigid fit of the board to the 3-D corners (initial pose).
  Transform T(Eigen::umeyama(src, dst, false));
  T.linear() = Orthonormalize(T.linear());
  // 3. Gauss–Newton (Levenberg–Marquardt damped) on the reprojection error in both images.
  Eigen::VectorXd r;
  Eigen::MatrixXd J;
  if (!Reproject(rig, b, T, px_left, px_right, &r, &J)) {
    out.message = "board behind a camera";
    return out;
  }
  double cost = r.squaredNorm(), lambda = 1e-6;
  for (int it = 0; it < 30; ++it) {
    Eigen::Matrix<double, 6, 6> H = J.transpose() * J;
    const Eigen::Matrix<double, 6, 1> g = J.transpose() * r;
    H.diagonal() *= 1 + lambda;
    const Eigen::Matrix<double, 6, 1> delta = -H.ldlt().solve(g);
    const Transform T_new = ExpSe3(delta) * T;
    Eigen::VectorXd r_new;
    Eigen::MatrixXd J_new;
    if (Reproject(rig, b, T_new, px_left, px_right, &r_new, &J_new) && r_new.squaredNorm() < cost) {
      const bool converged = cost - r_new.squaredNorm() < 1e-12 * (1 + cost);
      T = T_new, r = r_new, J = J_new, cost = r.squaredNorm();
      lambda = std::max(lambda / 10, 1e-12);
      if (converged || delta.norm() < 1e-12) break;
    } else {
      lambda *= 10;
      if (lambda > 1e6) break;
    }
  }
  out.ok = true;
  out.T_cam_pattern = T;
  out.rms_px = std::sqrt(cost / (2.0 * n));  // per image point: |r|² summed over 2n points
  // Covariance: σ̂² (JᵀJ)⁻¹ in the left perturbation [δt; δω] of the fit, σ̂²
  // from the residuals (4n coordinates, 6 unknowns); then in the sample's
  // coordinates: δθ = Rᵀ δω (pattern axes), δt_sample = δt − [t]× δω.
  const double sigma2 = cost / std::max(1.0, 4.0 * n - 6.0);
  const Eigen::Matrix<double, 6, 6> cov_left = sigma2 * (J.transpose() * J).inverse();
  Eigen::Matrix<double, 6, 6> M = Eigen::Matrix<double, 6, 6>::Zero();
  M.block<3, 3>(0, 3) = T.linear().transpose();
  M.block<3, 3>(3, 0) = Eigen::Matrix3d::Identity();
  M.block<3, 3>(3, 3) = -Skew(T.translation());
  out.cov = M * cov_left * M.transpose();
  out.cov = 0.5 * (out.cov + out.cov.transpose()).eval();
  return out;
}

// Covariance of the BELIEVED T_base_head from joint-angle noise σ_q (rad, each
// reported joint independently), in HeadEyeSample's coordinates [δθ (head
// axes); δt (base axes)]: Σ_j σ_q² g_j g_jᵀ with g_j the pose's derivative
// with respect to joint j (numerical). Rank ≤ the number of joints.
Eigen::Matrix<double, 6, 6> RobotPoseCovariance(const RobotModel& model, const Eigen::Vector2d& neck_q,
                                                const Eigen::VectorXd& carrier_q, double sigma_q) {
  const Transform T0 = model.T_base_head(neck_q, carrier_q);
  Eigen::Matrix<double, 6, 6> C = Eigen::Matrix<double, 6, 6>::Zero();
  const int joints = 2 + static_cast<int>(carrier_q.size());
  const double h = 1e-6;  // rad
  for (int j = 0; j < joints; ++j) {
    Eigen::Vector2d qn = neck_q;
    Eigen::VectorXd qc = carrier_q;
    if (j < 2) qn[j] += h;
    else qc[j - 2] += h;
    const Transform T = model.T_base_head(qn, qc);
    Eigen::Matrix<double, 6, 1> g;
    g << AxisAngleFromRotation(T0.rotation().transpose() * T.rotation()) / h, (T.translation() - T0.translation()) / h;
    C += sigma_q * sigma_q * g * g.transpose();
  }
  return C;
}

// Drives the neck to `target` by velocity commands (deadbeat: the commanded
// velocity covers the remaining error in one control period, within the speed
// limit) until it is there and still. Returns the last observation.
Observation DriveNeck(RobotBackend& backend, const Eigen::Vector2d& target, double dt_s, double v_max,
                      double tol_rad, int arm_dof) {
  const int max_cycles = static_cast<int>(30.0 / dt_s);
  for (int i = 0; i < max_cycles; ++i) {
    const Observation o = backend.Observe();
    const Eigen::Vector2d err = target - o.neck_q;
    if (err.cwiseAbs().maxCoeff() <= tol_rad && o.neck_q_dot.isZero()) return o;
    Command c = Command::Zero(arm_dof);
    c.neck_q_dot = (err / dt_s).cwiseMax(-v_max).cwiseMin(v_max);
    if (err.cwiseAbs().maxCoeff() <= tol_rad) c.neck_q_dot.setZero();
    backend.Apply(c);
    backend.Advance(dt_s);
  }
  throw Error(ExitCode::kTaskFailed, "the neck did not reach the target pose (yaw " +
                                         std::to_string(DegFromRad(target.x())) + "°, pitch " +
                                         std::to_string(DegFromRad(target.y())) + "°) within 30 s");
}

// Drives the head carrier's joints to `target` (as DriveNeck, each joint
// within 90 % of its speed limit).
Observation DriveCarrier(RobotBackend& backend, const DhChain& carrier, const Eigen::VectorXd& target, double dt_s,
                         double tol_rad, int arm_dof) {
  const int max_cycles = static_cast<int>(60.0 / dt_s);
  for (int i = 0; i < max_cycles; ++i) {
    const Observation o = backend.Observe();  // its carrier joint count is checked before the first pose
    const Eigen::VectorXd err = target - o.carrier_q;
    const bool there = err.cwiseAbs().maxCoeff() <= tol_rad;
    if (there && o.carrier_q_dot.isZero()) return o;
    Command c = Command::Zero(arm_dof);
    c.carrier_q_dot = Eigen::VectorXd::Zero(target.size());
    if (!there)
      for (int j = 0; j < target.size(); ++j) {
        const double v_max = 0.9 * carrier.links()[j].q_dot_max;
        c.carrier_q_dot[j] = std::clamp(err[j] / dt_s, -v_max, v_max);
      }
    backend.Apply(c);
    backend.Advance(dt_s);
  }
  throw Error(ExitCode::kTaskFailed, "the head carrier did not reach its target pose within 60 s");
}

// Holds the head still until both head cameras deliver a fresh frame.
Observation WaitForFrames(RobotBackend& backend, double dt_s, int arm_dof) {
  const int max_cycles = static_cast<int>(10.0 / dt_s);
  for (int i = 0; i < max_cycles; ++i) {
    backend.Apply(Command::Zero(arm_dof));
    backend.Advance(dt_s);
    const Observation o = backend.Observe();
    auto l = o.cameras.find("head_left"), r = o.cameras.find("head_right");
    if (l != o.cameras.end() && r != o.cameras.end() && l->second.fresh && r->second.fresh &&
        !l->second.image.empty() && !r->second.image.empty())
      return o;
  }
  throw Error(ExitCode::kTaskFailed, "no fresh head_left/head_right frames within 10 s of simulated time");
}

std::string Fixed(double x, int precision) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(precision);
  s << x;
  return s.str();
}

int RunSimulateHeadEye(const SimulateHeadEyeOptions& opts, const Context& ctx) {
  if (opts.motions < 2)
    throw Error(ExitCode::kUsage, "--motions must be at least 2 (got " + std::to_string(opts.motions) +
                                      "): a head-eye calibration needs N+1 >= 3 poses");
  if (opts.motions > 200) throw Error(ExitCode::kUsage, "--motions must be at most 200");
  const fs::path dir(opts.out);
  const std::string dataset_path = (dir / "dataset.yaml").string(), truth_path = (dir / "truth.yaml").string();
  if (fs::exists(dir) && !fs::is_directory(dir))
    throw Error(ExitCode::kUsage, "--out must name a folder ('" + opts.out + "' is a file)", {.file = opts.out});
  for (const auto& p : {dataset_path, truth_path})
    if (fs::exists(p) && !ctx.force)
      throw Error(ExitCode::kOutputExists, "refusing to overwrite '" + p + "' (use --force)", {.file = p});

  LoadPlugins(ctx);
  Value scenario = LoadDocument(opts.scenario, "scenarios");
  const BoardGeometry board = ReadBoard(scenario, opts.scenario);
  // Render only the two head cameras.
  Value sim = scenario.Find("sim") ? scenario.At("sim") : Value::Map();
  Value cams = Value::List();
  cams.Append(Value("head_left"));
  cams.Append(Value("head_right"));
  sim.Set("cameras", cams);
  scenario.Set("sim", sim);
  const double joint_noise = RadFromDeg(sim.GetDouble("joint_noise_deg", 0.0));

  // What the pipeline believes: neck kinematics and the stereo rig.
  const RobotModel model = RobotModel::FromScenario(scenario);
  const CameraModel* left = model.camera("head_left");
  const CameraModel* right = model.camera("head_right");
  if (!left || !right) throw Error(ExitCode::kConfig, "the scenario's believed robot has no head_left/head_right camera");
  const StereoRig rig(left->Clone(), right->Clone(), model.T_right_left);

  // The backend, exactly as Engine::Setup::FromScenario creates it.
  const Value& backend_node = scenario.At("backend");
  const std::string backend_name = backend_node.At("name").AsString();
  Value params = Value::Map();
  if (const Value* p = backend_node.Find("params")) params = *p;
  if (!params.Has("scenario")) params.Set("scenario", scenario);
  auto backend = Registry::Default().Create<RobotBackend>(backend_name, params);
  const uint64_t seed = opts.seed >= 0 ? static_cast<uint64_t>(opts.seed)
                                       : static_cast<uint64_t>(scenario.GetInt("seed", 1));
  backend->Reset(seed);
  backend->SetActiveCameras({"head_left", "head_right"});

  double dt_s = 0.01;
  if (const Value* task = scenario.Find("task")) dt_s = task->GetDouble("control_period_s", dt_s);
  else dt_s = 1.0 / sim.GetDouble("control_rate_hz", 100.0);
  const double v_max = 1.0;  // rad/s, below the neck's limits in the shipped scenarios
  const double tol_rad = 1e-6 + 4 * joint_noise;
  const int arm_dof = model.arms[0].dof();

  const Observation start = backend->Observe();
  const bool carried = model.head_carrier.dof() > 0;
  if (carried && start.carrier_q.size() != model.head_carrier.dof())
    throw Error(ExitCode::kConfig, "the scenario declares a " + std::to_string(model.head_carrier.dof()) +
                                       "-joint robot.head_carrier but backend '" + backend_name + "' reports " +
                                       std::to_string(start.carrier_q.size()) + " carrier joints");
  const int poses = opts.motions + 1;

  HeadEyeDataset ds;
  ds.setup = HeadEyeSetup::kEyeInHand;
  ds.format = "vgrasp";
  ds.source = dataset_path;
  std::vector<Transform> T_cam_pattern_true;
  std::vector<double> reprojection_px;
  Transform T_head_cam_true = Transform::Identity(), T_base_pattern_true = Transform::Identity();
  Progress progress("simulate head-eye", poses);
  // One sample with the head still at its current pose.
  auto capture = [&](int k) {
    const Observation o = WaitForFrames(*backend, dt_s, arm_dof);
    const cv::Mat gl = GrayOf(o.cameras.at("head_left").image), gr = GrayOf(o.cameras.at("head_right").image);
    const std::vector<Eigen::Vector2d> cl = FindBoardCorners(gl, board), cr = FindBoardCorners(gr, board);
    std::string where = "pose " + std::to_string(k) + " (";
    if (carried) {
      where += "carrier q [";
      for (int j = 0; j < o.carrier_q.size(); ++j) where += (j ? " " : "") + Fixed(DegFromRad(o.carrier_q[j]), 2);
      where += "]°)";
    } else {
      where += "yaw " + Fixed(DegFromRad(o.neck_q.x()), 2) + "°, pitch " + Fixed(DegFromRad(o.neck_q.y()), 2) + "°)";
    }
    if (cl.empty() || cr.empty())
      throw Error(ExitCode::kNotFound, "chessboard " + std::to_string(board.cols) + "x" + std::to_string(board.rows) +
                                           " not found in the " + (cl.empty() ? "head_left" : "head_right") +
                                           " image at " + where);
    const BoardPose pose = MeasureBoardPose(rig, board, cl, cr);
    if (!pose.ok) throw Error(ExitCode::kNotFound, "board pose not measured at " + where + ": " + pose.message);
    HeadEyeSample s;
    s.T_base_head = model.T_base_head(o.neck_q, o.carrier_q);  // BELIEVED kinematics, observed angles
    s.T_cam_pattern = pose.T_cam_pattern;
    s.cov_cam_pattern = pose.cov;
    // The robot pose's covariance, when the scenario declares joint noise.
    if (joint_noise > 0) s.cov_base_head = RobotPoseCovariance(model, o.neck_q, o.carrier_q, joint_noise);
    ds.samples.push_back(s);
    reprojection_px.push_back(pose.rms_px);
    // Ground truth, for truth.yaml and the summary only.
    if (const auto truth = backend->Truth()) {
      const auto& Tw = truth->T_world;
      if (Tw.count("head") && Tw.count("head_left") && Tw.count("base") && Tw.count(board.name)) {
        T_head_cam_true = Tw.at("head").inverse() * Tw.at("head_left");
        T_base_pattern_true = Tw.at("base").inverse() * Tw.at(board.name);
        T_cam_pattern_true.push_back(Tw.at("head_left").inverse() * Tw.at(board.name));
      }
    }
    progress.Step(where + ": reprojection " + Fixed(pose.rms_px, 3) + " px");
    return o;
  };
  if (carried) {
    // Pose 0 at the start; the others planned from its board measurement.
    const Observation o0 = capture(0);
    const std::vector<Eigen::VectorXd> targets = CarrierPoses(
        model, rig, board, o0.neck_q, o0.carrier_q, ds.samples[0].T_cam_pattern, poses - 1, seed);
    for (int k = 1; k < poses; ++k) {
      DriveCarrier(*backend, model.head_carrier, targets[k - 1], dt_s, tol_rad, arm_dof);
      capture(k);
    }
  } else {
    const std::vector<Eigen::Vector2d> targets = NeckPoses(poses, start.neck_q, seed);
    for (int k = 0; k < poses; ++k) {
      DriveNeck(*backend, targets[k], dt_s, v_max, tol_rad, arm_dof);
      capture(k);
    }
  }
  const bool have_truth = T_cam_pattern_true.size() == ds.samples.size();
  if (!have_truth)
    throw Error(ExitCode::kConfig, "backend '" + backend_name + "' gives no ground truth for the head and board '" +
                                       board.name + "' (truth.yaml needs a simulator)");

  // Measurement error of the board poses against the truth (summary only).
  double sum_rot2 = 0, sum_tr2 = 0, max_rot = 0, max_tr = 0, sum_px2 = 0;
  for (size_t k = 0; k < ds.samples.size(); ++k) {
    const PoseDifference d = ComparePoses(T_cam_pattern_true[k], ds.samples[k].T_cam_pattern);
    sum_rot2 += d.rotation_rad * d.rotation_rad;
    sum_tr2 += d.translation_mm * d.translation_mm;
    max_rot = std::max(max_rot, d.rotation_rad);
    max_tr = std::max(max_tr, d.translation_mm);
    sum_px2 += reprojection_px[k] * reprojection_px[k];
  }
  const double n = static_cast<double>(ds.samples.size());

  fs::create_directories(dir);
  SaveHeadEyeDataset(dataset_path, ds, ctx.force);
  Value truth = Value::Map();
  truth.Set("units", "mm");
  truth.Set("scenario", opts.scenario);
  truth.Set("seed", static_cast<int64_t>(seed));
  truth.Set("motions", opts.motions);
  truth.Set("moved_by", carried ? "head_carrier" : "neck");
  truth.Set("T_head_cam", TransformToValue(T_head_cam_true));
  truth.Set("T_base_pattern", TransformToValue(T_base_pattern_true));
  truth.Set("believed_T_head_cam", TransformToValue(model.T_head_cam));
  const std::string header =
      "# Ground truth for dataset.yaml, written by `vgrasp simulate head-eye`.\n"
      "# T_head_cam: the simulator's TRUE pose of the left head camera (rig frame) in\n"
      "#   the head, from the backend's Truth() (T_world_head^-1 * T_world_head_left),\n"
      "#   i.e. the scenario's robot.T_head_cam.\n"
      "# T_base_pattern: the TRUE pose of the board (world.boards[0], frame at the first\n"
      "#   inner corner) in the robot base, from Truth() (T_world_base^-1 * T_world_board);\n"
      "#   the base does not move. believed_T_head_cam: what the pipeline was told.\n"
      "# Units: mm.\n";
  SaveTextFile(truth_path, header + ToYaml(truth), ctx.force);
  progress.Done("wrote " + dataset_path + " and " + truth_path);

  const double rms_rot_deg = DegFromRad(std::sqrt(sum_rot2 / n)), rms_tr = std::sqrt(sum_tr2 / n);
  if (ctx.json) {
    Value v = Value::Map();
    v.Set("out", opts.out);
    v.Set("dataset", dataset_path);
    v.Set("truth", truth_path);
    v.Set("scenario", opts.scenario);
    v.Set("seed", static_cast<int64_t>(seed));
    v.Set("motions", opts.motions);
    v.Set("moved_by", carried ? "head_carrier" : "neck");
    v.Set("samples", static_cast<int64_t>(ds.samples.size()));
    v.Set("board", board.name);
    v.Set("reprojection_rms_px", std::sqrt(sum_px2 / n));
    Value err = Value::Map();  // measured T_cam_pattern vs the truth
    err.Set("rms_rotation_deg", rms_rot_deg);
    err.Set("max_rotation_deg", DegFromRad(max_rot));
    err.Set("rms_translation_mm", rms_tr);
    err.Set("max_translation_mm", max_tr);
    v.Set("T_cam_pattern_error", err);
    v.Set("T_head_cam_true", TransformToValue(T_head_cam_true));
    PrintJson(v);
  } else {
    std::cout << "wrote " << dataset_path << " (" << ds.samples.size() << " samples) and " << truth_path << "\n"
              << "board pose error vs truth: rms " << Fixed(rms_rot_deg, 4) << "°, " << Fixed(rms_tr, 3)
              << " mm (max " << Fixed(DegFromRad(max_rot), 4) << "°, " << Fixed(max_tr, 3) << " mm); "
              << "reprojection rms " << Fixed(std::sqrt(sum_px2 / n), 3) << " px\n"
              << "next: vgrasp calibrate head-eye --data " << dataset_path << "\n";
  }
  return 0;
}

Action SetupSimulateHeadEye(CLI::App& app, Context& ctx) {
  auto opts = std::make_shared<SimulateHeadEyeOptions>();
  app.add_option("--motions", opts->motions, "Number of head motions N (N+1 poses, N >= 2)")->required();
  app.add_option("--out", opts->out, "Output folder (dataset.yaml, truth.yaml)")->required();
  app.add_option("--seed", opts->seed, "Seed for the poses and image noise (default: the scenario's)");
  app.add_option("--scenario", opts->scenario,
                 "Scenario file or embedded name (needs world.boards; with robot.head_carrier, e.g. "
                 "headeye_carrier, the carrier moves the head instead of the neck)")
      ->capture_default_str();
  AddForceFlag(app, ctx);
  AddJsonFlag(app, ctx);
  return [opts, &ctx] { return RunSimulateHeadEye(*opts, ctx); };
}

}  // namespace

VGRASP_SUBCOMMAND("simulate head-eye",
                  "Head-eye data set from simulated stereo images of a chessboard (dataset.yaml + truth.yaml)",
                  SetupSimulateHeadEye);

}  // namespace vgrasp::cli
