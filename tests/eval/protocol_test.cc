// The protocol end to end on a reduced set (one point per ramp, one bisection step, short
// courses): what it returns is consistent, whatever the gait's numbers are.
#include "eval/protocol.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sim/scenario.h"

namespace lipmwalk::eval {
namespace {

ProtocolOptions Tiny() {
  ProtocolOptions o = ProtocolOptions::Quick();
  o.ramp_step = {0.1, 0.1, 0.05, 0.5};
  o.ramp_cap = o.ramp_step;  // one point per direction
  o.push_first_Ns = 0.5;
  o.push_cap_Ns = 1.0;
  o.push_bisection_steps = 1;
  o.course_length_m = 0.4;
  o.workers = 2;
  return o;
}

GTEST_TEST(ProtocolTest, QuickOptionsAreTheReducedSet) {
  const ProtocolOptions q = ProtocolOptions::Quick(), f = ProtocolOptions::Full();
  EXPECT_TRUE(q.quick);
  EXPECT_FALSE(f.quick);
  EXPECT_EQ(q.seeds, 1);
  EXPECT_EQ(f.seeds, 3);
  EXPECT_DOUBLE_EQ(q.ramp_step[0], 2.0 * f.ramp_step[0]);
  EXPECT_DOUBLE_EQ(q.ramp_step[3], 2.0 * f.ramp_step[3]);
  EXPECT_EQ(q.push_bisection_steps, 3);
  EXPECT_EQ(f.push_bisection_steps, 5);
  EXPECT_DOUBLE_EQ(q.course_length_m, 2.0);
  EXPECT_DOUBLE_EQ(f.course_length_m, 5.0);
}

GTEST_TEST(ProtocolTest, TheResultIsConsistentWithItsRuns) {
  std::vector<std::string> lines;
  const EvalResult r = RunProtocol(Tiny(), [&](const std::string& l) { lines.push_back(l); });
  EXPECT_EQ(static_cast<int>(lines.size()), r.rounds);

  // counts: every run is in one group; falls are runs that fell
  int runs = 0, falls = 0;
  for (const auto& [group, n] : r.runs_by_group) runs += n;
  for (const auto& [group, n] : r.falls_by_group) falls += n;
  EXPECT_EQ(runs, r.runs_total);
  EXPECT_EQ(falls, r.falls_total);
  int expected_runs = 2 + 2;  // CoM (on the spot, 10 cm/s) and the two courses, one seed
  for (const RampResult& ramp : r.ramps) {
    ASSERT_EQ(ramp.ramp.points().size(), 1u);
    expected_runs += 1;
    const RampPoint& p = ramp.ramp.points()[0];
    EXPECT_EQ(p.holds(), std::isfinite(ramp.ramp.MaxMeasured()));
    if (p.holds()) {
      EXPECT_EQ(ramp.ramp.MaxMeasured(), p.measured_mean);
    }
    EXPECT_GE(ramp.limit_used, ramp.limit_configured);
  }
  for (const PushResult& p : r.pushes) {
    EXPECT_TRUE(p.search.done());
    expected_runs += static_cast<int>(p.search.trials().size());
    const double held = p.search.LargestHolding(), failed = p.search.SmallestFailing();
    if (std::isfinite(held) && std::isfinite(failed)) {
      EXPECT_LT(held, failed);
    }
    EXPECT_LT(p.heading_at_push_max_deg, 90.0);
  }
  EXPECT_EQ(r.runs_total, expected_runs);

  // half-speed pushes exactly when a forward point held, at half its measured speed
  const double v_max = r.ramps[0].ramp.MaxMeasured();
  const bool half = std::isfinite(v_max) && v_max > 0.0;
  EXPECT_EQ(r.pushes.size(), half ? 12u : 6u);
  if (half) {
    EXPECT_DOUBLE_EQ(FindPush(r, PushAxis::kLateral, true, true)->walk_speed, 0.5 * v_max);
  }

  // CoM errors: measured when the runs held
  EXPECT_EQ(std::isfinite(r.com.in_place_mm), r.com.in_place_falls == 0);
  if (r.com.in_place_falls == 0) {
    EXPECT_GT(r.com.in_place_mm, 0.0);
    // 3 s of Fig. 9 at 12 ms per cycle
    EXPECT_NEAR(static_cast<double>(r.plots.fig9.size()), 3.0 / 0.012, 1.0);
  }
  EXPECT_EQ(std::isfinite(r.com.max_forward_mm), r.ramps[0].ramp.points()[0].holds());

  // courses: one error per seed that did not fall
  ASSERT_EQ(r.courses.size(), 2u);
  for (const CourseResult& c : r.courses) {
    EXPECT_EQ(c.runs, 1);
    EXPECT_EQ(static_cast<int>(c.errors.size()), c.runs - c.falls);
    for (const OdometryError& e : c.errors) {
      EXPECT_GE(e.position_m, 0.0);
      EXPECT_NEAR(e.position_pct, 100.0 * e.position_m / e.path_length_m, 1e-9);
    }
  }

  // cost figures from the runs
  EXPECT_GT(r.engine_cycle_us_median, 0.0);
  EXPECT_GT(r.realtime_factor, 0.0);

  // one video per class, each a valid scenario with a part to render
  ASSERT_EQ(r.videos.size(), 6u);
  for (const VideoSpec& v : r.videos) {
    const sim::Scenario s = sim::ParseScenario(v.run.yaml, v.name);
    EXPECT_LT(v.from_s, v.to_s) << v.name;
    EXPECT_LE(v.to_s, s.duration_s + 1e-9) << v.name;
  }
  EXPECT_NE(r.params_yaml.find("max_speed_forward"), std::string::npos);
}

// A selection runs only what it selects, on the robot of the options: every run's scenario
// carries the robot's variation and its name prefix.
GTEST_TEST(ProtocolTest, ASelectionRunsOnlyItsMeasurementsOnTheGivenRobot) {
  ProtocolOptions o = Tiny();
  o.selection.ramps = {false, false, false, false};
  o.selection.com = false;
  o.selection.odometry = false;
  o.selection.push_axes = {true, false, false};
  o.selection.push_open_loop = false;
  o.selection.fixed_forward = true;
  o.fixed_forward_request = 0.1;
  o.variation = sim::DrawRandomVariation(3, 1.0);
  o.run_name_prefix = "random_3__";
  const EvalResult r = RunProtocol(o);
  for (const RampResult& ramp : r.ramps) EXPECT_TRUE(ramp.ramp.points().empty());
  ASSERT_EQ(r.pushes.size(), 1u);  // lateral, closed loop, on the spot
  EXPECT_EQ(r.pushes[0].axis, PushAxis::kLateral);
  EXPECT_TRUE(r.pushes[0].closed_loop);
  EXPECT_EQ(r.courses[0].runs + r.courses[1].runs, 0);
  for (int loop = 0; loop < 2; ++loop) {
    EXPECT_EQ(r.fixed_forward[loop].seeds, 1);
    EXPECT_EQ(r.fixed_forward[loop].closed_loop, loop == 0);
    EXPECT_EQ(std::isfinite(r.fixed_forward[loop].speed_mean), r.fixed_forward[loop].holds());
  }
  EXPECT_EQ(r.runs_total, 2 + static_cast<int>(r.pushes[0].search.trials().size()));
  EXPECT_EQ(r.runs_by_group.count("fixed_forward"), 1u);
  // the one video: the lateral push, on the varied robot
  ASSERT_EQ(r.videos.size(), 1u);
  EXPECT_EQ(r.videos[0].run.name.rfind("random_3__push_spot_lateral_closed_", 0), 0u);
  const sim::Scenario s = sim::ParseScenario(r.videos[0].run.yaml, "video.yaml");
  EXPECT_FALSE(s.variation.IsNominal());
  EXPECT_DOUBLE_EQ(s.variation.extra_latency_s, o.variation.extra_latency_s);
  EXPECT_DOUBLE_EQ(s.variation.link_mass_scale[0], o.variation.link_mass_scale[0]);
}

}  // namespace
}  // namespace lipmwalk::eval
