// The physics step is converged (issue 10): the forward speed at the planner's 0.30 m/s limit
// (scenarios/walk_forward_max.yaml, over the steady part from 4 s) differs by less than 1.5 %
// between the default step (the scenario sets none: DefaultPhysicsStep, 4 ms on the V6 without
// play) and a quarter of it, open loop and closed loop, with the servo, the gear friction, the
// elliptic contact cone and the hip coupling of the simulator. doc/simulator.md "The default
// physics step" has the sideways walk, turning and the robots with play.
#include <gtest/gtest.h>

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

Scenario ForwardMax(bool closed_loop) {
  Scenario s = LoadScenario(SourceDir() + "/scenarios/walk_forward_max.yaml");
  s.closed_loop = closed_loop;
  return s;
}

RunResult RunAt(Scenario s, double physics_dt_s) {
  s.physics_dt_s = physics_dt_s;
  RunOptions o;
  o.write_files = false;
  o.write_timing = false;
  o.window_from_s = 4.0;
  return RunScenario(s, o);
}

void ExpectConverged(bool closed_loop) {
  const Scenario s = ForwardMax(closed_loop);
  const double h = s.physics_dt_s;  // the file sets none: the default
  EXPECT_EQ(h, 0.004);
  const RunResult coarse = RunAt(s, h), fine = RunAt(s, h / 4);
  ASSERT_FALSE(coarse.fell);
  ASSERT_FALSE(fine.fell);
  const double vc = coarse.window.gt_mean_velocity.x, vf = fine.window.gt_mean_velocity.x;
  std::printf("%s loop, forward speed: %.4f m/s at %.2g ms, %.4f m/s at %.2g ms (%+.2f %%)\n",
              closed_loop ? "closed" : "open", vc, 1e3 * h, vf, 1e3 * h / 4,
              100.0 * (vc - vf) / vf);
  EXPECT_NEAR(vc, vf, 0.015 * vf);
}

GTEST_TEST(TimestepTest, ForwardSpeedAgreesWithinOneAndAHalfPercentAtAQuarterOfTheStep) {
  ExpectConverged(false);
}

GTEST_TEST(TimestepTest, TheClosedLoopAgreesWithinOneAndAHalfPercentAtAQuarterOfTheStep) {
  ExpectConverged(true);
}

}  // namespace
}  // namespace lipmwalk::sim
