// The slow loop's maths (core/observer/slow_loop.h) against analytic expectations.
#include "core/observer/slow_loop.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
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

// The lateral tracking's slope: a measured swing m = a e + b over a phase gives a whatever the
// offset b; a phase with too few cycles or no expected swing gives no sample.
GTEST_TEST(SlowLoopTest, LateralSlopeIsTheRegressionSlopeOfMeasuredOnExpected) {
  for (const double a : {1.0, 0.3, -0.2, 1.4}) {
    LateralSums s;
    for (int k = 0; k < 21; ++k) {
      const double e = 0.010 * std::sin(3.14159265358979 * k / 20.0) - 0.004;  // a phase's swing
      AccumulateLateral(e, a * e + 0.003, &s);
    }
    EXPECT_EQ(s.n, 21);
    EXPECT_NEAR(LateralSlope(s), a, 1e-9) << a;
  }
  LateralSums few;
  for (int k = 0; k < kMinLateralCycles - 1; ++k) AccumulateLateral(0.01 * k, 0.01 * k, &few);
  EXPECT_TRUE(std::isnan(LateralSlope(few)));
  AccumulateLateral(std::numeric_limits<double>::quiet_NaN(), 0.0, &few);  // skipped
  EXPECT_EQ(few.n, kMinLateralCycles - 1);
  AccumulateLateral(0.01 * (kMinLateralCycles - 1), 0.01 * (kMinLateralCycles - 1), &few);
  EXPECT_NEAR(LateralSlope(few), 1.0, 1e-9);
  LateralSums flat;  // an expected swing of 1 mm standard deviation (< kMinLateralSwing)
  for (int k = 0; k < 20; ++k) AccumulateLateral(k % 2 ? 0.001 : -0.001, 0.0, &flat);
  EXPECT_TRUE(std::isnan(LateralSlope(flat)));
}

// The rhythm: below min_tracking the factor grows by (weight / tau) (min_tracking - tracking) per
// phase, within the band it holds, above 2 - min_tracking it shrinks; always within [1, 1 + max].
GTEST_TEST(SlowLoopTest, RhythmGrowsWhileTheSwingIsNotFollowedAndHoldsInTheBand) {
  const double tau = 4.0, w = 0.25, lo = 0.7, max_change = 0.2;
  RhythmState s;
  // the tracking estimate: one phase moves it by min(1, w / (tau / 8)) = 0.5 of the way
  UpdateRhythm(0.2, w, tau, lo, max_change, &s);
  EXPECT_NEAR(s.tracking, 1.0 + 0.5 * (0.2 - 1.0), 1e-12);  // 0.6
  EXPECT_NEAR(s.factor, 1.0 + (w / tau) * (lo - 0.6), 1e-12);
  const double f1 = s.factor;
  UpdateRhythm(0.2, w, tau, lo, max_change, &s);  // tracking 0.4
  EXPECT_NEAR(s.tracking, 0.4, 1e-12);
  EXPECT_NEAR(s.factor, f1 + (w / tau) * (lo - 0.4), 1e-12);
  for (int k = 0; k < 200; ++k) UpdateRhythm(0.2, w, tau, lo, max_change, &s);
  EXPECT_EQ(s.factor, 1.0 + max_change);  // saturated, no further
  // the slower rhythm swings (slope 1.15, inside [0.7, 1.3]): the factor holds
  for (int k = 0; k < 200; ++k) UpdateRhythm(1.15, w, tau, lo, max_change, &s);
  EXPECT_NEAR(s.tracking, 1.15, 1e-9);
  EXPECT_EQ(s.factor, 1.0 + max_change);
  // swinging much further than expected: it shrinks back, never below 1
  UpdateRhythm(1.8, w, tau, lo, max_change, &s);
  const double t = 1.15 + 0.5 * (1.8 - 1.15);
  EXPECT_NEAR(s.factor, 1.0 + max_change - (w / tau) * (t - 1.3), 1e-12);
  for (int k = 0; k < 200; ++k) UpdateRhythm(5.0, w, tau, lo, max_change, &s);  // clamped to 2
  EXPECT_NEAR(s.tracking, 2.0, 1e-9);
  EXPECT_EQ(s.factor, 1.0);
}

