// The single robot's metrics over the seeds (seed_stats.h): the per-seed values of each metric,
// the median and its bootstrap interval, the interval's exact coverage with K seeds, and their
// place in metrics.json and report.md.
#include "eval/seed_stats.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <string>
#include <vector>

#include "eval/bootstrap.h"
#include "eval/report.h"

namespace lipmwalk::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const SeedStatistic& Find(const std::vector<SeedStatistic>& all, const std::string& key) {
  for (const SeedStatistic& s : all) {
    if (s.key == key) return s;
  }
  throw std::runtime_error("no statistic " + key);
}

RampPoint Point(std::vector<double> per_seed, std::vector<double> com) {
  RampPoint p;
  p.seeds = static_cast<int>(per_seed.size());
  std::vector<double> held;
  for (double v : per_seed) {
    if (std::isnan(v)) {
      ++p.falls;
    } else {
      held.push_back(v);
    }
  }
  if (!held.empty()) {
    double sum = 0.0;
    for (double v : held) sum += v;
    p.measured_mean = sum / static_cast<double>(held.size());
  }
  p.measured_per_seed = per_seed;
  p.com_error_per_seed = com;
  return p;
}

// A 3-seed result: a forward ramp where seed 3 falls at the second point, a lateral push search
// where the seeds differ, two courses where seed 2 fell on the L.
EvalResult ThreeSeeds() {
  EvalResult r;
  r.options = ProtocolOptions::Full();
  r.options.seeds = 3;
  for (int d = 0; d < kNumDirections; ++d) {
    r.ramps.emplace_back(static_cast<Direction>(d), 0.1, 0.6, 2);
  }
  SpeedRamp& fwd = r.ramps[0].ramp;
  fwd.Add(Point({0.09, 0.10, 0.08}, {2.0, 2.2, 1.9}));
  fwd.Add(Point({0.19, 0.18, kNaN}, {2.5, 2.7, kNaN}));  // does not hold
  fwd.Add(Point({kNaN, kNaN, kNaN}, {kNaN, kNaN, kNaN}));
  r.com.in_place_per_seed = {2.09, 1.58, 1.60};
  r.com.in_place_mm = (2.09 + 1.58 + 1.60) / 3.0;
  r.com.v10_per_seed = {1.0, kNaN, 3.0};  // seed 2 fell
  r.com.v10_mm = 2.0;
  // the lateral push on the spot, closed loop: per trial of the search, which seeds fell
  r.pushes.emplace_back(PushAxis::kLateral, true, false, kOnTheSpotSpeed, r.options);
  PushResult& push = r.pushes.back();
  const std::vector<std::vector<bool>> fell = {
      {false, false, false}, {false, true, false}, {false, false, false}, {false, false, true}};
  for (const std::vector<bool>& f : fell) {
    if (push.search.done()) break;
    ImpulseTrial t;
    t.impulse_Ns = push.search.Next();
    t.seeds = 3;
    for (bool x : f) t.falls += x ? 1 : 0;
    push.search.Add(t);
    push.trial_fell_per_seed.push_back(f);
  }
  r.courses.resize(2);
  r.courses[0].position_pct_per_seed = {1.0, 2.0, 3.0};
  r.courses[0].heading_deg_per_seed = {1.0, 1.0, 1.0};
  r.courses[1].position_pct_per_seed = {3.0, kNaN, 5.0};
  r.courses[1].heading_deg_per_seed = {2.0, kNaN, 4.0};
  r.courses[0].position_pct_mean = 2.0;
  r.courses[1].position_pct_mean = 4.0;
  return r;
}

GTEST_TEST(SeedStatsTest, CoverageOfOrderStatisticsIsBinomial) {
  // the range of n seeds encloses the median unless all lie on one side: 1 - 2 / 2^n
  EXPECT_DOUBLE_EQ(OrderStatisticCoverage(3, 1, 3), 0.75);
  EXPECT_DOUBLE_EQ(OrderStatisticCoverage(5, 1, 5), 1.0 - 2.0 / 32.0);
  EXPECT_DOUBLE_EQ(OrderStatisticCoverage(6, 1, 6), 1.0 - 2.0 / 64.0);
  // x(2) .. x(9) of 10: 1 - 2 (C(10,0) + C(10,1)) / 1024
  EXPECT_DOUBLE_EQ(OrderStatisticCoverage(10, 2, 9), 1.0 - 2.0 * 11.0 / 1024.0);
  // one value, or an empty interval, covers nothing
  EXPECT_EQ(OrderStatisticCoverage(1, 1, 1), 0.0);
  EXPECT_EQ(OrderStatisticCoverage(4, 3, 2), 0.0);
}

