// The slow loop's sole tilt in the simulator (issue 12; core/observer/slow_loop.h, doc/balance.md
// "The sole tilt (fwd13)" and "(tilt14)"): tilt14's variant
// (config/ablations/sole_tilt_tilt14.yaml, written into each scenario: learnt standing too, from a
// flat sole only, the torso angle's common bias left out of the correction; off by default), noise
// on, closed loop, on robots whose encoders are off on one leg's roll joints (robot_variation: the
// engine is not told).
//
// Figures of main 6fa5482 (the sole tilt off, the default, is its code path) in the comments,
// measured with lipmwalk-sim on the same scenarios (physics step 2 ms for the random robots and
// weak_knees, which have gear play; 4 ms for the nominal robot with calibration offsets and the
// miscalibrated profile).
#include <gtest/gtest.h>

#include <string>

#include "sim/runner.h"
#include "sim/scenario.h"

namespace lipmwalk::sim {
namespace {

// tilt14's overlay (config/ablations/sole_tilt_tilt14.yaml) and the test's own keys.
constexpr const char* kTilt14 = "sole_tilt_time_constant: 0.5";

// Stand 1 s, then walk forward at `vx` (backward for vx < 0) for `walk_s`; closed loop, default
// noise, the defaults with tilt14's overlay, more observer keys `observer` (", key: value" or "")
// and planner keys `planner` ("key: value, ..." or ""); the window from `window_from_s` to the end.
RunResult Walk(double vx, double walk_s, int seed, const std::string& variation,
               const std::string& planner, const std::string& observer, double window_from_s) {
  const std::string params = "params: {observer: {" + std::string(kTilt14) + observer + "}" +
                             (planner.empty() ? "" : ", planner: {" + planner + "}") + "}\n";
  const std::string text =
      "duration_s: " + std::to_string(1.0 + walk_s) + "\nseed: " + std::to_string(seed) +
      "\nnoise: default\nclosed_loop: true\n" + variation + params +
      "commands:\n  - {t: 0.0, mode: stand}\n  - {t: 1.0, mode: speed, vx: " + std::to_string(vx) +
      ", vy: 0.0, vtheta: 0.0}\n";
  const Scenario s = ParseScenario(text, "sole_tilt_sim_test.yaml");
  RunOptions o;
  o.write_files = false;
  o.write_timing = false;
  o.window_from_s = window_from_s;
  return RunScenario(s, o);
}

// Issue 12's calibration target with two joints offset on one leg (the sole-to-torso roll 4 deg
// off), 0.30 m/s for 20 s, nominal robot: the quick balance protocol's two falling pairs of main.
// RHipRoll +2 deg with RAnkleRoll +2 deg: main falls in seeds 1-3 (at 4.2, 6.5, 6.9 s);
// LHipRoll −2 deg with LAnkleRoll −2 deg: main falls in seed 1 (7.9 s). fwd13's variants each
// kept one of them falling, and main's code with this test's overlay (fwd13's sole tilt at 0.5 s,
// emulated on this branch with the new keys at fwd13's values) fell with the left pair in seed 3;
// now none of the six runs falls.
GTEST_TEST(SoleTiltSimTest, WalksThirtyCentimetresPerSecondWithHipAndAnkleRollOffsetOnOneLeg) {
  for (int seed = 1; seed <= 3; ++seed) {
    for (const char* pair : {"{RHipRoll: 0.0349066, RAnkleRoll: 0.0349066}",
                             "{LHipRoll: -0.0349066, LAnkleRoll: -0.0349066}"}) {
      const RunResult r =
          Walk(0.30, 20.0, seed,
               std::string("robot_variation:\n  joint_offset_rad: ") + pair + "\n", "", "", 4.0);
      EXPECT_FALSE(r.fell) << pair << ", seed " << seed << ": fell at " << r.fall_time_s;
    }
  }
}

// Issue 12's speed tracking at 0.30 m/s on the population's slowest robots. random:2 (LHipRoll
// +0.90, LAnkleRoll +0.99 deg among its offsets) and random:3 (LAnkleRoll +0.92 deg): at main they
// walk 0.64 and 0.54 of the request over the last 10 s of 14 s (seed 1). Now random:2 walks
// within the target's 5 % (1.03, 1.02, 1.02 in seeds 1-3, heading-frame speed); random:3 does not
// reach it (0.84-0.88: doc/balance.md "(tilt14)"), so its criterion is that it keeps most of the
// gain: at least 0.8 (main's code with the overlay, emulated as above: 0.56 in seed 1).
GTEST_TEST(SoleTiltSimTest, RandomRobotsWithLegRollOffsetsWalkTheRequestedSpeed) {
  for (int robot : {2, 3}) {
    const std::string variation =
        "robot_variation:\n  random: {seed: " + std::to_string(robot) + ", spread: 1.0}\n";
    const RunResult r = Walk(0.30, 13.0, 1, variation, "", "", 4.0);
    ASSERT_FALSE(r.fell) << "random:" << robot << " fell at " << r.fall_time_s;
    const double ratio = r.window.gt_mean_velocity.x / 0.30;
    if (robot == 2) {
      EXPECT_NEAR(ratio, 1.0, 0.05) << "random:2";
    } else {
      EXPECT_GE(ratio, 0.8) << "random:3";
    }
  }
}

// The torso angle's bias is no leg's calibration (SoleTiltCorrection's deadband): the
// miscalibrated profile (IMU roll bias +0.0087 rad, LHipRoll +1 deg) walking backward at the
// backward ramp's raised limits (max_step_backward 0.12 m). Its measured sole tilts are left
// 0.035, right 0.018 rad (the IMU's bias and seed 1's angle bias, 0.0098 rad, in both); fwd13's
// correction took them whole and walked 0.203 and 0.187 m/s of 0.24 and 0.28 requests (the quick
// protocol's backward maximum 0.264 -> 0.203 m/s); main 0.243 and 0.283; now 0.241 and 0.279.
GTEST_TEST(SoleTiltSimTest, AnImuTiltDoesNotSlowTheBackwardWalk) {
  const std::string variation =
      "robot_variation:\n  joint_offset_rad: {LHipRoll: 0.01745, RAnklePitch: -0.01745, "
      "LKneePitch: 0.01745}\n  imu_angle_bias_rad: [0.00873, -0.00524]\n";
  for (double v : {0.24, 0.28}) {
    const char* limits = "max_step_backward: 0.12, max_speed_backward: 0.44";
    const RunResult r = Walk(-v, 13.0, 1, variation, limits, "", 4.0);
    ASSERT_FALSE(r.fell) << v << ": fell at " << r.fall_time_s;
    EXPECT_NEAR(-r.window.gt_mean_velocity.x / v, 1.0, 0.05) << v;
    // the bias in the correction (observer.sole_tilt_common_deadband 0): measured, it fell in both
    const RunResult whole =
        Walk(-v, 13.0, 1, variation, limits, ", sole_tilt_common_deadband: 0.0", 4.0);
    EXPECT_TRUE(whole.fell || -whole.window.gt_mean_velocity.x / v < 0.9) << v;
  }
}

// The flat-sole gate (observer.sole_tilt_flat_share): walking on the spot, weak_knees' (the
// profile's fields, 2 ms step for its gear play) feet roll
// onto their inner edges (the FSRs put 99-100 % of a foot's load on one edge) and the measured roll
// then follows the correction: without the gate (sole_tilt_flat_share 0) the estimates ran to
// +0.070 and −0.035 rad and the CoM y-error over the last 10 s was 10.8 mm; main 1.98 mm, now
// 2.19 mm.
GTEST_TEST(SoleTiltSimTest, AFootOnItsEdgeTeachesNoTilt) {
  const RunResult r = Walk(0.0, 13.0, 1,
                           "robot_variation:\n  servo_strength_scale: {LKneePitch: 0.7, "
                           "RKneePitch: 0.7}\n  backlash_rad: {LKneePitch: 0.01745, RKneePitch: "
                           "0.01745}\n",
                           "", "", 4.0);
  ASSERT_FALSE(r.fell) << "fell at " << r.fall_time_s;
  EXPECT_LT(r.window.com_error_y_mm_mean, 3.0);
  const RunResult ungated = Walk(0.0, 13.0, 1,
                                 "robot_variation:\n  servo_strength_scale: {LKneePitch: 0.7, "
                                 "RKneePitch: 0.7}\n  backlash_rad: {LKneePitch: 0.01745, "
                                 "RKneePitch: 0.01745}\n",
                                 "", ", sole_tilt_flat_share: 0.0", 4.0);
  EXPECT_GT(ungated.window.com_error_y_mm_mean, 5.0);  // the gate is what keeps it
}

// Turning on the spot (the quick protocol's turning ramp point, 100 deg/s requested with the turn
// limits raised, nominal robot): the sole tilt costs no turning. With the turns' steps sampled
// (before kSoleTiltMaxTurnStep) the nominal robot turned 77.2 deg/s over the last 10 s against
// 81.2 with the sole tilt off; now 81.3.
GTEST_TEST(SoleTiltSimTest, TurningOnTheSpotTeachesNoTilt) {
  const auto turn = [](const std::string& observer) {
    const std::string text =
        "duration_s: 14\nseed: 1\nnoise: default\nclosed_loop: true\nparams: {planner: "
        "{max_step_turn: 1.2, max_turn_rate: 3.2}" +
        observer +
        "}\ncommands:\n  - {t: 0.0, mode: stand}\n  - {t: 1.0, mode: speed, vx: 0.0, vy: 0.0, "
        "vtheta: 1.7453}\n";
    RunOptions o;
    o.write_files = false;
    o.write_timing = false;
    o.window_from_s = 4.0;
    return RunScenario(ParseScenario(text, "sole_tilt_turn.yaml"), o);
  };
  const RunResult on = turn(std::string(", observer: {") + kTilt14 + "}");
  const RunResult off = turn("");  // the default: off
  ASSERT_FALSE(on.fell);
  ASSERT_FALSE(off.fell);
  EXPECT_GT(on.window.gt_mean_velocity.theta, 0.98 * off.window.gt_mean_velocity.theta)
      << on.window.gt_mean_velocity.theta << " against " << off.window.gt_mean_velocity.theta;
}

}  // namespace
}  // namespace lipmwalk::sim
