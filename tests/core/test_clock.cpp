#include <gtest/gtest.h>

#include "vgrasp/clock.h"

namespace vgrasp {
namespace {

TEST(Clock, SimulatedClockAdvancesExactly) {
  SimulatedClock clock;
  for (int i = 0; i < 1000; ++i) clock.Advance(0.01);
  EXPECT_NEAR(clock.Now(), 10.0, 1e-9);
  EXPECT_TRUE(clock.IsSimulated());
  clock.Reset();
  EXPECT_EQ(clock.Now(), 0.0);
}

TEST(Clock, PacedClockAsFastAsPossibleKeepsSimulatedTime) {
  PacedClock clock(std::make_unique<SimulatedClock>(), 0);  // <= 0: no pacing
  for (int i = 0; i < 100000; ++i) clock.Advance(0.01);  // would be 1000 s if paced
  EXPECT_NEAR(clock.Now(), 1000.0, 1e-6);
  EXPECT_TRUE(clock.IsSimulated());
}

TEST(Clock, PacedClockDecoratesTheInnerClock) {
  auto inner = std::make_unique<SimulatedClock>();
  SimulatedClock* raw = inner.get();
  PacedClock clock(std::move(inner), 1000);
  raw->Advance(2.5);  // time kept by the inner clock shows through
  EXPECT_DOUBLE_EQ(clock.Now(), 2.5);
  clock.Advance(0.001);
  EXPECT_DOUBLE_EQ(raw->Now(), 2.501);
  clock.SetSpeedFactor(0);
  EXPECT_EQ(clock.speed_factor(), 0);
}

TEST(Clock, WallClockIsMonotonic) {
  WallClock clock;
  const double t0 = clock.Now();
  clock.Advance(0.002);
  EXPECT_GE(clock.Now(), t0 + 0.002);  // sleeps at least the tick
  EXPECT_FALSE(clock.IsSimulated());
}

}  // namespace
}  // namespace vgrasp
