#include "vgrasp/clock.h"

#include <thread>

namespace vgrasp {

Clock::~Clock() = default;

WallClock::WallClock() : start_(std::chrono::steady_clock::now()), next_tick_(start_) {}

double WallClock::Now() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void WallClock::Advance(double dt_s) {
  // Sleep to an absolute schedule so a slow cycle does not shift all later ones;
  // if we fell far behind, re-anchor instead of busy-catching-up.
  next_tick_ += std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(dt_s));
  const auto now = std::chrono::steady_clock::now();
  if (next_tick_ < now - std::chrono::milliseconds(200)) next_tick_ = now;
  std::this_thread::sleep_until(next_tick_);
}

PacedClock::PacedClock(std::unique_ptr<Clock> inner, double speed_factor)
    : inner_(std::move(inner)), factor_(speed_factor) {}

double PacedClock::Now() const { return inner_->Now(); }

void PacedClock::SetSpeedFactor(double factor) {
  std::lock_guard<std::mutex> lock(mutex_);
  factor_ = factor;
  anchored_ = false;
}

double PacedClock::speed_factor() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return factor_;
}

void PacedClock::Reanchor() {
  std::lock_guard<std::mutex> lock(mutex_);
  anchored_ = false;
}

void PacedClock::Advance(double dt_s) {
  std::chrono::steady_clock::time_point due;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto now = std::chrono::steady_clock::now();
    if (!anchored_) {  // the schedule starts where this step starts
      anchor_wall_ = now;
      anchor_s_ = inner_->Now();
      anchored_ = true;
    }
    inner_->Advance(dt_s);
    if (factor_ <= 0) return;
    due = anchor_wall_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                             std::chrono::duration<double>((inner_->Now() - anchor_s_) / factor_));
    if (due < now - std::chrono::milliseconds(200)) {  // fell far behind: re-anchor, do not rush
      anchor_wall_ = now;
      anchor_s_ = inner_->Now();
      return;
    }
  }
  std::this_thread::sleep_until(due);
}

}  // namespace vgrasp
