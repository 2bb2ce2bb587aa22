// Clocks: the engine runs on its backend's clock — simulated time headless (as
// fast as the CPU allows), or wall time on a real robot and in a paced console.
// Times are seconds since the clock's start.
#pragma once

#include <chrono>
#include <memory>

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

// Simulated time paced to wall time by a factor (1 = real time, 10 = ten times
// faster, <= 0 = as fast as possible). Used by the console's speed control.
class PacedClock final : public Clock {
 public:
  explicit PacedClock(double speed_factor = 1.0);
  double Now() const override { return now_s_; }
  void Advance(double dt_s) override;
  bool IsSimulated() const override { return true; }
  void SetSpeedFactor(double factor);
  double speed_factor() const { return factor_; }

 private:
  double now_s_ = 0;
  double factor_;
  std::chrono::steady_clock::time_point anchor_wall_;
  double anchor_sim_s_ = 0;
};

}  // namespace vgrasp
