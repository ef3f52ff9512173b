#include "core/pendulum/step_planning.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "closed_form_timing.h"
#include "common/alloc_counter.h"  // counts this program's heap allocations
#include "core/pendulum/lipm.h"
#include "core/pendulum/pendulum_refit.h"

namespace lipmwalk::pendulum {
namespace {

using testing::SolveTimingClosedForm;

SupportLeg Other(SupportLeg leg) {
  return leg == SupportLeg::kLeft ? SupportLeg::kRight : SupportLeg::kLeft;
}

double Side(SupportLeg leg) { return leg == SupportLeg::kLeft ? 1.0 : -1.0; }

StepPlanParams WithHeights(double h_x, double h_y, bool capped) {
  StepPlanParams p;
  p.height_x = h_x;
  p.height_y = h_y;
  if (capped) {
    p.r_x_min = -0.004;  // the paper's example cap
    p.r_x_max = 0.004;
  } else {  // wide enough never to bind in the sweep
    p.r_x_min = -1.0;
    p.r_x_max = 1.0;
  }
  return p;
}

// Worst errors over the continuity sweep, for the final checks.
struct SweepStats {
  int solvable = 0, unsolvable = 0, capped = 0, free = 0, stops = 0, starts = 0;
  int max_iterations = 0;
  double position = 0.0, velocity = 0.0, eq4 = 0.0, eq4_requested = 0.0, eq5 = 0.0, eq7 = 0.0,
         eq8 = 0.0;
};

// Checks one planned support change against the formulas of both phases, recomputed here.
void CheckSupportChange(const StepPlanParams& params, const PendulumPhase& before,
                        const StepPlanRequest& request, const StepPlan& plan, SweepStats* stats) {
  const PendulumPhase& cur = plan.current;
  const PendulumPhase& next = plan.next;
  // Algorithm 1: ≤ 10 iterations, |Δt_e| ≤ 0.1 ms at exit
  EXPECT_LE(plan.timing.iterations, 10);
  EXPECT_LE(std::abs(plan.timing.last_step), 1e-4);
  stats->max_iterations = std::max(stats->max_iterations, plan.timing.iterations);
  EXPECT_GT(cur.t_e, before.t);
  EXPECT_LT(next.t_b, 0.0);
  EXPECT_EQ(next.t, next.t_b);
  // continuity, each phase evaluated with its own formulas; Q̄ = Q − s̄
  const ComState end = CalcComState(cur, cur.t_e);
  const ComState begin = CalcComState(next, next.t_b);
  stats->position = std::max(stats->position, (end.p_QC - next.s - begin.p_QC).norm());
  stats->velocity = std::max(stats->velocity, (end.v_QC - begin.v_QC).norm());
  // eqs. (4), (5) in y and (7), (8) in x, from eqs. (1)-(3) directly
  const LipmState y_end = CalcLipmState(cur.k.y(), cur.x0.y(), cur.xd0.y(), cur.t_e);
  const LipmState y_begin = CalcLipmState(next.k.y(), next.x0.y(), next.xd0.y(), next.t_b);
  const LipmState x_end = CalcLipmState(cur.k.x(), cur.x0.x(), cur.xd0.x(), cur.t_e);
  const LipmState x_begin = CalcLipmState(next.k.x(), next.x0.x(), next.xd0.x(), next.t_b);
  const double eq4 = (y_end.x - y_begin.x) - (next.r.y() + next.s.y() - cur.r.y());
  const double eq4_requested = (y_end.x - y_begin.x) - (next.r.y() + request.s.y() - cur.r.y());
  stats->eq4 = std::max(stats->eq4, std::abs(eq4));
  stats->eq4_requested = std::max(stats->eq4_requested, std::abs(eq4_requested));
  stats->eq5 = std::max(stats->eq5, std::abs(y_end.xd - y_begin.xd));
  stats->eq7 =
      std::max(stats->eq7, std::abs((x_end.x - x_begin.x) - (next.r.x() + next.s.x() - cur.r.x())));
  stats->eq8 = std::max(stats->eq8, std::abs(x_end.xd - x_begin.xd));
  // the re-plan keeps the CoM where it is at the current time (system (9)'s state rows)
  const ComState now_before = CalcComState(before), now_after = CalcComState(cur);
  EXPECT_LT((now_after.p_QC - now_before.p_QC).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((now_after.v_QC - now_before.v_QC).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(cur.x0.y(), before.x0.y());
  EXPECT_EQ(cur.r.y(), before.r.y());
  // the cap, exactly (it is applied by clamping)
  EXPECT_GE(cur.r.x(), params.r_x_min);
  EXPECT_LE(cur.r.x(), params.r_x_max);
  plan.sagittal.capped ? ++stats->capped : ++stats->free;
  // the next phase as specified
  EXPECT_EQ(next.r, Eigen::Vector2d(0.0, Side(request.next_support) * params.pivot_y));
  EXPECT_EQ(next.x0.x(), 0.0);
  EXPECT_EQ(next.xd0.y(), 0.0);
  EXPECT_EQ(next.s, plan.s);
  if (request.next_type == PhaseType::kWalk) {
    EXPECT_EQ(next.x0.y(), -Side(request.next_support) * CalcAmplitudeY(params));
    if (!plan.sagittal.capped) {
      EXPECT_EQ(next.s.x(), request.s.x());
    }
  } else {
    ++stats->stops;
    EXPECT_EQ(next.t_e, 0.0);
    EXPECT_EQ(next.x0.y(), -next.r.y());
    if (!plan.sagittal.capped) {
      // the stop phase ends at rest at Q̄'s origin
      const ComState rest = CalcComState(next, 0.0);
      EXPECT_LT(rest.v_QC.cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_NEAR(rest.p_QC.x(), 0.0, 1e-12);
      EXPECT_NEAR(rest.p_QC.y(), 0.0, 1e-15);
    }
  }
}

// The sweep: steps −6..+8 cm in x and −8..+8 cm in y, pendulum heights 0.22-0.32 m with
// current and next pendulums of different heights, the r_x cap active (±4 mm) and inactive,
// both legs, start and walking current phases, walking and stop next phases: 4608 combinations.
// The CoM is continuous to 1e-6 (here: to rounding), eqs. (4), (5), (7), (8) hold, Algorithm 1
// stays within 10 iterations and 0.1 ms, the cap is never exceeded; the cases without a solution
// (the closed form says which) report it.
GTEST_TEST(StepPlanningTest, SupportChangeIsContinuousAcrossTheSweep) {
  struct Heights {
    double cur_x, cur_y, next_x, next_y;
  };
  const Heights heights[] = {{0.22, 0.32, 0.32, 0.22},
                             {0.262, 0.262, 0.262, 0.262},
                             {0.32, 0.22, 0.22, 0.32},
                             {0.25, 0.29, 0.30, 0.24}};
  std::mt19937 rng(2011);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  SweepStats stats;
  for (int ix = 0; ix < 8; ++ix) {
    for (int iy = 0; iy < 9; ++iy) {
      for (const Heights& h : heights) {
        for (const bool capped : {true, false}) {
          for (const SupportLeg leg : {SupportLeg::kLeft, SupportLeg::kRight}) {
            for (const bool start : {true, false}) {
              for (const PhaseType next_type : {PhaseType::kWalk, PhaseType::kStop}) {
                const StepPlanParams cur_params = WithHeights(h.cur_x, h.cur_y, capped);
                const StepPlanParams params = WithHeights(h.next_x, h.next_y, capped);
                // the current phase: from stand, or mid-phase with some x motion
                PendulumPhase current = MakeStartPhase(cur_params, leg);
                if (!start) {
                  current.type = PhaseType::kWalk;
                  current.t = -0.1 * unit(rng);
                  current.t_b = -0.125;
                  current.t_e = 0.125;
                  current.r.x() = 0.006 * (unit(rng) - 0.5);
                  current.x0 = {0.02 * (unit(rng) - 0.5),
                                -Side(leg) * CalcAmplitudeY(cur_params) * (0.9 + 0.2 * unit(rng))};
                  current.xd0 = {-0.05 + 0.35 * unit(rng), 0.0};
                  current.s = {0.03, 0.0};
                }
                StepPlanRequest request;
                request.s = {-0.06 + 0.02 * ix, -0.08 + 0.02 * iy};
                request.next_support = Other(leg);
                request.next_type = next_type;
                const StepPlan plan = PlanStep(params, current, request);
                const double b = next_type == PhaseType::kStop ? Side(leg) * params.pivot_y
                                                               : Side(leg) * CalcAmplitudeY(params);
                const auto ref =
                    SolveTimingClosedForm(current.k.y(), current.x0.y(), current.r.y(),
                                          CalcPendulumConstant(params.gravity, params.height_y), b,
                                          -Side(leg) * params.pivot_y, request.s.y());
                if (!ref) {
                  ++stats.unsolvable;
                  EXPECT_EQ(plan.status, StepPlanStatus::kTimingFailed);
                  EXPECT_EQ(plan.timing.status, SupportChangeTimingStatus::kNoSolution);
                  continue;
                }
                ++stats.solvable;
                if (start) ++stats.starts;
                ASSERT_EQ(plan.status, StepPlanStatus::kOk)
                    << StatusName(plan.status) << ", " << StatusName(plan.timing.status) << ", "
                    << StatusName(plan.sagittal.status) << " at s̄ " << request.s.transpose()
                    << (start ? " start" : " walk") << " -> " << PhaseTypeName(next_type) << " t_e "
                    << ref->t_e << " t " << current.t;
                CheckSupportChange(params, current, request, plan, &stats);
                // t_e agrees with the closed form to the residual's share (see the timing test)
                EXPECT_NEAR(
                    plan.current.t_e, ref->t_e,
                    2.0 * std::abs(plan.timing.residual_position) / std::abs(ref->velocity) +
                        1e-12);
              }
            }
          }
        }
      }
    }
  }
  // the figures, for the test report (--gtest_output=xml)
  const auto record = [](const char* key, double value) {
    char text[32];
    std::snprintf(text, sizeof(text), "%.6g", value);
    ::testing::Test::RecordProperty(key, text);
  };
  record("solvable", stats.solvable);
  record("unsolvable", stats.unsolvable);
  record("capped", stats.capped);
  record("max_iterations", stats.max_iterations);
  record("max_position_jump_m", stats.position);
  record("max_velocity_jump_mps", stats.velocity);
  record("max_eq4_residual_vs_request_m", stats.eq4_requested);
  EXPECT_GE(stats.solvable + stats.unsolvable, 4608);
  EXPECT_GT(stats.solvable, 1000);
  EXPECT_GT(stats.unsolvable, 100);
  EXPECT_GT(stats.capped, 200);
  EXPECT_GT(stats.free, 200);
  EXPECT_GT(stats.stops, 200);
  EXPECT_GT(stats.starts, 200);
  // the issue asks 1e-6 m and 1e-6 m/s; the achieved step makes it hold to rounding
  EXPECT_LT(stats.position, 1e-12);
  EXPECT_LT(stats.velocity, 1e-12);
  EXPECT_LT(stats.eq4, 1e-12);
  EXPECT_LT(stats.eq5, 1e-12);
  EXPECT_LT(stats.eq7, 1e-12);
  EXPECT_LT(stats.eq8, 1e-12);
  // against the requested s̄_y, eq. (4) holds to Algorithm 1's residual: the printed step stops
  // within its 10 iterations at most a few µm short in the most asymmetric cases
  EXPECT_LT(stats.eq4_requested, 5e-6);
  EXPECT_LE(stats.max_iterations, 10);
}

// With the Newton slope the same support changes meet the requested step to 1 nm.
GTEST_TEST(StepPlanningTest, NewtonSlopeMeetsTheRequestedStep) {
  SupportChangeTimingOptions newton;
  newton.newton_slope = true;
  double worst = 0.0;
  int worst_iterations = 0;
  for (const double h : {0.22, 0.32}) {
    const StepPlanParams cur_params = WithHeights(0.262, 0.54 - h, true);
    const StepPlanParams params = WithHeights(0.262, h, true);
    for (int mm = -80; mm <= 20; mm += 5) {
      StepPlanRequest request;
      request.s = {0.03, mm * 1e-3};
      const StepPlan plan =
          PlanStep(params, MakeStartPhase(cur_params, SupportLeg::kLeft), request, newton);
      if (plan.status != StepPlanStatus::kOk) continue;
      worst = std::max(worst, std::abs(plan.s.y() - request.s.y()));
      worst_iterations = std::max(worst_iterations, plan.timing.iterations);
    }
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_LE(worst_iterations, 5);
}

// doc/paper_notes.md's no-solution example through the full planning: +40 mm towards the support
// side.
GTEST_TEST(StepPlanningTest, StepOf40MmTowardsTheSupportSideHasNoSolution) {
  const StepPlanParams params;
  PendulumPhase current = MakeStartPhase(params, SupportLeg::kLeft);
  current.type = PhaseType::kWalk;
  current.x0.y() = -CalcAmplitudeY(params);
  StepPlanRequest request;
  request.s = {0.0, 0.04};  // left: towards the left support foot
  request.next_support = SupportLeg::kRight;
  const StepPlan plan = PlanStep(params, current, request);
  EXPECT_EQ(plan.status, StepPlanStatus::kTimingFailed);
  EXPECT_EQ(plan.timing.status, SupportChangeTimingStatus::kNoSolution);
  EXPECT_EQ(plan.current.t_e, current.t_e);  // nothing changed
  EXPECT_EQ(plan.current.r, current.r);
}

// Walking in place, the phase lasts single_support_duration: t_e = −t̄_b = T/2, and the CoM at
// rest over the x pivot stays there.
GTEST_TEST(StepPlanningTest, WalkingInPlaceTakesTheNominalDuration) {
  const StepPlanParams params;
  PendulumPhase current = MakeStartPhase(params, SupportLeg::kRight);
  current.type = PhaseType::kWalk;
  current.x0.y() = CalcAmplitudeY(params);
  current.t = -0.1;
  StepPlanRequest request;
  request.next_support = SupportLeg::kLeft;
  const StepPlan plan = PlanStep(params, current, request);
  ASSERT_EQ(plan.status, StepPlanStatus::kOk);
  // mirrored pendulums: the guess is exact, rounding only
  EXPECT_NEAR(plan.current.t_e, params.single_support_duration / 2.0, 1e-12);
  EXPECT_NEAR(plan.next.t_b, -params.single_support_duration / 2.0, 1e-12);
  EXPECT_NEAR(plan.current.r.x(), 0.0, 1e-15);
  EXPECT_NEAR(plan.current.xd0.x(), 0.0, 1e-15);
  EXPECT_FALSE(plan.sagittal.capped);
  EXPECT_NEAR(plan.s.norm(), 0.0, 1e-12);
}

// Walking in place, mirrored pendulums: a nominal 0.25 s phase (t_b = −0.125 s).
PendulumPhase InPlacePhase(const StepPlanParams& params) {
  PendulumPhase current = MakeStartPhase(params, SupportLeg::kRight);
  current.type = PhaseType::kWalk;
  current.x0.y() = CalcAmplitudeY(params);
  current.t_b = -params.single_support_duration / 2.0;
  current.t = -0.1;
  return current;
}

// The span floor (pendulum.min_phase_span) against the closed form of mirrored pendulums: with
// (x̄0)_y = −(x0)_y = −A, eq. (6) gives t̄_b = −t_e and eq. (4) the foot distance
// r̄_y + s̄_y − r_y = 2 A cosh(k_y t_e). A floor of 0.30 s on a phase that began at −0.125 s puts
// the support change at t_e = 0.175 s and the left foot out by 2 A cosh(0.175 k_y) − 2 r_y.
GTEST_TEST(StepPlanningTest, SpanFloorMovesTheLandingFootOutToTheClosedForm) {
  StepPlanParams params;
  params.min_phase_span = 0.30;
  const PendulumPhase current = InPlacePhase(params);
  StepPlanRequest request;
  request.next_support = SupportLeg::kLeft;
  const StepPlan plan = PlanStep(params, current, request);
  ASSERT_EQ(plan.status, StepPlanStatus::kOk);
  const double k = CalcPendulumConstant(params.gravity, params.height_y);
  const double a = CalcAmplitudeY(params);
  const double t_e = current.t_b + 0.30;
  EXPECT_NEAR(plan.current.t_e, t_e, 1e-9);
  EXPECT_NEAR(plan.current.t_e - plan.current.t_b, 0.30, 1e-9);
  EXPECT_NEAR(plan.next.t_b, -t_e, 1e-9);
  const double s_y = 2.0 * a * std::cosh(k * t_e) - 2.0 * params.pivot_y;
  EXPECT_GT(s_y, 0.005);  // outward (left), by millimetres at least
  EXPECT_NEAR(plan.s.y(), s_y, 1e-9);
  EXPECT_NEAR(plan.next.s.y(), s_y, 1e-9);
  // the CoM is continuous across the support change (eqs. (4), (5), Q̄ = Q − s̄)
  const ComState end = CalcComState(plan.current, plan.current.t_e);
  const ComState begin = CalcComState(plan.next, plan.next.t_b);
  EXPECT_NEAR(end.p_QC.y() - plan.s.y(), begin.p_QC.y(), 1e-9);
  EXPECT_NEAR(end.v_QC.y(), begin.v_QC.y(), 1e-9);
}

// Where the paper's timing is already longer than the floor, or the floor is off, or the next
// phase is a stop, the plan is the paper's to the bit.
GTEST_TEST(StepPlanningTest, SpanFloorThatDoesNotBindChangesNothing) {
  const StepPlanParams paper;
  const PendulumPhase current = InPlacePhase(paper);
  for (const PhaseType type : {PhaseType::kWalk, PhaseType::kStop}) {
    StepPlanRequest request;
    request.next_support = SupportLeg::kLeft;
    request.next_type = type;
    request.s = {0.03, 0.02};
    const StepPlan reference = PlanStep(paper, current, request);
    ASSERT_EQ(reference.status, StepPlanStatus::kOk);
    const double span = reference.current.t_e - reference.current.t_b;
    // below the span, and for a stop above it too
    for (const double floor : {0.0, span - 0.01, type == PhaseType::kStop ? span + 0.1 : 0.0}) {
      StepPlanParams params = paper;
      params.min_phase_span = floor;
      const StepPlan plan = PlanStep(params, current, request);
      ASSERT_EQ(plan.status, StepPlanStatus::kOk);
      EXPECT_EQ(plan.current.t_e, reference.current.t_e) << floor;
      EXPECT_EQ(plan.s.y(), reference.s.y()) << floor;
      EXPECT_EQ(plan.s.x(), reference.s.x()) << floor;
    }
  }
}

// A negative floor is rejected as a parameter error.
GTEST_TEST(StepPlanningTest, NegativeSpanFloorIsInvalid) {
  StepPlanParams params;
  params.min_phase_span = -0.1;
  EXPECT_NE(FindInvalidStepPlanParam(params), nullptr);
  params.min_phase_span = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(FindInvalidStepPlanParam(params), nullptr);
}

// From stand to a constant speed: the cap limits each phase's speed change, the speed ramps up,
// and once it is reached the walk uses the optimal pivot and the requested step (section 2.3).
GTEST_TEST(StepPlanningTest, ConstantSpeedConvergesToTheOptimalPivot) {
  const StepPlanParams params;
  const double step = 0.15 * params.single_support_duration;  // 15 cm/s
  PendulumPhase phase = MakeStartPhase(params, SupportLeg::kLeft);
  int capped_phases = 0;
  double previous_step = 0.0;
  for (int i = 0; i < 16; ++i) {
    StepPlanRequest request;
    request.s = {step, 0.0};
    request.next_support = Other(phase.support);
    const StepPlan plan = PlanStep(params, phase, request);
    ASSERT_EQ(plan.status, StepPlanStatus::kOk) << i;
    if (plan.sagittal.capped) {
      ++capped_phases;
      EXPECT_GT(plan.s.x(), previous_step);  // accelerating at the cap
      EXPECT_LT(plan.s.x(), step);
    }
    previous_step = plan.s.x();
    phase = plan.next;
  }
  EXPECT_GE(capped_phases, 2);
  EXPECT_LE(capped_phases, 8);
  // steady state: the last phase planned again from its begin
  StepPlanRequest request;
  request.s = {step, 0.0};
  request.next_support = Other(phase.support);
  const StepPlan plan = PlanStep(params, phase, request);
  ASSERT_EQ(plan.status, StepPlanStatus::kOk);
  EXPECT_FALSE(plan.sagittal.capped);
  EXPECT_NEAR(plan.current.r.x(), 0.0, 1e-6);  // converged to a µm
  EXPECT_NEAR(plan.s.x(), step, 1e-15);
}

// A walk from stand to stand: start, walking at 20 cm/s, braking at the cap, stop at rest.
GTEST_TEST(StepPlanningTest, WalkFromStandToStand) {
  const StepPlanParams params;
  const double step = 0.20 * params.single_support_duration;
  PendulumPhase phase = MakeStartPhase(params, SupportLeg::kRight);
  SweepStats stats;
  bool stopped = false;
  for (int i = 0; i < 40 && !stopped; ++i) {
    StepPlanRequest request;
    request.next_support = Other(phase.support);
    request.next_type = i < 10 ? PhaseType::kWalk : PhaseType::kStop;
    request.s = {i < 10 ? step : 0.0, 0.0};
    StepPlan plan = PlanStep(params, phase, request);
    if (request.next_type == PhaseType::kStop && plan.sagittal.capped) {
      request.next_type = PhaseType::kWalk;  // brake
      plan = PlanStep(params, phase, request);
    }
    ASSERT_EQ(plan.status, StepPlanStatus::kOk) << i;
    CheckSupportChange(params, phase, request, plan, &stats);
    stopped = plan.next.type == PhaseType::kStop;
    phase = plan.next;
  }
  ASSERT_TRUE(stopped);
  const ComState rest = CalcComState(phase, phase.t_e);
  EXPECT_LT(rest.v_QC.cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(rest.p_QC.x(), 0.0, 1e-12);
  EXPECT_NEAR(rest.p_QC.y(), 0.0, 1e-15);
  EXPECT_LT(stats.position, 1e-12);
  EXPECT_LT(stats.velocity, 1e-12);
}

// The start phase holds the CoM at rest where it stands, over the x pivot; the cap then decides
// how hard the first step pushes it, and a wider cap (the engine's balance cap) pushes harder.
GTEST_TEST(StepPlanningTest, StartPhaseBeginsAtRestWhereTheCoMStands) {
  StepPlanParams params;
  const Eigen::Vector2d p_rest(0.004, -0.003);
  const PendulumPhase start = MakeStartPhase(params, SupportLeg::kLeft, p_rest);
  EXPECT_EQ(start.type, PhaseType::kStart);
  EXPECT_EQ(start.t_b, 0.0);
  EXPECT_EQ(start.r.y(), params.pivot_y);
  const ComState at_rest = CalcComState(start, 0.0);
  EXPECT_LT((at_rest.p_QC - p_rest).norm(), 1e-17);  // r_y + (p_y − r_y): one rounding
  EXPECT_EQ(at_rest.v_QC, Eigen::Vector2d::Zero());
  StepPlanRequest request;
  request.s = {0.03, 0.0};
  request.next_support = SupportLeg::kRight;
  const StepPlan narrow = PlanStep(params, start, request);
  params.r_x_min = -0.015;
  params.r_x_max = 0.015;
  const StepPlan wide = PlanStep(params, start, request);
  ASSERT_EQ(narrow.status, StepPlanStatus::kOk);
  ASSERT_EQ(wide.status, StepPlanStatus::kOk);
  EXPECT_TRUE(narrow.sagittal.capped);
  EXPECT_EQ(narrow.current.r.x(), StepPlanParams{}.r_x_min);
  EXPECT_LT(wide.current.r.x(), narrow.current.r.x());
  EXPECT_GT(wide.s.x(), narrow.s.x());
  // the CoM starts where it stood, whatever the pivot
  EXPECT_LT((CalcComState(wide.current, 0.0).p_QC - p_rest).norm(), 1e-15);
}

// Planning from a stop phase continues its pendulum through the inflection point, like a start.
GTEST_TEST(StepPlanningTest, PlanningFromAStopPhaseContinuesTheWalk) {
  const StepPlanParams params;
  PendulumPhase phase = MakeStartPhase(params, SupportLeg::kLeft);
  StepPlanRequest request;
  request.next_support = SupportLeg::kRight;
  request.next_type = PhaseType::kStop;
  const StepPlan to_stop = PlanStep(params, phase, request);
  // start straight into stop has no solution (the feet are exactly the closest approaches apart)
  EXPECT_EQ(to_stop.timing.status, SupportChangeTimingStatus::kNoSolution);
  request.next_type = PhaseType::kWalk;
  const StepPlan walk = PlanStep(params, phase, request);
  ASSERT_EQ(walk.status, StepPlanStatus::kOk);
  request.next_support = SupportLeg::kLeft;
  request.next_type = PhaseType::kStop;
  const StepPlan stop = PlanStep(params, walk.next, request);
  ASSERT_EQ(stop.status, StepPlanStatus::kOk);
  PendulumPhase stopping = stop.next;
  stopping.t = -0.02;  // a new request arrives while stopping
  request.next_support = SupportLeg::kRight;
  request.next_type = PhaseType::kWalk;
  request.s = {0.01, 0.0};
  const StepPlan resumed = PlanStep(params, stopping, request);
  ASSERT_EQ(resumed.status, StepPlanStatus::kOk) << StatusName(resumed.status);
  EXPECT_EQ(resumed.current.type, PhaseType::kWalk);
  EXPECT_GT(resumed.current.t_e, 0.0);
  SweepStats stats;
  CheckSupportChange(params, stopping, request, resumed, &stats);
  EXPECT_LT(stats.position, 1e-12);
}

// A refit late in the phase can move the support change before the current time.
GTEST_TEST(StepPlanningTest, SupportChangeAlreadyPassedIsReported) {
  const StepPlanParams params;
  PendulumPhase phase = MakeStartPhase(params, SupportLeg::kLeft);
  phase.type = PhaseType::kWalk;
  phase.x0.y() = -CalcAmplitudeY(params);
  phase.t = 0.2;  // beyond the 0.125 s this step needs
  StepPlanRequest request;
  request.next_support = SupportLeg::kRight;
  const StepPlan plan = PlanStep(params, phase, request);
  EXPECT_EQ(plan.status, StepPlanStatus::kSupportChangePassed);
  EXPECT_NEAR(plan.timing.t_e, 0.125, 1e-9);
}

GTEST_TEST(StepPlanningTest, InvalidInputIsReported) {
  const StepPlanParams params;
  const PendulumPhase start = MakeStartPhase(params, SupportLeg::kLeft);
  StepPlanRequest request;
  request.next_support = SupportLeg::kRight;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // parameters
  for (int i = 0; i < 5; ++i) {
    StepPlanParams bad = params;
    if (i == 0) bad.gravity = 0.0;
    if (i == 1) bad.height_y = nan;
    if (i == 2) bad.single_support_duration = -1.0;
    if (i == 3) bad.r_x_min = 0.001;  // a cap must contain the optimal pivot
    if (i == 4) bad.pivot_y = 0.0;
    EXPECT_EQ(PlanStep(bad, start, request).status, StepPlanStatus::kInvalidParams) << i;
  }
  // phase
  PendulumPhase bad_phase = start;
  bad_phase.support = SupportLeg::kBoth;
  EXPECT_EQ(PlanStep(params, bad_phase, request).status, StepPlanStatus::kInvalidPhase);
  bad_phase = start;
  bad_phase.k.x() = 0.0;
  EXPECT_EQ(PlanStep(params, bad_phase, request).status, StepPlanStatus::kInvalidPhase);
  bad_phase = start;
  bad_phase.x0.x() = nan;
  EXPECT_EQ(PlanStep(params, bad_phase, request).status, StepPlanStatus::kInvalidPhase);
  // request
  StepPlanRequest bad = request;
  bad.next_support = SupportLeg::kLeft;  // the same leg again
  EXPECT_EQ(PlanStep(params, start, bad).status, StepPlanStatus::kInvalidRequest);
  bad = request;
  bad.next_type = PhaseType::kStart;
  EXPECT_EQ(PlanStep(params, start, bad).status, StepPlanStatus::kInvalidRequest);
  bad = request;
  bad.s.y() = nan;
  EXPECT_EQ(PlanStep(params, start, bad).status, StepPlanStatus::kInvalidRequest);
  EXPECT_EQ(PlanStep(params, start, 0.0, nan, request).status, StepPlanStatus::kInvalidRequest);
}

// The per-cycle functions never touch the heap: one planned walk with seeking, prediction and
// refits, with operator new counted.
GTEST_TEST(StepPlanningTest, NoHeapAllocation) {
  const StepPlanParams params;
  PendulumPhase phase = MakeStartPhase(params, SupportLeg::kLeft);
  StepPlanRequest request;
  request.s = {0.04, 0.0};
  request.next_support = SupportLeg::kRight;
  double checksum = 0.0;
  const long before = lipmwalk::testing::AllocationCount();
  StepPlan plan = PlanStep(params, phase, request);
  for (int cycle = 0; cycle < 1000; ++cycle) {
    const ComState target = PredictCom(plan.current, plan.next, 0.04);
    const ComState now = CalcComState(plan.current);
    const PendulumYRefit fit =
        RefitPendulumY(plan.current.k.y(), plan.current.r.y(), now.p_QC.y(), now.v_QC.y());
    checksum += target.p_QC.x() + fit.t;
    PendulumPhase current = plan.current;
    if (Seek(0.012, plan.next, &current)) {
      request.next_support = Other(current.support);
      plan = PlanStep(params, current, request);
    } else {
      plan.current = current;
    }
  }
  EXPECT_EQ(lipmwalk::testing::AllocationCount() - before, 0);
  EXPECT_EQ(plan.status, StepPlanStatus::kOk);
  EXPECT_TRUE(std::isfinite(checksum));
}

GTEST_TEST(StepPlanningTest, StatusesHaveNames) {
  EXPECT_STREQ(StatusName(StepPlanStatus::kOk), "ok");
  EXPECT_STREQ(StatusName(StepPlanStatus::kTimingFailed), "support change timing failed");
  EXPECT_STREQ(StatusName(SupportChangeTimingStatus::kNoSolution), "no solution");
  EXPECT_STREQ(StatusName(SagittalPivotStatus::kSingular), "singular");
}

}  // namespace
}  // namespace lipmwalk::pendulum
