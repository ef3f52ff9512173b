// The capture step forward/backward (src/core/engine/capture_step.h) against the 3D-LIPM's
// analytics: the capture point and the state it brings to rest, the landing target and its
// limits, the moved landing with the commanded CoM unchanged (eq. (7): r̄ + s̄) and the swing foot
// continuous, the prop phase's geometry, the faster swing's correction window
// (SwingCorrection::u1, swing_trajectory.h), and the state machine that holds the correction.
#include "core/engine/capture_step.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/engine/gait_geometry.h"
#include "core/engine/push_reaction.h"
#include "core/engine/swing_trajectory.h"
#include "core/pendulum/pendulum_phase.h"

namespace lipmwalk::engine {
namespace {

using pendulum::PhaseType;

// Identities of closed-form expressions of O(0.1 m) values: rounding near 1e-16 m.
constexpr double kExact = 1e-12;

GTEST_TEST(CaptureStepTest, WantedOnlyWhenDeviationAndCapturePointBothPassTheThreshold) {
  CaptureParams p;
  p.step = true;
  p.threshold_x = 0.02;
  EXPECT_TRUE(CaptureStepWanted(p, -0.021, -0.03));
  EXPECT_FALSE(CaptureStepWanted(p, -0.019, -0.10));  // the capture point alone: no
  EXPECT_FALSE(CaptureStepWanted(p, -0.030, -0.01));  // the deviation alone: no
  EXPECT_FALSE(CaptureStepWanted(p, 0.03, 0.05));     // forward only with capture.forward
  p.forward = true;
  EXPECT_TRUE(CaptureStepWanted(p, 0.03, 0.05));
  EXPECT_FALSE(CaptureStepWanted(p, 0.03, -0.05));  // not the same direction
  EXPECT_FALSE(CaptureStepWanted(p, std::numeric_limits<double>::quiet_NaN(), -0.05));
  p.step = false;
  EXPECT_FALSE(CaptureStepWanted(p, -0.05, -0.05));
}

GTEST_TEST(CaptureStepTest, LandingTargetIsThePlannedStepPlusTheCapturePointWithinTheLimits) {
  Params params;
  params.capture.step_gain = 1.0;
  params.capture.max_shift = 0.08;
  params.planner.max_step_backward = 0.06;
  params.planner.max_step_forward = 0.08;
  EXPECT_NEAR(CaptureLandingX(params, 0.0, -0.035), -0.035, kExact);
  EXPECT_NEAR(CaptureLandingX(params, 0.02, -0.035), -0.015, kExact);
  params.capture.step_gain = 0.4;
  EXPECT_NEAR(CaptureLandingX(params, 0.0, -0.05), -0.02, kExact);
  params.capture.step_gain = 1.0;
  EXPECT_NEAR(CaptureLandingX(params, 0.0, -0.2), -0.08, kExact);    // the shift's bound
  EXPECT_NEAR(CaptureLandingX(params, -0.04, -0.2), -0.09, kExact);  // the reach: 1.5 x 0.06
  EXPECT_NEAR(CaptureLandingX(params, 0.08, 0.2), 0.12, kExact);     // 1.5 x 0.08 forward
}

// A walking queue on the spot (the engine's own planning), slot 0 a walk phase at the share
// t_share of its duration.
PhaseQueue SpotQueue(const Params& params, double t_share) {
  PhaseQueue q;
  const double T = params.pendulum.single_support_duration;
  EXPECT_TRUE(StartWalk(params, SupportLeg::kLeft, Eigen::Vector2d::Zero(), T, &q));
  for (int i = 0; i < 4; ++i) {
    PlanThirdPhase(params, {0.0, 0.0, 0.0}, T, false, &q);
    ShiftQueue(&q);
  }
  pendulum::PendulumPhase& ph = q.slot[0].pendulum;
  ph.t = ph.t_b + t_share * (ph.t_e - ph.t_b);
  return q;
}

// The CoM of slot 0's pendulum continued into slot 1 (eq. (21)), in slot 0's frame Q.
Eigen::Vector2d ComAhead(const PhaseQueue& q, double lookahead) {
  return pendulum::PredictCom(q.slot[0].pendulum, q.slot[1].pendulum, lookahead).p_QC;
}

GTEST_TEST(CaptureStepTest, MovedLandingKeepsTheCommandedComAndTheSwingFootContinuous) {
  Params params;
  params.capture.move_share = 1.0;  // the correction over the whole rest of the swing (below)
  const PhaseQueue before = SpotQueue(params, 0.3);
  ASSERT_EQ(before.count, 2);
  ASSERT_EQ(before.slot[0].pendulum.type, PhaseType::kWalk);
  PhaseQueue after = before;
  const double u = 0.4, x = -0.05;
  ASSERT_TRUE(MoveLandingX(params, 0, x, u, 0.005, &after));
  // the landing step moved, the successor's frame with it
  EXPECT_NEAR(after.slot[0].feet.next_step.x, x, kExact);
  EXPECT_NEAR(after.slot[1].feet.step.x, x, kExact);
  EXPECT_NEAR(after.slot[1].pendulum.s.x(), EffectiveStep(after.slot[0].feet.next_step).x(),
              kExact);
  // the commanded CoM over this phase and into the next is the plan's (r̄ + s̄ unchanged)
  for (double d : {0.0, 0.05, 0.15, 0.3, 0.4}) {
    const Eigen::Vector2d a = ComAhead(before, d), b = ComAhead(after, d);
    EXPECT_NEAR(a.x(), b.x(), 1e-9) << d;
    EXPECT_NEAR(a.y(), b.y(), 1e-9) << d;
  }
  // the swing foot where it was at u, and as fast: a step h on, old and new path differ by
  // O(h^2) only (the correction starts at u, so no central difference across it)
  const SolePose s0 = CalcSwingSoleInEndFrame(params, before.slot[0].feet, u);
  const SolePose s1 = CalcSwingSoleInEndFrame(params, after.slot[0].feet, u);
  EXPECT_NEAR(s0.x, s1.x, 1e-9);
  EXPECT_NEAR(s0.y, s1.y, 1e-9);
  EXPECT_NEAR(s0.z, s1.z, 1e-9);
  const double h = 1e-3;
  const SolePose a0 = CalcSwingSoleInEndFrame(params, before.slot[0].feet, u + h);
  const SolePose a1 = CalcSwingSoleInEndFrame(params, after.slot[0].feet, u + h);
  // the paths' velocities alike: what is left is the correction's curvature, at most
  // (1/2) 6 |Δ| / (1 − u)^2 h^2 = 0.5 x 6 x 0.05 / 0.36 x 1e-6 = 4.2e-7 m (Hermite h00'' = −6)
  EXPECT_NEAR(a0.x, a1.x, 1e-6);
  EXPECT_NEAR(a0.y, a1.y, 1e-6);
  EXPECT_NEAR(a0.z, a1.z, 1e-6);
  EXPECT_GT(std::abs(CalcSwingSoleInEndFrame(params, after.slot[0].feet, 0.8).x -
                     CalcSwingSoleInEndFrame(params, before.slot[0].feet, 0.8).x),
            0.02);  // and then it goes its own way
  const SupportLeg swing = OtherLeg(after.slot[0].feet.support);
  const Pose2 landing = Compose(after.slot[0].feet.next_step, SupportSolePose(params, swing));
  const SolePose end = CalcSwingSoleInEndFrame(params, after.slot[0].feet, 1.0);
  EXPECT_NEAR(end.x, landing.x, 1e-9);
  EXPECT_NEAR(end.y, landing.y, 1e-9);
  EXPECT_NEAR(end.z, 0.0, 1e-9);
  // refused where nothing swings or the swing is over
  PhaseQueue late = before;
  EXPECT_FALSE(MoveLandingX(params, 0, x, 1.0, 0.0, &late));
  EXPECT_FALSE(MoveLandingX(params, 1, x, 0.2, 0.0, &late));  // slot 2 is not planned
}

GTEST_TEST(CaptureStepTest, TheFasterSwingReachesTheLandingPointByU1ThenComesDown) {
  Params params;
  params.capture.move_share = 0.5;
  PhaseQueue q = SpotQueue(params, 0.3);
  const double u = 0.3, x = -0.06;
  ASSERT_TRUE(MoveLandingX(params, 0, x, u, 0.02, &q));
  const SwingCorrection& c = q.slot[0].feet.correction;
  ASSERT_TRUE(c.active);
  EXPECT_NEAR(c.u1, u + 0.5 * (1.0 - u), kExact);
  const SupportLeg swing = OtherLeg(q.slot[0].feet.support);
  const Pose2 landing = Compose(q.slot[0].feet.next_step, SupportSolePose(params, swing));
  // from u1 on the foot stands over its landing point's x and only its lift (and the plan's own
  // outward excursion of swing.lift_outward in y) changes
  for (double v : {c.u1, 0.8, 0.95, 1.0}) {
    const SolePose s = CalcSwingSoleInEndFrame(params, q.slot[0].feet, v);
    EXPECT_NEAR(s.x, landing.x, 1e-9) << v;
    EXPECT_NEAR(s.y, landing.y, std::abs(params.swing.lift_outward) + 1e-9) << v;
  }
  EXPECT_NEAR(CalcSwingSoleInEndFrame(params, q.slot[0].feet, 1.0).y, landing.y, 1e-9);
  EXPECT_NEAR(CalcSwingSoleInEndFrame(params, q.slot[0].feet, 1.0).z, 0.0, 1e-9);
  // the correction is zero with zero slope past u1 and its slope the derivative of its offset
  double o[3], d[3];
  EvalSwingCorrection(c, 0.9, o);
  EvalSwingCorrectionSlope(c, 0.9, d);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(o[i], 0.0, kExact) << i;
    EXPECT_NEAR(d[i], 0.0, 1e-9) << i;
  }
  for (double v : {0.35, 0.5, 0.6}) {
    double a[3], b[3];
    EvalSwingCorrection(c, v - 1e-6, a);
    EvalSwingCorrection(c, v + 1e-6, b);
    EvalSwingCorrectionSlope(c, v, d);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR((b[i] - a[i]) / 2e-6, d[i], 1e-6) << v << " " << i;
  }
}

GTEST_TEST(CaptureStepTest, ThePropPhaseKeepsThePlanOfTheCoMAndOfTheOldSupportFoot) {
  Params params;
  PhaseQueue q = SpotQueue(params, 0.3);
  CaptureStepState state;
  state.moved_phase = 7;
  state.applied_x = -0.05;
  const double planned = q.slot[0].feet.next_step.x;
  ASSERT_TRUE(MoveLandingX(params, 0, planned + state.applied_x, 0.4, 0.0, &q));
  // before planning the phase after the prop phase: the plan's geometry back
  UndoCaptureStep(state, &q);
  EXPECT_NEAR(q.slot[0].feet.next_step.x, planned, kExact);
  const double T = params.pendulum.single_support_duration;
  PlanThirdPhase(params, {0.0, 0.0, 0.0}, T, false, &q);
  ASSERT_EQ(q.count, 3);
  const PhaseQueue plan = q;
  PropAfterCaptureStep(state, true, &q);
  // the capture foot lands behind; the old support foot stays where it is (its step undoes the
  // shift), so slot 2's frame and everything in it is the plan's
  EXPECT_NEAR(q.slot[0].feet.next_step.x, planned - 0.05, kExact);
  EXPECT_NEAR(q.slot[1].feet.next_step.x, plan.slot[1].feet.next_step.x + 0.05, kExact);
  EXPECT_NEAR(q.slot[1].pendulum.s.x() + q.slot[2].pendulum.s.x(),
              plan.slot[1].pendulum.s.x() + plan.slot[2].pendulum.s.x(), kExact);
  EXPECT_NEAR(q.slot[1].pendulum.s.x() + q.slot[1].pendulum.r.x(),
              plan.slot[1].pendulum.s.x() + plan.slot[1].pendulum.r.x(), kExact);
  EXPECT_EQ(q.slot[2].pendulum.r.x(), plan.slot[2].pendulum.r.x());
  EXPECT_FALSE(q.slot[1].feet.swing);  // prop_down: a double support
  // the commanded CoM over the three phases is the plan's (slot 0's Q)
  for (double d : {0.1, 0.3}) {
    EXPECT_NEAR(ComAhead(q, d).x(), ComAhead(plan, d).x(), 1e-9) << d;
  }
}

GTEST_TEST(CaptureStepTest, StartsOnceHoldsTheCorrectionForTwoPhasesAndHandsBack) {
  Params params;
  params.capture.step = true;
  params.capture.threshold_x = 0.02;
  params.capture.step_gain = 1.0;
  PhaseQueue q = SpotQueue(params, 0.05);
  CaptureStepState state;
  // below the threshold: nothing
  EXPECT_FALSE(UpdateCaptureStep(params, -0.01, -0.05, true, 10, &q, &state));
  EXPECT_EQ(state.moved_phase, -1);
  // invalid: nothing
  EXPECT_FALSE(UpdateCaptureStep(params, -0.03, -0.05, false, 10, &q, &state));
  const double planned = q.slot[0].feet.next_step.x;
  ASSERT_TRUE(UpdateCaptureStep(params, -0.03, -0.04, true, 10, &q, &state));
  EXPECT_EQ(state.moved_phase, 10);
  EXPECT_EQ(state.steps, 1);
  EXPECT_NEAR(q.slot[0].feet.next_step.x, planned - 0.04, kExact);
  // it follows a growing capture point (by 5 mm or more), never back
  EXPECT_FALSE(UpdateCaptureStep(params, -0.03, -0.043, true, 10, &q, &state));
  EXPECT_TRUE(UpdateCaptureStep(params, -0.03, -0.06, true, 10, &q, &state));
  EXPECT_NEAR(q.slot[0].feet.next_step.x, planned - 0.06, kExact);
  EXPECT_FALSE(UpdateCaptureStep(params, -0.03, -0.02, true, 10, &q, &state));
  EXPECT_NEAR(q.slot[0].feet.next_step.x, planned - 0.06, kExact);
  EXPECT_TRUE(CaptureStepHoldsCorrection(state, 10));
  EXPECT_TRUE(CaptureStepPlanning(state, 10));
  EXPECT_TRUE(CaptureStepHoldsCorrection(state, 11));  // the prop phase
  EXPECT_FALSE(CaptureStepPlanning(state, 11));
  EXPECT_FALSE(CaptureStepHoldsCorrection(state, 12));
  // two phases on the state forgets the step
  UpdateCaptureStep(params, 0.0, 0.0, true, 12, &q, &state);
  EXPECT_EQ(state.moved_phase, -1);
  // switched off: never
  params.capture.step = false;
  PhaseQueue q2 = SpotQueue(params, 0.05);
  CaptureStepState s2;
  EXPECT_FALSE(UpdateCaptureStep(params, -0.05, -0.1, true, 3, &q2, &s2));
}

// The backward brace (UpdateBrace with the forward brace and the rate start off): a hold starts
// only behind, beyond hold_threshold, on a valid cycle; it restarts at hold_time and runs down by
// the cycle time; off clears it.
GTEST_TEST(CaptureStepTest, BackwardBraceStartsBehindTheThresholdAndHoldsForHoldTime) {
  CaptureParams p;
  p.hold_threshold = 0.015;
  p.hold_forward_threshold = 0.0;  // the backward brace alone
  p.hold_rate_threshold = 0.0;
  p.hold_time = 0.06;
  const double dt = 0.012;
  BraceState s;
  EXPECT_FALSE(UpdateBrace(p, -0.014, 0.0, true, true, dt, &s));  // not beyond the threshold
  EXPECT_FALSE(UpdateBrace(p, 0.05, 0.0, true, true, dt, &s));    // forward: no
  EXPECT_FALSE(UpdateBrace(p, -0.05, 0.0, true, false, dt, &s));  // not a valid cycle: no
  EXPECT_FALSE(UpdateBrace(p, std::numeric_limits<double>::quiet_NaN(), 0.0, true, true, dt, &s));
  EXPECT_EQ(s.hold_s, 0.0);
  EXPECT_TRUE(UpdateBrace(p, -0.016, 0.0, true, true, dt, &s));
  EXPECT_NEAR(s.hold_s, 0.06, kExact);
  // the deviation back: the hold runs down by dt per cycle, 0.06 s = 5 cycles
  for (int k = 1; k <= 4; ++k) {
    EXPECT_TRUE(UpdateBrace(p, 0.0, 0.0, true, true, dt, &s)) << k;
    EXPECT_NEAR(s.hold_s, 0.06 - k * dt, kExact);
  }
  EXPECT_FALSE(UpdateBrace(p, 0.0, 0.0, true, true, dt, &s));
  EXPECT_NEAR(s.hold_s, 0.0, kExact);
  // a running hold restarts at hold_time; an invalid cycle lets it run down
  EXPECT_TRUE(UpdateBrace(p, -0.02, 0.0, true, true, dt, &s));
  EXPECT_TRUE(UpdateBrace(p, -0.02, 0.0, true, false, dt, &s));
  EXPECT_NEAR(s.hold_s, 0.06 - dt, kExact);
  // not on the spot (a walk or a turn asked): a running hold ends at once, none starts
  EXPECT_FALSE(UpdateBrace(p, -0.02, 0.0, false, true, dt, &s));
  EXPECT_EQ(s.hold_s, 0.0);
  EXPECT_FALSE(UpdateBrace(p, -0.05, 0.0, false, true, dt, &s));
  EXPECT_EQ(s.hold_s, 0.0);
  // a hold_time below the cycle holds for the cycle
  p.hold_time = 0.0;
  EXPECT_TRUE(UpdateBrace(p, -0.02, 0.0, true, true, dt, &s));
  EXPECT_NEAR(s.hold_s, dt, kExact);
  // off: never, the state cleared
  p.hold_threshold = 0.0;
  EXPECT_FALSE(UpdateBrace(p, -0.05, 0.0, true, true, dt, &s));
  EXPECT_EQ(s.hold_s, 0.0);
  EXPECT_EQ(s.lift_scale, 1.0);
}

// The lift share moves towards hold_lift_scale while the brace holds and back to 1 after it, by
// dt / kBraceFadeTime per cycle (0.012 s / 0.06 s = 0.2), never past its target.
GTEST_TEST(CaptureStepTest, BackwardBraceFadesTheLiftShareDownAndBack) {
  CaptureParams p;
  p.hold_threshold = 0.015;
  p.hold_forward_threshold = 0.0;  // the backward brace alone
  p.hold_rate_threshold = 0.0;
  p.hold_time = 0.1;
  p.hold_lift_scale = 0.3;
  const double dt = 0.012;
  const double rate = dt / kBraceFadeTime;
  BraceState s;
  ASSERT_TRUE(UpdateBrace(p, -0.02, 0.0, true, true, dt, &s));
  EXPECT_NEAR(s.lift_scale, 1.0 - rate, kExact);
  ASSERT_TRUE(UpdateBrace(p, -0.02, 0.0, true, true, dt, &s));
  EXPECT_NEAR(s.lift_scale, 1.0 - 2.0 * rate, kExact);
  for (int k = 0; k < 3; ++k) UpdateBrace(p, -0.02, 0.0, true, true, dt, &s);
  EXPECT_NEAR(s.lift_scale, 0.3, kExact);  // 0.7 to fade at 0.2 a cycle: at its target, not past
  // released (0.1 s on): back up at the same rate to 1, not past
  for (int k = 0; k < 8; ++k) EXPECT_TRUE(UpdateBrace(p, 0.0, 0.0, true, true, dt, &s));
  EXPECT_NEAR(s.lift_scale, 0.3, kExact);
  EXPECT_FALSE(UpdateBrace(p, 0.0, 0.0, true, true, dt, &s));
  EXPECT_NEAR(s.lift_scale, 0.3 + rate, kExact);
  for (int k = 0; k < 10; ++k) UpdateBrace(p, 0.0, 0.0, true, true, dt, &s);
  EXPECT_NEAR(s.lift_scale, 1.0, kExact);
}

// Which brace starts (BraceWanted, brace14): backward beyond hold_threshold behind, forward
// beyond hold_forward_threshold ahead, each also from the gyro's torso pitch rate beyond
// hold_rate_threshold towards its side with e_x at least hold_rate_deviation on that side; a
// direction that is off never starts, from either signal; NaN fails every start.
GTEST_TEST(CaptureStepTest, BraceWantedMirrorsTheBackwardBraceAndStartsEarlyFromThePitchRate) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CaptureParams p;
  p.hold_threshold = 0.015;
  p.hold_forward_threshold = 0.0;
  p.hold_rate_threshold = 0.0;
  p.hold_rate_deviation = 0.0;
  // the backward brace alone: main's start
  EXPECT_EQ(BraceWanted(p, -0.016, 0.0), -1);
  EXPECT_EQ(BraceWanted(p, -0.014, -5.0), 0);  // the rate start off
  EXPECT_EQ(BraceWanted(p, 0.05, 5.0), 0);     // the forward brace off
  // the forward brace: mirrored
  p.hold_forward_threshold = 0.01;
  EXPECT_EQ(BraceWanted(p, 0.011, 0.0), 1);
  EXPECT_EQ(BraceWanted(p, 0.009, 0.0), 0);
  EXPECT_EQ(BraceWanted(p, -0.014, 0.0), 0);
  // the rate start: the pitch rate beyond the threshold towards the side, e_x of that sign
  p.hold_rate_threshold = 1.0;
  EXPECT_EQ(BraceWanted(p, -0.001, -1.01), -1);
  EXPECT_EQ(BraceWanted(p, -0.001, -0.99), 0);  // not beyond
  EXPECT_EQ(BraceWanted(p, 0.001, -1.5), 0);    // e_x on the other side
  EXPECT_EQ(BraceWanted(p, 0.001, 1.01), 1);
  EXPECT_EQ(BraceWanted(p, -0.001, 1.5), 0);
  EXPECT_EQ(BraceWanted(p, 0.0, 1.5), 1);  // e_x = 0 >= hold_rate_deviation 0
  // ... and at least hold_rate_deviation on that side
  p.hold_rate_deviation = 0.006;
  EXPECT_EQ(BraceWanted(p, 0.005, 1.5), 0);
  EXPECT_EQ(BraceWanted(p, 0.006, 1.5), 1);
  EXPECT_EQ(BraceWanted(p, -0.005, -1.5), 0);
  EXPECT_EQ(BraceWanted(p, -0.006, -1.5), -1);
  // a direction that is off starts from neither signal
  p.hold_forward_threshold = 0.0;
  EXPECT_EQ(BraceWanted(p, 0.05, 3.0), 0);
  EXPECT_EQ(BraceWanted(p, -0.01, -3.0), -1);
  p.hold_forward_threshold = 0.01;
  p.hold_threshold = 0.0;
  EXPECT_EQ(BraceWanted(p, -0.05, -3.0), 0);
  EXPECT_EQ(BraceWanted(p, 0.05, 0.0), 1);
  // NaN: no start from it (the IMU invalid: the deviation still starts)
  p.hold_threshold = 0.015;
  EXPECT_EQ(BraceWanted(p, nan, 3.0), 0);
  EXPECT_EQ(BraceWanted(p, -0.01, nan), 0);
  EXPECT_EQ(BraceWanted(p, -0.02, nan), -1);
  EXPECT_EQ(BraceWanted(p, 0.02, nan), 1);
}

