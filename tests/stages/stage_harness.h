// A synthetic world for stage-controller unit tests: a kinematic robot (base on
// the floor, neck, hands moved directly by their twists), pinhole cameras, and
// fake perception that projects known points exactly (no images). Believed =
// true here unless a test perturbs the model, so errors are those of the laws.
#pragma once

#include <gtest/gtest.h>

#include <map>
#include <random>

#include "../engine/fake_robot.h"
#include "vgrasp/control/stage_controller.h"
#include "vgrasp/engine/frame_tree.h"
#include "vgrasp/engine/stage_context.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/perception/rectangle_pose.h"
#include "vgrasp/plugin/registry.h"

namespace vgrasp::testing {

class Pinhole : public CameraModel {
 public:
  Pinhole(double f, int w, int h) : f_(f), w_(w), h_(h) {}
  std::string model_name() const override { return "test_pinhole"; }
  int width() const override { return w_; }
  int height() const override { return h_; }
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& p) const override {
    if (p.z() <= 0) return std::nullopt;
    return Eigen::Vector2d(f_ * p.x() / p.z() + w_ / 2.0, f_ * p.y() / p.z() + h_ / 2.0);
  }
  std::optional<Eigen::Vector2d> ProjectWithJacobians(const Eigen::Vector3d& p, Eigen::Matrix<double, 2, 3>*,
                                                      Eigen::MatrixXd*) const override {
    return Project(p);
  }
  Eigen::Vector3d Unproject(const Eigen::Vector2d& px) const override {
    return Eigen::Vector3d((px.x() - w_ / 2.0) / f_, (px.y() - h_ / 2.0) / f_, 1);
  }
  Eigen::Vector2d Distort(const Eigen::Vector2d& n) const override {
    return Eigen::Vector2d(f_ * n.x() + w_ / 2.0, f_ * n.y() + h_ / 2.0);
  }
  Eigen::Vector4d intrinsics() const override { return Eigen::Vector4d(f_, f_, w_ / 2.0, h_ / 2.0); }
  std::vector<std::string> param_names() const override { return {}; }
  Eigen::VectorXd params() const override { return {}; }
  void set_params(const Eigen::VectorXd&) override {}
  Value ToValue() const override { return Value::Map(); }
  std::unique_ptr<CameraModel> Clone() const override { return std::make_unique<Pinhole>(*this); }

 private:
  double f_;
  int w_, h_;
};

// The world, seen by the fake perception components.
struct World {
  // Red mark (rectangle) pose in world; green marks (one per arm) in world.
  Transform T_world_rect = Transform::Identity();
  double rect_w = 100, rect_h = 100;
  std::array<Transform, 2> T_world_green;
  double green_w = 80, green_h = 40;
  bool red_visible = true, green_visible = true;
  // Other red things (not the mark): pose and size (mm).
  std::vector<std::pair<Transform, Eigen::Vector2d>> red_distractors;
  // Filled each cycle: camera model → pose of that camera in world (truth).
  std::map<const CameraModel*, Transform> T_world_cam;
  double pixel_noise = 0;
  mutable std::mt19937 rng{5};
};

inline std::vector<Eigen::Vector3d> RectCorners(double w, double h) {
  return {{-w / 2, -h / 2, 0}, {w / 2, -h / 2, 0}, {w / 2, h / 2, 0}, {-w / 2, h / 2, 0}};
}

