#include "eval/run_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace lipmwalk::eval {
namespace {

RunSpec Walk(const std::string& name, double duration, double vx, std::uint64_t seed) {
  RunSpec spec;
  spec.name = name;
  spec.group = "test";
  spec.yaml = "duration_s: " + YamlNumber(duration) + "\nseed: " + std::to_string(seed) +
              "\nnoise: default\ncommands:\n  - {t: 0, mode: stand}\n  - {t: 0.5, mode: speed, "
              "vx: " +
              YamlNumber(vx) + "}\n";
  return spec;
}

GTEST_TEST(RunPoolTest, ForEachInParallelCallsEveryIndexOnceAndRethrows) {
  std::vector<std::atomic<int>> calls(37);
  ForEachInParallel(37, 4, [&](int i) { ++calls[i]; });
  for (const std::atomic<int>& c : calls) EXPECT_EQ(c.load(), 1);
  ForEachInParallel(0, 2, [](int) { FAIL(); });
  EXPECT_THROW(ForEachInParallel(5, 2,
                                 [](int i) {
                                   if (i == 3) throw std::runtime_error("three");
                                 }),
               std::runtime_error);
  EXPECT_THROW(ForEachInParallel(1, 0, [](int) {}), std::invalid_argument);
}

GTEST_TEST(RunPoolTest, ParallelRunsEqualSerialRunsInTheOrderOfTheSpecs) {
  std::vector<RunSpec> specs;
  for (int i = 0; i < 5; ++i) specs.push_back(Walk("w" + std::to_string(i), 1.0 + 0.2 * i, 0.1, i));
  const std::vector<RunOutcome> parallel = RunAll(specs, 3);
  ASSERT_EQ(parallel.size(), specs.size());
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const RunOutcome serial = RunOne(specs[i]);
    // each run owns its simulator and seed: bit-identical whatever the thread
    EXPECT_EQ(parallel[i].result.cycles, serial.result.cycles);
    EXPECT_EQ(parallel[i].result.gt_final_pose.x, serial.result.gt_final_pose.x);
    EXPECT_EQ(parallel[i].result.gt_final_pose.y, serial.result.gt_final_pose.y);
    EXPECT_EQ(parallel[i].result.odometry_final_pose.x, serial.result.odometry_final_pose.x);
    EXPECT_EQ(parallel[i].gt_path_length_m, serial.gt_path_length_m);
  }
  // the order of the specs: durations grow
  for (std::size_t i = 1; i < parallel.size(); ++i) {
    EXPECT_GT(parallel[i].result.cycles, parallel[i - 1].result.cycles);
  }
  EXPECT_EQ(RunAll({}, 2).size(), 0u);
  EXPECT_THROW(RunAll(specs, 0), std::invalid_argument);
}

GTEST_TEST(RunPoolTest, SeriesSampleAndPathComeFromTheCycles) {
  RunSpec spec = Walk("w", 2.0, 0.1, 1);
  spec.keep_series = true;
  spec.sample_time_s = 1.0;
  const RunOutcome o = RunOne(spec);
  ASSERT_EQ(static_cast<int>(o.series.size()), o.result.cycles);
  // the sample is the series' pose at the first cycle at or after 1.0 s
  for (const SeriesSample& x : o.series) {
    if (x.t + 5e-7 >= 1.0) {
      EXPECT_EQ(x.X_0T.x, o.sampled_pose.x);
      EXPECT_EQ(x.X_0T.theta, o.sampled_pose.theta);
      break;
    }
  }
  // the sampled path is at least the chord from the start to the last position
  const Pose2& last = o.series.back().X_0T;
  EXPECT_GE(o.gt_path_length_m, std::hypot(last.x, last.y) - 1e-12);
  // nothing asked: no sample, no series
  const RunOutcome plain = RunOne(Walk("w", 0.6, 0.0, 1));
  EXPECT_TRUE(std::isnan(plain.sampled_pose.x));
  EXPECT_TRUE(plain.series.empty());
}

GTEST_TEST(RunPoolTest, AFailingRunIsReportedWithItsName) {
  std::vector<RunSpec> specs = {Walk("good", 0.6, 0.0, 1), Walk("good2", 0.6, 0.0, 2)};
  RunSpec bad = Walk("bad_params", 0.6, 0.0, 1);
  bad.yaml += "params: {planner: {no_such_key: 1}}\n";
  specs.push_back(bad);
  try {
    RunAll(specs, 2);
    ADD_FAILURE() << "RunAll did not throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad_params"), std::string::npos) << e.what();
  }
  EXPECT_GE(DefaultWorkers(), 1);
}

}  // namespace
}  // namespace lipmwalk::eval
