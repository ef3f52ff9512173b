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

// The trapezoidal turn (TurnBlend): ends, continuity of the rotation and its speed, the mean,
// the peak-to-mean ratio against its closed form, and the raised cosine at ramp 0.5.
GTEST_TEST(SwingTrajectoryTest, TurnBlendIsATrapezoidWithSineRampsOfTheStatedPeak) {
  constexpr double kPi = 3.14159265358979323846;
  for (double r : {0.05, 0.1, 0.2, 0.3, 0.45}) {
    auto p = [r](double s) { return TurnBlend(s, r); };
    EXPECT_EQ(p(0.0), 0.0) << r;
    EXPECT_DOUBLE_EQ(p(1.0), 1.0) << r;
    EXPECT_EQ(p(-0.3), 0.0) << r;  // clamped outside
    EXPECT_DOUBLE_EQ(p(1.4), 1.0) << r;
    EXPECT_NEAR(p(0.5), 0.5, 1e-12) << r;
    // zero speed at both ends (one-sided: clamped outside), the peak speed over the middle
    const double k = TurnPeakToMean(r);
    EXPECT_NEAR(k, 1.0 / (1.0 - 2.0 * r * (1.0 - 2.0 / kPi)), 1e-12) << r;
    EXPECT_NEAR((p(1e-7) - p(0.0)) / 1e-7, 0.0, 1e-4) << r;
    EXPECT_NEAR((p(1.0) - p(1.0 - 1e-7)) / 1e-7, 0.0, 1e-4) << r;
    double peak = 0.0, mean = 0.0, last_speed = 0.0, largest_speed_jump = 0.0;
    double last = 0.0, largest_jump = 0.0;
    const int n = 20000;
    for (int i = 1; i <= n; ++i) {
      const double s = (i - 0.5) / n;
      const double speed = Derivative(p, s);
      peak = std::max(peak, speed);
      mean += p(s) / n;
      EXPECT_GE(speed, -1e-9) << r << " " << s;  // monotonic
      if (i > 1) largest_speed_jump = std::max(largest_speed_jump, std::abs(speed - last_speed));
      largest_jump = std::max(largest_jump, std::abs(p(s) - last));
      last_speed = speed;
      last = p(s);
      // point-symmetric about (1/2, 1/2)
      EXPECT_NEAR(p(s) + p(1.0 - s), 1.0, 1e-12) << r << " " << s;
    }
    EXPECT_NEAR(peak, k, 1e-6) << r;  // the speed's peak, the mean speed over the window being 1
    EXPECT_NEAR(Derivative(p, 0.5), k, 1e-6) << r;  // constant in the middle
    EXPECT_NEAR(Derivative(p, r + 0.5 * (0.5 - r)), k, 1e-6) << r;
    EXPECT_NEAR(mean, 0.5, 1e-6) << r;  // the window's mean progress (MeanTurnProgress)
    // continuous and C1: no jump of the rotation or its speed beyond a step's share of the
    // largest slope and curvature (k / n, k pi / (2 r) / n)
    EXPECT_LT(largest_jump, 1.01 * k / n) << r;
    EXPECT_LT(largest_speed_jump, 1.01 * k * kPi / (2.0 * r) / n) << r;
    // the inverse
    EXPECT_NEAR(TurnRampForPeakToMean(k), r, 1e-12) << r;
  }
  // ramp 0.5: the raised cosine, peak pi / 2
  for (double s : {0.0, 0.1, 0.37, 0.5, 0.8, 1.0}) EXPECT_EQ(TurnBlend(s, 0.5), Blend(s));
  EXPECT_EQ(TurnPeakToMean(0.5), 0.5 * kPi);
  EXPECT_EQ(TurnPeakToMean(0.7), 0.5 * kPi);  // clamped
  EXPECT_EQ(TurnPeakToMean(0.0), TurnPeakToMean(kMinTurnRamp));
  EXPECT_EQ(TurnRampForPeakToMean(2.0), 0.5);
  EXPECT_EQ(TurnRampForPeakToMean(1.0), kMinTurnRamp);
  // TurnProfile maps the window onto it
  const TurnWindow w{0.1, 0.9, 0.2};
  EXPECT_EQ(TurnProfile(0.05, w), 0.0);
  EXPECT_DOUBLE_EQ(TurnProfile(0.3, w), TurnBlend(0.25, 0.2));
  EXPECT_DOUBLE_EQ(TurnProfile(0.95, w), 1.0);
}

// With swing.turn_ramp_share below 0.5 the window keeps the raised cosine wherever it fits, and
// beyond its widest span shortens the ramps to the longest whose peak is the allowed speed.
GTEST_TEST(SwingTrajectoryTest, TurnWindowShortensItsRampsOnlyBeyondTheWidestRaisedCosine) {
  SwingParams p;
  p.turn_delay = 0.05;
  p.turn_end = 0.55;
  p.turn_speed_share = 0.9;
  const double hip_speed = 4.5, gain = std::sqrt(2.0), T = 0.2;
  SwingParams cosine = p;  // turn_ramp_share 0.5
  p.turn_ramp_share = 0.1;
  for (double rotation : {0.1, 0.4, 0.6}) {  // within the raised cosine's reach: unchanged
    const TurnWindow a = CalcTurnWindow(p, rotation, T, hip_speed, gain);
    const TurnWindow b = CalcTurnWindow(cosine, rotation, T, hip_speed, gain);
    EXPECT_EQ(a.begin, b.begin) << rotation;
    EXPECT_EQ(a.end, b.end) << rotation;
    EXPECT_EQ(a.ramp, 0.5) << rotation;
  }
  // beyond it: the widest window, ramps shortened so that the peak speed is the allowed share
  const double speed = p.turn_speed_share * hip_speed;
  const double widest_rotation = 0.95 * T * speed * gain / (0.5 * 3.14159265358979323846);
  for (double rotation : {1.05 * widest_rotation, 1.3 * widest_rotation}) {
    const TurnWindow w = CalcTurnWindow(p, rotation, T, hip_speed, gain);
    EXPECT_DOUBLE_EQ(w.end, 1.0);
    EXPECT_LT(w.ramp, 0.5);
    EXPECT_GT(w.ramp, p.turn_ramp_share);
    auto q = [&](double u) { return (rotation / gain) * TurnProfile(u, w); };
    EXPECT_NEAR(Derivative(q, 0.5 * (w.begin + w.end)) / T, speed, 1e-6) << rotation;
  }
  // at the shortest ramps' reach the ramp is turn_ramp_share; beyond it too (the peak then
  // exceeds the share: the rate limiter's and the turn limit's business)
  const double k = TurnPeakToMean(p.turn_ramp_share);
  const double reach = 0.95 * T * speed * gain / k;
  EXPECT_NEAR(CalcTurnWindow(p, reach, T, hip_speed, gain).ramp, p.turn_ramp_share, 1e-9);
  EXPECT_EQ(CalcTurnWindow(p, 2.0 * reach, T, hip_speed, gain).ramp, p.turn_ramp_share);
  EXPECT_EQ(WidestTurnWindow(p).ramp, p.turn_ramp_share);
}

}  // namespace
}  // namespace lipmwalk::engine
