// Issue 13 in the simulator (the nominal simulated Nao, default sensor noise and bias, the closed
// loop as the evaluation): the target mode ends within 5 cm and 0.05 rad of a target 1.87 m away
// with a 3 rad turn, by ground truth, and 720 deg on the spot end with the odometry's heading
// within 3 deg of the true one.
//
// On main 781481a the target walk stopped 0.152 m and 0.143 rad from the target (its odometry
// 0.008 m and 0.042 rad from it): the gyro's vertical component integrated 3.6 % less than the
// turn (core/observer/gyro_odometry.h) and the last turning steps took half of what remained
// (core/planner/target_walk.h).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sim/runner.h"
#include "sim/scenario.h"

namespace lipmwalk::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

RunResult RunCommands(const std::string& commands, double duration_s) {
  const std::string yaml = "robot: nao_v6\nduration_s: " + std::to_string(duration_s) +
                           "\nseed: 1\nnoise: default\nclosed_loop: true\ncommands:\n"
                           "  - {t: 0.0, mode: stand}\n" +
                           commands;
  const Scenario s = ParseScenario(yaml, "odometry_sim_test.yaml");
  RunOptions o;
  o.write_files = false;
  o.write_timing = false;
  return RunScenario(s, o);
}

GTEST_TEST(OdometrySimTest, TargetModeEndsWithinTolerance) {
  const Pose2 goal{-0.5, 1.8, -3.0};
  const RunResult r =
      RunCommands("  - {t: 1.0, mode: target, x: -0.5, y: 1.8, theta: -3.0}\n", 25.0);
  ASSERT_FALSE(r.fell) << r.fall_time_s;
  const Pose2& g = r.gt_final_pose;
  EXPECT_LT(std::hypot(g.x - goal.x, g.y - goal.y), 0.05) << g.x << ", " << g.y;
  EXPECT_LT(std::abs(WrapAngle(g.theta - goal.theta)), 0.05) << g.theta;
}

GTEST_TEST(OdometrySimTest, TwoTurnsOnTheSpotKeepTheHeading) {
  // 4 pi at 1 rad/s, then stand 3 s: the true turn is what the walk made of it, the odometry's
  // heading must follow it within 3 deg
  const RunResult r = RunCommands(
      "  - {t: 1.0, mode: speed, vx: 0.0, vy: 0.0, vtheta: 1.0}\n"
      "  - {t: 13.566, mode: stand}\n",
      17.0);
  ASSERT_FALSE(r.fell) << r.fall_time_s;
  const double error = WrapAngle(r.odometry_final_pose.theta - r.gt_final_pose.theta);
  EXPECT_LT(std::abs(error), 3.0 * kPi / 180.0)
      << "odometry " << r.odometry_final_pose.theta << ", true " << r.gt_final_pose.theta;
}

}  // namespace
}  // namespace lipmwalk::sim