GTEST_TEST(SlowLoopTest, RhythmIgnoresBadInput) {
  RhythmState s;
  s.factor = 1.1;
  s.tracking = 0.5;
  UpdateRhythm(std::numeric_limits<double>::quiet_NaN(), 0.25, 4.0, 0.7, 0.2, &s);
  UpdateRhythm(0.1, 0.25, 0.0, 0.7, 0.2, &s);  // off
  UpdateRhythm(0.1, 0.0, 4.0, 0.7, 0.2, &s);   // no phase
  EXPECT_EQ(s.factor, 1.1);
  EXPECT_EQ(s.tracking, 0.5);
  UpdateRhythm(1.0, 0.25, 4.0, 0.7, 0.0, &s);  // no room: back to 1
  EXPECT_EQ(s.factor, 1.0);
}

// The cap: the planner's step at the nominal duration T0 f is about f v_x T0 (forward), 2 f v T0
// (the outer foot sideways and turning), so the cap is margin max_step / (v T0) on the axis that
// binds, never below 1.
GTEST_TEST(SlowLoopTest, RhythmFactorIsCappedWhereTheStepLimitWouldBind) {
  const PlannerParams lim;  // 0.08 forward, 0.06 backward, 0.11 sideways, 0.9 rad
  const double T = 0.25;
  EXPECT_EQ(CapRhythmFactor(1.2, T, Pose2{}, Pose2{}, lim), 1.2);  // on the spot
  // 0.30 m/s: 0.075 m at f = 1, the cap 0.95 0.08 / 0.075 = 1.013
  EXPECT_NEAR(CapRhythmFactor(1.2, T, Pose2{0.30, 0.0, 0.0}, Pose2{}, lim),
              kRhythmStepMargin * 0.08 / (0.30 * T), 1e-12);
  EXPECT_EQ(CapRhythmFactor(1.2, T, Pose2{0.10, 0.0, 0.0}, Pose2{}, lim), 1.2);  // room enough
  // the requested speed counts where it is the larger (the planner still accelerating)
  EXPECT_NEAR(CapRhythmFactor(1.2, T, Pose2{0.05, 0.0, 0.0}, Pose2{0.28, 0.0, 0.0}, lim),
              kRhythmStepMargin * 0.08 / (0.28 * T), 1e-12);
  EXPECT_EQ(CapRhythmFactor(1.2, T, Pose2{0.05, 0.0, 0.0}, Pose2{0.40, 0.0, 0.0}, lim), 1.0);
  // backward: the backward limit
  EXPECT_NEAR(CapRhythmFactor(1.2, T, Pose2{-0.2, 0.0, 0.0}, Pose2{}, lim),
              kRhythmStepMargin * 0.06 / (0.2 * T), 1e-12);
  // sideways: the outer foot's step covers two phases
  EXPECT_NEAR(CapRhythmFactor(1.2, T, Pose2{0.0, 0.18, 0.0}, Pose2{}, lim),
              kRhythmStepMargin * 0.11 / (2.0 * 0.18 * T), 1e-12);
  // turning keeps the nominal duration
  EXPECT_EQ(CapRhythmFactor(1.2, T, Pose2{0.0, 0.0, 1.0}, Pose2{}, lim), 1.0);
  EXPECT_EQ(CapRhythmFactor(1.2, T, Pose2{}, Pose2{0.0, 0.0, -0.11}, lim), 1.0);
  EXPECT_EQ(CapRhythmFactor(1.2, T, Pose2{0.0, 0.0, 0.09}, Pose2{}, lim), 1.2);
  EXPECT_EQ(
      CapRhythmFactor(1.2, T, Pose2{}, Pose2{std::numeric_limits<double>::quiet_NaN(), 0, 0}, lim),
      1.2);
}

// SoleTilt inverts R_y(pitch) R_x(roll) applied to the vertical, for any length of z_S.
GTEST_TEST(SlowLoopTest, SoleTiltInvertsPitchAfterRoll) {
  for (double roll : {-0.3, -0.05, 0.0, 0.02, 0.4}) {
    for (double pitch : {-0.5, -0.01, 0.0, 0.03, 0.3}) {
      const Eigen::Vector3d z = (Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX())) *
                                Eigen::Vector3d::UnitZ();
      const Eigen::Vector2d t = SoleTilt(2.5 * z);
      EXPECT_NEAR(t.x(), roll, 1e-12) << roll << " " << pitch;
      EXPECT_NEAR(t.y(), pitch, 1e-12) << roll << " " << pitch;
    }
  }
  EXPECT_EQ(SoleTilt(Eigen::Vector3d::UnitZ()), Eigen::Vector2d::Zero());
  EXPECT_EQ(SoleTilt(Eigen::Vector3d::Zero()), Eigen::Vector2d::Zero());
  EXPECT_EQ(SoleTilt(Eigen::Vector3d(NAN, 0.0, 1.0)), Eigen::Vector2d::Zero());
}

