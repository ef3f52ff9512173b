// planner::ClipToSpeedRegion (issue 11, doc/soak.md): the superellipsoid of exponent p leaves
// p = 2 and every request inside the region unchanged, keeps the axes' limits, scales a combined
// request onto the region's surface along its own direction, and clips combinations the more the
// smaller p is (p = 1: the shares of the limits add up to 1).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/planner/step_planner.h"

namespace lipmwalk::planner {
namespace {

PlannerParams Params(double p) {
  PlannerParams params;  // forward 0.30, backward 0.22, sideways 0.12 m/s, 1.6 rad/s
  params.speed_region_exponent = p;
  return params;
}

// The region's norm sum(|share|^p)^(1/p) of a speed.
double Norm(const PlannerParams& q, const Pose2& v) {
  const double p = q.speed_region_exponent;
  const double vx_max = v.x >= 0.0 ? q.max_speed_forward : q.max_speed_backward;
  return std::pow(std::pow(std::abs(v.x) / vx_max, p) +
                      std::pow(std::abs(v.y) / q.max_speed_sideways, p) +
                      std::pow(std::abs(v.theta) / q.max_turn_rate, p),
                  1.0 / p);
}

TEST(SpeedRegionTest, TheEllipsoidIsUnchanged) {
  const Pose2 v{-0.15, -0.02, 0.83};
  const Pose2 c = ClipToSpeedRegion(Params(2.0), v);
  EXPECT_EQ(c.x, v.x);
  EXPECT_EQ(c.y, v.y);
  EXPECT_EQ(c.theta, v.theta);
}

TEST(SpeedRegionTest, AxesKeepTheirLimits) {
  for (double p : {1.0, 1.5}) {
    const PlannerParams q = Params(p);
    EXPECT_DOUBLE_EQ(ClipToSpeedRegion(q, {0.30, 0.0, 0.0}).x, 0.30);
    EXPECT_DOUBLE_EQ(ClipToSpeedRegion(q, {-0.22, 0.0, 0.0}).x, -0.22);
    EXPECT_DOUBLE_EQ(ClipToSpeedRegion(q, {0.0, -0.12, 0.0}).y, -0.12);
    EXPECT_DOUBLE_EQ(ClipToSpeedRegion(q, {0.0, 0.0, 1.6}).theta, 1.6);
  }
}

TEST(SpeedRegionTest, CombinationsAreScaledOntoTheSurfaceAlongTheirDirection) {
  // the falling request: backward and turning, inside the ellipsoid (norm 0.86)
  const Pose2 v{-0.15, -0.02, 0.83};
  const PlannerParams q = Params(1.0);
  const Pose2 c = ClipToSpeedRegion(q, v);
  // shares 0.682 + 0.167 + 0.519 = 1.367: scaled by 1 / 1.367
  const double sum = 0.15 / 0.22 + 0.02 / 0.12 + 0.83 / 1.6;
  EXPECT_NEAR(c.x, v.x / sum, 1e-12);
  EXPECT_NEAR(c.y, v.y / sum, 1e-12);
  EXPECT_NEAR(c.theta, v.theta / sum, 1e-12);
  EXPECT_NEAR(Norm(q, c), 1.0, 1e-12);
  // a smaller exponent clips more: p = 1.5 lies between
  const Pose2 mid = ClipToSpeedRegion(Params(1.5), v);
  EXPECT_NEAR(Norm(Params(1.5), mid), 1.0, 1e-12);
  EXPECT_LT(std::abs(c.theta), std::abs(mid.theta));
  EXPECT_LT(std::abs(mid.theta), std::abs(v.theta));
}

TEST(SpeedRegionTest, InsideTheRegionNothingChanges) {
  const PlannerParams q = Params(1.0);
  const Pose2 v{0.10, 0.03, 0.4};  // shares 0.333 + 0.25 + 0.25 < 1
  const Pose2 c = ClipToSpeedRegion(q, v);
  EXPECT_EQ(c.x, v.x);
  EXPECT_EQ(c.y, v.y);
  EXPECT_EQ(c.theta, v.theta);
}

TEST(SpeedRegionTest, AZeroLimitDoesNotCountAndNonFiniteIsNotAmplified) {
  PlannerParams q = Params(1.0);
  q.max_speed_sideways = 0.0;
  const Pose2 c = ClipToSpeedRegion(q, {0.15, 0.0, 0.8});  // 0.5 + 0.5: on the surface
  EXPECT_DOUBLE_EQ(c.x, 0.15);
  EXPECT_DOUBLE_EQ(c.theta, 0.8);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Pose2 n = ClipToSpeedRegion(Params(1.0), {nan, 0.0, 0.0});
  EXPECT_TRUE(std::isnan(n.x));  // passed through as it came, never scaled up
  EXPECT_EQ(n.theta, 0.0);
}

TEST(SpeedRegionTest, PlanStepWalksTheClippedSpeed) {
  // a steady walk: from the previous speed equal to the clipped request, the planned speed stays
  PlannerParams q = Params(1.0);
  q.max_accel_forward = q.max_accel_sideways = 10.0;
  q.max_accel_turn = 100.0;
  q.max_centripetal_accel = 2.0;  // the region alone
  RequestState request;
  request.mode = WalkRequest::Mode::kSpeed;
  request.speed = {0.20, 0.0, 1.0};  // shares 0.667 + 0.625 = 1.292
  StepInput in;
  in.duration = in.duration_x = 0.25;
  PlannerState state;
  PlanStep(q, request, in, &state);
  const double sum = 0.20 / 0.30 + 1.0 / 1.6;
  EXPECT_NEAR(state.speed.x, 0.20 / sum, 1e-9);
  EXPECT_NEAR(state.speed.theta, 1.0 / sum, 1e-9);
  // the same request with the ellipsoid: unclipped (norm 0.91 < 1)
  PlannerParams e = q;
  e.speed_region_exponent = 2.0;
  PlannerState s2;
  PlanStep(e, request, in, &s2);
  EXPECT_NEAR(s2.speed.x, 0.20, 1e-9);
}

TEST(SpeedRegionTest, StepListStepsAreClippedIntoTheStepRegion) {
  // step limits: forward 0.08, backward 0.06, sideways 0.11 m, turn 0.9 rad
  const Pose2 s{-0.03, -0.08, -0.5};  // shares 0.5 + 0.727 + 0.556 = 1.783 at p = 1
  const Pose2 c = ClipStepToRegion(Params(1.0), s);
  const double sum = 0.03 / 0.06 + 0.08 / 0.11 + 0.5 / 0.9;
  EXPECT_NEAR(c.x, s.x / sum, 1e-12);
  EXPECT_NEAR(c.y, s.y / sum, 1e-12);
  EXPECT_NEAR(c.theta, s.theta / sum, 1e-12);
  const Pose2 e = ClipStepToRegion(Params(2.0), s);  // the per-axis clamp alone, as before
  EXPECT_EQ(e.x, s.x);
  EXPECT_EQ(e.y, s.y);
  EXPECT_EQ(e.theta, s.theta);
  EXPECT_DOUBLE_EQ(ClipStepToRegion(Params(1.0), {0.08, 0.0, 0.0}).x, 0.08);  // an axis: as is
  // PlanStep takes a list's step through it: a rightward, clockwise step is taken by the right
  // foot, the next support leg (OuterFootMoves)
  RequestState request;
  request.mode = WalkRequest::Mode::kSteps;
  request.num_steps = 1;
  request.steps[0] = s;
  StepInput in;
  in.next_support = SupportLeg::kRight;
  PlannerState state;
  const StepPlan plan = PlanStep(Params(1.0), request, in, &state);
  ASSERT_TRUE(plan.step_consumed);
  EXPECT_NEAR(plan.step.x, s.x / sum, 1e-12);
  EXPECT_NEAR(plan.step.y, s.y / sum, 1e-12);
  EXPECT_NEAR(plan.step.theta, s.theta / sum, 1e-12);
}

// After a step list the planner accelerates from the list's last step taken as a speed; a list's
// step may be larger than any speed request (sideways 0.085 m is 0.17 m/s over the two phases of
// 0.25 s, the limit 0.12): the stored speed is clipped into the speed region, so that a speed
// request after the list starts inside it (soak seed 4, game time 517.1 s, doc/soak.md). On
// 9480e30 the stored speed was (0.096, -0.17, -0.125).
TEST(SpeedRegionTest, TheSpeedAfterAStepListIsInsideTheSpeedRegion) {
  const PlannerParams q = Params(2.0);  // the ellipsoid, the default limits
  RequestState request;
  request.mode = WalkRequest::Mode::kSteps;
  request.num_steps = 1;
  request.steps[0] = {0.024, -0.085, -0.0627};  // the soak's list's last step
  StepInput in;
  in.next_support = SupportLeg::kRight;
  in.duration = in.duration_x = 0.25;
  PlannerState state;
  const StepPlan plan = PlanStep(q, request, in, &state);
  ASSERT_TRUE(plan.step_consumed);
  EXPECT_DOUBLE_EQ(plan.step.y, -0.085);  // the list's step itself: as given (the step limits)
  // the speed (0.096, -0.17, -0.125): ellipsoid norm sqrt(0.32^2 + 1.417^2 + 0.078^2) = 1.455
  const double n = std::hypot(std::hypot(0.096 / 0.30, 0.17 / 0.12), 0.1254 / 1.6);
  EXPECT_NEAR(state.speed.y, -0.17 / n, 1e-9);
  EXPECT_NEAR(state.speed.x, 0.096 / n, 1e-9);
  EXPECT_LE(
      std::hypot(std::hypot(state.speed.x / 0.30, state.speed.y / 0.12), state.speed.theta / 1.6),
      1.0 + 1e-12);
  // a speed request then starts from there: the next sideways speed is within the limit
  request.mode = WalkRequest::Mode::kSpeed;
  request.speed = {0.024, 0.053, -0.13};
  in.next_support = SupportLeg::kLeft;
  PlanStep(q, request, in, &state);
  EXPECT_LE(std::abs(state.speed.y), 0.12);
}

// planner.step_list_speed_limit: a list's step taken as a speed is clipped into the speed region
// (the sideways and turning steps over two phases, the forward step over duration_x).
TEST(SpeedRegionTest, StepListSpeedLimitClipsAListStepAsASpeed) {
  PlannerParams q = Params(1.5);
  q.max_speed_forward = 0.22;
  q.max_speed_backward = 0.08;
  q.max_turn_rate = 1.0;
  // the soak's (-0.011, 0.070, 0.559) at T = 0.25: speed (-0.044, 0.14, 1.118)
  const Pose2 s{-0.011, 0.070, 0.559};
  const Pose2 c = ClipStepToSpeedRegion(q, s, 0.25, 0.25);
  const Pose2 v{s.x / 0.25, s.y / 0.5, s.theta / 0.5};
  // first the ellipsoid (norm of v), then the p = 1.5 region
  const double n2 =
      std::sqrt(std::pow(v.x / 0.08, 2) + std::pow(v.y / 0.12, 2) + std::pow(v.theta / 1.0, 2));
  const Pose2 e{v.x / n2, v.y / n2, v.theta / n2};
  const double n15 =
      std::pow(std::pow(std::abs(e.x) / 0.08, 1.5) + std::pow(std::abs(e.y) / 0.12, 1.5) +
                   std::pow(std::abs(e.theta) / 1.0, 1.5),
               1.0 / 1.5);
  EXPECT_NEAR(c.x, e.x / n15 * 0.25, 1e-9);
  EXPECT_NEAR(c.y, e.y / n15 * 0.5, 1e-9);
  EXPECT_NEAR(c.theta, e.theta / n15 * 0.5, 1e-9);
  EXPECT_NEAR(c.theta / s.theta, c.y / s.y, 1e-12);  // along the step's own direction
  // inside the region: unchanged
  const Pose2 small{0.01, 0.01, 0.05};
  const Pose2 u = ClipStepToSpeedRegion(q, small, 0.25, 0.25);
  EXPECT_DOUBLE_EQ(u.x, small.x);
  EXPECT_DOUBLE_EQ(u.y, small.y);
  EXPECT_DOUBLE_EQ(u.theta, small.theta);
  // PlanStep applies it with the key on only
  RequestState request;
  request.mode = WalkRequest::Mode::kSteps;
  request.num_steps = 1;
  request.steps[0] = s;
  StepInput in;
  in.next_support = SupportLeg::kLeft;  // leftward, counter-clockwise: the left foot
  in.duration = in.duration_x = 0.25;
  PlannerState state;
  const StepPlan off = PlanStep(q, request, in, &state);
  const Pose2 region = ClipStepToRegion(q, s);  // the step limits' region alone, as before
  EXPECT_DOUBLE_EQ(off.step.theta, region.theta);
  q.step_list_speed_limit = true;
  const StepPlan on = PlanStep(q, request, in, &state);
  const Pose2 both = ClipStepToSpeedRegion(q, region, 0.25, 0.25);
  EXPECT_DOUBLE_EQ(on.step.theta, both.theta);
  EXPECT_LT(std::abs(on.step.theta), 0.5 + 1e-9);  // at most the turn limit 1.0 rad/s x 0.5 s
}

// The speed-step convention: the forward step over duration_x, the sideways and turning steps the
// outer foot's over two phases; SpeedOfStep inverts StepOfSpeed.
TEST(SpeedRegionTest, StepOfSpeedAndItsInverse) {
  const Pose2 v{0.2, -0.1, 0.5};
  const Pose2 s = StepOfSpeed(v, 0.3, 0.25);
  EXPECT_DOUBLE_EQ(s.x, 0.06);
  EXPECT_DOUBLE_EQ(s.y, -0.05);
  EXPECT_DOUBLE_EQ(s.theta, 0.25);
  const Pose2 back = SpeedOfStep(s, 0.3, 0.25);
  EXPECT_DOUBLE_EQ(back.x, v.x);
  EXPECT_DOUBLE_EQ(back.y, v.y);
  EXPECT_DOUBLE_EQ(back.theta, v.theta);
}

}  // namespace
}  // namespace lipmwalk::planner