// UpdateBrace: the hold of the backward brace (the tests above) with BraceWanted's start, in
// either direction; off only when both directions are off.
GTEST_TEST(CaptureStepTest, UpdateBraceHoldsForEitherDirection) {
  CaptureParams p;
  p.hold_threshold = 0.015;
  p.hold_forward_threshold = 0.01;
  p.hold_rate_threshold = 1.0;
  p.hold_rate_deviation = 0.0;
  p.hold_time = 0.06;
  p.hold_lift_scale = 0.0;
  const double dt = 0.012;
  BraceState s;
  EXPECT_FALSE(UpdateBrace(p, 0.005, 0.5, true, true, dt, &s));
  EXPECT_TRUE(UpdateBrace(p, 0.005, 1.2, true, true, dt, &s));  // forward, from the rate
  EXPECT_NEAR(s.hold_s, 0.06, kExact);
  EXPECT_NEAR(s.lift_scale, 1.0 - dt / kBraceFadeTime, kExact);
  EXPECT_TRUE(UpdateBrace(p, 0.0, 0.0, true, true, dt, &s));  // runs down
  EXPECT_NEAR(s.hold_s, 0.06 - dt, kExact);
  EXPECT_TRUE(UpdateBrace(p, 0.02, 0.0, true, true, dt, &s));  // forward, from e_x: restarts
  EXPECT_NEAR(s.hold_s, 0.06, kExact);
  EXPECT_FALSE(UpdateBrace(p, 0.02, 2.0, false, true, dt, &s));  // not on the spot: let go
  EXPECT_EQ(s.hold_s, 0.0);
  EXPECT_FALSE(UpdateBrace(p, 0.02, 2.0, true, false, dt, &s));  // invalid: no start
  // only the forward brace on: still a brace
  p.hold_threshold = 0.0;
  EXPECT_TRUE(UpdateBrace(p, 0.02, 0.0, true, true, dt, &s));
  // both off: never, the state cleared
  p.hold_forward_threshold = 0.0;
  EXPECT_FALSE(UpdateBrace(p, 0.02, 2.0, true, true, dt, &s));
  EXPECT_EQ(s.hold_s, 0.0);
  EXPECT_EQ(s.lift_scale, 1.0);
}

