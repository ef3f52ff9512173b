// The fast loop's maths (src/core/engine/push_reaction.h, the SwingCorrection of
// swing_trajectory.h): the capture point, the wanted landing shift and its limits, and the swing
// re-plan: position and velocity of the commanded swing foot continuous at the change, the foot
// landing at the moved point, the support change re-timed for the moved step.
#include "core/engine/push_reaction.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/engine/gait_geometry.h"
#include "core/engine/swing_trajectory.h"
#include "core/observer/slow_loop.h"
#include "core/pendulum/pendulum_phase.h"

namespace lipmwalk::engine {
namespace {

using pendulum::PhaseType;

// Identities of closed-form expressions of O(0.1 m) values: rounding near 1e-16 m.
constexpr double kExact = 1e-12;

GTEST_TEST(PushReactionTest, CapturePointOfAPendulumDeviationGrowsWithItsUnstablePart) {
  // a deviation of the LIPM e(t) = a cosh(kt) + (b / k) sinh(kt) has the capture point
  // e + ė / k = (a + b / k) e^{kt}: only its unstable part
  const double k = 6.1, a = 0.004, b = 0.05;
  for (double t : {0.0, 0.05, 0.12}) {
    const double e = a * std::cosh(k * t) + b / k * std::sinh(k * t);
    const double ed = a * k * std::sinh(k * t) + b * std::cosh(k * t);
    const Eigen::Vector2d xi = CapturePointDeviation({e, -e}, {ed, -ed}, {k, k});
    EXPECT_NEAR(xi.x(), (a + b / k) * std::exp(k * t), kExact) << t;
    EXPECT_NEAR(xi.y(), -(a + b / k) * std::exp(k * t), kExact) << t;
  }
}

GTEST_TEST(PushReactionTest, DeviationRateFollowsARampAndForgetsOnInvalidSamples) {
  PushReactionState s;
  const double dt = 0.012, v = 0.3;
  UpdateDeviation({0.0, 0.0}, dt, 0.5, true, &s);
  EXPECT_EQ(s.e_rate.norm(), 0.0);  // one sample: no rate yet
  for (int i = 1; i <= 40; ++i) UpdateDeviation({0.0, v * dt * i}, dt, 0.5, true, &s);
  // the first-order low-pass of a constant difference quotient: error (1 - 0.5)^40 v
  EXPECT_NEAR(s.e_rate.y(), v, 1e-9);
  EXPECT_NEAR(s.e_rate.x(), 0.0, kExact);
  UpdateDeviation({0.0, 1.0}, dt, 0.5, false, &s);
  EXPECT_FALSE(s.have_last);
  EXPECT_EQ(s.e_rate.norm(), 0.0);
  UpdateDeviation({0.0, 1.0}, dt, 0.5, true, &s);  // no jump from the stale sample
  EXPECT_EQ(s.e_rate.norm(), 0.0);
}

GTEST_TEST(PushReactionTest, LandingShiftOutwardsOnlyBeyondTheThresholdWithinTheReach) {
  ReactionParams p;
  p.threshold_y = 0.025;
  p.threshold_x = 0.06;
  p.step_gain = 1.0;
  p.max_widening = 0.06;
  p.max_shift_x = 0.04;
  p.step_x = false;
  EXPECT_EQ(WantedLandingShift(p, {0.07, 0.0}, 1.0).norm(), 0.0);  // forward/backward off
  p.step_x = true;
  const double left = 1.0, right = -1.0;
  EXPECT_EQ(WantedLandingShift(p, {0.0, 0.024}, left).norm(), 0.0);  // below the threshold
  EXPECT_NEAR(WantedLandingShift(p, {0.0, 0.030}, left).y(), 0.030, kExact);
  EXPECT_NEAR(WantedLandingShift(p, {0.0, 0.200}, left).y(), 0.060, kExact);  // the reach
  EXPECT_NEAR(WantedLandingShift(p, {0.0, -0.040}, right).y(), -0.040, kExact);
  // towards the support foot: the swing foot would have to cross it
  EXPECT_EQ(WantedLandingShift(p, {0.0, 0.040}, right).norm(), 0.0);
  EXPECT_EQ(WantedLandingShift(p, {0.0, -0.040}, left).norm(), 0.0);
  EXPECT_EQ(WantedLandingShift(p, {0.059, 0.0}, left).x(), 0.0);
  EXPECT_NEAR(WantedLandingShift(p, {0.07, 0.0}, left).x(), 0.04, kExact);
  EXPECT_NEAR(WantedLandingShift(p, {-0.07, 0.0}, right).x(), -0.04, kExact);
  p.step_gain = 0.5;
  EXPECT_NEAR(WantedLandingShift(p, {0.0, 0.05}, left).y(), 0.025, kExact);
}

GTEST_TEST(PushReactionTest, SwingCorrectionJoinsPositionAndVelocityAndVanishesAtTouchDown) {
  const double u0 = 0.37;
  const double p_old[3] = {0.01, 0.06, 0.008}, dp_old[3] = {0.2, -0.05, 0.03};
  const double b_new[3] = {0.02, 0.09, 0.007}, db_new[3] = {0.1, 0.3, 0.02};
  const double rate_old = 1.0 / 0.25, rate_new = 1.0 / 0.4;  // the phase lengthened
  const SwingCorrection c =
      StartSwingCorrection(u0, p_old, dp_old, b_new, db_new, rate_old, rate_new, 0.004);
  ASSERT_TRUE(c.active);
  double o[3], d[3];
  EvalSwingCorrection(c, u0, o);
  EvalSwingCorrectionSlope(c, u0, d);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(b_new[i] + o[i], p_old[i], kExact) << i;  // position
    // velocity in time: (B' + c') rate_new = P_old' rate_old
    EXPECT_NEAR((db_new[i] + d[i]) * rate_new, dp_old[i] * rate_old, kExact) << i;
  }
  EvalSwingCorrection(c, 1.0, o);
  EvalSwingCorrectionSlope(c, 1.0, d);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(o[i], 0.0, kExact) << i;  // lands where the new path lands
    EXPECT_NEAR(d[i], 0.0, kExact) << i;  // with its zero velocity
  }
  // the slope is the derivative of the offset (central difference, h = 1e-6)
  for (double u : {0.45, 0.7, 0.93}) {
    double a[3], b[3];
    EvalSwingCorrection(c, u - 1e-6, a);
    EvalSwingCorrection(c, u + 1e-6, b);
    EvalSwingCorrectionSlope(c, u, d);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR((b[i] - a[i]) / 2e-6, d[i], 1e-6) << u << " " << i;
  }
  // the extra lift peaks half-way
  SwingCorrection lift_only;
  lift_only.active = true;
  lift_only.u0 = 0.5;
  lift_only.lift = 0.01;
  EvalSwingCorrection(lift_only, 0.75, o);
  EXPECT_NEAR(o[2], 0.01, kExact);
  EXPECT_FALSE(StartSwingCorrection(1.0, p_old, dp_old, b_new, db_new, 1.0, 1.0, 0.0).active);
  EXPECT_FALSE(StartSwingCorrection(0.5, p_old, dp_old, b_new, db_new, 0.0, 1.0, 0.0).active);
}

