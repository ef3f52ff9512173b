#include "core/pendulum/pendulum_phase.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "core/pendulum/lipm.h"
#include "core/pendulum/step_planning.h"
#include "lipmwalk/params.h"

namespace lipmwalk::pendulum {
namespace {

// A planned walk from stand: start, `walking` phases at `step_x`, braking phases (s̄ = 0) until
// the CoM can come to rest within the cap, stop. Each phase is planned from the previous one's
// begin, as the engine does at each support change.
std::vector<PendulumPhase> PlanWalk(int walking, double step_x) {
  const StepPlanParams params;
  std::vector<PendulumPhase> phases{MakeStartPhase(params, SupportLeg::kLeft)};
  for (int i = 0; i < 40; ++i) {
    StepPlanRequest request;
    request.s = {i < walking ? step_x : 0.0, 0.0};
    request.next_support =
        phases.back().support == SupportLeg::kLeft ? SupportLeg::kRight : SupportLeg::kLeft;
    request.next_type = i < walking ? PhaseType::kWalk : PhaseType::kStop;
    StepPlan plan = PlanStep(params, phases.back(), request);
    if (request.next_type == PhaseType::kStop && plan.sagittal.capped) {
      request.next_type = PhaseType::kWalk;  // too fast to stop: brake first
      plan = PlanStep(params, phases.back(), request);
    }
    EXPECT_EQ(plan.status, StepPlanStatus::kOk) << StatusName(plan.status);
    phases.back() = plan.current;
    phases.push_back(plan.next);
    if (plan.next.type == PhaseType::kStop) break;
  }
  EXPECT_EQ(phases.back().type, PhaseType::kStop);
  return phases;
}

// Eq. (10): the CoM is r + x(t) per axis; at t = 0 that is r + x0 moving at ẋ0.
GTEST_TEST(PendulumPhaseTest, ComIsPivotPlusPendulum) {
  PendulumPhase phase;
  phase.k = {6.0, 6.5};
  phase.r = {0.012, 0.05};
  phase.x0 = {0.003, -0.04};
  phase.xd0 = {0.2, 0.0};
  const ComState at_zero = CalcComState(phase, 0.0);
  EXPECT_EQ(at_zero.p_QC, phase.r + phase.x0);
  EXPECT_EQ(at_zero.v_QC, phase.xd0);
  for (const double t : {-0.1, 0.05, 0.13}) {
    const ComState com = CalcComState(phase, t);
    for (int axis = 0; axis < 2; ++axis) {
      const LipmState x = CalcLipmState(phase.k[axis], phase.x0[axis], phase.xd0[axis], t);
      EXPECT_EQ(com.p_QC[axis], phase.r[axis] + x.x);
      EXPECT_EQ(com.v_QC[axis], x.xd);
    }
  }
  phase.t = 0.05;
  EXPECT_EQ(CalcComState(phase).p_QC, CalcComState(phase, 0.05).p_QC);
}

GTEST_TEST(PendulumPhaseTest, SeekAdvancesAndHandsOverAtTheSupportChange) {
  const std::vector<PendulumPhase> walk = PlanWalk(2, 0.03);
  const PendulumPhase& first = walk[1];
  const PendulumPhase& second = walk[2];
  PendulumPhase phase = first;
  const double remaining = first.t_e - first.t;
  ASSERT_GT(remaining, 0.1);
  EXPECT_FALSE(Seek(0.5 * remaining, second, &phase));
  EXPECT_DOUBLE_EQ(phase.t, first.t + 0.5 * remaining);
  // 7 ms beyond the change: the next phase, 7 ms after its begin
  EXPECT_TRUE(Seek(0.5 * remaining + 0.007, second, &phase));
  EXPECT_EQ(phase.support, second.support);
  EXPECT_EQ(phase.r, second.r);
  EXPECT_EQ(phase.s, second.s);
  EXPECT_NEAR(phase.t, second.t_b + 0.007, 1e-15);
  // landing exactly on t_e hands over at t̄_b
  phase = first;
  phase.t = 0.0;
  EXPECT_TRUE(Seek(first.t_e, second, &phase));
  EXPECT_DOUBLE_EQ(phase.t, second.t_b);
}

// Eq. (21) equals seeking the phase forward by the look-ahead, on both sides of t_e: the CoM of
// the phase reached, converted into the current Q by adding s̄ when it is the next one.
// Algorithm 1's input from two planned phases: each walk phase's own support change t_e, put back
// into eq. (4) with that input, gives the step the planner chose for the next phase.
GTEST_TEST(PendulumPhaseTest, LateralTimingInputReproducesThePlannedStep) {
  const std::vector<PendulumPhase> walk = PlanWalk(4, 0.05);
  int checked = 0;
  for (size_t i = 1; i + 1 < walk.size(); ++i) {
    const PendulumPhase& cur = walk[i];
    const PendulumPhase& next = walk[i + 1];
    if (cur.type != PhaseType::kWalk || next.type != PhaseType::kWalk) continue;
    const SupportChangeTimingInput in = LateralTimingInput(cur, next);
    EXPECT_EQ(in.k, cur.k.y());
    EXPECT_EQ(in.x0, cur.x0.y());
    EXPECT_EQ(in.r, cur.r.y());
    EXPECT_EQ(in.k_next, next.k.y());
    EXPECT_EQ(in.x0_next, next.x0.y());
    EXPECT_EQ(in.r_next, next.r.y());
    EXPECT_EQ(in.s_next, 0.0);
    EXPECT_EQ(in.t_e_guess, 0.0);
    double t_b_next = 0.0;
    EXPECT_NEAR(CalcStepForSupportChange(in, cur.t_e, &t_b_next), next.s.y(), 1e-4) << i;
    EXPECT_NEAR(t_b_next, next.t_b, 1e-3) << i;
    ++checked;
  }
  EXPECT_GE(checked, 3);
}

GTEST_TEST(PendulumPhaseTest, PredictionEqualsSeekingForward) {
  const std::vector<PendulumPhase> walk = PlanWalk(3, 0.04);
  int before = 0, after = 0;
  for (size_t i = 0; i + 1 < walk.size(); ++i) {
    const PendulumPhase& next = walk[i + 1];
    for (double t = walk[i].t_b; t < walk[i].t_e; t += 0.005) {
      PendulumPhase current = walk[i];
      current.t = t;
      for (const double lookahead : {0.0, 0.01, 0.04, 0.08, 0.15}) {
        const ComState predicted = PredictCom(current, next, lookahead);
        PendulumPhase sought = current;
        ComState expected;
        if (Seek(lookahead, next, &sought)) {
          expected = CalcComState(sought);
          expected.p_QC += next.s;  // Q̄ -> Q
          ++after;
        } else {
          expected = CalcComState(sought);
          ++before;
        }
        // the two evaluate the same pendulum at times that differ by rounding of t sums
        EXPECT_LT((predicted.p_QC - expected.p_QC).cwiseAbs().maxCoeff(), 1e-12);
        EXPECT_LT((predicted.v_QC - expected.v_QC).cwiseAbs().maxCoeff(), 1e-12);
      }
    }
  }
  EXPECT_GT(before, 100);
  EXPECT_GT(after, 100);
}

// Seeking through a whole planned walk in 1 ms steps: one hand-over per phase, and the CoM path,
// followed in the first phase's frame by adding each step, is smooth across every hand-over.
GTEST_TEST(PendulumPhaseTest, SeekingAPlannedWalkIsSmooth) {
  const std::vector<PendulumPhase> walk = PlanWalk(6, 0.03);
  constexpr double kDt = 0.001;
  size_t index = 0;
  PendulumPhase phase = walk[0];
  Eigen::Vector2d p_WQ = Eigen::Vector2d::Zero();  // the current Q's origin in the first Q
  ComState previous = CalcComState(phase);
  int handovers = 0;
  double total = 0.0;
  while (index + 1 < walk.size() || phase.t < phase.t_e) {
    const PendulumPhase& next = index + 1 < walk.size() ? walk[index + 1] : phase;
    const double t_before = phase.t;
    double dt = kDt;
    if (Seek(kDt, next, &phase)) {
      ++handovers;
      ++index;
      p_WQ += phase.s;
    } else {
      dt = phase.t - t_before;  // shorter where the stop phase reaches its end
    }
    total += dt;
    const ComState com = CalcComState(phase);
    const Eigen::Vector2d p = com.p_QC + p_WQ;
    // |CoM acceleration| = k² |x| <= 42 * 0.06 = 2.5 m/s²: a Taylor step is exact to a dt²/2
    EXPECT_LT((p - previous.p_QC - previous.v_QC * dt).cwiseAbs().maxCoeff(), 1.3e-6) << total;
    EXPECT_LT((com.v_QC - previous.v_QC).cwiseAbs().maxCoeff(), 2.5e-3) << total;
    previous = com;
    previous.p_QC = p;
    ASSERT_LT(total, 10.0);
  }
  EXPECT_EQ(handovers, static_cast<int>(walk.size()) - 1);
  // the stop phase has come to rest at its end, at its frame's origin in y
  EXPECT_EQ(phase.type, PhaseType::kStop);
  EXPECT_LT(CalcComState(phase).v_QC.cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(CalcComState(phase).p_QC.y(), 0.0, 1e-12);
}

// A stop phase never hands over: the CoM rests at t_e, and the prediction stops there too.
GTEST_TEST(PendulumPhaseTest, StopPhaseRestsAtItsEnd) {
  const std::vector<PendulumPhase> walk = PlanWalk(1, 0.0);
  PendulumPhase stop = walk.back();
  ASSERT_EQ(stop.type, PhaseType::kStop);
  EXPECT_EQ(stop.t_e, 0.0);
  const PendulumPhase other = walk[0];
  EXPECT_FALSE(Seek(1.0, other, &stop));
  EXPECT_EQ(stop.t, 0.0);
  EXPECT_FALSE(Seek(1.0, other, &stop));
  EXPECT_EQ(stop.type, PhaseType::kStop);
  stop.t = -0.05;
  const ComState predicted = PredictCom(stop, other, 0.2);
  EXPECT_EQ(predicted.p_QC, CalcComState(stop, 0.0).p_QC);
}

GTEST_TEST(PendulumPhaseTest, InvalidSeekChangesNothing) {
  const std::vector<PendulumPhase> walk = PlanWalk(1, 0.02);
  PendulumPhase phase = walk[1];
  const double t = phase.t;
  EXPECT_FALSE(Seek(-0.01, walk[2], &phase));
  EXPECT_FALSE(Seek(std::numeric_limits<double>::quiet_NaN(), walk[2], &phase));
  EXPECT_FALSE(Seek(std::numeric_limits<double>::infinity(), walk[2], &phase));
  EXPECT_EQ(phase.t, t);
  EXPECT_EQ(phase.type, walk[1].type);
}

GTEST_TEST(PendulumPhaseTest, PhaseTypesHaveNames) {
  EXPECT_STREQ(PhaseTypeName(PhaseType::kStart), "start");
  EXPECT_STREQ(PhaseTypeName(PhaseType::kWalk), "walk");
  EXPECT_STREQ(PhaseTypeName(PhaseType::kStop), "stop");
}

}  // namespace
}  // namespace lipmwalk::pendulum
