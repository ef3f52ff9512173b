#include "tune/output.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <sstream>

#include "config/params_yaml.h"
#include "test_files.h"

namespace lipmwalk::tune {
namespace {

using testing::TempDir;
using testing::WriteText;

// A spec and a made-up result of 2 particles x 2 iterations (no simulation).
struct Fixture {
  Fixture() : dir("output") {
    WriteText(dir.path / "walk.yaml", testing::kForwardScenario);
    spec = ParseTuneSpec(
        "parameters:\n"
        "  - {key: pendulum.height_y, min: 0.2, max: 0.4}\n"
        "  - {key: observer.max_error, min: 0.001, max: 0.02}\n"
        "base_params: {stance: {torso_pitch: 0.05}}\n"
        "scenarios: [{file: walk.yaml}]\n"
        "pso: {particles: 2, iterations: 2, seed: 4}\n",
        "spec.yaml", dir.path.string());
    const double xs[4][2] = {
        {0.262, 0.01}, {0.3333333333333333, 0.005}, {0.25, 0.0123}, {0.4, 0.02}};
    const double com_errors[4] = {5.5, 3.25, 2.1, 0.0};  // ratings 5.5, 122, 2.1, invalid
    for (int k = 0; k < 4; ++k) {
      ScenarioRating r;
      r.com_error_y_mm = com_errors[k];
      r.window_cycles = 333;
      if (k == 1) {  // fell at 6.5 s of 8: factor 1 + 1.5 / 8
        r.fell = true;
        r.fall_time_s = 6.5;
        r.fall_factor = 1.1875;
      }
      result.evaluations.push_back(k == 3 ? InvalidEvaluation(spec, "rejected")
                                          : CombineRatings(spec, {r}));
      result.pso.evaluations.push_back(
          {k / 2, k % 2, Eigen::Vector2d(xs[k][0], xs[k][1]), result.evaluations.back().value});
    }
    result.pso.best_index = 2;
    result.pso.best_value_per_iteration = {5.5, 2.1};
    info.command = "lipmwalk-tune spec.yaml --out x";
    info.date = "2024-01-02T03:04:05Z";
    info.wall_time_s = 12.34;
    info.threads = 2;
  }
  TempDir dir;
  TuneSpec spec;
  TuneResult result;
  RunInfo info;
};

std::vector<std::vector<std::string>> Cells(const std::string& csv) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(csv);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> row;
    std::string cell;
    std::istringstream l(line);
    while (std::getline(l, cell, ',')) row.push_back(cell);
    if (!line.empty() && line.back() == ',') row.push_back("");
    rows.push_back(row);
  }
  return rows;
}

GTEST_TEST(TuneOutputTest, EvaluationsCsvHasOneRowPerEvaluationWithExactNumbers) {
  const Fixture f;
  const auto rows = Cells(EvaluationsCsv(f.spec, f.result));
  ASSERT_EQ(rows.size(), 5u);
  const std::vector<std::string> header = {"iteration",
                                           "particle",
                                           "pendulum.height_y",
                                           "observer.max_error",
                                           "objective",
                                           "com_error_y",
                                           "speed_error",
                                           "fall_penalty",
                                           "valid",
                                           "walk.com_error_y_mm",
                                           "walk.speed_error_mm_s",
                                           "walk.fell",
                                           "walk.fall_time_s",
                                           "walk.window_cycles"};
  EXPECT_EQ(rows[0], header);
  for (std::size_t k = 1; k < rows.size(); ++k) {
    ASSERT_EQ(rows[k].size(), header.size()) << "row " << k;
    const PsoEvaluation& e = f.result.pso.evaluations[k - 1];
    EXPECT_EQ(std::stoi(rows[k][0]), e.iteration);
    EXPECT_EQ(std::stoi(rows[k][1]), e.particle);
    EXPECT_EQ(std::strtod(rows[k][2].c_str(), nullptr), e.x[0]);  // every digit kept
    EXPECT_EQ(std::strtod(rows[k][3].c_str(), nullptr), e.x[1]);
    EXPECT_EQ(std::strtod(rows[k][4].c_str(), nullptr), f.result.evaluations[k - 1].value);
  }
  EXPECT_EQ(rows[2][11], "1");    // fell
  EXPECT_EQ(rows[2][12], "6.5");  // at
  EXPECT_EQ(rows[1][12], "");     // no fall, no time
  EXPECT_EQ(rows[4][8], "0");     // invalid
  EXPECT_EQ(rows[4][9], "");
}

