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

PacedClock::PacedClock(double speed_factor)
    : factor_(speed_factor), anchor_wall_(std::chrono::steady_clock::now()) {}

void PacedClock::SetSpeedFactor(double factor) {
  factor_ = factor;
  anchor_wall_ = std::chrono::steady_clock::now();
  anchor_sim_s_ = now_s_;
}

void PacedClock::Advance(double dt_s) {
  now_s_ += dt_s;
  if (factor_ <= 0) return;
  const auto due = anchor_wall_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                      std::chrono::duration<double>((now_s_ - anchor_sim_s_) / factor_));
  const auto now = std::chrono::steady_clock::now();
  if (due < now - std::chrono::milliseconds(200)) {  // fell behind: re-anchor
    anchor_wall_ = now;
    anchor_sim_s_ = now_s_;
    return;
  }
  std::this_thread::sleep_until(due);
}

}  // namespace vgrasp
