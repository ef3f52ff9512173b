#include "core/odometry/heading_hold.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace lipmwalk::odometry {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Only a speed request that walks straight (some translation, no turn) while walking is held;
// everything else passes the requested turn through and forgets the held heading.
GTEST_TEST(HeadingHoldTest, HoldsOnlyAStraightSpeedWalk) {
  HeadingHoldState s;
  const Pose2 straight{0.2, 0.0, 0.0};
  EXPECT_EQ(HeadingHoldTurn(0.5, true, true, {0.2, 0.0, 0.3}, 1.0, &s), 0.3);  // a turn asked
  EXPECT_FALSE(s.holding);
  EXPECT_EQ(HeadingHoldTurn(0.5, true, true, {0.0, 0.0, 0.0}, 1.0, &s), 0.0);  // in place
  EXPECT_FALSE(s.holding);
  EXPECT_EQ(HeadingHoldTurn(0.5, false, true, straight, 1.0, &s), 0.0);  // a target or steps
  EXPECT_FALSE(s.holding);
  EXPECT_EQ(HeadingHoldTurn(0.5, true, false, straight, 1.0, &s), 0.0);  // standing
  EXPECT_FALSE(s.holding);
  EXPECT_EQ(HeadingHoldTurn(0.0, true, true, straight, 1.0, &s), 0.0);  // off
  EXPECT_FALSE(s.holding);
  // on: the heading it begins with is held (no turn at first), then k (held − now)
  EXPECT_EQ(HeadingHoldTurn(0.5, true, true, straight, 1.0, &s), 0.0);
  EXPECT_TRUE(s.holding);
  EXPECT_EQ(s.heading, 1.0);
  EXPECT_NEAR(HeadingHoldTurn(0.5, true, true, straight, 1.1, &s), -0.05, 1e-12);
  EXPECT_NEAR(HeadingHoldTurn(0.5, true, true, {0.0, -0.05, 0.0}, 0.9, &s), 0.05, 1e-12);
  // a large deviation is turned back at kMaxHoldTurnRate at most
  EXPECT_NEAR(HeadingHoldTurn(0.5, true, true, straight, 3.0, &s), -kMaxHoldTurnRate, 1e-12);
  // a turn asked forgets it: the next straight walk holds its own heading
  HeadingHoldTurn(0.5, true, true, {0.2, 0.0, 0.5}, 2.0, &s);
  EXPECT_FALSE(s.holding);
  EXPECT_EQ(HeadingHoldTurn(0.5, true, true, straight, 2.0, &s), 0.0);
  EXPECT_EQ(s.heading, 2.0);
}

// Across ±π the deviation is wrapped: held at 3.1 rad, a heading of −3.1 rad is 0.083 rad past it.
GTEST_TEST(HeadingHoldTest, WrapsTheDeviation) {
  HeadingHoldState s;
  HeadingHoldTurn(1.0, true, true, {0.2, 0.0, 0.0}, 3.1, &s);
  EXPECT_NEAR(HeadingHoldTurn(1.0, true, true, {0.2, 0.0, 0.0}, -3.1, &s), -(2 * kPi - 6.2), 1e-12);
}

// Closed loop against a constant disturbing turn d (the gait turning by itself): ψ̇ = ω_hold + d,
// the heading measured a step (0.25 s) late. The proportional hold settles at d / k off the held
// heading and the rate goes to zero: with d = 0.08 rad/s (4.6 deg/s, the worst robot's drift)
// and k = 0.5 1/s, 0.16 rad, the rate below 1e-4 rad/s after 30 s (the transient decays as
// exp(−k t)), and no overshoot beyond 10 % (k times the delay, 0.125, is far below the 1 of a
// delayed loop's limit of stability).
GTEST_TEST(HeadingHoldTest, StopsAConstantDriftAtDOverKOff) {
  const double d = 0.08, k = 0.5, dt = 0.012, delay = 0.25;
  const int lag = static_cast<int>(std::lround(delay / dt));
  HeadingHoldState s;
  std::vector<double> psi(1, 0.0);
  double max_dev = 0.0, rate = 0.0;
  for (int i = 0; i < static_cast<int>(30.0 / dt); ++i) {
    const double measured = psi[std::max(0, static_cast<int>(psi.size()) - 1 - lag)];
    const double w = HeadingHoldTurn(k, true, true, {0.2, 0.0, 0.0}, measured, &s);
    rate = w + d;
    psi.push_back(psi.back() + rate * dt);
    max_dev = std::max(max_dev, psi.back());
  }
  EXPECT_NEAR(psi.back(), d / k, 1e-3);
  EXPECT_LT(std::abs(rate), 1e-4);
  EXPECT_LT(max_dev, 1.1 * d / k);
}

}  // namespace
}  // namespace lipmwalk::odometry
