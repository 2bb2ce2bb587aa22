// MakeRunSnapshot: the console's view of one cycle as a pure function — fields
// copied from telemetry and truth, and the believed mark reprojected through the
// believed head camera, checked against a hand-computed pinhole projection.
#include <gtest/gtest.h>

#include "fake_robot.h"
#include "vgrasp/engine/run_snapshot.h"
#include "vgrasp/math/rotation.h"

namespace vgrasp {
namespace {

// f = 500 px, principal point at the image centre, no distortion.
class Pinhole500 : public CameraModel {
 public:
  std::string model_name() const override { return "pinhole500"; }
  int width() const override { return 640; }
  int height() const override { return 480; }
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& p) const override {
    if (p.z() <= 0) return std::nullopt;
    return Eigen::Vector2d(500 * p.x() / p.z() + 320, 500 * p.y() / p.z() + 240);
  }
  std::optional<Eigen::Vector2d> ProjectWithJacobians(const Eigen::Vector3d& p, Eigen::Matrix<double, 2, 3>*,
                                                      Eigen::MatrixXd*) const override {
    return Project(p);
  }
  Eigen::Vector3d Unproject(const Eigen::Vector2d& px) const override {
    return Eigen::Vector3d((px.x() - 320) / 500, (px.y() - 240) / 500, 1);
  }
  Eigen::Vector2d Distort(const Eigen::Vector2d& n) const override { return 500 * n + Eigen::Vector2d(320, 240); }
  Eigen::Vector4d intrinsics() const override { return {500, 500, 320, 240}; }
  std::vector<std::string> param_names() const override { return {}; }
  Eigen::VectorXd params() const override { return {}; }
  void set_params(const Eigen::VectorXd&) override {}
  Value ToValue() const override { return Value::Map(); }
  std::unique_ptr<CameraModel> Clone() const override { return std::make_unique<Pinhole500>(*this); }
};

TEST(RunSnapshot, CopiesTheCycleAndTruth) {
  const RobotModel model = testing::FakeModel();
  Telemetry t;
  t.cycle = 17;
  t.time_s = 1.25;
  t.stage = "approach";
  t.time_in_stage_s = 0.5;
  t.error_norm = 3.5;
  t.frames.Set("base", Transform::Identity());
  t.frames.Set("hand_left", MakeTransform(Eigen::Matrix3d::Identity(), {300, 200, -100}));
  t.features["head_left"].message = "2 blobs";
  t.errors.Set("e_x_mm", 1.5);
  t.command = Command::Zero(6);
  t.command.base_velocity.x() = 120;
  t.safety_flags = kClampVelocity;
  GroundTruth truth;
  truth.T_world["valve"] = MakeTransform(RotZ(0.3), {4000, 10, 900});
  truth.scalars["valve_angle_rad"] = 0.25;
  const RunSnapshot s = MakeRunSnapshot(EngineState::kPaused, t, truth, model, Eigen::Vector2d(100, 100));
  EXPECT_EQ(s.state, EngineState::kPaused);
  EXPECT_EQ(s.cycle, 17);
  EXPECT_EQ(s.time_s, 1.25);
  EXPECT_EQ(s.stage, "approach");
  EXPECT_EQ(s.time_in_stage_s, 0.5);
  EXPECT_EQ(s.error_norm, 3.5);
  EXPECT_EQ(s.T_base.at("hand_left").translation(), Eigen::Vector3d(300, 200, -100));
  EXPECT_EQ(s.features.at("head_left").message, "2 blobs");
  EXPECT_EQ(s.errors.At("e_x_mm").AsDouble(), 1.5);
  EXPECT_EQ(s.command.base_velocity.x(), 120);
  EXPECT_EQ(s.safety_flags, static_cast<uint32_t>(kClampVelocity));
  EXPECT_TRUE(s.T_world_true.at("valve").isApprox(truth.T_world.at("valve")));
  EXPECT_EQ(s.truth_scalars.at("valve_angle_rad"), 0.25);
  EXPECT_TRUE(s.reprojected_mark.empty());  // no believed valve yet
  EXPECT_TRUE(MakeRunSnapshot(EngineState::kRunning, t, std::nullopt, model, Eigen::Vector2d(100, 100)).T_world_true.empty());
}

TEST(RunSnapshot, ReprojectsTheBelievedMarkThroughTheHeadCamera) {
  RobotModel model = testing::FakeModel();
  model.cameras["head_left"] = std::make_shared<Pinhole500>();
  Telemetry t;
  t.frames.Set("base", Transform::Identity());
  // The camera at the base origin looking along base x; the valve 1 m ahead of
  // it, turned 90° about the viewing axis, shifted 50 mm right in the image.
  Eigen::Matrix3d R_base_cam;
  R_base_cam.col(0) = Eigen::Vector3d(0, -1, 0);
  R_base_cam.col(1) = Eigen::Vector3d(0, 0, -1);
  R_base_cam.col(2) = Eigen::Vector3d(1, 0, 0);
  const Transform T_base_cam = MakeTransform(R_base_cam, Eigen::Vector3d::Zero());
  const Transform T_cam_valve = MakeTransform(RotZ(M_PI / 2), {50, 0, 1000});
  t.frames.Set("head_left", T_base_cam);
  t.frames.Set("valve", T_base_cam * T_cam_valve);
  const RunSnapshot s = MakeRunSnapshot(EngineState::kRunning, t, std::nullopt, model, Eigen::Vector2d(100, 60));
  ASSERT_EQ(s.reprojected_mark.count("head_left"), 1u);
  EXPECT_EQ(s.reprojected_mark.count("head_right"), 0u);  // no such camera in the model
  const auto& px = s.reprojected_mark.at("head_left");
  ASSERT_EQ(px.size(), 4u);
  // Corner (-50, -30) of the mark, turned 90°: (30, -50) in the camera, +50 in x.
  // u = 500 · 80 / 1000 + 320 = 360, v = 500 · (-50) / 1000 + 240 = 215.
  EXPECT_NEAR(px[0].x(), 360, 1e-9);
  EXPECT_NEAR(px[0].y(), 215, 1e-9);
  // Corner (50, 50)·(hx, hy) = (50, 30) → (-30, 50) + (50, 0) = (20, 50): u = 330, v = 265.
  EXPECT_NEAR(px[2].x(), 330, 1e-9);
  EXPECT_NEAR(px[2].y(), 265, 1e-9);
  // No mark size in the target: nothing to reproject (no invented default).
  EXPECT_TRUE(MakeRunSnapshot(EngineState::kRunning, t, std::nullopt, model, std::nullopt).reprojected_mark.empty());
  // Behind the camera: no outline.
  t.frames.Set("valve", T_base_cam * MakeTransform(Eigen::Matrix3d::Identity(), {0, 0, -1000}));
  EXPECT_TRUE(MakeRunSnapshot(EngineState::kRunning, t, std::nullopt, model, Eigen::Vector2d(100, 60)).reprojected_mark.empty());
}

}  // namespace
}  // namespace vgrasp
