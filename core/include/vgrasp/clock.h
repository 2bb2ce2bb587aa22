// Clocks: the engine runs on its backend's clock — simulated time headless (as
// fast as the CPU allows), or wall time on a real robot and in a paced console.
// Times are seconds since the clock's start.
#pragma once

#include <chrono>
#include <memory>
#include <mutex>

namespace vgrasp {

class Clock {
 public:
  virtual ~Clock();
  virtual double Now() const = 0;           // s
  // Let `dt_s` of this clock's time pass (simulated: advance; wall: sleep).
  virtual void Advance(double dt_s) = 0;
  virtual bool IsSimulated() const = 0;
};

class SimulatedClock final : public Clock {
 public:
  double Now() const override { return now_s_; }
  void Advance(double dt_s) override { now_s_ += dt_s; }
  bool IsSimulated() const override { return true; }
  void Reset(double t_s = 0) { now_s_ = t_s; }

 private:
  double now_s_ = 0;
};

// Wall time; Advance sleeps until the next tick so a loop keeps its rate.
class WallClock final : public Clock {
 public:
  WallClock();
  double Now() const override;
  void Advance(double dt_s) override;
  bool IsSimulated() const override { return false; }

 private:
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point next_tick_;
};

// A decorator that paces another clock to wall time: Now() is the inner clock's;
// Advance(dt) advances the inner clock, then sleeps until wall time has caught up
// with it by the speed factor (1 = real time, 10 = ten times faster, <= 0 = as
// fast as possible). The engine's run loop advances one by a control period per
// running cycle (Engine::Setup::pacing: the console's speed control); a backend
// may wrap its own clock in one (the simulator's `pace`).
// SetSpeedFactor and Reanchor may be called from any thread.
class PacedClock final : public Clock {
 public:
  explicit PacedClock(std::unique_ptr<Clock> inner, double speed_factor = 1.0);
  double Now() const override;
  void Advance(double dt_s) override;
  bool IsSimulated() const override { return inner_->IsSimulated(); }
  void SetSpeedFactor(double factor);  // re-anchors
  double speed_factor() const;
  // Start a new schedule from now (after a pause: do not rush to catch up).
  void Reanchor();

 private:
  std::unique_ptr<Clock> inner_;
  mutable std::mutex mutex_;  // factor and anchor (the UI thread sets the speed)
  double factor_;
  std::chrono::steady_clock::time_point anchor_wall_;
  double anchor_s_ = 0;
  bool anchored_ = false;
};

}  // namespace vgrasp