// A walking queue on the spot (the engine's own planning), slot 0 a right support phase whose
// swing foot (the left) lands at slot 1, at its in-sync time t.
PhaseQueue SpotQueue(const Params& params, double t_share) {
  PhaseQueue q;
  const double T = params.pendulum.single_support_duration;
  EXPECT_TRUE(StartWalk(params, SupportLeg::kLeft, Eigen::Vector2d::Zero(), T, &q));
  for (int i = 0; i < 4; ++i) {
    PlanThirdPhase(params, {0.0, 0.0, 0.0}, T, false, &q);
    ShiftQueue(&q);
  }
  if (q.slot[0].pendulum.support != SupportLeg::kRight) {
    PlanThirdPhase(params, {0.0, 0.0, 0.0}, T, false, &q);
    ShiftQueue(&q);
  }
  pendulum::PendulumPhase& ph = q.slot[0].pendulum;
  ph.t = ph.t_b + t_share * (ph.t_e - ph.t_b);
  return q;
}

// The commanded swing foot (Q(end) of slot 0) at commanded time tau.
SolePose SwingAt(const Params& params, const PhaseQueue& q, double tau) {
  return CalcSwingSoleInEndFrame(params, q.slot[0].feet, PhaseProgress(q.slot[0].pendulum, tau));
}

