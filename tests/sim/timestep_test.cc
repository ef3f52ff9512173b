// The physics step is converged (issue 10): the forward speed at the planner's 0.30 m/s limit
// (scenarios/walk_forward_max.yaml, open loop, over the steady part from 4 s) differs by less than
// 1.5 % between the default 2 ms step and a quarter of it, with the servo, the gear friction and
// the elliptic contact cone of the simulator.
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

RunResult RunAt(double physics_dt_s) {
  Scenario s = LoadScenario(SourceDir() + "/scenarios/walk_forward_max.yaml");
  s.physics_dt_s = physics_dt_s;
  RunOptions o;
  o.write_files = false;
  o.write_timing = false;
  o.window_from_s = 4.0;
  return RunScenario(s, o);
}

GTEST_TEST(TimestepTest, ForwardSpeedAgreesWithinOneAndAHalfPercentAtAQuarterOfTheStep) {
  const RunResult coarse = RunAt(0.002), fine = RunAt(0.0005);
  ASSERT_FALSE(coarse.fell);
  ASSERT_FALSE(fine.fell);
  const double v2 = coarse.window.gt_mean_velocity.x, v05 = fine.window.gt_mean_velocity.x;
  std::printf("forward speed: %.4f m/s at 2 ms, %.4f m/s at 0.5 ms (%.2f %%)\n", v2, v05,
              100.0 * (v2 - v05) / v05);
  EXPECT_NEAR(v2, v05, 0.015 * v05);
}

}  // namespace
}  // namespace lipmwalk::sim