// A flat foot's FSRs: the load shares (FL, FR, RL, RR: left edge FL + RL, front FL + FR).
constexpr SoleLoad kFlat{0.5, 0.5, true};
constexpr double kEdge = 0.03;  // observer.sole_tilt_edge_share

GTEST_TEST(SlowLoopTest, SoleLoadSharesAreTheEdgesShareOfTheFootsLoad) {
  const SoleLoad l = SoleLoadShares(1.0, 2.0, 0.5, 1.5);  // 5 kg
  EXPECT_TRUE(l.valid);
  EXPECT_DOUBLE_EQ(l.left_share, 1.5 / 5.0);
  EXPECT_DOUBLE_EQ(l.front_share, 3.0 / 5.0);
  EXPECT_DOUBLE_EQ(SoleLoadShares(-0.02, 2.0, 0.0, 2.0).left_share, 0.0);  // noise below 0
  EXPECT_FALSE(SoleLoadShares(0.2, 0.2, 0.2, 0.2).valid);                  // below kSoleTiltMinLoad
  EXPECT_FALSE(SoleLoadShares(NAN, 0.2, 0.2, 0.2).valid);
}

// A constant measured tilt d of one leg on a flat foot: its estimate approaches d as
// 1 − (1 − dt/tau)^n (a low-pass of the measurement, which the correction does not change while
// the foot is flat: slow_loop.h), the other leg's estimate stays; it saturates at ±max_tilt; a
// sample beyond 2 max_tilt or without valid FSRs is skipped.
GTEST_TEST(SlowLoopTest, SoleTiltIsALowPassOfTheSupportLegsMeasurement) {
  const double tau = 1.0, max_tilt = 0.07;
  const Eigen::Vector2d d(0.033, -0.012);  // random:2's left roll offsets' sum; a pitch
  SoleTiltState s;
  const int n = static_cast<int>(std::lround(tau / kDt));
  for (int k = 0; k < n; ++k) UpdateSoleTilt(0, d, kFlat, kDt, tau, max_tilt, kEdge, true, &s);
  const double share = 1.0 - std::pow(1.0 - kDt / tau, n);
  EXPECT_NEAR(s.tilt[0].x(), d.x() * share, 1e-12);
  EXPECT_NEAR(s.tilt[0].y(), d.y() * share, 1e-12);
  EXPECT_EQ(s.tilt[1], Eigen::Vector2d::Zero());
  for (int k = 0; k < 20 * n; ++k) UpdateSoleTilt(0, d, kFlat, kDt, tau, max_tilt, kEdge, true, &s);
  EXPECT_NEAR(s.tilt[0].x(), d.x(), 1e-8);
  EXPECT_NEAR(s.tilt[0].y(), d.y(), 1e-8);
  // the right leg: saturation at max_tilt (a 0.1 rad tilt is within 2 max_tilt)
  for (int k = 0; k < 20 * n; ++k) {
    UpdateSoleTilt(1, Eigen::Vector2d(0.1, -0.1), kFlat, kDt, tau, max_tilt, kEdge, true, &s);
  }
  EXPECT_DOUBLE_EQ(s.tilt[1].x(), max_tilt);
  EXPECT_DOUBLE_EQ(s.tilt[1].y(), -max_tilt);
  // skipped: beyond 2 max_tilt (a foot on its edge), no FSRs, non-finite, tau 0, a bad side
  const SoleTiltState before = s;
  UpdateSoleTilt(0, Eigen::Vector2d(0.0, 0.15), kFlat, kDt, tau, max_tilt, kEdge, true, &s);
  UpdateSoleTilt(0, Eigen::Vector2d(0.01, 0.0), SoleLoad{}, kDt, tau, max_tilt, kEdge, true, &s);
  UpdateSoleTilt(0, Eigen::Vector2d(NAN, 0.0), kFlat, kDt, tau, max_tilt, kEdge, true, &s);
  UpdateSoleTilt(0, Eigen::Vector2d(0.01, 0.0), kFlat, kDt, 0.0, max_tilt, kEdge, true, &s);
  UpdateSoleTilt(2, Eigen::Vector2d(0.01, 0.0), kFlat, kDt, tau, max_tilt, kEdge, true, &s);
  EXPECT_EQ(s.tilt[0], before.tilt[0]);
  EXPECT_EQ(s.tilt[1], before.tilt[1]);
}