GTEST_TEST(PushReactionTest, MovedLandingPointKeepsTheSwingFootContinuousAndRetimesTheStep) {
  const Params params;
  const PhaseQueue before = SpotQueue(params, 0.3);
  ASSERT_EQ(before.slot[0].pendulum.type, PhaseType::kWalk);
  ASSERT_EQ(before.slot[0].pendulum.support, SupportLeg::kRight);
  PhaseQueue after = before;
  const Eigen::Vector2d shift(0.01, 0.04);  // forward and outwards (the left foot swings)
  ASSERT_TRUE(MoveLandingPoint(params, shift, Eigen::Vector2d::Zero(), 0.005, &after));

  const pendulum::PendulumPhase& p0 = before.slot[0].pendulum;
  const pendulum::PendulumPhase& p1 = after.slot[0].pendulum;
  const double tau = p0.t + params.observer.delay;
  // the landing point moved by the shift (in y exactly; x as system (9) achieves it)
  EXPECT_NEAR(after.slot[0].feet.next_step.y - before.slot[0].feet.next_step.y, shift.y(), 1e-9);
  EXPECT_NEAR(after.slot[1].pendulum.s.y() - before.slot[1].pendulum.s.y(), shift.y(), 1e-9);
  // a wider step lands later (Algorithm 1), and the CoM is continuous at the new support change
  EXPECT_GT(p1.t_e, p0.t_e + 0.005);
  const pendulum::ComState end = pendulum::CalcComState(p1, p1.t_e);
  pendulum::ComState begin =
      pendulum::CalcComState(after.slot[1].pendulum, after.slot[1].pendulum.t_b);
  begin.p_QC += after.slot[1].pendulum.s;
  EXPECT_LT((end.p_QC - begin.p_QC).norm(), 1e-9);
  EXPECT_LT((end.v_QC - begin.v_QC).norm(), 1e-9);
  // the lateral pendulum of slot 0 and its time are untouched (the commanded CoM y does not jump)
  EXPECT_EQ(p1.t, p0.t);
  EXPECT_EQ(p1.x0.y(), p0.x0.y());
  // the commanded progress does not jump
  EXPECT_NEAR(PhaseProgress(p1, tau), PhaseProgress(p0, tau), kExact);
  // the commanded swing foot: position continuous, velocity continuous in time (one-sided
  // differences of h = 1e-6 s: O(h) = 1e-4 m/s of the foot's acceleration)
  const SolePose a = SwingAt(params, before, tau), b = SwingAt(params, after, tau);
  EXPECT_NEAR(a.x, b.x, kExact);
  EXPECT_NEAR(a.y, b.y, kExact);
  EXPECT_NEAR(a.z, b.z, kExact);
  const double h = 1e-6;
  const SolePose a0 = SwingAt(params, before, tau - h), b1 = SwingAt(params, after, tau + h);
  EXPECT_NEAR((a.x - a0.x) / h, (b1.x - b.x) / h, 1e-3);
  EXPECT_NEAR((a.y - a0.y) / h, (b1.y - b.y) / h, 1e-3);
  EXPECT_NEAR((a.z - a0.z) / h, (b1.z - b.z) / h, 1e-3);
  // it lands at the moved point, on the ground, with zero velocity
  const SolePose land = CalcSwingSoleInEndFrame(params, after.slot[0].feet, 1.0);
  const SolePose planned = CalcSwingSoleInEndFrame(params, before.slot[0].feet, 1.0);
  EXPECT_NEAR(land.y - planned.y, shift.y(), 1e-9);
  EXPECT_NEAR(land.z, 0.0, kExact);
  double p[3], dp[3];
  SwingPathAndSlope(params, after.slot[0].feet, 1.0, p, dp);
  // a one-sided difference of 1e-4 at u = 1: its truncation, 1e-4 x the path's curvature
  // (O(0.1 m)), against a slope of O(0.1 m) per unit u mid-swing
  EXPECT_NEAR(std::hypot(dp[0], dp[1]), 0.0, 1e-4);
}

