// The population's pure logic: quantiles and the summary over robots on known inputs, fall
// handling, the metrics of a protocol result, the population that --robots builds, and the
// scenario text that carries a robot's variation.
#include "eval/population.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "eval/report.h"
#include "sim/scenario.h"

namespace lipmwalk::eval {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

RobotValue Value(double v, bool fell = false) {
  RobotValue r;
  r.value = v;
  r.fell = fell;
  r.measured = true;
  return r;
}

int MetricIndex(const std::string& key) {
  const std::vector<PopulationMetric>& m = PopulationMetrics();
  for (std::size_t i = 0; i < m.size(); ++i) {
    if (m[i].key == key) return static_cast<int>(i);
  }
  ADD_FAILURE() << "no metric " << key;
  return 0;
}

GTEST_TEST(PopulationTest, QuantilesInterpolateLinearlyBetweenOrderStatistics) {
  // 1..10: h = q * 9
  const std::vector<double> x = {7, 3, 10, 1, 5, 2, 9, 4, 8, 6};
  EXPECT_DOUBLE_EQ(Quantile(x, 0.5), 5.5);
  EXPECT_DOUBLE_EQ(Quantile(x, 0.1), 1.9);  // 1 + 0.9 * (2 - 1)
  EXPECT_DOUBLE_EQ(Quantile(x, 0.9), 9.1);
  EXPECT_DOUBLE_EQ(Quantile(x, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(Quantile(x, 1.0), 10.0);
  EXPECT_DOUBLE_EQ(Quantile({4.0}, 0.1), 4.0);
  EXPECT_TRUE(std::isnan(Quantile({}, 0.5)));
  // a quantile that touches a fall (+inf) is a fall
  EXPECT_DOUBLE_EQ(Quantile({1.0, 2.0, kInf}, 0.5), 2.0);
  EXPECT_TRUE(std::isinf(Quantile({1.0, 2.0, kInf}, 0.9)));
}

GTEST_TEST(PopulationTest, HigherIsBetterReportsTheLowEndAndCountsFallsAsZero) {
  // five robots: 0.30, 0.35, 0.40, 0.25 and one that fell (its value is ignored: worth 0)
  const Aggregate a = AggregateValues(
      {Value(0.30), Value(0.35), Value(0.40), Value(0.25), Value(0.99, true), RobotValue{}}, true);
  EXPECT_EQ(a.robots, 5);  // the unmeasured one is not counted
  EXPECT_EQ(a.falls, 1);
  EXPECT_DOUBLE_EQ(a.median, 0.30);                  // sorted 0, 0.25, 0.30, 0.35, 0.40
  EXPECT_NEAR(a.bad_percentile, 0.4 * 0.25, 1e-12);  // h = 0.4: 0 + 0.4 * 0.25
  EXPECT_DOUBLE_EQ(a.worst, 0.0);
  EXPECT_DOUBLE_EQ(a.best, 0.40);
}

GTEST_TEST(PopulationTest, LowerIsBetterReportsTheHighEndAndAFallIsTheWorst) {
  const Aggregate a = AggregateValues({Value(2.0), Value(4.0), Value(3.0)}, false);
  EXPECT_EQ(a.falls, 0);
  EXPECT_DOUBLE_EQ(a.median, 3.0);
  EXPECT_DOUBLE_EQ(a.bad_percentile, 3.8);  // p90: h = 1.8
  EXPECT_DOUBLE_EQ(a.worst, 4.0);           // the max
  EXPECT_DOUBLE_EQ(a.best, 2.0);
  const Aggregate f = AggregateValues({Value(2.0), Value(kNaN, true), Value(3.0)}, false);
  EXPECT_EQ(f.falls, 1);
  EXPECT_DOUBLE_EQ(f.median, 3.0);
  EXPECT_TRUE(std::isinf(f.worst));
  EXPECT_TRUE(std::isinf(f.bad_percentile));
  const Aggregate none = AggregateValues({RobotValue{}}, false);
  EXPECT_EQ(none.robots, 0);
  EXPECT_TRUE(std::isnan(none.median));
}

// A protocol result with made-up outcomes: the forward ramp holds 0.2 m/s, the backward ramp
// holds nothing, the lateral push on the spot holds below 2 N s, the open loop holds nothing,
// the CoM run on the spot lost a seed.
EvalResult Synthetic() {
  EvalResult r;
  r.options = ProtocolOptions::Population(2);
  for (int d = 0; d < kNumDirections; ++d)
    r.ramps.emplace_back(static_cast<Direction>(d), 0.1, 0.3, 1);
  RampPoint held;
  held.seeds = 2;
  held.measured_mean = 0.2;
  held.com_error_y_mm = 3.0;
  RampPoint fell;
  fell.seeds = 2;
  fell.falls = 1;
  fell.measured_mean = 0.25;
  r.ramps[0].ramp.Add(held);
  r.ramps[0].ramp.Add(fell);
  r.ramps[1].ramp.Add(fell);
  r.ramps[2].ramp.Add(held);
  r.ramps[3].ramp.Add(held);
  r.com.in_place_mm = 2.5;  // the mean of the seed that stood
  r.com.in_place_falls = 1;
  r.com.v10_mm = 3.5;
  r.com.max_forward_mm = 3.0;
  for (int loop = 0; loop < 2; ++loop) {
    r.pushes.emplace_back(PushAxis::kLateral, loop == 0, false, 0.0, r.options);
    PushResult& p = r.pushes.back();
    while (!p.search.done()) {
      const bool holds = loop == 0 && p.search.Next() < 2.0;
      p.search.Add(ImpulseTrial{0.0, 2, holds ? 0 : 2});
    }
  }
  r.fixed_forward[0] = {true, 0.3, 2, 0, 0.33, 2.0, {}, {}};
  r.fixed_forward[1] = {false, 0.3, 2, 1, 0.31, 2.2, {}, {}};
  r.courses.resize(2);
  r.courses[0] = {"straight", 5.0, 2, 0, {}, 4.0, 2.0, 5.0, {}, {}};
  r.courses[1] = {"L", 5.0, 2, 0, {}, 6.0, 4.0, 5.0, {}, {}};
  r.runs_total = 10;
  r.engine_cycle_us_median = 6.0;
  return r;
}

GTEST_TEST(PopulationTest, AMeasurementThatFailedEntirelyIsAFallWithTheWorstValue) {
  const std::vector<RobotValue> v = ExtractMetrics(Synthetic());
  ASSERT_EQ(v.size(), PopulationMetrics().size());
  const RobotValue& fwd = v[MetricIndex("forward_max_mps")];
  EXPECT_FALSE(fwd.fell);
  EXPECT_DOUBLE_EQ(fwd.value, 0.2);
  const RobotValue& bwd = v[MetricIndex("backward_max_mps")];  // no point held
  EXPECT_TRUE(bwd.fell);
  EXPECT_DOUBLE_EQ(bwd.value, 0.0);
  EXPECT_NEAR(v[MetricIndex("turn_max_dps")].value, 0.2 * 180.0 / 3.14159265358979323846, 1e-9);
  // a CoM run that lost a seed is a fall, worth +inf
  EXPECT_TRUE(v[MetricIndex("com_error_y_mm.in_place")].fell);
  EXPECT_TRUE(std::isinf(v[MetricIndex("com_error_y_mm.in_place")].value));
  EXPECT_DOUBLE_EQ(v[MetricIndex("com_error_y_mm.v10")].value, 3.5);
  // the lateral push: the closed loop held 1.75 (0.5, 1 held; 2 fell; bisection below 2)
  const RobotValue& closed = v[MetricIndex("push_max_Ns.lateral")];
  EXPECT_FALSE(closed.fell);
  EXPECT_GT(closed.value, 1.5);
  EXPECT_LT(closed.value, 2.0);
  EXPECT_TRUE(v[MetricIndex("push_max_Ns_open_loop.lateral")].fell);
  EXPECT_DOUBLE_EQ(v[MetricIndex("push_max_Ns_open_loop.lateral")].value, 0.0);
  // the forward push was never run although selected: nothing held, a fall
  EXPECT_TRUE(v[MetricIndex("push_max_Ns.forward")].fell);
  // the fixed request: the open loop lost a seed
  EXPECT_DOUBLE_EQ(v[MetricIndex("fixed_forward_mps.closed_loop")].value, 0.33);
  EXPECT_TRUE(v[MetricIndex("fixed_forward_mps.open_loop")].fell);
  EXPECT_DOUBLE_EQ(v[MetricIndex("odometry_error_pct")].value, 5.0);
  EXPECT_DOUBLE_EQ(v[MetricIndex("odometry_error_deg")].value, 3.0);
  EXPECT_DOUBLE_EQ(v[MetricIndex("engine_cycle_us_median")].value, 6.0);
}

GTEST_TEST(PopulationTest, MeasurementsNotSelectedAreNotCounted) {
  EvalResult r = Synthetic();
  r.options.selection.ramps = {false, false, false, false};
  r.options.selection.odometry = false;
  const std::vector<RobotValue> v = ExtractMetrics(r);
  EXPECT_FALSE(v[MetricIndex("forward_max_mps")].measured);
  EXPECT_FALSE(v[MetricIndex("com_error_y_mm.max_forward")].measured);
  EXPECT_FALSE(v[MetricIndex("push_max_Ns_half_speed.lateral")].measured);
  EXPECT_FALSE(v[MetricIndex("odometry_error_pct")].measured);
  EXPECT_TRUE(v[MetricIndex("push_max_Ns.lateral")].measured);
}

GTEST_TEST(PopulationTest, RobotsBuildsNominalTheProfilesAndNRandomRobots) {
  const std::vector<PopulationRobot> p = BuildPopulation(3, sim::DefaultProfileDir());
  ASSERT_EQ(p.size(), 1u + 4u + 3u);
  EXPECT_EQ(p[0].name, "nominal");
  EXPECT_EQ(p[0].kind, "nominal");
  EXPECT_TRUE(p[0].variation.IsNominal());
  const std::vector<std::string> profiles = {"new", "worn", "miscalibrated", "weak_knees"};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(p[1 + i].name, profiles[i]);
    EXPECT_EQ(p[1 + i].kind, "profile");
    EXPECT_EQ(p[1 + i].draw_seed, 0u);
  }
  for (int i = 1; i <= 3; ++i) {
    const PopulationRobot& r = p[4 + i];
    EXPECT_EQ(r.name, "random:" + std::to_string(i));
    EXPECT_EQ(r.kind, "random");
    EXPECT_EQ(r.draw_seed, static_cast<std::uint64_t>(i));
    // the draw of seed i, spread 1.0: the same YAML as a fresh draw
    EXPECT_EQ(sim::FormatRobotVariationYaml(r.variation),
              sim::FormatRobotVariationYaml(sim::DrawRandomVariation(i, 1.0)));
    EXPECT_FALSE(r.variation.IsNominal());
  }
  EXPECT_NE(sim::FormatRobotVariationYaml(p[5].variation),
            sim::FormatRobotVariationYaml(p[6].variation));
  EXPECT_EQ(BuildPopulation(0, sim::DefaultProfileDir()).size(), 5u);
  EXPECT_THROW(BuildPopulation(-1, sim::DefaultProfileDir()), std::invalid_argument);
}

GTEST_TEST(PopulationTest, SlugsAreFileNames) {
  EXPECT_EQ(RobotSlug("random:12"), "random_12");
  EXPECT_EQ(RobotSlug("weak_knees"), "weak_knees");
  EXPECT_EQ(RobotSlug("worn+random:7"), "worn_random_7");
}

GTEST_TEST(PopulationTest, TheScenarioTextCarriesTheRobotsVariation) {
  EXPECT_EQ(VariationScenarioText(sim::RobotVariation{}), "");
  const sim::RobotVariation v = sim::DrawRandomVariation(5, 1.0);
  const RunSpec spec = WalkRun("w", "g", {0.1, 0.0, 0.0}, "{}", 1);
  const sim::Scenario s = sim::ParseScenario(spec.yaml + VariationScenarioText(v), "w.yaml");
  // the same fields (the name, in the first comment line, becomes "custom")
  const auto fields = [](const std::string& yaml) { return yaml.substr(yaml.find('\n')); };
  EXPECT_EQ(fields(sim::FormatRobotVariationYaml(s.variation)),
            fields(sim::FormatRobotVariationYaml(v)));
  for (int j = 0; j < kNumLolaJoints; ++j) {
    EXPECT_NEAR(s.variation.joint_offset_rad[j], v.joint_offset_rad[j], 1e-9) << j;
    EXPECT_NEAR(s.variation.servo_strength_scale[j], v.servo_strength_scale[j], 1e-9) << j;
  }
  EXPECT_NEAR(s.variation.extra_latency_s, v.extra_latency_s, 1e-12);
}

GTEST_TEST(PopulationTest, AMissingGameHalfIsReportedNotRun) {
  const std::vector<PopulationRobot> robots = BuildPopulation(0, sim::DefaultProfileDir());
  const std::vector<GameHalfResult> g = RunGameHalves("/nonexistent/game_half.yaml", robots, 1);
  ASSERT_EQ(g.size(), robots.size());
  for (std::size_t i = 0; i < g.size(); ++i) {
    EXPECT_EQ(g[i].robot, robots[i].name);
    EXPECT_FALSE(g[i].run);
    EXPECT_NE(g[i].note.find("/nonexistent/game_half.yaml"), std::string::npos);
  }
  const std::string md = FormatGameHalf(g);
  EXPECT_NE(md.find("| nominal | not run: no scenario /nonexistent/game_half.yaml"),
            std::string::npos)
      << md;
}

GTEST_TEST(PopulationTest, TheKneeTemperatureIsSetAgainstTheNaosLimit) {
  GameHalfResult hot, cool;
  hot.robot = "worn";
  cool.robot = "nominal";
  hot.run = cool.run = true;
  hot.knee_final_c[0] = 77.0;
  hot.knee_final_c[1] = 70.0;
  cool.knee_final_c[0] = 60.0;
  cool.knee_final_c[1] = 61.5;
  EXPECT_DOUBLE_EQ(hot.knee_max_final_c(), 77.0);
  const std::string md = FormatGameHalf({cool, hot});
  EXPECT_NE(md.find("| nominal | 60.0 / 61.5 | 14.5 K below |"), std::string::npos) << md;
  EXPECT_NE(md.find("| worn | 77.0 / 70.0 | **above: stiffness reduced** |"), std::string::npos)
      << md;
  // a robot that fell did not walk the half: no verdict against the limit
  hot.fell = true;
  hot.fall_time_s = 50.0;
  const std::string fell = FormatGameHalf({hot});
  EXPECT_NE(fell.find("| worn | 77.0 / 70.0 | — (fell: not a whole half) |"), std::string::npos)
      << fell;
}

GTEST_TEST(PopulationTest, ThePopulationJsonHasEveryMetricWithItsBadEnd) {
  PopulationResult pop;
  pop.robots = BuildPopulation(0, sim::DefaultProfileDir());
  pop.robots.resize(2);
  pop.options = ProtocolOptions::Population(2);
  pop.results = {Synthetic(), Synthetic()};
  const std::string j = FormatPopulationMetricsJson(pop, ReportContext{});
  EXPECT_NE(j.find("\"mode\": \"population\""), std::string::npos);
  EXPECT_NE(j.find("\"p10\""), std::string::npos);
  EXPECT_NE(j.find("\"p90\""), std::string::npos);
  EXPECT_NE(j.find("\"forward_max_mps\""), std::string::npos);
  const std::string md = FormatPopulationReport(pop, ReportContext{});
  EXPECT_NE(md.find("**simulated**"), std::string::npos);
  EXPECT_NE(md.find("Paper, real robot"), std::string::npos);
  // both robots fell walking backward: the median, its interval and the bad end are all 0
  EXPECT_NE(md.find("| maximum speed backward | m/s | low (higher is better) | 0.000 | 0.000 .. "
                    "0.000 | p10 0.000 | min 0.000 | 2 / 2 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("95 % confidence"), std::string::npos);
  EXPECT_NE(j.find("\"median_ci95\": ["), std::string::npos) << j;
}

}  // namespace
}  // namespace lipmwalk::eval