// Projects a rectangle: blob (centroid, area, principal axis) and quad corners.
class FakeMarks : public FeatureDetector {
 public:
  FakeMarks(const World* w, bool green) : w_(w), green_(green) {}
  Features Detect(const Image&, const CameraModel* camera) const override {
    Features f;
    auto it = w_->T_world_cam.find(camera);
    if (it == w_->T_world_cam.end()) return f;
    const bool wrist = camera->width() == 640;
    if (green_ != wrist && green_) return f;  // green marks: wrist cameras only
    const int n_marks = green_ ? 2 : 1 + static_cast<int>(w_->red_distractors.size());
    std::normal_distribution<double> noise(0, w_->pixel_noise);
    for (int m = 0; m < n_marks; ++m) {
      const bool distractor = !green_ && m >= 1;
      if (!distractor && (green_ ? !w_->green_visible : !w_->red_visible)) continue;
      const Transform T_world_mark = green_ ? w_->T_world_green[m]
                                     : distractor ? w_->red_distractors[m - 1].first : w_->T_world_rect;
      const auto corners = distractor ? RectCorners(w_->red_distractors[m - 1].second.x(), w_->red_distractors[m - 1].second.y())
                                      : RectCorners(green_ ? w_->green_w : w_->rect_w, green_ ? w_->green_h : w_->rect_h);
      Quad q;
      bool ok = true;
      for (int k = 0; k < 4; ++k) {
        auto px = camera->Project(it->second.inverse() * T_world_mark * corners[k]);
        if (!px || !camera->InImage(*px)) { ok = false; break; }
        q.corners[k] = *px + Eigen::Vector2d(noise(w_->rng), noise(w_->rng));
        q.ideal_corners[k] = q.corners[k];
      }
      if (!ok) continue;
      Blob b;
      // Polygon centroid/area (shoelace) and the principal axis from the long side.
      double a = 0;
      Eigen::Vector2d c = Eigen::Vector2d::Zero();
      for (int k = 0; k < 4; ++k) {
        const Eigen::Vector2d& p0 = q.corners[k];
        const Eigen::Vector2d& p1 = q.corners[(k + 1) % 4];
        const double cr = p0.x() * p1.y() - p1.x() * p0.y();
        a += cr;
        c += (p0 + p1) * cr;
      }
      b.area_px = std::abs(a) / 2;
      b.centroid = c / (3 * a);
      const Eigen::Vector2d axis = (q.corners[1] - q.corners[0]) + (q.corners[2] - q.corners[3]);
      b.angle_rad = std::atan2(axis.y(), axis.x());
      if (b.angle_rad > M_PI / 2) b.angle_rad -= M_PI;
      if (b.angle_rad <= -M_PI / 2) b.angle_rad += M_PI;
      f.blobs.push_back(b);
      f.quads.push_back(q);
    }
    std::sort(f.blobs.begin(), f.blobs.end(), [](const Blob& x, const Blob& y) { return x.area_px > y.area_px; });
    return f;
  }

 private:
  const World* w_;
  bool green_;
};

// Returns the TRUE rectangle pose in the left camera for the red mark; for a
// green-mark-sized rectangle (the wrist tilt control) it solves the chapter's
// shape constraint on the quad's corners, so pixel noise reaches the estimate.
class FakeEstimator : public PoseEstimator {
 public:
  FakeEstimator(const World* w) : w_(w) {}
  PoseEstimate Estimate(const RectangleObservation& obs) const override {
    PoseEstimate e;
    auto it = w_->T_world_cam.find(obs.left);
    if (it == w_->T_world_cam.end() || !obs.left_quad) return e;
    if (obs.width_mm == w_->green_w && obs.height_mm == w_->green_h) {
      std::array<Eigen::Vector2d, 4> xn;
      for (int k = 0; k < 4; ++k) xn[k] = obs.left->Unproject(obs.left_quad->corners[k]).hnormalized();
      const ShapeConstraintSolution s = SolveShapeConstraint(xn, obs.width_mm, obs.height_mm);
      e.ok = s.ok;
      e.message = s.message;
      e.T_cam_rect = s.T_cam_rect;
      return e;
    }
    e.ok = true;
    e.T_cam_rect = it->second.inverse() * w_->T_world_rect;
    return e;
  }

 private:
  const World* w_;
};

