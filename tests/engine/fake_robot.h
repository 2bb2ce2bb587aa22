// Test doubles for the engine: a kinematic fake robot backend (integrates the
// commanded velocities exactly) and a small believed robot model with a 2-joint
// neck and two 6-joint arms. Shared by tests/engine and tests/stages.
#pragma once

#include <atomic>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "vgrasp/engine/robot_model.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/robot/robot_backend.h"

namespace vgrasp::testing {

inline DhChain FakeArm(double side) {  // side +1 left, -1 right
  std::vector<DhLink> links = {
      {.a = 0, .alpha = -M_PI / 2, .d = 0, .offset = 0, .q_min = -2.5, .q_max = 2.5, .q_dot_max = 1.0},
      {.a = 0, .alpha = M_PI / 2, .d = 0, .offset = 0, .q_min = -2.5, .q_max = 2.5, .q_dot_max = 1.0},
      {.a = 0, .alpha = -M_PI / 2, .d = 300, .offset = 0, .q_min = -2.5, .q_max = 2.5, .q_dot_max = 1.0},
      {.a = 0, .alpha = M_PI / 2, .d = 0, .offset = 0, .q_min = -2.5, .q_max = 2.5, .q_dot_max = 1.0},
      {.a = 0, .alpha = -M_PI / 2, .d = 280, .offset = 0, .q_min = -2.5, .q_max = 2.5, .q_dot_max = 1.5},
      {.a = 0, .alpha = 0, .d = 100, .offset = 0, .q_min = -2.5, .q_max = 2.5, .q_dot_max = 1.5},
  };
  // Shoulder 200 mm to the side, arm pointing forward (x) at q = 0.
  const Transform T_base_shoulder = MakeTransform(RotY(M_PI / 2), Eigen::Vector3d(0, side * 200, 0));
  return DhChain(links, T_base_shoulder);
}

inline RobotModel FakeModel() {
  RobotModel m;
  m.neck = DhChain({{.a = 0, .alpha = M_PI / 2, .d = 150, .offset = 0, .q_min = -1.5, .q_max = 1.5, .q_dot_max = 1.5},
                    {.a = 80, .alpha = 0, .d = 0, .offset = 0, .q_min = -0.8, .q_max = 0.8, .q_dot_max = 1.5}});
  m.arms = {FakeArm(+1), FakeArm(-1)};
  // Head frame at q = 0: x forward, y up, z right (D-H above). Camera: x right,
  // y down, z forward.
  Eigen::Matrix3d R_head_cam;
  R_head_cam.col(0) = Eigen::Vector3d(0, 0, 1);
  R_head_cam.col(1) = Eigen::Vector3d(0, -1, 0);
  R_head_cam.col(2) = Eigen::Vector3d(1, 0, 0);
  m.T_head_cam = MakeTransform(R_head_cam, Eigen::Vector3d(50, 30, 0));
  m.T_right_left = MakeTransform(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-100, 0, 0));
  return m;
}

inline Eigen::VectorXd FakeArmStart() {
  Eigen::VectorXd q(6);
  q << 0.2, 0.3, 0.1, 1.0, 0.1, 0.2;
  return q;
}

class FakeBackend : public RobotBackend {
 public:
  void Reset(uint64_t) override {
    clock_.Reset();
    obs_ = Observation();
    for (auto& a : obs_.arms) {
      a.q = FakeArmStart();
      a.q_dot = Eigen::VectorXd::Zero(6);
    }
    applied.clear();
  }
  Observation Observe() override {
    obs_.time_s = clock_.Now();
    ++observe_calls;
    if (throw_on_observe) throw std::runtime_error("fake backend failure");
    return obs_;
  }
  void Apply(const Command& c) override {
    if (apply_failures > 0) {
      --apply_failures;
      throw std::runtime_error("fake actuator bus error");
    }
    applied.push_back(c);
    obs_.base_velocity = c.base_velocity;
    obs_.neck_q_dot = c.neck_q_dot;
    for (int i = 0; i < 2; ++i)
      obs_.arms[i].q_dot = c.arm_q_dot[i].size() ? c.arm_q_dot[i] : Eigen::VectorXd::Zero(6);
  }
  void Advance(double dt) override {
    const double yaw = obs_.base_pose.z();
    obs_.base_pose.x() += dt * (std::cos(yaw) * obs_.base_velocity.x() - std::sin(yaw) * obs_.base_velocity.y());
    obs_.base_pose.y() += dt * (std::sin(yaw) * obs_.base_velocity.x() + std::cos(yaw) * obs_.base_velocity.y());
    obs_.base_pose.z() += dt * obs_.base_velocity.z();
    obs_.neck_q += dt * obs_.neck_q_dot;
    for (auto& a : obs_.arms) a.q += dt * a.q_dot;
    clock_.Advance(dt);
  }
  Clock& clock() override { return clock_; }
  void SetActiveCameras(const std::vector<std::string>& cameras) override { active_cameras.push_back(cameras); }

  Observation& state() { return obs_; }
  std::vector<std::vector<std::string>> active_cameras;
  std::vector<Command> applied;
  std::atomic<int> observe_calls{0};  // read by tests from another thread
  bool throw_on_observe = false;
  int apply_failures = 0;  // the next this many Apply() calls throw

 private:
  SimulatedClock clock_;
  Observation obs_;
};

}  // namespace vgrasp::testing