GTEST_TEST(SeedStatsTest, WithThreeSeedsTheIntervalIsTheirRangeAndCoversThreeTimesInFour) {
  // the resampled median of 3 draws is the smallest value with probability
  // P(>= 2 of 3 draws are it) = 7/27 > 2.5 %: the 2.5 % quantile is the minimum, the 97.5 % the
  // maximum
  const SeedStatistic s =
      MakeSeedStatistic("com_error_y_mm.in_place", "x", "mm", 1.76, {2.09, 1.58, 1.60});
  EXPECT_EQ(s.n, 3);
  EXPECT_DOUBLE_EQ(s.median, 1.60);
  EXPECT_DOUBLE_EQ(s.ci95_lo, 1.58);
  EXPECT_DOUBLE_EQ(s.ci95_hi, 2.09);
  EXPECT_DOUBLE_EQ(s.coverage, 0.75);
  // 12 seeds: the interval is narrower than their range, and its coverage is that of the order
  // statistics it spans (x(4) .. x(9): 85 %, below 95 %)
  std::vector<double> twelve;
  for (int i = 0; i < 12; ++i) twelve.push_back(1.0 + 0.1 * i + 0.013 * (i % 3));
  const SeedStatistic m = MakeSeedStatistic("k", "x", "mm", kNaN, twelve);
  EXPECT_GT(m.ci95_lo, twelve.front());
  EXPECT_LT(m.ci95_hi, twelve.back());
  int i = 1, j = 12;  // x(i): the lowest value inside the interval, x(j) the highest
  while (twelve[static_cast<std::size_t>(i - 1)] < m.ci95_lo) ++i;
  while (twelve[static_cast<std::size_t>(j - 1)] > m.ci95_hi) --j;
  EXPECT_DOUBLE_EQ(m.coverage, OrderStatisticCoverage(12, i, j));
  EXPECT_LT(m.coverage, 0.95);
  EXPECT_GT(m.coverage, 0.5);
  // seeds without a value are left out; ties (a search grid) state no coverage
  const SeedStatistic t = MakeSeedStatistic("k", "x", "N s", kNaN, {1.5, kNaN, 1.5, 1.75});
  EXPECT_EQ(t.n, 3);
  EXPECT_DOUBLE_EQ(t.median, 1.5);
  EXPECT_TRUE(std::isnan(t.coverage));
  const SeedStatistic none = MakeSeedStatistic("k", "x", "N s", kNaN, {kNaN, kNaN});
  EXPECT_EQ(none.n, 0);
  EXPECT_TRUE(std::isnan(none.median) && std::isnan(none.ci95_lo));
}

GTEST_TEST(SeedStatsTest, ASampleKeepsItsFallsAsValuesAndLeavesOutWhatWasNotMeasured) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const SampleStatistic a = MakeSampleStatistic({3.0, 1.0, 2.0});
  EXPECT_EQ(a.n, 3);
  EXPECT_EQ(a.falls, 0);
  EXPECT_DOUBLE_EQ(a.median, 2.0);
  EXPECT_DOUBLE_EQ(a.ci95_lo, 1.0);
  EXPECT_DOUBLE_EQ(a.ci95_hi, 3.0);
  EXPECT_DOUBLE_EQ(a.coverage, 0.75);
  EXPECT_EQ(IntervalText(a, 2), "1.00 .. 3.00");
  EXPECT_EQ(CoverageText(a), "75.0 %");
  // NaN: not measured, left out; +inf: a fall, kept and counted
  const SampleStatistic f = MakeSampleStatistic({1.0, kInf, kNaN, 2.0});
  EXPECT_EQ(f.n, 3);
  EXPECT_EQ(f.falls, 1);
  EXPECT_DOUBLE_EQ(f.median, 2.0);
  EXPECT_DOUBLE_EQ(f.ci95_lo, 1.0);
  EXPECT_TRUE(std::isinf(f.ci95_hi));
  EXPECT_EQ(IntervalText(f, 1), "1.0 .. inf");
  // two falls of four: the median is the mean of the middle two, inf
  EXPECT_TRUE(std::isinf(MakeSampleStatistic({1.0, kInf, kInf, 2.0}).median));
  // ties: no coverage stated
  EXPECT_EQ(CoverageText(MakeSampleStatistic({1.0, 1.0, 2.0})), "ties");
  EXPECT_EQ(CoverageText(MakeSampleStatistic({})), "-");
  const SampleStatistic one = MakeSampleStatistic({4.0});
  EXPECT_DOUBLE_EQ(one.ci95_lo, 4.0);
  EXPECT_DOUBLE_EQ(one.ci95_hi, 4.0);
  EXPECT_DOUBLE_EQ(one.coverage, 0.0);
  EXPECT_EQ(CoverageText(one), "one value");
  // the paired difference: the seed pairs with both sides measured; both fell: left out
  const SampleStatistic d =
      PairedDifference({2.0, 3.0, kInf, kNaN, kInf, 9.0}, {1.0, 1.0, 1.0, 1.0, kInf});
  EXPECT_EQ(d.n, 3);  // {1, 2, inf}; seed 6 has no partner
  EXPECT_EQ(d.falls, 1);
  EXPECT_DOUBLE_EQ(d.median, 2.0);
  EXPECT_DOUBLE_EQ(d.ci95_lo, 1.0);
  EXPECT_TRUE(std::isinf(d.ci95_hi));
  // 2 seeds: the interval is their range; it encloses the median with probability 1/2
  const SampleStatistic two = MakeSampleStatistic({0.4, 0.2});
  EXPECT_DOUBLE_EQ(two.median, 0.30000000000000004);
  EXPECT_DOUBLE_EQ(two.ci95_lo, 0.2);
  EXPECT_DOUBLE_EQ(two.ci95_hi, 0.4);
  EXPECT_DOUBLE_EQ(two.coverage, 0.5);
}

