// The ablation table (ablation.h): a difference within noise when the seed intervals overlap,
// beyond it when they do not, no verdict from one seed; metrics.json read back.
#include "eval/ablation.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

namespace lipmwalk::eval {
namespace {

MetricOverSeeds M(double median, double lo, double hi, int seeds) {
  return MetricOverSeeds{median, median, lo, hi, seeds, NAN};
}

GTEST_TEST(AblationTest, OverlappingIntervalsAreWithinNoise) {
  // issue 15's CoM y-error of the defaults on seeds 1-3 (2.09 / 1.58 / 1.60 mm): range 1.58..2.09
  const MetricOverSeeds base = M(1.60, 1.58, 2.09, 3);
  EXPECT_EQ(CompareToBaseline(base, M(1.96, 1.90, 2.30, 3)), NoiseVerdict::kWithinNoise);
  EXPECT_EQ(CompareToBaseline(base, M(0.80, 0.62, 0.87, 3)), NoiseVerdict::kLower);
  EXPECT_EQ(CompareToBaseline(base, M(3.00, 2.50, 3.10, 3)), NoiseVerdict::kHigher);
  // touching ends overlap
  EXPECT_EQ(CompareToBaseline(base, M(2.5, 2.09, 2.8, 3)), NoiseVerdict::kWithinNoise);
  // one seed: no interval, no verdict, however large the difference
  EXPECT_EQ(CompareToBaseline(base, M(9.0, 9.0, 9.0, 1)), NoiseVerdict::kOneSeed);
  EXPECT_EQ(CompareToBaseline(base, M(NAN, NAN, NAN, 0)), NoiseVerdict::kNotMeasured);
  // pushes: per-seed values on the bisection grid; one grid step apart is not beyond noise
  MetricOverSeeds push = M(3.25, 3.25, 3.25, 3), next = M(3.375, 3.375, 3.375, 3);
  EXPECT_EQ(CompareToBaseline(push, next), NoiseVerdict::kHigher);  // no resolution known
  push.resolution = next.resolution = 0.125;
  EXPECT_EQ(CompareToBaseline(push, next), NoiseVerdict::kWithinNoise);
  EXPECT_EQ(CompareToBaseline(push, M(3.5, 3.5, 3.5, 3)), NoiseVerdict::kHigher);
}

GTEST_TEST(AblationTest, APairedDifferenceIsWithinNoiseWhenItsIntervalContainsZero) {
  // case - nominal on the same 3 seeds
  EXPECT_EQ(PairedVerdict(PairedDifference({1.1, 1.3, 1.0}, {1.0, 1.0, 1.2})),
            NoiseVerdict::kWithinNoise);  // {0.1, 0.3, -0.2}
  EXPECT_EQ(PairedVerdict(PairedDifference({1.1, 1.3, 1.4}, {1.0, 1.0, 1.2})),
            NoiseVerdict::kHigher);  // {0.1, 0.3, 0.2}: above 0
  EXPECT_EQ(PairedVerdict(PairedDifference({0.9, 0.7, 1.0}, {1.0, 1.0, 1.2})),
            NoiseVerdict::kLower);
  EXPECT_EQ(PairedVerdict(PairedDifference({2.0}, {1.0})), NoiseVerdict::kOneSeed);
  EXPECT_EQ(PairedVerdict(PairedDifference({}, {})), NoiseVerdict::kNotMeasured);
  // pushes on a 0.125 N s grid: one grid step on every seed is not beyond noise, two are
  const SampleStatistic step = PairedDifference({3.375, 3.375, 3.5}, {3.25, 3.25, 3.375});
  EXPECT_EQ(PairedVerdict(step), NoiseVerdict::kHigher);
  EXPECT_EQ(PairedVerdict(step, 0.125), NoiseVerdict::kWithinNoise);
  EXPECT_EQ(PairedVerdict(PairedDifference({3.5, 3.5, 3.625}, {3.25, 3.25, 3.375}), 0.125),
            NoiseVerdict::kHigher);
}

GTEST_TEST(AblationTest, TheTableMarksEachOverlayAgainstTheBaseline) {
  std::map<std::string, MetricOverSeeds> base, a, b;
  base["com_error_y_mm.in_place"] = M(1.60, 1.58, 2.09, 3);
  a["com_error_y_mm.in_place"] = M(0.80, 0.62, 0.87, 3);
  b["com_error_y_mm.in_place"] = M(2.0, 2.0, 2.0, 1);
  base["push_max_Ns.lateral"] = M(3.25, 3.25, 3.375, 3);
  a["push_max_Ns.lateral"] = M(3.375, 3.25, 3.5, 3);
  const std::string md = FormatAblationTable({"defaults", "a", "b"}, {base, a, b});
  EXPECT_NE(md.find("| metric | defaults | a | b | a vs defaults | b vs defaults |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| com_error_y_mm.in_place | 1.60 [1.58 .. 2.09] | 0.80 [0.62 .. 0.87] | 2.00 "
                    "| lower (beyond noise) | one seed |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| push_max_Ns.lateral | 3.250 [3.250 .. 3.375] | 3.375 [3.250 .. 3.500] | "
                    "n/a | within noise | not measured |"),
            std::string::npos)
      << md;
  EXPECT_THROW(FormatAblationTable({"x"}, {}), std::invalid_argument);
}

GTEST_TEST(AblationTest, SeedStatisticsAreReadFromMetricsJson) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("ablation_" + std::to_string(::getpid()) + ".json"))
                               .string();
  std::ofstream(path) << "{\"forward_max_mps\": 0.4, \"seed_statistics\": {\"what\": \"text\", "
                         "\"forward_max_mps\": {\"reported\": 0.39, \"median\": 0.4, \"ci95_lo\": "
                         "0.38, \"ci95_hi\": 0.41, \"coverage\": 0.75, \"seeds\": 3, \"per_seed\": "
                         "[0.38, 0.4, 0.41]}, \"odometry_error_pct\": {\"reported\": null, "
                         "\"median\": null, \"ci95_lo\": null, \"ci95_hi\": null, \"coverage\": "
                         "null, \"seeds\": 0, \"per_seed\": [null]}}}\n";
  const std::map<std::string, MetricOverSeeds> m = ReadSeedStatistics(path);
  ASSERT_EQ(m.count("forward_max_mps"), 1u);
  EXPECT_DOUBLE_EQ(m.at("forward_max_mps").ci95_lo, 0.38);
  EXPECT_EQ(m.at("forward_max_mps").seeds, 3);
  EXPECT_TRUE(std::isnan(m.at("odometry_error_pct").median));
  // a balance evaluation's statistics (the closed loop's)
  std::ofstream(path)
      << "{\"balance\": {\"statistics\": [{\"key\": \"com_error_y.on_the_spot\", "
         "\"closed\": {\"n\": 5, \"falls\": 0, \"median\": 4.64, \"ci95_lo\": 2.46, "
         "\"ci95_hi\": 5.54}, \"open\": {\"n\": 5, \"median\": 7.8}}]}}\n";
  const std::map<std::string, MetricOverSeeds> b = ReadSeedStatistics(path);
  ASSERT_EQ(b.count("balance.com_error_y.on_the_spot"), 1u);
  EXPECT_DOUBLE_EQ(b.at("balance.com_error_y.on_the_spot").median, 4.64);
  EXPECT_DOUBLE_EQ(b.at("balance.com_error_y.on_the_spot").ci95_hi, 5.54);
  EXPECT_EQ(b.at("balance.com_error_y.on_the_spot").seeds, 5);
  const std::string md = FormatAblationTable({"main", "x"}, {b, b});
  EXPECT_NE(md.find("| balance.com_error_y.on_the_spot | 4.64 [2.46 .. 5.54] | 4.64 [2.46 .. 5.54] "
                    "| within noise |"),
            std::string::npos)
      << md;
  EXPECT_EQ(md.find("forward_max_mps"), std::string::npos) << md;  // in neither: no row
  std::ofstream(path) << "{\"forward_max_mps\": 0.4}\n";
  EXPECT_THROW(ReadSeedStatistics(path), std::runtime_error);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace lipmwalk::eval
