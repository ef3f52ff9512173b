// The slow loop's effect in the simulator (issue 12; core/observer/slow_loop.h, doc/engine.md
// "The slow loop"): the closed loop with the shipped defaults, noise on, the nominal simulated Nao
// or one with a 2 degree encoder offset on one hip roll (robot_variation: the engine is not told).
//
// Figures of main 781481a (before the slow loop) in the comments, measured with lipmwalk-sim on the
// same scenarios (doc/balance.md, "The slow loop").
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sim/runner.h"
#include "sim/scenario.h"

namespace lipmwalk::sim {
namespace {

// Stand 1 s, then walk `v` (m/s, m/s, rad/s) for `walk_s`; closed loop, default noise.
RunResult Walk(const Pose2& v, double walk_s, int seed, const std::string& variation,
               double window_from_s) {
  const std::string text =
      "duration_s: " + std::to_string(1.0 + walk_s) + "\nseed: " + std::to_string(seed) +
      "\nnoise: default\nclosed_loop: true\n" + variation +
      "commands:\n  - {t: 0.0, mode: stand}\n  - {t: 1.0, mode: speed, vx: " + std::to_string(v.x) +
      ", vy: " + std::to_string(v.y) + ", vtheta: " + std::to_string(v.theta) + "}\n";
  const Scenario s = ParseScenario(text, "slow_loop_sim_test.yaml");
  RunOptions o;
  o.write_files = false;
  o.write_timing = false;
  o.window_from_s = window_from_s;
  return RunScenario(s, o);
}

// Issue 12's calibration target: 0.30 m/s for 20 s with a 2 degree (0.0349 rad) encoder offset on
// one hip roll. main: LHipRoll −2° fell in 3 of 3 seeds (seed 1 at 5.5 s), RHipRoll +2° in 3 of 3
// (the open loop walks both); now none falls (seeds 1-3).
GTEST_TEST(SlowLoopSimTest, WalksThirtyCentimetresPerSecondWithAHipRollOffset) {
  const char* cases[] = {"robot_variation:\n  joint_offset_rad: {LHipRoll: -0.0349}\n",
                         "robot_variation:\n  joint_offset_rad: {RHipRoll: 0.0349}\n"};
  for (const char* variation : cases) {
    for (int seed = 1; seed <= 3; ++seed) {
      const RunResult r = Walk({0.30, 0.0, 0.0}, 20.0, seed, variation, 4.0);
      EXPECT_FALSE(r.fell) << variation << "seed " << seed << " fell at " << r.fall_time_s;
    }
  }
}

// Issue 12's speed tracking: the true speed over the last 10 s of a 12 s walk within 5 % of the
// request. main (seed 1): forward 0.10 / 0.20 / 0.30 m/s walked 1.19 / 1.14 / 1.24 times the
// request, sideways 0.10 m/s 1.11; turning 1.0 rad/s 1.01 (within it already). Now 1.01 / 1.00 /
// 1.01, 0.98 and 1.03 (seed 1).
GTEST_TEST(SlowLoopSimTest, TracksTheRequestedSpeedWithinFivePercent) {
  const Pose2 requests[] = {
      {0.10, 0.0, 0.0}, {0.20, 0.0, 0.0}, {0.30, 0.0, 0.0}, {0.0, 0.10, 0.0}, {0.0, 0.0, 1.0}};
  for (const Pose2& q : requests) {
    const RunResult r = Walk(q, 12.0, 1, "", 3.0);
    ASSERT_FALSE(r.fell) << q.x << " " << q.y << " " << q.theta;
    const Pose2& v = r.window.gt_mean_velocity;
    const double want = q.x != 0.0 ? q.x : (q.y != 0.0 ? q.y : q.theta);
    const double got = q.x != 0.0 ? v.x : (q.y != 0.0 ? v.y : v.theta);
    EXPECT_NEAR(got / want, 1.0, 0.05)
        << "request (" << q.x << ", " << q.y << ", " << q.theta << "): measured " << got;
  }
}

// Issue 12's CoM y-error target on the robots that rock instead of swinging (the lateral rhythm,
// slow_loop.h): walking on the spot, the mean |expected - measured CoM y| over the last 10 s of
// 12 s. Main 9480e30 (seed 1, lipmwalk-sim; the same as this engine with
// observer.rhythm_time_constant 0): worn 4.39 mm, weak_knees 4.70 mm (the measured CoM y follows
// the expected swing by a regression slope of 0.1-0.4); now 2.62 and 2.18 mm.
GTEST_TEST(SlowLoopSimTest, TheLateralRhythmBringsTheCoMYErrorOfRockingRobotsBelowThreeMm) {
  for (const char* profile : {"worn", "weak_knees"}) {
    const std::string variation = std::string("robot_variation: {profile: ") + profile + "}\n";
    const RunResult r = Walk({0.0, 0.0, 0.0}, 12.0, 1, variation, 3.0);
    ASSERT_FALSE(r.fell) << profile;
    EXPECT_LE(r.window.com_error_y_mm_mean, 3.0) << profile;
  }
}

// Issue 12's speed tracking at 0.30 m/s on an imperfect robot (the step ratio over the planned
// step, observer.step_ratio_planned): the corrections shortened every step of a robot whose CoM
// lags the pendulum (worn: planned 0.064 m, commanded 0.055 m). weak_knees, seed 1, the true
// speed over the last 10 s of 12 s: main 9480e30 0.90 of the request, now 0.97. (worn: 0.89 ->
// 0.950, on the target's edge; doc/balance.md "Tracking 0.30 m/s".)
GTEST_TEST(SlowLoopSimTest, TracksThirtyCentimetresPerSecondOnAWeakKneesRobot) {
  const RunResult r =
      Walk({0.30, 0.0, 0.0}, 12.0, 1, "robot_variation: {profile: weak_knees}\n", 3.0);
  ASSERT_FALSE(r.fell);
  EXPECT_NEAR(r.window.gt_mean_velocity.x / 0.30, 1.0, 0.05);
}

}  // namespace
}  // namespace lipmwalk::sim