GTEST_TEST(PushReactionTest, NoMoveLateInTheSwingOrWithoutAWalkPhase) {
  Params params;
  params.reaction.max_progress = 0.9;
  // commanded progress beyond max_progress: refused, nothing changed
  const PhaseQueue late = SpotQueue(params, 0.75);
  ASSERT_GT(PhaseProgress(late.slot[0].pendulum, late.slot[0].pendulum.t + params.observer.delay),
            0.9);
  PhaseQueue q = late;
  EXPECT_FALSE(MoveLandingPoint(params, {0.0, 0.04}, Eigen::Vector2d::Zero(), 0.0, &q));
  EXPECT_EQ(q.slot[0].pendulum.t_e, late.slot[0].pendulum.t_e);
  EXPECT_EQ(q.slot[0].feet.next_step.y, late.slot[0].feet.next_step.y);
  EXPECT_FALSE(q.slot[0].feet.correction.active);
  // a start phase (both feet down)
  PhaseQueue start;
  ASSERT_TRUE(StartWalk(params, SupportLeg::kLeft, Eigen::Vector2d::Zero(),
                        params.pendulum.single_support_duration, &start));
  EXPECT_FALSE(MoveLandingPoint(params, {0.0, 0.04}, Eigen::Vector2d::Zero(), 0.0, &start));
}

GTEST_TEST(PushReactionTest, ReactsOnceTheCapturePointLeavesAndNeverMovesBack) {
  Params params;
  params.reaction.step = true;  // off by default (doc/balance.md)
  PhaseQueue q = SpotQueue(params, 0.2);
  PushReactionState s;
  const int id = 7;
  // quiet: a deviation below the threshold does nothing
  for (int i = 0; i < 3; ++i) EXPECT_FALSE(ReactToPush(params, {0.0, 0.005}, true, id, &q, &s));
  EXPECT_EQ(s.reactions, 0);
  // a step of 30 mm towards the swing (left) side: the rate adds (0.025 / 0.012) / k
  EXPECT_TRUE(ReactToPush(params, {0.0, 0.030}, true, id, &q, &s));
  EXPECT_EQ(s.reactions, 1);
  EXPECT_GT(s.applied.y(), 0.03);
  const double taken = s.applied.y();
  // the deviation falls back: the landing point stays
  EXPECT_FALSE(ReactToPush(params, {0.0, 0.0}, true, id, &q, &s));
  EXPECT_EQ(s.applied.y(), taken);
  // a new phase starts from nothing
  EXPECT_FALSE(ReactToPush(params, {0.0, 0.0}, true, id + 1, &q, &s));
  EXPECT_EQ(s.applied.norm(), 0.0);
  // switched off: no move
  Params off = params;
  off.reaction.step = false;
  PhaseQueue q2 = SpotQueue(off, 0.2);
  PushReactionState s2;
  EXPECT_FALSE(ReactToPush(off, {0.0, 0.0}, true, id, &q2, &s2));
  EXPECT_FALSE(ReactToPush(off, {0.0, 0.05}, true, id, &q2, &s2));
  EXPECT_EQ(s2.reactions, 0);
}

