// The walk governor's maths (src/core/engine/walk_governor.h): the instability ramp of the tilt,
// the scale's immediate drop, its hold and its linear recovery, and the request it scales.
#include "core/engine/walk_governor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace lipmwalk::engine {
namespace {

PlannerParams On() {
  PlannerParams p;
  p.governor_tilt_start = 0.10;
  p.governor_tilt_full = 0.20;
  p.governor_min_scale = 0.2;
  p.governor_hold = 0.5;
  p.governor_recovery = 2.0;
  return p;
}

StabilityInput Tilt(double roll, double pitch, double pitch_held = 0.0) {
  StabilityInput in;
  in.roll = roll;
  in.pitch = pitch;
  in.pitch_held = pitch_held;
  return in;
}

TEST(WalkGovernorTest, InstabilityIsTheTiltRampFromThePostureTheGaitHolds) {
  const PlannerParams p = On();
  EXPECT_DOUBLE_EQ(GovernorInstability(p, Tilt(0.0, 0.0)), 0.0);
  EXPECT_DOUBLE_EQ(GovernorInstability(p, Tilt(0.09, 0.0)), 0.0);
  EXPECT_NEAR(GovernorInstability(p, Tilt(0.15, 0.0)), 0.5, 1e-12);
  // hypot(0.09, 0.12) = 0.15: roll and pitch together
  EXPECT_NEAR(GovernorInstability(p, Tilt(0.09, -0.12)), 0.5, 1e-12);
  // the pitch is measured from the held torso pitch: 0.25 held, 0.25 measured is upright
  EXPECT_DOUBLE_EQ(GovernorInstability(p, Tilt(0.0, 0.25, 0.25)), 0.0);
  EXPECT_NEAR(GovernorInstability(p, Tilt(0.0, 0.43, 0.25)), 0.8, 1e-12);
  EXPECT_DOUBLE_EQ(GovernorInstability(p, Tilt(0.5, 0.0)), 1.0);  // saturates
}

TEST(WalkGovernorTest, NoTiltNoInstability) {
  const PlannerParams p = On();
  StabilityInput in = Tilt(0.5, 0.0);
  in.imu_valid = false;
  EXPECT_DOUBLE_EQ(GovernorInstability(p, in), 0.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_DOUBLE_EQ(GovernorInstability(p, Tilt(nan, 0.0)), 0.0);
  EXPECT_DOUBLE_EQ(GovernorInstability(p, Tilt(0.0, nan)), 0.0);
  // the CoM error alone does not count (a constant offset on imperfect robots)
  StabilityInput com = Tilt(0.0, 0.0);
  com.com_error = Eigen::Vector2d(0.05, 0.0);
  EXPECT_DOUBLE_EQ(GovernorInstability(p, com), 0.0);
}

TEST(WalkGovernorTest, ScaleDropsAtOnceHoldsThenRecoversLinearly) {
  const PlannerParams p = On();
  const double dt = 0.012;
  WalkGovernorState s;
  UpdateWalkGovernor(p, Tilt(0.15, 0.0), dt, &s);  // u = 0.5: 1 - 0.5 * 0.8
  EXPECT_NEAR(s.scale, 0.6, 1e-12);
  UpdateWalkGovernor(p, Tilt(0.12, 0.0), dt, &s);  // u = 0.2 would be 0.84: the lower one stays
  EXPECT_NEAR(s.scale, 0.6, 1e-12);
  UpdateWalkGovernor(p, Tilt(0.30, 0.0), dt, &s);  // saturated: min_scale
  EXPECT_NEAR(s.scale, 0.2, 1e-12);
  // upright again: held for governor_hold (0.5 s = 41.67 cycles)
  const double low = s.scale;
  int cycles = 0;
  while (s.scale == low && cycles < 1000) {
    UpdateWalkGovernor(p, Tilt(0.0, 0.0), dt, &s);
    ++cycles;
  }
  EXPECT_EQ(cycles, static_cast<int>(std::floor(0.5 / dt)) + 1);
  // then (1 - 0.2) / 2 s = 0.4 per second: back to 1 after 2 s more
  double t = 0.0;
  while (s.scale < 1.0 && t < 10.0) {
    UpdateWalkGovernor(p, Tilt(0.0, 0.0), dt, &s);
    t += dt;
  }
  EXPECT_NEAR(t, 2.0, dt + 1e-9);
  EXPECT_DOUBLE_EQ(s.scale, 1.0);
}

TEST(WalkGovernorTest, ATiltDuringTheRecoveryRestartsTheHold) {
  const PlannerParams p = On();
  const double dt = 0.012;
  WalkGovernorState s;
  UpdateWalkGovernor(p, Tilt(0.30, 0.0), dt, &s);
  for (int i = 0; i < 100; ++i) UpdateWalkGovernor(p, Tilt(0.0, 0.0), dt, &s);
  const double recovering = s.scale;
  EXPECT_GT(recovering, 0.2);
  EXPECT_LT(recovering, 1.0);
  UpdateWalkGovernor(p, Tilt(0.105, 0.0), dt, &s);  // u = 0.05: 0.96, above the scale: no drop
  EXPECT_DOUBLE_EQ(s.scale, recovering);
  EXPECT_DOUBLE_EQ(s.held_s, 0.0);
  UpdateWalkGovernor(p, Tilt(0.0, 0.0), dt, &s);  // held again
  EXPECT_DOUBLE_EQ(s.scale, recovering);
}

TEST(WalkGovernorTest, MinScaleOneIsOff) {
  PlannerParams p = On();
  p.governor_min_scale = 1.0;
  WalkGovernorState s;
  UpdateWalkGovernor(p, Tilt(0.5, 0.0), 0.012, &s);
  EXPECT_DOUBLE_EQ(s.scale, 1.0);
  planner::RequestState r;
  r.mode = WalkRequest::Mode::kSpeed;
  r.speed = {0.2, 0.1, 1.0};
  const planner::RequestState g = GovernRequest(s, r);
  EXPECT_DOUBLE_EQ(g.speed.x, 0.2);
  EXPECT_DOUBLE_EQ(g.speed.y, 0.1);
  EXPECT_DOUBLE_EQ(g.speed.theta, 1.0);
}

// governor_push_scale: while the push gate holds, the scale is at most it (the tilt's ramp
// still applies below it); then the same hold and a recovery from the lowest scale of the two
// sources in governor_recovery. Alone (min_scale 1) the tilt does nothing and the push does.
TEST(WalkGovernorTest, APushHoldsTheScaleAtThePushScaleThenRecovers) {
  PlannerParams p = On();
  p.governor_push_scale = 0.5;
  const double dt = 0.012;
  WalkGovernorState s;
  UpdateWalkGovernor(p, Tilt(0.0, 0.0), dt, &s, true);
  EXPECT_DOUBLE_EQ(s.scale, 0.5);
  UpdateWalkGovernor(p, Tilt(0.30, 0.0), dt, &s, true);  // the tilt's min_scale is lower
  EXPECT_NEAR(s.scale, 0.2, 1e-12);
  p.governor_min_scale = 1.0;  // the push alone
  s = WalkGovernorState{};
  UpdateWalkGovernor(p, Tilt(0.30, 0.0), dt, &s, false);
  EXPECT_DOUBLE_EQ(s.scale, 1.0);
  for (int i = 0; i < 10; ++i) UpdateWalkGovernor(p, Tilt(0.0, 0.0), dt, &s, true);
  EXPECT_DOUBLE_EQ(s.scale, 0.5);
  EXPECT_DOUBLE_EQ(s.held_s, 0.0);
  // the gate released: held 0.5 s, then (1 - 0.5) / 2 s = 0.25 per second, back after 2 s more
  double t = 0.0;
  while (s.scale < 1.0 && t < 10.0) {
    UpdateWalkGovernor(p, Tilt(0.0, 0.0), dt, &s, false);
    t += dt;
  }
  EXPECT_NEAR(t, 2.5, 2 * dt + 1e-9);
  p.governor_push_scale = 1.0;  // both off: no change for a push either
  s = WalkGovernorState{};
  UpdateWalkGovernor(p, Tilt(0.30, 0.0), dt, &s, true);
  EXPECT_DOUBLE_EQ(s.scale, 1.0);
}

TEST(WalkGovernorTest, ScalesSpeedAndTargetRatioOnly) {
  WalkGovernorState s;
  s.scale = 0.25;
  planner::RequestState r;
  r.mode = WalkRequest::Mode::kSpeed;
  r.speed = {0.2, -0.08, 1.2};
  planner::RequestState g = GovernRequest(s, r);
  EXPECT_DOUBLE_EQ(g.speed.x, 0.05);
  EXPECT_DOUBLE_EQ(g.speed.y, -0.02);
  EXPECT_DOUBLE_EQ(g.speed.theta, 0.3);
  r.mode = WalkRequest::Mode::kTarget;
  r.target_speed_ratio = 0.8;
  g = GovernRequest(s, r);
  EXPECT_DOUBLE_EQ(g.target_speed_ratio, 0.2);
  EXPECT_DOUBLE_EQ(g.X_WG.x, r.X_WG.x);
  s.scale = 0.0;
  EXPECT_DOUBLE_EQ(GovernRequest(s, r).target_speed_ratio, 0.05);  // LatchRequest's floor
  r.mode = WalkRequest::Mode::kSteps;
  r.num_steps = 1;
  r.steps[0] = {0.05, 0.02, 0.1};
  g = GovernRequest(s, r);
  EXPECT_DOUBLE_EQ(g.steps[0].x, 0.05);
  EXPECT_EQ(g.num_steps, 1);
}

}  // namespace
}  // namespace lipmwalk::engine
