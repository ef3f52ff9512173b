// Issue 13 in the simulator (the nominal simulated Nao, default sensor noise and bias, the closed
// loop as the evaluation): the target mode ends within 5 cm and 0.05 rad of a target 1.87 m away
// with a 3 rad turn, by ground truth, and 720 deg on the spot end with the odometry's heading
// within 3 deg of the true one.
//
// On main 781481a the target walk stopped 0.152 m and 0.143 rad from the target (its odometry
// 0.008 m and 0.042 rad from it): the gyro's vertical component integrated 3.6 % less than the
// turn (core/observer/gyro_odometry.h) and the last turning steps took half of what remained
// (core/planner/target_walk.h).
//
// The heading hold (core/odometry/heading_hold.h): population robot random:2 (DrawRandomVariation
// seed 2, spread 1), whose gait turns by itself, walks straight at 0.2 m/s. On main 318aef7 its
// true heading turned at −4.46 deg/s (lipmwalk-eval --odometry, seed 1, 2 ms step); with the hold
// the rate is that of the odometry's heading error, the gyro bias estimate's (0.05 deg/s, 1σ).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "sim/robot_variation.h"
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

// The true heading's rate [deg/s] walking straight at 0.2 m/s on random:2 (least squares from
// 8 s to 16 s after the request: the hold's transient, a 2 s time constant, has decayed to
// exp(−4) of the drift).
double StraightWalkHeadingRate(double heading_hold_gain, bool* fell) {
  const std::string yaml =
      "robot: nao_v6\nduration_s: 17\nseed: 1\nnoise: default\nclosed_loop: true\n"
      "params: {observer: {heading_hold_gain: " +
      std::to_string(heading_hold_gain) +
      "}}\ncommands:\n  - {t: 0.0, mode: stand}\n"
      "  - {t: 1.0, mode: speed, vx: 0.2, vy: 0.0, vtheta: 0.0}\n";
  Scenario s = ParseScenario(yaml, "odometry_sim_test.yaml");
  s.variation = DrawRandomVariation(2, 1.0);
  RunOptions o;
  o.write_files = false;
  o.write_timing = false;
  std::vector<double> t, yaw;
  double last = 0.0, unwrapped = 0.0;
  bool first = true;
  o.on_cycle = [&](const CycleRecord& c) {
    if (first) last = unwrapped = c.X_0T.theta;
    first = false;
    unwrapped += WrapAngle(c.X_0T.theta - last);
    last = c.X_0T.theta;
    if (c.t >= 9.0) {
      t.push_back(c.t);
      yaw.push_back(unwrapped);
    }
  };
  const RunResult r = RunScenario(s, o);
  *fell = r.fell;
  double mt = 0.0, my = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    mt += t[i] / t.size();
    my += yaw[i] / t.size();
  }
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    num += (t[i] - mt) * (yaw[i] - my);
    den += (t[i] - mt) * (t[i] - mt);
  }
  return num / den * 180.0 / kPi;
}

GTEST_TEST(OdometrySimTest, HeadingHoldWalksStraightOnARobotThatTurns) {
  bool fell = false;
  const double held = StraightWalkHeadingRate(0.5, &fell);
  ASSERT_FALSE(fell);
  EXPECT_LT(std::abs(held), 0.2) << "deg/s";  // issue 13's target
  // the same robot without the hold turns (the fixture is a drifting robot)
  const double free = StraightWalkHeadingRate(0.0, &fell);
  ASSERT_FALSE(fell);
  EXPECT_GT(std::abs(free), 2.0) << "deg/s";
  std::printf("true heading rate: %.3f deg/s held, %.3f deg/s without the hold\n", held, free);
}

}  // namespace
}  // namespace lipmwalk::sim