GTEST_TEST(PushReactionTest, HipStrategyActsOnlyTowardsTheSupportSideAndFades) {
  ReactionParams p;
  p.hip_roll_gain = -0.2;
  p.max_hip_roll = 0.15;
  p.threshold_y = 0.025;
  PushReactionState s;
  const double left_support = 1.0;
  s.xi = {0.0, -0.05};  // towards the swing side: a step catches it
  EXPECT_EQ(HipRollOffset(p, left_support, 1.0, true, &s), 0.0);
  s.xi = {0.0, 0.05};  // over the left support foot's outside
  EXPECT_NEAR(HipRollOffset(p, left_support, -0.5, true, &s), 0.1, kExact);
  EXPECT_NEAR(HipRollOffset(p, left_support, -2.0, true, &s), 0.15, kExact);  // the clip
  s.xi = {0.0, 0.0};
  EXPECT_NEAR(HipRollOffset(p, left_support, -2.0, true, &s), 0.12, kExact);  // fading
  p.hip_roll_gain = 0.0;
  PushReactionState off;
  off.xi = {0.0, 0.05};
  EXPECT_EQ(HipRollOffset(p, left_support, -2.0, true, &off), 0.0);
}

GTEST_TEST(PushReactionTest, PushGateHoldsWhileTheDeviationLeavesAndForGateHoldAfter) {
  ReactionParams p;
  p.gate_threshold = 0.03;
  p.gate_threshold_x = 0.03;  // both axes alike here (the next test: x on its own)
  p.gate_hold = 0.06;         // 5 cycles of 12 ms
  const double dt = 0.012;
  PushGateState s;
  EXPECT_FALSE(UpdatePushGate(p, {0.029, -0.029}, dt, &s));  // inside on both axes
  EXPECT_TRUE(UpdatePushGate(p, {0.0, -0.031}, dt, &s));     // y leaves
  EXPECT_TRUE(UpdatePushGate(p, {0.031, 0.0}, dt, &s));      // x leaves: the hold restarts
  // back inside: it holds gate_hold = 5 cycles more, then releases
  int held = 0;
  while (UpdatePushGate(p, {0.0, 0.0}, dt, &s) && held < 100) ++held;
  EXPECT_EQ(held, 4);  // 0.06 - 4 dt > 0, 0.06 - 5 dt = 0 (released on the fifth)
  EXPECT_FALSE(UpdatePushGate(p, {0.0, 0.0}, dt, &s));
  // a NaN never starts a hold
  EXPECT_FALSE(UpdatePushGate(p, {std::nan(""), 0.0}, dt, &s));
  // off: never holds, and switching it off releases a running hold
  EXPECT_TRUE(UpdatePushGate(p, {0.0, 0.05}, dt, &s));
  p.gate_threshold = 0.0;
  EXPECT_FALSE(UpdatePushGate(p, {0.0, 0.05}, dt, &s));
  EXPECT_EQ(s.hold_s, 0.0);
}

GTEST_TEST(PushReactionTest, PushGateHasItsOwnThresholdForwardAndBackward) {
  // gate_threshold_x (25 mm by default) forward/backward, gate_threshold (40 mm) sideways: a
  // deviation of 30 mm holds along x but not along y; 0 falls back to the sideways threshold
  ReactionParams p;
  EXPECT_EQ(p.gate_threshold, 0.04);
  EXPECT_EQ(p.gate_threshold_x, 0.025);
  const double dt = 0.012;
  PushGateState sx, sy, sb;
  EXPECT_FALSE(UpdatePushGate(p, {0.024, 0.039}, dt, &sx));  // inside both
  EXPECT_TRUE(UpdatePushGate(p, {-0.026, 0.0}, dt, &sx));    // backward beyond 25 mm
  EXPECT_FALSE(UpdatePushGate(p, {0.0, -0.030}, dt, &sy));   // sideways 30 mm: inside 40 mm
  EXPECT_TRUE(UpdatePushGate(p, {0.0, 0.041}, dt, &sy));
  p.gate_threshold_x = 0.0;
  EXPECT_FALSE(UpdatePushGate(p, {0.030, 0.0}, dt, &sb));  // x on the sideways 40 mm
  EXPECT_TRUE(UpdatePushGate(p, {0.041, 0.0}, dt, &sb));
}