// The braced swing foot: its height is lift_scale times the planned one over the whole swing (the
// lift profile is linear in the height, swing_trajectory.h), its x, y and yaw are the plan's; the
// extra lift of a swing correction scales alike; scale 0 keeps the foot on the ground.
GTEST_TEST(CaptureStepTest, BracedFeetScaleTheSwingLiftAndNothingElse) {
  const Params params;
  PhaseFeet feet;
  feet.support = SupportLeg::kLeft;
  feet.swing = true;
  feet.step = Pose2{0.0, -0.1, 0.0};
  feet.next_step = Pose2{-0.02, 0.1, 0.0};
  feet.step_height = 0.017;
  feet.correction.active = true;
  feet.correction.u0 = 0.2;
  feet.correction.u1 = 0.8;
  feet.correction.lift = 0.01;
  for (double scale : {0.0, 0.4, 1.0}) {
    const PhaseFeet braced = BracedFeet(feet, scale);
    EXPECT_NEAR(braced.step_height, scale * 0.017, kExact);
    EXPECT_NEAR(braced.correction.lift, scale * 0.01, kExact);
    for (double u : {0.1, 0.5, 0.7}) {
      const FeetPoses a = CalcFeetPoses(params, feet, u);
      const FeetPoses b = CalcFeetPoses(params, braced, u);
      EXPECT_NEAR(b.right.z, scale * a.right.z, kExact) << scale << " " << u;
      EXPECT_NEAR(b.right.x, a.right.x, kExact);
      EXPECT_NEAR(b.right.y, a.right.y, kExact);
      EXPECT_NEAR(b.right.yaw, a.right.yaw, kExact);
      EXPECT_NEAR(b.left.z, 0.0, kExact);  // the support foot
    }
  }
  EXPECT_GT(CalcFeetPoses(params, feet, 0.5).right.z, 0.017);  // the plan's foot is up
  EXPECT_NEAR(CalcFeetPoses(params, BracedFeet(feet, 0.0), 0.5).right.z, 0.0, kExact);
  // out of range: clamped; not finite: the plan's lift
  EXPECT_NEAR(BracedFeet(feet, 2.0).step_height, 0.017, kExact);
  EXPECT_NEAR(BracedFeet(feet, -1.0).step_height, 0.0, kExact);
  EXPECT_NEAR(BracedFeet(feet, std::numeric_limits<double>::quiet_NaN()).step_height, 0.017,
              kExact);
}

