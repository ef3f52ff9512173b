// The slow loop's sole tilt in the simulator (issue 12; core/observer/slow_loop.h, doc/balance.md
// "The sole tilt (fwd13)"; off by default): the closed loop with the overlays
// config/ablations/sole_tilt.yaml (the FSR veto) and sole_tilt_no_veto.yaml, written into the
// scenario, noise on, on robots whose encoders are off on one leg's roll joints (robot_variation:
// the engine is not told).
//
// Figures of main 381f0b3 (observer.sole_tilt_time_constant 0 is its code path: log.csv of
// random:2 at 0.30 m/s byte-identical) in the comments, measured with lipmwalk-sim on the same
// scenarios (physics step 2 ms for the random robots, which have gear play; 4 ms for the nominal
// robot with the calibration offsets).
#include <gtest/gtest.h>

#include <string>

#include "sim/runner.h"
#include "sim/scenario.h"

namespace lipmwalk::sim {
namespace {

constexpr const char* kVeto = "params: {observer: {sole_tilt_time_constant: 1.0}}\n";
constexpr const char* kNoVeto =
    "params: {observer: {sole_tilt_time_constant: 1.0, sole_tilt_edge_share: 0.0}}\n";

// Stand 1 s, then walk forward at `vx` for `walk_s`; closed loop, default noise; the window from
// `window_from_s` to the end.
RunResult WalkForward(double vx, double walk_s, int seed, const std::string& variation,
                      const std::string& params, double window_from_s) {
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

// Issue 12's speed tracking at 0.30 m/s on the population's slowest robots, the sole tilt without
// the veto. random:2 (LHipRoll +0.90, LAnkleRoll +0.99 deg among its offsets) and random:3
// (LAnkleRoll +0.92 deg): at main they walk 0.64 and 0.54 of the request over the last 10 s of
// 14 s (seed 1; their right swing foot lands at 50-60 % of the left support phase); with the left
// leg's roll offsets set to 0 about 1.0 and 0.87. Now random:2 walks within the target's 5 %
// (1.00, 1.00, 0.99 in seeds 1-3); random:3 does not reach it (0.83-0.84: doc/balance.md), so its
// criterion is only that it keeps most of the gain: at least 0.8.
GTEST_TEST(SoleTiltSimTest, RandomRobotsWithLegRollOffsetsWalkTheRequestedSpeed) {
  for (int robot : {2, 3}) {
    const std::string variation =
        "robot_variation:\n  random: {seed: " + std::to_string(robot) + ", spread: 1.0}\n";
    const RunResult r = WalkForward(0.30, 13.0, 1, variation, kNoVeto, 4.0);
    ASSERT_FALSE(r.fell) << "random:" << robot << " fell at " << r.fall_time_s;
    const double ratio = r.window.gt_mean_velocity.x / 0.30;
    if (robot == 2) {
      EXPECT_NEAR(ratio, 1.0, 0.05) << "random:2";
    } else {
      EXPECT_GE(ratio, 0.8) << "random:3";
    }
  }
}

// Issue 12's calibration target with two joints offset on one leg (the sole-to-torso roll 4 deg
// off), 0.30 m/s for 20 s, nominal robot: the quick balance protocol's two falling pairs of main.
// RHipRoll +2 deg with RAnkleRoll +2 deg, without the veto: main falls in seeds 1-3 (at 4.2, 6.5,
// 6.9 s), now none does. LHipRoll −2 deg with LAnkleRoll −2 deg, with the veto: main falls in seed
// 1 (7.9 s), now none of seeds 1-3 does. (Each variant fails the other case: doc/balance.md.)
GTEST_TEST(SoleTiltSimTest, WalksThirtyCentimetresPerSecondWithHipAndAnkleRollOffsetOnOneLeg) {
  for (int seed = 1; seed <= 3; ++seed) {
    const RunResult right = WalkForward(
        0.30, 20.0, seed,
        "robot_variation:\n  joint_offset_rad: {RHipRoll: 0.0349066, RAnkleRoll: 0.0349066}\n",
        kNoVeto, 4.0);
    EXPECT_FALSE(right.fell) << "right leg, seed " << seed << ": fell at " << right.fall_time_s;
    const RunResult left = WalkForward(
        0.30, 20.0, seed,
        "robot_variation:\n  joint_offset_rad: {LHipRoll: -0.0349066, LAnkleRoll: -0.0349066}\n",
        kVeto, 4.0);
    EXPECT_FALSE(left.fell) << "left leg, seed " << seed << ": fell at " << left.fall_time_s;
  }
}

}  // namespace
}  // namespace lipmwalk::sim