GTEST_TEST(PushReactionTest, PushDampingActsOnlyWhileTheGateHoldsAndSaturates) {
  ReactionParams p;
  const Eigen::Vector2d gyro(0.5, -1.2);  // roll rate, pitch rate [rad/s]
  // off by default: zeros even while holding
  EXPECT_EQ(PushDampingOffset(p, true, true, gyro), Eigen::Vector2d::Zero());
  p.damping_pitch_gain = 0.1;
  p.damping_roll_gain = -0.04;
  const Eigen::Vector2d d = PushDampingOffset(p, true, true, gyro);
  EXPECT_NEAR(d.x(), 0.1 * -1.2, kExact);   // ankle pitch from the pitch rate
  EXPECT_NEAR(d.y(), -0.04 * 0.5, kExact);  // ankle roll from the roll rate
  // no push (the gate does not hold), no IMU, a NaN rate: nothing
  EXPECT_EQ(PushDampingOffset(p, false, true, gyro), Eigen::Vector2d::Zero());
  EXPECT_EQ(PushDampingOffset(p, true, false, gyro), Eigen::Vector2d::Zero());
  EXPECT_EQ(PushDampingOffset(p, true, true, {std::nan(""), 0.0}), Eigen::Vector2d::Zero());
  // saturated at damping_max per joint
  p.damping_max = 0.05;
  const Eigen::Vector2d s = PushDampingOffset(p, true, true, {-10.0, 4.0});
  EXPECT_EQ(s.x(), 0.05);
  EXPECT_EQ(s.y(), 0.05);
}

GTEST_TEST(PushReactionTest, PushGateKeepsAPushOutOfTheSlowLoopsOffset) {
  // the slow loop's offset integrator (observer/slow_loop.h: tau 2 s, saturated at 15 mm) on a
  // robot with a constant 4 mm offset, pushed: the deviation jumps to 60 mm for 0.5 s. Without the
  // gate the integrator takes 0.006 of it per cycle and saturates at 15 mm (analytically: 4 mm +
  // 0.5 s / 2 s x 56 mm = 18 mm > 15 mm); with it the offset stays at what the robot's own
  // 4 mm gave it before the push.
  ReactionParams p;
  p.gate_threshold = 0.03;
  p.gate_hold = 1.0;
  const double dt = 0.012, tau = 2.0, max_offset = 0.015, d = 0.004;
  for (bool gate : {false, true}) {
    p.gate_threshold = gate ? 0.03 : 0.0;
    observer::ComOffsetState off;
    PushGateState g;
    double before = 0.0;
    for (int i = 0; i < 3000; ++i) {  // 36 s walking: the offset converges to d
      const Eigen::Vector2d residual(0.0, d - off.offset.y());
      if (!UpdatePushGate(p, residual, dt, &g)) {
        observer::UpdateComOffset(residual, dt, tau, max_offset, &off);
      }
    }
    before = off.offset.y();
    EXPECT_NEAR(before, d, 1e-6);
    for (int i = 0; i < 42; ++i) {  // the push: 0.5 s at 60 mm
      const Eigen::Vector2d residual(0.0, 0.06 - off.offset.y());
      if (!UpdatePushGate(p, residual, dt, &g)) {
        observer::UpdateComOffset(residual, dt, tau, max_offset, &off);
      }
    }
    if (gate) {
      EXPECT_EQ(off.offset.y(), before);
    } else {
      EXPECT_EQ(off.offset.y(), max_offset);
    }
  }
}

}  // namespace
}  // namespace lipmwalk::engine