GTEST_TEST(SeedStatsTest, EveryMetricHasOneValuePerSeed) {
  const std::vector<SeedStatistic> all = SeedStatistics(ThreeSeeds());
  // the four ramps, three CoM errors, 4 x 3 pushes, two odometry errors
  EXPECT_EQ(all.size(), 4u + 3u + 12u + 2u);
  // forward: each seed's highest speed on a point it did not fall on
  const SeedStatistic& fwd = Find(all, "forward_max_mps");
  EXPECT_EQ(fwd.per_seed, (std::vector<double>{0.19, 0.18, 0.08}));
  EXPECT_DOUBLE_EQ(fwd.median, 0.18);
  EXPECT_DOUBLE_EQ(fwd.reported, 0.09);  // the point that held on every seed
  // full speed's CoM error: the per-seed errors of the highest holding point (the first)
  EXPECT_EQ(Find(all, "com_error_y_mm.max_forward").per_seed, (std::vector<double>{2.0, 2.2, 1.9}));
  const SeedStatistic& v10 = Find(all, "com_error_y_mm.v10");
  EXPECT_EQ(v10.n, 2);
  EXPECT_DOUBLE_EQ(v10.median, 2.0);
  // the push search tried 0.5 (all held), 1.0 (seed 2 fell), 0.75 (all held), 0.875 (seed 3
  // fell); the largest trial each seed held: 1.0, 0.875, 1.0
  const EvalResult r = ThreeSeeds();
  const std::vector<ImpulseTrial>& trials =
      FindPush(r, PushAxis::kLateral, true, false)->search.trials();
  ASSERT_EQ(trials.size(), 4u);
  EXPECT_EQ(trials[1].impulse_Ns, 1.0);
  EXPECT_EQ(trials[3].impulse_Ns, 0.875);
  const SeedStatistic& lateral = Find(all, "push_max_Ns.lateral");
  ASSERT_EQ(lateral.per_seed.size(), 3u);
  EXPECT_DOUBLE_EQ(lateral.per_seed[0], 1.0);
  EXPECT_DOUBLE_EQ(lateral.per_seed[1], 0.875);
  EXPECT_DOUBLE_EQ(lateral.per_seed[2], 1.0);
  EXPECT_DOUBLE_EQ(lateral.reported, 0.75);  // held on every seed
  EXPECT_DOUBLE_EQ(lateral.median, 1.0);
  EXPECT_EQ(Find(all, "push_max_Ns_open_loop.lateral").n, 0);  // not run
  // odometry: the two courses' mean per seed; seed 2 fell on one
  const SeedStatistic& pct = Find(all, "odometry_error_pct");
  EXPECT_DOUBLE_EQ(pct.per_seed[0], 2.0);
  EXPECT_TRUE(std::isnan(pct.per_seed[1]));
  EXPECT_DOUBLE_EQ(pct.per_seed[2], 4.0);
  EXPECT_EQ(pct.n, 2);
}

GTEST_TEST(SeedStatsTest, MetricsJsonAndTheReportCarryTheMedianAndThe95PercentInterval) {
  const EvalResult r = ThreeSeeds();
  const YAML::Node j = YAML::Load(FormatMetricsJson(r, ReportContext{}));
  const YAML::Node s = j["seed_statistics"]["com_error_y_mm.in_place"];
  ASSERT_TRUE(s.IsMap());
  EXPECT_DOUBLE_EQ(s["median"].as<double>(), 1.60);
  EXPECT_DOUBLE_EQ(s["ci95_lo"].as<double>(), 1.58);
  EXPECT_DOUBLE_EQ(s["ci95_hi"].as<double>(), 2.09);
  EXPECT_DOUBLE_EQ(s["coverage"].as<double>(), 0.75);
  EXPECT_EQ(s["seeds"].as<int>(), 3);
  EXPECT_EQ(s["per_seed"].size(), 3u);
  // a seed without a value is null
  EXPECT_TRUE(j["seed_statistics"]["com_error_y_mm.v10"]["per_seed"][1].IsNull());
  for (const char* key : {"forward_max_mps", "turn_max_dps", "push_max_Ns.lateral",
                          "push_max_Ns_half_speed_open_loop.backward", "odometry_error_deg"}) {
    EXPECT_TRUE(j["seed_statistics"][key].IsMap()) << key;
  }
  const std::string md = FormatReport(r, ReportContext{});
  EXPECT_NE(md.find("## Over the seeds: median and 95 % confidence"), std::string::npos);
  EXPECT_NE(md.find("| CoM y-error on the spot [mm] | 1.76 | 1.60 | 1.58 .. 2.09 | 75.0 % | "
                    "2.09 / 1.58 / 1.60 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("75 % (3 seeds)"), std::string::npos);
}

}  // namespace
}  // namespace lipmwalk::eval