// The FSRs' veto: an update that would roll the foot further onto the edge already carrying
// nearly all its load is not taken (per axis); the opposite update, which lifts that edge, is.
GTEST_TEST(SlowLoopTest, SoleTiltUpdateDoesNotRollAFootFurtherOntoItsLoadedEdge) {
  const double tau = 1.0, max_tilt = 0.07, g = kDt / tau;
  const double lo = 0.5 * kEdge, hi = 1.0 - lo;  // beyond the edge share
  // on its right edge (the left carries little): a roll increase would lift the left edge further
  SoleTiltState s;
  UpdateSoleTilt(0, Eigen::Vector2d(0.02, 0.0), SoleLoad{lo, 0.5, true}, kDt, tau, max_tilt, kEdge,
                 true, &s);
  EXPECT_EQ(s.tilt[0].x(), 0.0);
  UpdateSoleTilt(0, Eigen::Vector2d(-0.02, 0.0), SoleLoad{lo, 0.5, true}, kDt, tau, max_tilt, kEdge,
                 true, &s);
  EXPECT_NEAR(s.tilt[0].x(), -0.02 * g, 1e-15);
  // on its left edge: a roll decrease is vetoed, an increase taken
  s = SoleTiltState{};
  UpdateSoleTilt(1, Eigen::Vector2d(-0.02, 0.0), SoleLoad{hi, 0.5, true}, kDt, tau, max_tilt, kEdge,
                 true, &s);
  EXPECT_EQ(s.tilt[1].x(), 0.0);
  UpdateSoleTilt(1, Eigen::Vector2d(0.02, 0.0), SoleLoad{hi, 0.5, true}, kDt, tau, max_tilt, kEdge,
                 true, &s);
  EXPECT_NEAR(s.tilt[1].x(), 0.02 * g, 1e-15);
  // pitch: on its toes a pitch increase (toe down) is vetoed, on its heel a decrease; the other
  // axis is updated all the same
  s = SoleTiltState{};
  UpdateSoleTilt(0, Eigen::Vector2d(0.01, 0.02), SoleLoad{0.5, hi, true}, kDt, tau, max_tilt, kEdge,
                 true, &s);
  EXPECT_EQ(s.tilt[0].y(), 0.0);
  EXPECT_NEAR(s.tilt[0].x(), 0.01 * g, 1e-15);
  UpdateSoleTilt(0, Eigen::Vector2d(0.0, -0.02), SoleLoad{0.5, lo, true}, kDt, tau, max_tilt, kEdge,
                 true, &s);
  EXPECT_EQ(s.tilt[0].y(), 0.0);
  UpdateSoleTilt(0, Eigen::Vector2d(0.0, -0.02), SoleLoad{0.5, hi, true}, kDt, tau, max_tilt, kEdge,
                 true, &s);
  EXPECT_NEAR(s.tilt[0].y(), -0.02 * g, 1e-15);
}

// Without the pitch the pitch estimate stays 0; with edge_share 0 there is no veto and a sample
// without FSRs is taken.
GTEST_TEST(SlowLoopTest, SoleTiltRollAloneAndWithoutTheVeto) {
  SoleTiltState s;
  UpdateSoleTilt(0, Eigen::Vector2d(0.02, 0.02), kFlat, kDt, 1.0, 0.07, kEdge, false, &s);
  EXPECT_NEAR(s.tilt[0].x(), 0.02 * kDt, 1e-15);
  EXPECT_EQ(s.tilt[0].y(), 0.0);
  s = SoleTiltState{};
  UpdateSoleTilt(0, Eigen::Vector2d(0.02, 0.0), SoleLoad{}, kDt, 1.0, 0.07, 0.0, false, &s);
  EXPECT_NEAR(s.tilt[0].x(), 0.02 * kDt, 1e-15);  // no FSRs, no veto: taken
  UpdateSoleTilt(0, Eigen::Vector2d(0.02, 0.0), SoleLoad{0.0, 0.5, true}, kDt, 1.0, 0.07, 0.0,
                 false, &s);
  EXPECT_GT(s.tilt[0].x(), 0.02 * kDt);  // on its right edge, no veto: taken
}