GTEST_TEST(TuneOutputTest, BestYamlIsAnOverlayTheConfigLoaderAccepts) {
  const Fixture f;
  const std::string text = BestFile(f.spec, f.result, f.info);
  EXPECT_EQ(text.rfind("# lipmwalk-tune: the best parameter set of spec.yaml\n", 0), 0u);
  EXPECT_NE(text.find("# objective 2.1 (start values: 5.5), iteration 1, particle 0"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("# date 2024-01-02T03:04:05Z"), std::string::npos);
  Params p;
  config::ApplyParamsText(text, "best.yaml", &p);
  EXPECT_EQ(p.pendulum.height_y, 0.25);  // the best set, exactly
  EXPECT_EQ(p.observer.max_error, 0.0123);
  EXPECT_EQ(p.stance.torso_pitch, 0.05);  // with base_params
  // the same overlay as a file, after the defaults
  WriteText(f.dir.path / "best.yaml", text);
  const std::vector<std::string> files = {config::DefaultParamFiles()[0],
                                          (f.dir.path / "best.yaml").string()};
  EXPECT_EQ(config::LoadParams(files).observer.max_error, 0.0123);
}

GTEST_TEST(TuneOutputTest, ReportShowsProgressParametersAndWallTime) {
  const Fixture f;
  const std::string md = ReportMarkdown(f.spec, f.result, f.info);
  for (const char* part :
       {"# lipmwalk-tune: spec.yaml", "- wall time: 12.3 s", "- threads: 2",
        "## Best value per iteration", "| 0 | 5.5000 | 5.5000 |", "| 1 | 2.1000 | 2.1000 |",
        "## Best parameters", "| pendulum.height_y | m | 0.2 | 0.4 | 0.262 | 0.25 | -0.012 |",
        "## Rating per scenario", "| walk | 1 | 4 - 8 | 5.50 -> 2.10 |",
        "1 of 4 parameter sets were rejected", "1 runs fell", "## Spec", "torso_pitch: 0.05"}) {
    EXPECT_NE(md.find(part), std::string::npos) << "missing '" << part << "' in\n" << md;
  }
}

GTEST_TEST(TuneOutputTest, WritesTheThreeFiles) {
  const Fixture f;
  const TempDir out("written");
  WriteTuneOutputs((out.path / "sub").string(), f.spec, f.result, f.info);
  EXPECT_EQ(testing::ReadText(out.path / "sub" / "evaluations.csv"),
            EvaluationsCsv(f.spec, f.result));
  EXPECT_EQ(testing::ReadText(out.path / "sub" / "best.yaml"), BestFile(f.spec, f.result, f.info));
  EXPECT_EQ(testing::ReadText(out.path / "sub" / "report.md"),
            ReportMarkdown(f.spec, f.result, f.info));
  EXPECT_EQ(UtcNow().size(), std::string("2024-01-02T03:04:05Z").size());
}

// --seeds 3: each set's rating per seed, whose mean is its rating, and the report's section
GTEST_TEST(OutputTest, ThePerSeedRatingsAverageToTheRatingAndTheReportGivesTheirInterval) {
  Fixture f;
  const TuneSpec spec = WithNoiseSeeds(f.spec, 3);
  ASSERT_EQ(spec.scenarios.size(), 3u);
  // the start rates 5.0 / 4.0 / 6.0 on the three seeds, the best 2.0 / 1.5 / 4.5
  const auto make = [&](double a, double b, double c) {
    std::vector<ScenarioRating> r(3);
    r[0].com_error_y_mm = a;
    r[1].com_error_y_mm = b;
    r[2].com_error_y_mm = c;
    return CombineRatings(spec, r);
  };
  TuneResult result;
  result.evaluations = {make(5.0, 4.0, 6.0), make(2.0, 1.5, 4.5)};
  result.pso.evaluations = {{0, 0, Eigen::Vector2d(0.262, 0.01), result.evaluations[0].value},
                            {0, 1, Eigen::Vector2d(0.25, 0.0123), result.evaluations[1].value}};
  result.pso.best_index = 1;
  result.pso.best_value_per_iteration = {result.evaluations[1].value};
  const std::vector<double> start = RatingPerSeed(spec, result.evaluations[0]);
  ASSERT_EQ(start.size(), 3u);
  EXPECT_NEAR(start[0], 5.0, 1e-12);
  EXPECT_NEAR(start[1], 4.0, 1e-12);
  EXPECT_NEAR(start[2], 6.0, 1e-12);
  EXPECT_NEAR((start[0] + start[1] + start[2]) / 3.0, result.evaluations[0].value, 1e-12);
  EXPECT_TRUE(RatingPerSeed(spec, InvalidEvaluation(spec, "no")).empty());
  EXPECT_TRUE(RatingPerSeed(f.spec, result.evaluations[0]).size() == 1u ||
              RatingPerSeed(f.spec, result.evaluations[0]).empty());
  const std::string md = ReportMarkdown(spec, result, f.info);
  EXPECT_NE(md.find("## Over the noise seeds (start and best)"), std::string::npos) << md;
  // 3 seeds: the interval is their range (coverage 75 %)
  EXPECT_NE(md.find("| start | 5.0000 / 4.0000 / 6.0000 | 5.0000 | 4.0000 .. 6.0000 | 75.0 % |"),
            std::string::npos)
      << md;
  EXPECT_NE(
      md.find("| best - start | -3.0000 / -2.5000 / -1.5000 | -2.5000 | -3.0000 .. -1.5000 |"),
      std::string::npos)
      << md;
  EXPECT_NE(md.find("better than the start on 3 of 3 seeds"), std::string::npos);
  // one seed: no such section
  EXPECT_EQ(ReportMarkdown(f.spec, f.result, f.info).find("Over the noise seeds"),
            std::string::npos);
}

}  // namespace
}  // namespace lipmwalk::tune
