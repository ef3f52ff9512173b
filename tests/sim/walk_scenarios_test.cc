// The walking engine's acceptance in the simulator (issue 5): the scenario files under scenarios/,
// noise on, the model alone (closed_loop: false), three seeds each: no fall, and the ground-truth
// speed within 15 % of the request over a steady window (from 3 s after the walk request to the
// end of the run, so that the per-step acceleration limits have passed).
//
// With closed_loop: false the engine does not use its measurements, so the noise seeds change the
// measured values only, not the motion: the three seeds must give the same ground truth, which the
// test checks too (the engine in the loop is deterministic). Beyond the scenario files: a diagonal
// request and requests at the planner's limits (the walk_forward.yaml scenario with its request
// replaced) walk without falling.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "sim/runner.h"
#include "sim/scenario.h"

namespace lipmwalk::sim {
namespace {

std::string SourceDir() {
  const char* v = std::getenv("LIPMWALK_SOURCE_DIR");
  return v != nullptr ? v : ".";
}

constexpr double kWalkStart = 1.0;        // every scenario stands for its first second [s]
constexpr double kSettle = 3.0;           // acceleration done by then [s]
constexpr double kSpeedTolerance = 0.15;  // the issue: within 15 % of the request
constexpr int kSeeds = 3;

// A scenario file as it is, or with its walk request (the second command, a speed request)
// replaced by `speed`.
RunResult RunSeed(const std::string& file, int seed, const Pose2* speed = nullptr) {
  Scenario s = LoadScenario(SourceDir() + "/scenarios/" + file);
  EXPECT_FALSE(s.closed_loop) << file;
  EXPECT_NE(s.noise_name, "none") << file;
  s.seed = static_cast<std::uint64_t>(seed);
  if (speed != nullptr) {
    EXPECT_EQ(s.commands.size(), 2u) << file;
    EXPECT_EQ(s.commands.back().request.mode, WalkRequest::Mode::kSpeed) << file;
    s.commands.back().request.speed = *speed;
  }
  RunOptions o;
  o.write_files = false;
  o.write_timing = false;
  o.window_from_s = kWalkStart + kSettle;
  return RunScenario(s, o);
}

// Checks one speed scenario over its seeds (with its request replaced if `replace`).
void ExpectSpeed(const std::string& file, const Pose2& request, bool replace = false) {
  Pose2 first;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const RunResult r = RunSeed(file, seed, replace ? &request : nullptr);
    ASSERT_FALSE(r.fell) << file << " seed " << seed << " fell at " << r.fall_time_s;
    const Pose2& v = r.window.gt_mean_velocity;
    const double req[3] = {request.x, request.y, request.theta};
    const double got[3] = {v.x, v.y, v.theta};
    const char* names[3] = {"x", "y", "theta"};
    for (int i = 0; i < 3; ++i) {
      if (req[i] == 0.0) continue;
      EXPECT_NEAR(got[i], req[i], kSpeedTolerance * std::abs(req[i]))
          << file << " seed " << seed << ": " << names[i] << " speed " << got[i] << " for "
          << req[i];
    }
    if (seed == 1) {
      first = v;
    } else {
      EXPECT_EQ(v.x, first.x) << "open loop: the seed must not change the motion";
      EXPECT_EQ(v.theta, first.theta);
    }
  }
}

GTEST_TEST(WalkScenariosTest, Forward) { ExpectSpeed("walk_forward.yaml", {0.20, 0.0, 0.0}); }
GTEST_TEST(WalkScenariosTest, Backward) { ExpectSpeed("walk_backward.yaml", {-0.12, 0.0, 0.0}); }
GTEST_TEST(WalkScenariosTest, SidewaysLeft) {
  ExpectSpeed("walk_sideways_left.yaml", {0.0, 0.08, 0.0});
}
GTEST_TEST(WalkScenariosTest, SidewaysRight) {
  ExpectSpeed("walk_sideways_right.yaml", {0.0, -0.08, 0.0});
}
GTEST_TEST(WalkScenariosTest, TurnInPlace) { ExpectSpeed("turn_in_place.yaml", {0.0, 0.0, 1.0}); }
GTEST_TEST(WalkScenariosTest, Mixed) { ExpectSpeed("walk_mixed.yaml", {0.15, 0.05, 0.5}); }

// A head request (walk_request.h UpperBodyRequest: its mass in the CoM placement) while walking:
// the head turned 0.6 rad and pitched down 0.45 rad (looking at a ball to the side) throughout
// walk_forward.yaml's walk; it walks as without it (no fall, the speed within 15 %), and the
// simulated head reaches the request.
GTEST_TEST(WalkScenariosTest, HeadRequestWhileWalking) {
  Scenario s = LoadScenario(SourceDir() + "/scenarios/walk_forward.yaml");
  for (ScenarioCommand& c : s.commands) {
    c.request.upper_body.head = true;
    c.request.upper_body.head_yaw_rad = 0.6;
    c.request.upper_body.head_pitch_rad = 0.45;
  }
  RunOptions o;
  o.write_files = false;
  o.write_timing = false;
  o.window_from_s = kWalkStart + kSettle;
  // the measured head over the window: mean and largest deviation from the request [rad]
  double yaw_sum = 0.0, pitch_sum = 0.0, worst = 0.0;
  int n = 0;
  o.on_cycle = [&](const CycleRecord& c) {
    if (c.t < kWalkStart + kSettle) return;
    const double yaw = c.frame->joint_position[Index(Joint::kHeadYaw)];
    const double pitch = c.frame->joint_position[Index(Joint::kHeadPitch)];
    yaw_sum += yaw;
    pitch_sum += pitch;
    worst = std::max({worst, std::abs(yaw - 0.6), std::abs(pitch - 0.45)});
    ++n;
  };
  const RunResult r = RunScenario(s, o);
  ASSERT_FALSE(r.fell) << "fell at " << r.fall_time_s;
  EXPECT_NEAR(r.window.gt_mean_velocity.x, 0.20, kSpeedTolerance * 0.20);
  ASSERT_GT(n, 0);
  // the yaw within an encoder step or two; the pitch sags under the head's own weight at the
  // head's stiffness 0.5 (measured: 0.469 rad mean for 0.45), within 0.03 rad
  EXPECT_NEAR(yaw_sum / n, 0.6, 0.01);
  EXPECT_NEAR(pitch_sum / n, 0.45, 0.03);
  EXPECT_GT(pitch_sum / n, 0.45);  // down, not up: the weight pulls it
  std::printf("head request 0.6 / 0.45 rad: measured mean %.4f / %.4f, worst deviation %.4f rad\n",
              yaw_sum / n, pitch_sum / n, worst);
}

// Forward and sideways inside the speed limits: it fell at 6.3 s before the forward steps were
// sized by the time between pivot passages (with lateral steps the phases are asymmetric).
GTEST_TEST(WalkScenariosTest, Diagonal) {
  ExpectSpeed("walk_forward.yaml", {0.20, 0.08, 0.0}, true);
}

// Any request within the planner's limits (the speed ellipsoid and the centripetal acceleration
// of a curve, planner.max_centripetal_accel) walks without falling: requests at those limits, in
// each direction and in combinations, one seed each (the motion does not depend on it).
GTEST_TEST(WalkScenariosTest, RequestsAtTheLimitsDoNotFall) {
  const Pose2 requests[] = {{0.30, 0.0, 0.0},   {-0.22, 0.0, 0.0},     {0.0, 0.12, 0.0},
                            {0.0, -0.12, 0.0},  {0.0, 0.0, 1.6},       {0.0, 0.0, -1.6},
                            {0.21, 0.085, 0.0}, {-0.155, -0.085, 0.0}, {0.30, 0.0, 1.6},
                            {0.25, 0.1, -1.0},  {-0.2, 0.05, 1.0},     {0.0, 0.1, 1.2}};
  for (const Pose2& v : requests) {
    const RunResult r = RunSeed("walk_forward.yaml", 1, &v);
    EXPECT_FALSE(r.fell) << "(" << v.x << ", " << v.y << ", " << v.theta << ") fell at "
                         << r.fall_time_s;
  }
}

GTEST_TEST(WalkScenariosTest, StandWalkStandFiveTimes) {
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const RunResult r = RunSeed("stand_walk_stand.yaml", seed);
    EXPECT_FALSE(r.fell) << "seed " << seed << " fell at " << r.fall_time_s;
  }
}

// The target is 1.5 m ahead and 0.5 m left of the start, heading unchanged: the true end pose is
// within 10 cm and 0.1 rad of it.
GTEST_TEST(WalkScenariosTest, WalkToTarget) {
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const RunResult r = RunSeed("walk_to_target.yaml", seed);
    ASSERT_FALSE(r.fell) << "seed " << seed << " fell at " << r.fall_time_s;
    EXPECT_LT(std::hypot(r.gt_final_pose.x - 1.5, r.gt_final_pose.y - 0.5), 0.10)
        << "seed " << seed << ": ended at " << r.gt_final_pose.x << ", " << r.gt_final_pose.y;
    EXPECT_LT(std::abs(r.gt_final_pose.theta), 0.10) << "seed " << seed;
  }
}

}  // namespace
}  // namespace lipmwalk::sim
