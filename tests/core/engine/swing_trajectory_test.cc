#include "core/engine/swing_trajectory.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace lipmwalk::engine {
namespace {

// Central difference; with h = 1e-6 the truncation error is O(h^2) on smooth profiles.
template <class F>
double Derivative(F f, double u) {
  const double h = 1e-6;
  return (f(u + h) - f(u - h)) / (2 * h);
}

GTEST_TEST(SwingTrajectoryTest, ProfilesHaveZeroVelocityAtLiftOffAndTouchDown) {
  EXPECT_EQ(Blend(0.0), 0.0);
  EXPECT_DOUBLE_EQ(Blend(1.0), 1.0);
  EXPECT_DOUBLE_EQ(Blend(0.5), 0.5);
  EXPECT_EQ(LiftProfile(0.0), 0.0);
  EXPECT_EQ(LiftProfile(1.0), 0.0);
  EXPECT_DOUBLE_EQ(LiftProfile(0.5), 1.0);
  // one-sided at the ends: the profiles are clamped outside [0, 1]
  for (double u : {1e-4, 1.0 - 1e-4}) {
    EXPECT_NEAR(Derivative(Blend, u), 0.0, 2e-3) << u;
    EXPECT_NEAR(Derivative(LiftProfile, u), 0.0, 5e-3) << u;
  }
  EXPECT_NEAR(Derivative(LiftProfile, 0.5), 0.0, 1e-6);  // apex
}

GTEST_TEST(SwingTrajectoryTest, FootStartsAndEndsOnTheGroundAtItsPoses) {
  const Pose2 start{-0.06, -0.10, -0.2};
  const Pose2 target{0.07, -0.11, 0.3};
  const TurnWindow turn{0.1, 0.6};
  for (double delay : {0.0, 0.15}) {
    const SolePose a = CalcSwingPose(0.0, start, target, 0.02, 0.005, -1.0, -0.05, delay, turn);
    const SolePose b = CalcSwingPose(1.0, start, target, 0.02, 0.005, -1.0, -0.05, delay, turn);
    EXPECT_DOUBLE_EQ(a.x, start.x);
    EXPECT_DOUBLE_EQ(a.y, start.y);
    EXPECT_DOUBLE_EQ(a.yaw, start.theta);
    EXPECT_EQ(a.z, 0.0);
    EXPECT_EQ(a.pitch, 0.0);
    EXPECT_DOUBLE_EQ(b.x, target.x);
    EXPECT_DOUBLE_EQ(b.y, target.y);
    EXPECT_DOUBLE_EQ(b.yaw, target.theta);
    EXPECT_EQ(b.z, 0.0);
    const SolePose mid = CalcSwingPose(0.5, start, target, 0.02, 0.005, -1.0, -0.05, delay, turn);
    EXPECT_DOUBLE_EQ(mid.z, 0.02);
    EXPECT_DOUBLE_EQ(mid.pitch, -0.05);
    EXPECT_NEAR(mid.y, 0.5 * (start.y + target.y) - 0.005, 1e-15);  // right foot: outward is -y
  }
  // with a move delay the foot first rises without moving, and lands vertically
  const SolePose early = CalcSwingPose(0.1, start, target, 0.02, 0.0, 1.0, 0.0, 0.15, turn);
  EXPECT_DOUBLE_EQ(early.x, start.x);
  EXPECT_GT(early.z, 0.0);
  const SolePose late = CalcSwingPose(0.9, start, target, 0.02, 0.0, 1.0, 0.0, 0.15, turn);
  EXPECT_DOUBLE_EQ(late.x, target.x);
  EXPECT_GT(late.z, 0.0);
}

GTEST_TEST(SwingTrajectoryTest, TouchDownVelocityIsZeroInEveryCoordinate) {
  const Pose2 start{-0.05, 0.1, 0.0}, target{0.06, 0.12, 0.4};
  for (double delay : {0.0, 0.1}) {
    auto pose = [&](double u) {
      return CalcSwingPose(std::min(u, 1.0), start, target, 0.02, 0.005, 1.0, 0.1, delay,
                           TurnWindow{delay, 1.0 - delay});
    };
    const double u = 1.0 - 1e-4;
    EXPECT_NEAR(Derivative([&](double v) { return pose(v).x; }, u), 0.0, 1e-3);
    EXPECT_NEAR(Derivative([&](double v) { return pose(v).y; }, u), 0.0, 1e-3);
    EXPECT_NEAR(Derivative([&](double v) { return pose(v).z; }, u), 0.0, 1e-3);
    EXPECT_NEAR(Derivative([&](double v) { return pose(v).yaw; }, u), 0.0, 1e-3);
  }
}

GTEST_TEST(SwingTrajectoryTest, FootTurnsWithinItsWindowOnly) {
  const Pose2 start{-0.05, 0.1, -0.2}, target{0.06, 0.12, 0.3};
  const TurnWindow turn{0.1, 0.55};
  auto yaw = [&](double u) {
    return CalcSwingPose(std::clamp(u, 0.0, 1.0), start, target, 0.02, 0.0, 1.0, 0.0, 0.0, turn)
        .yaw;
  };
  EXPECT_EQ(yaw(0.05), start.theta);  // still on the ground: no rotation yet
  EXPECT_EQ(yaw(0.1), start.theta);
  EXPECT_DOUBLE_EQ(yaw(0.55), target.theta);  // turned before the touch-down
  EXPECT_DOUBLE_EQ(yaw(0.8), target.theta);
  EXPECT_NEAR(yaw(0.325), 0.5 * (start.theta + target.theta), 1e-15);  // the window's middle
  // the rotation starts and ends at rest (same differentiation error as above)
  EXPECT_NEAR(Derivative(yaw, 0.1 + 1e-4), 0.0, 2e-2);
  EXPECT_NEAR(Derivative(yaw, 0.55 - 1e-4), 0.0, 2e-2);
  // while the position follows its own, wider profile
  const SolePose mid = CalcSwingPose(0.55, start, target, 0.02, 0.0, 1.0, 0.0, 0.0, turn);
  EXPECT_LT(mid.x, target.x);
  EXPECT_DOUBLE_EQ(TurnProfile(0.3, TurnWindow{0.3, 0.3}), 1.0);  // a degenerate window: a step
  EXPECT_EQ(TurnProfile(0.29, TurnWindow{0.3, 0.3}), 0.0);
}

GTEST_TEST(SwingTrajectoryTest, TurnWindowStretchesWhereTheHipYawPitchIsTooSlow) {
  SwingParams p;
  p.turn_delay = 0.1;
  p.turn_end = 0.6;
  p.turn_speed_share = 0.8;
  p.move_delay = 0.05;
  const double hip_speed = 4.5, gain = std::sqrt(2.0), T = 0.25;
  // a small rotation: the nominal window
  const TurnWindow small = CalcTurnWindow(p, 0.1, T, hip_speed, gain);
  EXPECT_DOUBLE_EQ(small.begin, 0.1);
  EXPECT_DOUBLE_EQ(small.end, 0.6);
  // a large one: stretched until the HipYawPitch's peak speed, by differentiating its travel
  // (rotation / gain) over the window, is the allowed share (central difference: O(h^2) error)
  const double rotation = 0.6;
  const TurnWindow big = CalcTurnWindow(p, -rotation, T, hip_speed, gain);
  EXPECT_GT(big.end, 0.6);
  EXPECT_DOUBLE_EQ(big.begin, 0.1);
  auto q = [&](double u) { return (rotation / gain) * TurnProfile(u, big); };
  const double middle = 0.5 * (big.begin + big.end);
  EXPECT_NEAR(Derivative(q, middle) / T, p.turn_speed_share * hip_speed, 1e-6);
  // never beyond the end of the horizontal motion
  const TurnWindow huge = CalcTurnWindow(p, 2.0, T, hip_speed, gain);
  EXPECT_DOUBLE_EQ(huge.end, 1.0 - p.move_delay);
  // which is the widest window (the turn limit's bound, turn_limit.h)
  const TurnWindow widest = WidestTurnWindow(p);
  EXPECT_DOUBLE_EQ(widest.begin, huge.begin);
  EXPECT_DOUBLE_EQ(widest.end, huge.end);
  // a turn delay past 0.9 is clamped, and the window keeps 0.05
  p.turn_delay = 0.99;
  EXPECT_DOUBLE_EQ(WidestTurnWindow(p).begin, 0.9);
  EXPECT_DOUBLE_EQ(WidestTurnWindow(p).end, 0.95);
  p.move_delay = 0.0;
  EXPECT_DOUBLE_EQ(WidestTurnWindow(p).end, 1.0);
}

}  // namespace
}  // namespace lipmwalk::engine
