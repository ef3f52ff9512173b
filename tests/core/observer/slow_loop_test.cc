// The slow loop's maths (core/observer/slow_loop.h) against analytic expectations.
#include "core/observer/slow_loop.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "lipmwalk/sensor_frame.h"

namespace lipmwalk::observer {
namespace {

constexpr double kDt = 0.012;  // the V6 cycle [s]

// A robot whose measured CoM sits a constant d from the model's and that follows the commanded
// CoM exactly: the residual is d − offset. The closed loop is offset' = (d − offset) / tau, so
// offset(t) = d (1 − exp(−t/tau)) (discretised: 1 − (1 − dt/tau)^n).
GTEST_TEST(SlowLoopTest, OffsetConvergesToAConstantErrorWithItsTimeConstant) {
  const double tau = 2.0;
  const Eigen::Vector2d d(0.007, -0.004);
  ComOffsetState s;
  const int n_tau = static_cast<int>(std::lround(tau / kDt));  // cycles in one time constant
  for (int k = 0; k < n_tau; ++k) UpdateComOffset(d - s.offset, kDt, tau, 0.015, &s);
  const double expected = 1.0 - std::pow(1.0 - kDt / tau, n_tau);  // 0.632 (e^-1 to 1e-3)
  EXPECT_NEAR(expected, 1.0 - std::exp(-1.0), 2e-3);
  EXPECT_NEAR(s.offset.x(), d.x() * expected, 1e-12);
  EXPECT_NEAR(s.offset.y(), d.y() * expected, 1e-12);
  for (int k = 0; k < 10 * n_tau; ++k) UpdateComOffset(d - s.offset, kDt, tau, 0.015, &s);
  EXPECT_NEAR(s.offset.x(), d.x(), 1e-6);  // e^-11 of the error left
  EXPECT_NEAR(s.offset.y(), d.y(), 1e-6);
}

// A constant bias the robot does not follow (the residual stays 0.03 m whatever is commanded)
// drives the integrator into its saturation and no further.
GTEST_TEST(SlowLoopTest, OffsetSaturatesUnderAnUnfollowedBias) {
  ComOffsetState s;
  for (int k = 0; k < 10000; ++k) {
    UpdateComOffset(Eigen::Vector2d(0.03, -0.03), kDt, 2.0, 0.015, &s);
  }
  EXPECT_DOUBLE_EQ(s.offset.x(), 0.015);
  EXPECT_DOUBLE_EQ(s.offset.y(), -0.015);
  // and it comes back from the bound as soon as the residual turns (no wind-up)
  UpdateComOffset(Eigen::Vector2d(-0.001, 0.001), kDt, 2.0, 0.015, &s);
  EXPECT_NEAR(s.offset.x(), 0.015 - 0.001 * kDt / 2.0, 1e-15);
}

GTEST_TEST(SlowLoopTest, OffsetOffOrNonFiniteLeavesTheState) {
  ComOffsetState s;
  s.offset << 0.002, 0.001;
  UpdateComOffset(Eigen::Vector2d(0.01, 0.01), kDt, 0.0, 0.015, &s);  // tau 0: off
  UpdateComOffset(Eigen::Vector2d(NAN, 0.01), kDt, 2.0, 0.015, &s);
  EXPECT_EQ(s.offset, Eigen::Vector2d(0.002, 0.001));
}

// Executed phases of 0.24 s for planned 0.25 s: the ratio approaches 0.96 as 1 − (1 − w/tau)^n.
GTEST_TEST(SlowLoopTest, RatioApproachesAConstantSampleWithItsTimeConstant) {
  const double tau = 1.0, w = 0.24, sample = 0.96;
  RatioEstimate r;
  for (int n = 1; n <= 20; ++n) {
    UpdateRatio(sample, w, tau, 0.15, &r);
    const double expected = 1.0 + (sample - 1.0) * (1.0 - std::pow(1.0 - w / tau, n));
    EXPECT_NEAR(r.ratio, expected, 1e-12) << n;
  }
}

// The bound: a sample beyond it counts as the bound, the estimate never leaves it.
GTEST_TEST(SlowLoopTest, RatioIsBounded) {
  RatioEstimate r;
  UpdateRatio(0.5, 0.25, 0.25, 0.15, &r);  // gain 1: one sample is the estimate
  EXPECT_DOUBLE_EQ(r.ratio, 0.85);
  for (int k = 0; k < 100; ++k) {
    UpdateRatio(3.0, 0.25, 1.0, 0.15, &r);
    EXPECT_LE(r.ratio, 1.15);
  }
  EXPECT_NEAR(r.ratio, 1.15, 1e-9);  // approached from below: (1 − 0.25)^99 of 0.3 left
  const double held = r.ratio;
  UpdateRatio(NAN, 0.25, 1.0, 0.15, &r);
  UpdateRatio(0.9, 0.25, 0.0, 0.15, &r);  // off
  EXPECT_EQ(r.ratio, held);
  const double before = r.ratio;
  UpdateRatio(0.9, 0.0, 1.0, 0.15, &r);  // no weight
  EXPECT_EQ(r.ratio, before);
}

// The step-size ratio as the engine applies it (walking_engine.cc PlanAhead): the forward step is
// v · T · (executed / planned duration) / (measured / commanded step). A servo whose real steps are
// 10 % longer and phases that end 4 % early: the estimates converge to 1.10 and 0.96, and the
// real speed (real step / executed duration) comes back to the request.
GTEST_TEST(SlowLoopTest, StepSizedByTheRatiosWalksTheRequestedSpeed) {
  const double v = 0.20, T = 0.25, lag = 1.10, shortening = 0.96;
  RatioEstimate duration, step;
  double real_speed = 0.0;
  for (int phase = 0; phase < 200; ++phase) {
    const double commanded = v * T * duration.ratio / step.ratio;
    const double executed = T * shortening;
    const double real_step = commanded * lag;
    real_speed = real_step / executed;
    UpdateRatio(executed / T, executed, 1.0, 0.15, &duration);
    UpdateRatio(real_step / commanded, executed, 1.0, 0.2, &step);
  }
  EXPECT_NEAR(duration.ratio, shortening, 1e-9);
  EXPECT_NEAR(step.ratio, lag, 1e-9);
  EXPECT_NEAR(real_speed, v, 1e-9);
  // without the ratios the same robot walks lag / shortening = 1.146 times the request
  EXPECT_NEAR(v * T * lag / (T * shortening) / v, 1.1458, 1e-4);
}

// The heat relief's schedule: none below start, linear to max_raise at full, held above; nothing
// for an unreported temperature, a zero height or an empty band.
GTEST_TEST(SlowLoopTest, HeatReliefTargetIsLinearBetweenStartAndFull) {
  EXPECT_EQ(HeatReliefTarget(25.0, 60.0, 74.0, 0.01), 0.0);
  EXPECT_EQ(HeatReliefTarget(60.0, 60.0, 74.0, 0.01), 0.0);
  EXPECT_NEAR(HeatReliefTarget(67.0, 60.0, 74.0, 0.01), 0.005, 1e-15);
  EXPECT_NEAR(HeatReliefTarget(74.0, 60.0, 74.0, 0.01), 0.01, 1e-15);
  EXPECT_NEAR(HeatReliefTarget(95.0, 60.0, 74.0, 0.01), 0.01, 1e-15);
  EXPECT_EQ(HeatReliefTarget(std::numeric_limits<double>::quiet_NaN(), 60.0, 74.0, 0.01), 0.0);
  EXPECT_EQ(HeatReliefTarget(80.0, 60.0, 74.0, 0.0), 0.0);   // off
  EXPECT_EQ(HeatReliefTarget(80.0, 74.0, 74.0, 0.01), 0.0);  // no band
}

// The raise follows the schedule at kHeatReliefRate: from 0 to the full 10 mm in 5 s of 12 ms
// cycles, back down at the same rate once the knee has cooled; a non-finite temperature lets it
// fall back to 0 (nothing is known, the nominal stance is the safe one).
GTEST_TEST(SlowLoopTest, HeatReliefRaiseIsRateLimited) {
  HeatReliefState s;
  const double dt = 0.012;
  UpdateHeatRelief(80.0, dt, 60.0, 74.0, 0.01, &s);
  EXPECT_NEAR(s.raise_m, kHeatReliefRate * dt, 1e-15);
  int cycles = 1;
  while (s.raise_m < 0.01 && cycles < 10000) {
    UpdateHeatRelief(80.0, dt, 60.0, 74.0, 0.01, &s);
    ++cycles;
  }
  EXPECT_NEAR(cycles * dt, 0.01 / kHeatReliefRate, dt);
  EXPECT_EQ(s.raise_m, 0.01);  // it stops at the target, exactly
  UpdateHeatRelief(67.0, dt, 60.0, 74.0, 0.01, &s);
  EXPECT_NEAR(s.raise_m, 0.01 - kHeatReliefRate * dt, 1e-15);
  for (int k = 0; k < 10000; ++k) {
    UpdateHeatRelief(std::numeric_limits<double>::quiet_NaN(), dt, 60.0, 74.0, 0.01, &s);
  }
  EXPECT_EQ(s.raise_m, 0.0);
  UpdateHeatRelief(80.0, 0.0, 60.0, 74.0, 0.01, &s);  // no time: no change
  EXPECT_EQ(s.raise_m, 0.0);
}

GTEST_TEST(SlowLoopTest, HottestKneeIgnoresOtherJointsAndBadValues) {
  LolaJointArray t{};
  for (double& x : t) x = 30.0;
  t[Index(Joint::kLHipPitch)] = 90.0;  // not a knee
  t[Index(Joint::kLKneePitch)] = 55.0;
  t[Index(Joint::kRKneePitch)] = 61.5;
  EXPECT_EQ(HottestKnee(t), 61.5);
  t[Index(Joint::kRKneePitch)] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(HottestKnee(t), 55.0);
  t[Index(Joint::kLKneePitch)] = 1e9;  // implausible
  EXPECT_TRUE(std::isnan(HottestKnee(t)));
  EXPECT_TRUE(std::isnan(HottestKnee(SensorFrame{}.joint_temperature)));  // not reported
}

}  // namespace
}  // namespace lipmwalk::observer