// Runs one stage controller in the synthetic world.
class StageHarness {
 public:
  explicit StageHarness(const std::string& controller, const Value& params = Value::Map())
      : model_(FakeModel()), ctx_(&model_, [this](const std::string& kind, const std::string& name, const Value& p) {
          return MakeComponent(kind, name, p);
        }) {
    model_.cameras["head_left"] = std::make_shared<Pinhole>(800, 768, 576);
    model_.cameras["head_right"] = std::make_shared<Pinhole>(800, 768, 576);
    model_.cameras["wrist_left"] = std::make_shared<Pinhole>(500, 640, 480);
    model_.cameras["wrist_right"] = std::make_shared<Pinhole>(500, 640, 480);
    // Wrist camera: 60 mm above the hand's approach axis (hand z), looking along it.
    for (auto& T : model_.T_hand_wrist) T = MakeTransform(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, -60, 0));
    static bool loaded = [] {
      Registry::Default().AddSearchPath(VGRASP_PLUGIN_DIR);
      Registry::Default().Load();
      return true;
    }();
    (void)loaded;
    stage_ = Registry::Default().Create<StageController>(controller, params);
    for (int i = 0; i < 2; ++i) {
      obs_.arms[i].q = Eigen::VectorXd::Zero(6);
      T_base_hand_[i] = MakeTransform(RotY(M_PI / 2), Eigen::Vector3d(400, i == 0 ? 250 : -250, -200));
    }
    Value task = Value::Map();
    task.Set("target", Value::Map());
    ctx_.SetTask(task);
  }

  std::unique_ptr<Component> MakeComponent(const std::string& kind, const std::string& name, const Value& p) {
    if (kind == kind::kFeatureDetector) {
      const bool green = p.GetString("color", "red") == "green";
      return std::make_unique<FakeMarks>(&world, green);
    }
    if (kind == kind::kPoseEstimator) return std::make_unique<FakeEstimator>(&world);
    throw Error(ExitCode::kPlugin, "no fake for " + kind + "/" + name);
  }

  void SetTask(const Value& task) { ctx_.SetTask(task); }
  StageContext& ctx() { return ctx_; }
  Observation& obs() { return obs_; }
  RobotModel& model() { return model_; }
  std::array<Transform, 2>& hands() { return T_base_hand_; }
  Eigen::Vector3d& base_pose() { return obs_.base_pose; }
  Transform T_world_base() const {
    return MakeTransform(RotZ(obs_.base_pose.z()), Eigen::Vector3d(obs_.base_pose.x(), obs_.base_pose.y(), 0));
  }

  void Enter() {
    Refresh();
    ctx_.EnterStage("test", t_);
    stage_->Prepare(ctx_);  // the engine's set-up step (task and arms are final here)
    stage_->Enter(ctx_);
  }

  // One cycle: perception sees the current state, the stage steps, the robot integrates.
  StageOutput Cycle() {
    Refresh();
    StageOutput out = stage_->Step(ctx_, obs_);
    last_ = out;
    Integrate(out.intent);
    t_ += dt_;
    ++cycles_;
    return out;
  }

  // Runs until the stage leaves kRunning or max_s passes.
  StageOutput RunUntilDone(double max_s) {
    StageOutput out;
    while (t_ < max_s) {
      out = Cycle();
      if (out.status.state != StageState::kRunning) break;
    }
    return out;
  }

  World world;
  double camera_period_s = 0.04;  // 25 Hz frames: `fresh` only then
  std::function<void(Observation&, const std::array<Transform, 2>&)> sense;  // e.g. forces
  int cycles_ = 0;

 private:
  void Refresh() {
    obs_.time_s = t_;
    FrameTree frames = FrameTree::Build(model_, obs_);
    for (int i = 0; i < 2; ++i) {
      const std::string arm = i == 0 ? "left" : "right";
      frames.Set("hand_" + arm, T_base_hand_[i]);
      frames.Set("wrist_" + arm, T_base_hand_[i] * model_.T_hand_wrist[i]);
    }
    const Transform T_wb = T_world_base();
    const bool fresh = std::fmod(t_ + 1e-9, camera_period_s) < dt_ - 1e-9 || camera_period_s <= dt_;
    for (const char* cam : {"head_left", "head_right", "wrist_left", "wrist_right"}) {
      world.T_world_cam[model_.camera(cam)] = T_wb * frames.T_base(cam);
      CameraFrame& f = obs_.cameras[cam];
      f.image = Image(2, 2, 3);
      f.fresh = fresh;
      if (fresh) f.stamp_s = t_;
    }
    if (sense) sense(obs_, T_base_hand_);
    ctx_.BeginCycle(frames, t_, dt_);
  }

  void Integrate(const ControlIntent& in) {
    const double yaw = obs_.base_pose.z();
    const Eigen::Vector3d v = in.base_velocity;
    // Hands are fixed in base; the base moves in world.
    obs_.base_pose.x() += dt_ * (std::cos(yaw) * v.x() - std::sin(yaw) * v.y());
    obs_.base_pose.y() += dt_ * (std::sin(yaw) * v.x() + std::cos(yaw) * v.y());
    obs_.base_pose.z() += dt_ * v.z();
    obs_.base_velocity = v;
    obs_.neck_q += dt_ * in.neck_q_dot;
    for (int i = 0; i < 2; ++i) {
      if (!in.hand_twist_in_base[i]) continue;
      const Twist& tw = *in.hand_twist_in_base[i];
      // Exact for a constant twist over dt: rotate about the hand origin, translate.
      Transform T = T_base_hand_[i];
      T.translation() += dt_ * tw.head<3>();
      T.linear() = RotationFromAxisAngle(dt_ * tw.tail<3>()) * T.linear();
      T_base_hand_[i] = T;
    }
    for (int i = 0; i < 2; ++i) {
      if (in.gripper[i] == GripperCommand::kClose) close_time_[i] += dt_;
      obs_.arms[i].gripper_closed = close_time_[i] > 0.5;
    }
  }

  RobotModel model_;
  StageContext ctx_;
  std::unique_ptr<StageController> stage_;
  Observation obs_;
  std::array<Transform, 2> T_base_hand_;
  std::array<double, 2> close_time_ = {0, 0};
  StageOutput last_;
  double t_ = 0, dt_ = 0.01;
};

}  // namespace vgrasp::testing
