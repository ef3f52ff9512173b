#include "core/engine/phase_queue.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

#include "core/body/nao_data.h"
#include "core/pendulum/pendulum_phase.h"

namespace lipmwalk::engine {
namespace {

using pendulum::CalcComState;
using pendulum::ComState;
using pendulum::PendulumPhase;
using pendulum::PhaseType;

// Continuity and "nothing changes" are identities of the closed-form pendulums: every value below
// is a handful of exp/cosh evaluations of O(0.1 m) quantities, so rounding stays near 1e-16 m;
// 1e-9 (m, m/s, s) leaves room for the nm residual of Algorithm 1 that the achieved step absorbs
// (step_planning.h) and is still far below anything a joint could resolve.
constexpr double kExact = 1e-9;

// The CoM at the end of phase `a` and at the begin of its successor `b`, both in a's frame Q:
// Q̄ = Q − s̄, so b's position is moved by b.s; velocities carry over unchanged.
void ExpectContinuousHandOver(const PendulumPhase& a, const PendulumPhase& b, const char* what) {
  const ComState end = CalcComState(a, a.t_e);
  ComState begin = CalcComState(b, b.t_b);
  begin.p_QC += b.s;
  EXPECT_LT((end.p_QC - begin.p_QC).norm(), kExact) << what;
  EXPECT_LT((end.v_QC - begin.v_QC).norm(), kExact) << what;
}

void ExpectSamePhase(const PendulumPhase& a, const PendulumPhase& b, double tol, const char* what) {
  EXPECT_EQ(a.support, b.support) << what;
  EXPECT_EQ(a.type, b.type) << what;
  EXPECT_NEAR(a.t, b.t, tol) << what;
  EXPECT_NEAR(a.t_b, b.t_b, tol) << what;
  EXPECT_NEAR(a.t_e, b.t_e, tol) << what;
  EXPECT_LE((a.k - b.k).norm(), tol) << what;
  EXPECT_LE((a.r - b.r).norm(), tol) << what;
  EXPECT_LE((a.x0 - b.x0).norm(), tol) << what;
  EXPECT_LE((a.xd0 - b.xd0).norm(), tol) << what;
  EXPECT_LE((a.s - b.s).norm(), tol) << what;
}

void ExpectSamePose(const Pose2& a, const Pose2& b, double tol, const char* what) {
  EXPECT_NEAR(a.x, b.x, tol) << what;
  EXPECT_NEAR(a.y, b.y, tol) << what;
  EXPECT_NEAR(a.theta, b.theta, tol) << what;
}

// A step the planner could ask for next: sideways motion and turning only by the outer foot
// (step_planner.h), i.e. y and θ have the sign of the landing foot's side (+ for the left).
Pose2 OuterFootStep(double x, double y_abs, double theta_abs, SupportLeg landing_support) {
  const double side = SideSign(landing_support);
  return {x, side * y_abs, side * theta_abs};
}

// The queue in steady walking: started, then `steps` forward steps of `x` planned and handed over,
// the last hand-over leaving slot 0 a walk phase with a planned successor (count 2).
PhaseQueue WalkingQueue(const Params& params, int steps, double x) {
  PhaseQueue q;
  EXPECT_TRUE(StartWalk(params, SupportLeg::kLeft, Eigen::Vector2d::Zero(),
                        params.pendulum.single_support_duration, &q));
  for (int i = 0; i < steps; ++i) {
    PlanThirdPhase(params, {x, 0.0, 0.0}, params.pendulum.single_support_duration, false, &q);
    ShiftQueue(&q);
  }
  return q;
}

// Start, a sequence of steps with rotation, sideways motion and speed changes, and the stop: the
// CoM position and velocity are continuous across every hand-over (the queue's own slots, each
// evaluated with its own pendulum), the start phase begins at rest, and the stop phase ends at
// rest between the feet.
GTEST_TEST(PhaseQueueTest, ComIsContinuousFromStartThroughStepsToStop) {
  const Params params;
  const double T = params.pendulum.single_support_duration;
  const Eigen::Vector2d p_rest(0.004, -0.002);  // a resting CoM slightly off the middle
  PhaseQueue q;
  ASSERT_TRUE(StartWalk(params, SupportLeg::kLeft, p_rest, T, &q));
  ASSERT_EQ(q.count, 2);
  EXPECT_EQ(q.slot[0].pendulum.type, PhaseType::kStart);
  EXPECT_EQ(q.slot[0].pendulum.support, SupportLeg::kLeft);
  EXPECT_EQ(q.slot[1].pendulum.support, SupportLeg::kRight);
  // the start phase: at rest where the CoM stood at its begin
  const ComState rest = CalcComState(q.slot[0].pendulum, q.slot[0].pendulum.t_b);
  EXPECT_LT((rest.p_QC - p_rest).norm(), kExact);
  EXPECT_LT(rest.v_QC.norm(), kExact);
  // the commanded time (delay ahead) starts at the start phase's begin
  EXPECT_NEAR(q.slot[0].pendulum.t + params.observer.delay, q.slot[0].pendulum.t_b, kExact);
  ExpectContinuousHandOver(q.slot[0].pendulum, q.slot[1].pendulum, "start -> first step");

  // forward, sideways (outer foot), turning (outer foot), faster, slower, then the stop
  struct Planned {
    double x, y_abs, theta_abs;
  };
  const std::array<Planned, 9> plan = {{{0.0, 0.0, 0.0},
                                        {0.02, 0.0, 0.0},
                                        {0.03, 0.02, 0.0},
                                        {0.04, 0.0, 0.0},
                                        {0.04, 0.0, 0.3},
                                        {0.05, 0.03, 0.2},
                                        {0.03, 0.0, 0.0},
                                        {0.02, 0.0, 0.0},
                                        {0.0, 0.0, 0.0}}};
  int hand_overs = 1;
  for (std::size_t i = 0; i <= plan.size(); ++i) {
    const bool stop = i == plan.size();
    const SupportLeg landing = OtherLeg(q.slot[1].pendulum.support);
    const Pose2 step =
        stop ? Pose2{} : OuterFootStep(plan[i].x, plan[i].y_abs, plan[i].theta_abs, landing);
    const PendulumPhase slot1_before = q.slot[1].pendulum;
    const Pose2 achieved = PlanThirdPhase(params, step, T, stop, &q);
    ASSERT_EQ(q.count, 3);
    EXPECT_EQ(q.planning_failures, 0) << "step " << i;
    // slot 1 was re-planned from its begin state: its begin is unchanged
    EXPECT_NEAR(q.slot[1].pendulum.t_b, slot1_before.t_b, kExact);
    ExpectContinuousHandOver(q.slot[0].pendulum, q.slot[1].pendulum, "slot 0 -> 1 after plan");
    ExpectContinuousHandOver(q.slot[1].pendulum, q.slot[2].pendulum, "slot 1 -> 2 after plan");
    // the achieved step is written into both feet records; rotation and y as asked (x is what
    // system (9) achieves within the r_x cap: shorter while accelerating, longer while braking)
    ExpectSamePose(q.slot[1].feet.next_step, achieved, 0.0, "slot 1 next step");
    ExpectSamePose(q.slot[2].feet.step, achieved, 0.0, "slot 2 step");
    EXPECT_EQ(achieved.theta, step.theta);
    EXPECT_NEAR(achieved.y, step.y, kExact);
    EXPECT_EQ(q.slot[2].pendulum.type, stop ? PhaseType::kStop : PhaseType::kWalk);
    EXPECT_EQ(q.slot[2].pendulum.support, landing);
    ShiftQueue(&q);
    ++hand_overs;
    ASSERT_EQ(q.count, 2);
    ExpectContinuousHandOver(q.slot[0].pendulum, q.slot[1].pendulum, "after the shift");
  }
  ShiftQueue(&q);  // into the stop phase
  ++hand_overs;
  ASSERT_EQ(q.count, 1);
  EXPECT_EQ(hand_overs, static_cast<int>(plan.size()) + 3);

  const PendulumPhase& stop = q.slot[0].pendulum;
  ASSERT_EQ(stop.type, PhaseType::kStop);
  EXPECT_NEAR(stop.t_e, 0.0, kExact);
  const ComState end = CalcComState(stop, stop.t_e);
  EXPECT_LT(end.v_QC.norm(), kExact);      // at rest
  EXPECT_NEAR(end.p_QC.y(), 0.0, kExact);  // laterally midway between the feet
  // sagittally over the feet: both soles lie at x = −pivot_x in Q, spanning the sole's x range
  const body::SoleData& sole = body::NaoData().sole;
  EXPECT_GT(end.p_QC.x(), -params.pendulum.pivot_x + sole.x_back);
  EXPECT_LT(end.p_QC.x(), -params.pendulum.pivot_x + sole.x_front);
  EXPECT_EQ(q.planning_failures, 0);
}

// Paper section 3.2: the correction refits the pendulum to the estimate. Fed the exact CoM x state
// of slot 0's own pendulum (and its own y), it must find the plan it already has: t_e, r, x0, xd0
// and the whole successor unchanged to rounding. Checked at several times of a steady phase.
GTEST_TEST(PhaseQueueTest, CorrectionWithTheExactStateChangesNothing) {
  const Params params;
  std::mt19937 rng(20110705);
  struct Walk {
    int steps;
    double x;
  };
  // steady walking in place and at 0.12 and 0.24 m/s, and accelerating (the planning cap binds:
  // the successor's step is the achieved one, which system (9) reproduces with the same pivot)
  for (const Walk& walk : {Walk{8, 0.0}, Walk{8, 0.03}, Walk{8, 0.06}, Walk{2, 0.06}}) {
    const double x = walk.x;
    const PhaseQueue steady = WalkingQueue(params, walk.steps, x);
    ASSERT_EQ(steady.count, 2);
    ASSERT_EQ(steady.planning_failures, 0);
    // the accelerating queue's step really is shortened by the cap, the steady ones are not
    if (walk.steps == 2) {
      EXPECT_LT(steady.slot[0].feet.next_step.x, x - 0.005);
    } else {
      EXPECT_NEAR(steady.slot[0].feet.next_step.x, x, kExact);
    }
    const PendulumPhase& p0 = steady.slot[0].pendulum;
    std::uniform_real_distribution<double> time(p0.t_b, p0.t_e - 0.02);
    for (int trial = 0; trial < 5; ++trial) {
      PhaseQueue q = steady;
      q.slot[0].pendulum.t = time(rng);
      // with and without a third slot (ReplanSuccessor then also re-plans slot 1's successor)
      if (trial % 2 == 1) {
        PlanThirdPhase(params, {x, 0.0, 0.0}, params.pendulum.single_support_duration, false, &q);
      }
      const PhaseQueue before = q;
      const ComState exact = CalcComState(q.slot[0].pendulum);
      ASSERT_TRUE(ReplanSuccessor(params, 0, exact.p_QC.x(), exact.v_QC.x(), true, 0.06, &q));
      EXPECT_EQ(q.count, before.count);
      for (int i = 0; i < q.count; ++i) {
        ExpectSamePhase(q.slot[i].pendulum, before.slot[i].pendulum, kExact, "slot");
        ExpectSamePose(q.slot[i].feet.step, before.slot[i].feet.step, kExact, "feet.step");
        ExpectSamePose(q.slot[i].feet.next_step, before.slot[i].feet.next_step, kExact,
                       "feet.next_step");
      }
      EXPECT_EQ(q.planning_failures, before.planning_failures);
    }
  }
}

// Eq. (21) with the queue: the CoM predicted Δ ahead from slot 0 equals what the engine gets by
// advancing the queue itself over the support change (ShiftQueue with the overshoot carried into
// slot 1) and evaluating the new slot 0 there, moved into the old frame by s̄.
GTEST_TEST(PhaseQueueTest, PredictionAcrossTheSupportChangeEqualsTheNextSlot) {
  const Params params;
  const double delay = params.observer.delay;
  PhaseQueue steady = WalkingQueue(params, 6, 0.05);
  PlanThirdPhase(params, {0.05, 0.0, 0.0}, params.pendulum.single_support_duration, false, &steady);
  const PendulumPhase& p0 = steady.slot[0].pendulum;
  int crossed = 0;
  for (double t = p0.t_e - 2.0 * delay; t < p0.t_e; t += 0.003) {
    PhaseQueue q = steady;
    q.slot[0].pendulum.t = t;
    const ComState predicted = pendulum::PredictCom(q.slot[0].pendulum, q.slot[1].pendulum, delay);
    // advance as the engine does (walking_engine.cc): time, then the hand-over at t_e
    Eigen::Vector2d shift = Eigen::Vector2d::Zero();
    q.slot[0].pendulum.t += delay;
    if (q.slot[0].pendulum.t >= q.slot[0].pendulum.t_e) {
      const double overshoot = q.slot[0].pendulum.t - q.slot[0].pendulum.t_e;
      shift = q.slot[1].pendulum.s;
      ShiftQueue(&q);
      q.slot[0].pendulum.t = q.slot[0].pendulum.t_b + overshoot;
      ++crossed;
    }
    ComState reached = CalcComState(q.slot[0].pendulum);
    reached.p_QC += shift;
    EXPECT_LT((predicted.p_QC - reached.p_QC).norm(), kExact) << "t = " << t;
    EXPECT_LT((predicted.v_QC - reached.v_QC).norm(), kExact) << "t = " << t;
  }
  EXPECT_GT(crossed, 5);  // most look-aheads of the sweep cross the support change
}

// A lateral step with no support change timing (the landing foot would have to come inwards of
// where the swinging CoM turns back) is widened outwards in 1 cm steps by ReplanSuccessor, up to
// max_widening; without widening it fails and leaves the queue exactly as it was.
GTEST_TEST(PhaseQueueTest, LateralStepWithoutSolutionIsWidenedOrRejected) {
  const Params params;
  PhaseQueue q = WalkingQueue(params, 5, 0.03);
  ASSERT_EQ(q.count, 2);
  // slot 1's step, 4 cm inwards of the support foot's side (a crossing step)
  const double outward = SideSign(q.slot[1].pendulum.support);
  q.slot[1].pendulum.s.y() -= outward * 0.04;
  const ComState exact = CalcComState(q.slot[0].pendulum);
  // the plain pendulum planning has no solution for it
  {
    pendulum::StepPlanRequest request;
    request.s = q.slot[1].pendulum.s;
    request.next_support = q.slot[1].pendulum.support;
    const pendulum::StepPlan plan =
        pendulum::PlanStep(MakeStepPlanParams(params, q.slot[1].duration, true), q.slot[0].pendulum,
                           exact.p_QC.x(), exact.v_QC.x(), request);
    ASSERT_EQ(plan.status, pendulum::StepPlanStatus::kTimingFailed);
  }

  // without widening: failure, nothing changed
  const PhaseQueue before = q;
  EXPECT_FALSE(ReplanSuccessor(params, 0, exact.p_QC.x(), exact.v_QC.x(), true, 0.0, &q));
  ASSERT_EQ(q.count, before.count);
  for (int i = 0; i < q.count; ++i) {
    // bit for bit: the function must not touch the queue when it fails
    ExpectSamePhase(q.slot[i].pendulum, before.slot[i].pendulum, 0.0, "unchanged slot");
    ExpectSamePose(q.slot[i].feet.next_step, before.slot[i].feet.next_step, 0.0, "unchanged");
  }
  EXPECT_EQ(q.planning_failures, before.planning_failures);

  // with widening: a plan, the step moved outwards by whole centimetres within the limit
  const double max_widening = 0.06;
  ASSERT_TRUE(ReplanSuccessor(params, 0, exact.p_QC.x(), exact.v_QC.x(), true, max_widening, &q));
  const double widened = outward * (q.slot[1].pendulum.s.y() - before.slot[1].pendulum.s.y());
  EXPECT_GT(widened, 0.0);
  EXPECT_LE(widened, max_widening + 1e-6);
  // whole centimetres, up to Algorithm 1's eq. (4) residual taken into the step (nm to µm)
  EXPECT_NEAR(widened * 100.0, std::round(widened * 100.0), 1e-4);
  EXPECT_GT(q.slot[0].pendulum.t_e, q.slot[0].pendulum.t);
  ExpectContinuousHandOver(q.slot[0].pendulum, q.slot[1].pendulum, "widened step");
  ExpectSamePose(q.slot[0].feet.next_step, q.slot[1].feet.step, 0.0, "feet follow the widening");
  EXPECT_NEAR(q.slot[1].feet.step.y, q.slot[1].pendulum.s.y(), kExact);
}

// doc/soak.md: stopping from backward walking, the closed loop's estimate said the CoM ran back
// faster than planned; the last walk phase's pivot cap could not bring it to rest, the stop phase's
// pivot range neither, and the stop ended with the CoM behind the feet and still moving (the robot
// stood and fell backward). From backward steps of 3 cm (0.12 m/s; the walk stops after steps up
// to planner.stop_step_max_x = 4 cm) and an estimate 0.05 to 0.15 m/s faster backward than the plan
// in the middle of the last walk phase, the queue must still end in a stop phase that leaves the
// CoM at rest over the feet: within 1 cm of Q's origin (the stand's resting place) and not moving,
// the CoM continuous throughout. Without a disturbance the same stop needs no extra step.
GTEST_TEST(PhaseQueueTest, StopFromABackwardRunawayEndsAtRestOverTheFeet) {
  const Params params;
  const double T = params.pendulum.single_support_duration;
  const double step = -0.03;
  for (const double dv : {0.0, -0.05, -0.10, -0.15}) {
    PhaseQueue q = WalkingQueue(params, 6, step);
    PlanThirdPhase(params, {}, T, true, &q);
    ShiftQueue(&q);
    ASSERT_EQ(q.count, 2);
    ASSERT_EQ(q.slot[1].pendulum.type, PhaseType::kStop);
    q.slot[0].pendulum.t = 0.0;
    const ComState planned = CalcComState(q.slot[0].pendulum);
    ASSERT_TRUE(ReplanSuccessor(params, 0, planned.p_QC.x(), planned.v_QC.x() + dv, true,
                                params.observer.max_step_adjustment, &q));
    // on to the stop: each walk phase gets the planner's stop request again
    int walk_phases = 0;
    while (q.slot[1].pendulum.type != PhaseType::kStop && walk_phases < 10) {
      ASSERT_EQ(q.slot[1].pendulum.type, PhaseType::kWalk);
      EXPECT_TRUE(q.slot[1].feet.swing);
      PlanThirdPhase(params, {}, T, true, &q);
      ExpectContinuousHandOver(q.slot[0].pendulum, q.slot[1].pendulum, "slot 0 -> 1");
      ExpectContinuousHandOver(q.slot[1].pendulum, q.slot[2].pendulum, "slot 1 -> 2");
      ShiftQueue(&q);
      ++walk_phases;
    }
    ExpectContinuousHandOver(q.slot[0].pendulum, q.slot[1].pendulum, "into the stop");
    ShiftQueue(&q);
    const PendulumPhase& stop = q.slot[0].pendulum;
    ASSERT_EQ(stop.type, PhaseType::kStop) << "dv " << dv;
    const ComState end = CalcComState(stop, stop.t_e);
    EXPECT_LT(std::abs(end.p_QC.x()), 0.01) << "dv " << dv << ", " << walk_phases << " steps";
    EXPECT_LT(std::abs(end.v_QC.x()), 1e-6) << "dv " << dv;
    EXPECT_LE(walk_phases, kMaxStopCatchSteps) << "dv " << dv;
    if (dv == 0.0) {
      EXPECT_EQ(walk_phases, 0);
    }
    EXPECT_EQ(q.planning_failures, 0);
  }
}

// doc/soak.md (issue 11): an imperfect robot's constant CoM offset makes the lateral refit move
// the in-sync phase's time ahead, cycle after cycle, and ReplanSuccessor re-times the support
// change earlier: phases of 0.21 s for 0.25, and the robot walks faster than its steps are
// planned for. planner.min_phase_duration_ratio keeps a corrected walk phase at that share of
// its planned span by moving the landing foot instead (the inverse of Algorithm 1). Here the
// refit's time jump is applied by hand: slot 0's t and t_b move 30 ms ahead (the span shrinks
// by exactly that, Algorithm 1 keeping t_e). With the floor 0.95 the re-planned span is the floor
// (to Algorithm 1's 0.1 ms), the lateral step moves by less than max_widening and the CoM stays
// continuous; off (0), without room (max_widening 0), or above the floor (a 5 ms jump), the
// re-timing is the paper's.
GTEST_TEST(PhaseQueueTest, CorrectionKeepsThePhaseDurationFloor) {
  const double kJump = 0.03;
  auto replanned = [&](double ratio, double jump, double max_widening, PhaseQueue* out) {
    Params params;
    params.planner.min_phase_duration_ratio = ratio;
    PhaseQueue q = WalkingQueue(params, 5, 0.05);
    EXPECT_EQ(q.count, 2);
    PendulumPhase& ph = q.slot[0].pendulum;
    ph.t = ph.t_b + 0.06;
    ph.t += jump;
    ph.t_b += jump;
    const ComState com = CalcComState(ph);
    EXPECT_TRUE(ReplanSuccessor(params, 0, com.p_QC.x(), com.v_QC.x(), true, max_widening, &q));
    *out = q;
    return q.slot[0].pendulum.t_e - q.slot[0].pendulum.t_b;
  };
  PhaseQueue plain, floored, no_room, small_jump_plain, small_jump_floored;
  const PhaseQueue walking = WalkingQueue(Params{}, 5, 0.05);
  const double planned = walking.slot[0].planned_span;
  ASSERT_NEAR(planned, walking.slot[0].pendulum.t_e - walking.slot[0].pendulum.t_b, kExact);
  ASSERT_GT(planned, 0.2);

  EXPECT_NEAR(replanned(0.0, kJump, 0.06, &plain), planned - kJump, 1e-4);
  const double span = replanned(0.95, kJump, 0.06, &floored);
  EXPECT_NEAR(span, 0.95 * planned, 1e-4);
  const double moved = floored.slot[1].pendulum.s.y() - plain.slot[1].pendulum.s.y();
  EXPECT_GT(std::abs(moved), 1e-3);
  EXPECT_LE(std::abs(floored.slot[1].pendulum.s.y() - walking.slot[1].pendulum.s.y()), 0.06 + 1e-6);
  ExpectContinuousHandOver(floored.slot[0].pendulum, floored.slot[1].pendulum, "floored");
  ExpectSamePose(floored.slot[0].feet.next_step, floored.slot[1].feet.step, 0.0, "feet");
  EXPECT_NEAR(floored.slot[0].pendulum.s.x(), plain.slot[0].pendulum.s.x(), kExact);

  EXPECT_NEAR(replanned(0.95, kJump, 0.0, &no_room), planned - kJump, 1e-4);
  const double a = replanned(0.0, 0.005, 0.06, &small_jump_plain);
  const double b = replanned(0.95, 0.005, 0.06, &small_jump_floored);
  EXPECT_NEAR(a, planned - 0.005, 1e-4);
  EXPECT_EQ(a, b);
  ExpectSamePhase(small_jump_plain.slot[1].pendulum, small_jump_floored.slot[1].pendulum, 0.0,
                  "above the floor: unchanged");
}

}  // namespace
}  // namespace lipmwalk::engine
