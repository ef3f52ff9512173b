#include "core/planner/target_walk.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/planner/step_planner.h"

namespace lipmwalk::planner {
namespace {

constexpr double kT = 0.25;  // single support duration [s]

// The step the planner plans from rest, the goal X_QG ahead of the planning frame (identity).
StepPlan PlanTowards(const Pose2& X_QG, SupportLeg next_support) {
  PlannerParams params;
  RequestState request;
  request.mode = WalkRequest::Mode::kTarget;
  request.X_WG = X_QG;
  StepInput in;
  in.next_support = next_support;
  in.duration = in.duration_x = kT;
  PlannerState state;
  return PlanStep(params, request, in, &state);
}

// The last turning step takes the whole remaining rotation (0.08 rad, beyond the 0.05 rad
// tolerance): before issue 13 it took half of it (0.04 rad), so the walk stopped at the edge of
// the tolerance instead of on the target.
GTEST_TEST(TargetWalkTest, TheLastTurningStepTakesTheWholeRemainder) {
  const StepPlan plan = PlanTowards({0.0, 0.0, 0.08}, SupportLeg::kLeft);
  EXPECT_FALSE(plan.stop);
  EXPECT_NEAR(plan.step.theta, 0.08, 1e-12);
  const StepPlan right = PlanTowards({0.0, 0.0, -0.08}, SupportLeg::kRight);
  EXPECT_NEAR(right.step.theta, -0.08, 1e-12);
}

GTEST_TEST(TargetWalkTest, TheLastSidewaysStepTakesTheWholeRemainder) {
  const StepPlan plan = PlanTowards({0.0, 0.02, 0.0}, SupportLeg::kLeft);
  EXPECT_NEAR(plan.step.y, 0.02, 1e-12);
}

// Far from the target the approach is what it was: half the speed that stops in time for the
// outer foot's motions, the speed that stops in time forward; within one acceleration step
// (max_accel x 2 T) the remainder over 2 T.
GTEST_TEST(TargetWalkTest, ApproachSpeeds) {
  PlannerParams p;
  const Pose2 far{1.0, 0.5, 2.0};
  const Pose2 v = TargetApproachSpeed(p, far, kT);
  EXPECT_NEAR(v.x, ApproachSpeed(1.0, p.max_accel_forward, kT), 1e-12);
  EXPECT_NEAR(v.y, ApproachSpeed(0.5, p.max_accel_sideways, 2 * kT) / 2, 1e-12);
  EXPECT_NEAR(v.theta, ApproachSpeed(2.0, p.max_accel_turn, 2 * kT) / 2, 1e-12);
  const double edge = p.max_accel_turn * 2 * kT;
  EXPECT_NEAR(TargetApproachSpeed(p, {0, 0, -edge}, kT).theta, -edge / (2 * kT), 1e-12);
  // the stopping speed: a (sqrt(1/4 + 2 d / (a T)) - 1/2), e.g. d = 1, a = 0.05, T = 0.25
  EXPECT_NEAR(ApproachSpeed(1.0, 0.05, 0.25), 0.05 * (std::sqrt(0.25 + 160.0) - 0.5), 1e-12);
  EXPECT_NEAR(ApproachSpeed(0.001, 0.05, 0.25), 0.001 / 0.25, 1e-12);  // no overshoot
  EXPECT_EQ(ApproachSpeed(0.0, 0.05, 0.25), 0.0);
}

}  // namespace
}  // namespace lipmwalk::planner