// tilt14's correction: each leg takes half the legs' difference, which a torso angle bias b (in
// both measurements alike) does not enter, and of their mean only what exceeds the deadband. A
// bias alone (both legs b, |b| within the deadband) corrects nothing; an offset o on one leg
// with the bias: the legs differ by o, each takes o/2 of it, and the mean o/2 + b beyond the
// deadband; deadband 0 is the estimates as they are; the result is clamped to +-max_tilt.
GTEST_TEST(SlowLoopTest, SoleTiltCorrectionLeavesOutACommonBiasWithinTheDeadband) {
  const double db = 0.02, max_tilt = 0.07;
  SoleTiltState s;
  s.tilt = {Eigen::Vector2d(0.0098, -0.004), Eigen::Vector2d(0.0098, -0.004)};  // the IMU's bias
  std::array<Eigen::Vector2d, 2> c = SoleTiltCorrection(s, db, max_tilt);
  EXPECT_EQ(c[0], Eigen::Vector2d::Zero());
  EXPECT_EQ(c[1], Eigen::Vector2d::Zero());
  // the right pair of the protocol (+0.0698 rad on the right leg) with the bias 0.0098
  const double o = 0.0698, b = 0.0098;
  s.tilt = {Eigen::Vector2d(b, 0.0), Eigen::Vector2d(o + b, 0.0)};
  c = SoleTiltCorrection(s, db, max_tilt);
  const double mean_out = 0.5 * o + b - db;  // beyond the deadband
  EXPECT_NEAR(c[0].x(), mean_out - 0.5 * o, 1e-15);
  EXPECT_NEAR(c[1].x(), mean_out + 0.5 * o, 1e-15);
  EXPECT_NEAR(c[1].x() - c[0].x(), o, 1e-15);  // the difference is kept whole
  EXPECT_EQ(c[0].y(), 0.0);
  // a negative mean: the deadband from the other side
  s.tilt = {Eigen::Vector2d(-0.05, 0.0), Eigen::Vector2d(-0.01, 0.0)};
  c = SoleTiltCorrection(s, db, max_tilt);
  EXPECT_NEAR(c[0].x(), (-0.03 + db) - 0.02, 1e-15);
  EXPECT_NEAR(c[1].x(), (-0.03 + db) + 0.02, 1e-15);
  // deadband 0, negative or not finite: the estimates themselves
  s.tilt = {Eigen::Vector2d(0.0349, 0.01), Eigen::Vector2d(0.0177, -0.01)};
  for (double none : {0.0, -0.01, static_cast<double>(NAN)}) {
    c = SoleTiltCorrection(s, none, max_tilt);
    EXPECT_EQ(c[0], s.tilt[0]);
    EXPECT_EQ(c[1], s.tilt[1]);
  }
  // clamped: a difference of 0.16 rad puts each leg 0.08 from the mean
  s.tilt = {Eigen::Vector2d(0.08, 0.0), Eigen::Vector2d(-0.08, 0.0)};
  c = SoleTiltCorrection(s, db, max_tilt);
  EXPECT_DOUBLE_EQ(c[0].x(), max_tilt);
  EXPECT_DOUBLE_EQ(c[1].x(), -max_tilt);
}

// The flat-sole gate: flat while each edge carries at least the share (the limits included), not
// flat on an edge or without valid FSRs; no gate (share <= 0) is always flat.
GTEST_TEST(SlowLoopTest, SoleIsFlatWhileBothEdgesCarryTheirShare) {
  EXPECT_TRUE(SoleIsFlat(SoleLoad{0.5, 0.5, true}, 0.1));
  EXPECT_TRUE(SoleIsFlat(SoleLoad{0.1, 0.5, true}, 0.1));
  EXPECT_TRUE(SoleIsFlat(SoleLoad{0.9, 0.5, true}, 0.1));
  EXPECT_FALSE(SoleIsFlat(SoleLoad{0.09, 0.5, true}, 0.1));
  EXPECT_FALSE(SoleIsFlat(SoleLoad{0.91, 0.5, true}, 0.1));
  EXPECT_FALSE(SoleIsFlat(SoleLoad{0.5, 0.5, false}, 0.1));
  EXPECT_TRUE(SoleIsFlat(SoleLoad{0.0, 0.5, false}, 0.0));
  EXPECT_TRUE(SoleIsFlat(SoleLoadShares(1.0, 1.0, 1.0, 1.0), 0.45));
  EXPECT_FALSE(SoleIsFlat(SoleLoadShares(0.0, 2.0, 0.0, 2.0), 0.1));  // on its right edge
}

}  // namespace
}  // namespace lipmwalk::observer