// On the spot for the capture step and the brace: x and y within max_speed, the turn within
// max_turn_rate, for the planned and the asked speed alike.
GTEST_TEST(CaptureStepTest, OnTheSpotMeansNeitherWalkingNorTurning) {
  CaptureParams p;
  p.max_speed = 0.03;
  p.max_turn_rate = 0.1;
  const Pose2 still{0.0, 0.0, 0.0};
  EXPECT_TRUE(StepsOnTheSpot(p, still, still));
  EXPECT_TRUE(StepsOnTheSpot(p, Pose2{0.03, -0.03, 0.1}, Pose2{-0.03, 0.03, -0.1}));
  EXPECT_FALSE(StepsOnTheSpot(p, Pose2{0.031, 0.0, 0.0}, still));   // walking (planned)
  EXPECT_FALSE(StepsOnTheSpot(p, still, Pose2{0.0, -0.031, 0.0}));  // walking (asked)
  EXPECT_FALSE(StepsOnTheSpot(p, Pose2{0.0, 0.0, 0.11}, still));    // turning (planned)
  EXPECT_FALSE(StepsOnTheSpot(p, still, Pose2{0.0, 0.0, -1.0}));    // turning (asked)
  EXPECT_FALSE(StepsOnTheSpot(p, Pose2{0.0, 0.0, std::numeric_limits<double>::quiet_NaN()}, still));
}

// The brace's on the spot: a speed request that steps on the spot; a target or a step list never
// (their planned speed, which stands for the asked one, is near zero walking off or arriving).
GTEST_TEST(CaptureStepTest, TheBraceIsOnTheSpotOnlyForASpeedRequest) {
  CaptureParams p;
  p.max_speed = 0.03;
  p.max_turn_rate = 0.1;
  const Pose2 still{0.0, 0.0, 0.0};
  EXPECT_TRUE(BraceOnTheSpot(p, true, still, still));
  EXPECT_FALSE(BraceOnTheSpot(p, false, still, still));  // a target or a step list from rest
  EXPECT_FALSE(BraceOnTheSpot(p, true, still, Pose2{0.1, 0.0, 0.0}));  // a walk asked
  EXPECT_FALSE(BraceOnTheSpot(p, true, still, Pose2{0.0, 0.0, 0.5}));  // a turn asked
}

}  // namespace
}  // namespace lipmwalk::engine
