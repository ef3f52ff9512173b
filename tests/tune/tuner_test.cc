// End-to-end tuning runs on a 2 s scenario (label sim; about 20 short simulator runs).
#include "tune/tuner.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "config/params_yaml.h"
#include "eval/run_pool.h"
#include "test_files.h"
#include "tune/output.h"
#include "tune/study.h"

namespace lipmwalk::tune {
namespace {

using testing::ReadText;
using testing::TempDir;
using testing::WriteText;

const char* kSpec =
    "parameters:\n"
    "  - {key: pendulum.height_y, min: 0.24, max: 0.30}\n"
    "  - {key: pendulum.pivot_y, min: 0.045, max: 0.055}\n"
    "scenarios:\n"
    "  - {file: short.yaml, window_start_s: 1.0}\n"
    "objective: {com_error_y: 1.0, fall_penalty: 100.0}\n"
    "pso: {particles: 2, iterations: 1, seed: 5}\n";

struct SpecDir {
  SpecDir() : dir("tuner") {
    WriteText(dir.path / "short.yaml", testing::kShortScenario);
    WriteText(dir.path / "spec.yaml", kSpec);
  }
  std::string Spec() const { return (dir.path / "spec.yaml").string(); }
  TempDir dir;
};

GTEST_TEST(TunerTest, GenerationRatingsMatchSingleEvaluations) {
  const SpecDir d;
  const TuneSpec spec = LoadTuneSpec(d.Spec());
  const std::vector<Eigen::VectorXd> xs = {Eigen::Vector2d(0.262, 0.05),
                                           Eigen::Vector2d(0.28, 0.046)};
  const std::vector<Evaluation> parallel = EvaluateGeneration(spec, xs, 2);
  ASSERT_EQ(parallel.size(), 2u);
  for (std::size_t i = 0; i < xs.size(); ++i) {
    const Evaluation alone = EvaluateParameterSet(spec, xs[i]);
    ASSERT_TRUE(parallel[i].valid);
    // the same run on another thread: bit for bit the same
    EXPECT_EQ(parallel[i].value, alone.value);
    EXPECT_EQ(parallel[i].ratings[0].window_cycles, alone.ratings[0].window_cycles);
    // the window [1, 2) s holds 1 / 0.012 = 83 or 84 cycles of a run that did not fall
    EXPECT_FALSE(parallel[i].ratings[0].fell);
    EXPECT_NEAR(parallel[i].ratings[0].window_cycles, 83.5, 1.0);
    EXPECT_GT(parallel[i].ratings[0].com_error_y_mm, 0.0);
    EXPECT_EQ(parallel[i].value, parallel[i].com_error_y);
  }
}

GTEST_TEST(TunerTest, SameSeedSameEvaluationsWhateverTheThreadCount) {
  const SpecDir d;
  TuneSpec spec = LoadTuneSpec(d.Spec());
  spec.pso.iterations = 2;  // the second generation moves the swarm
  TuneOptions one, two;
  one.threads = 1;
  two.threads = 2;
  int generations = 0;
  two.on_generation = [&](int it, const TuneResult& so_far) {
    EXPECT_EQ(it, generations++);
    EXPECT_EQ(so_far.evaluations.size(), static_cast<std::size_t>(2 * (it + 1)));
  };
  const TuneResult a = RunTune(spec, one);
  const TuneResult b = RunTune(spec, two);
  EXPECT_EQ(generations, 2);
  ASSERT_EQ(a.evaluations.size(), 4u);
  EXPECT_EQ(EvaluationsCsv(spec, a), EvaluationsCsv(spec, b));
  EXPECT_EQ(BestParamsYaml(spec, a), BestParamsYaml(spec, b));
  // the best is the smallest rating of all
  for (const Evaluation& e : a.evaluations) EXPECT_GE(e.value, a.best().value);
  // generation 0 particle 0 holds the start values (the engine's defaults)
  EXPECT_EQ(a.pso.evaluations[0].x, SearchBounds(spec).start);
}

GTEST_TEST(TunerTest, CommandLineWritesTheThreeFilesReproducibly) {
  const SpecDir d;
  const std::string tool = testing::Env("LIPMWALK_BINARY_DIR") + "/bin/lipmwalk-tune ";
  const std::string out_a = (d.dir.path / "a").string(), out_b = (d.dir.path / "b").string();
  const std::string quiet = " 2> " + (d.dir.path / "log.txt").string() + " > /dev/null";
  ASSERT_EQ(std::system((tool + d.Spec() + " --out " + out_a + " --threads 2" + quiet).c_str()), 0)
      << ReadText(d.dir.path / "log.txt");
  ASSERT_EQ(std::system((tool + d.Spec() + " --out " + out_b + " --threads 1" + quiet).c_str()), 0)
      << ReadText(d.dir.path / "log.txt");
  const std::string csv = ReadText(d.dir.path / "a" / "evaluations.csv");
  EXPECT_EQ(csv, ReadText(d.dir.path / "b" / "evaluations.csv"));
  // a header and 2 particles x 1 iteration
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  const std::string report = ReadText(d.dir.path / "a" / "report.md");
  EXPECT_NE(report.find("## Best parameters"), std::string::npos);
  EXPECT_NE(report.find("- wall time: "), std::string::npos);
  // best.yaml sets both tuned parameters within their bounds
  Params p;
  config::ApplyParamsFile((d.dir.path / "a" / "best.yaml").string(), &p);
  EXPECT_GE(p.pendulum.height_y, 0.24);
  EXPECT_LE(p.pendulum.height_y, 0.30);
  EXPECT_GE(p.pendulum.pivot_y, 0.045);
  EXPECT_LE(p.pendulum.pivot_y, 0.055);

  // bad arguments and a bad spec: exit status 2 and 1
  EXPECT_EQ(WEXITSTATUS(std::system((tool + d.Spec() + quiet).c_str())), 2);  // no --out
  WriteText(d.dir.path / "bad.yaml", "parameters: [{key: nothing, min: 0, max: 1}]\n");
  EXPECT_EQ(WEXITSTATUS(std::system(
                (tool + (d.dir.path / "bad.yaml").string() + " --out " + out_a + quiet).c_str())),
            1);
  EXPECT_NE(ReadText(d.dir.path / "log.txt").find("bad.yaml:1:20: parameters[0].key"),
            std::string::npos)
      << ReadText(d.dir.path / "log.txt");
}

GTEST_TEST(TunerTest, AnInterruptedStudyResumedEqualsAnUninterruptedOne) {
  const SpecDir d;
  TuneSpec spec = LoadTuneSpec(d.Spec());
  spec.pso.iterations = 3;
  RunInfo info;
  info.command = "test";
  info.date = "2026-01-01T00:00:00Z";
  TuneOptions options;
  options.threads = 2;
  const std::string whole = (d.dir.path / "whole").string();
  const TuneResult uninterrupted = RunStudy(spec, whole, false, options, info);

  // stopped after generation 0, as SIGINT does
  const std::string part = (d.dir.path / "part").string();
  TuneOptions stopping = options;
  stopping.stop_requested = [] { return true; };
  try {
    RunStudy(spec, part, false, stopping, info);
    ADD_FAILURE() << "the study did not stop";
  } catch (const TuneInterrupted& e) {
    EXPECT_EQ(e.generations_done, 1);
  }
  // best.yaml already holds the best of generation 0; the final files are not written yet
  EXPECT_TRUE(std::filesystem::exists(d.dir.path / "part" / "best.yaml"));
  EXPECT_FALSE(std::filesystem::exists(d.dir.path / "part" / "evaluations.csv"));
  // a new study into it is refused
  EXPECT_THROW(RunStudy(spec, part, false, options, info), StudyError);

  // resumed: generations 1 and 2 are rated, generation 0 is not rated again
  TuneOptions resuming = options;
  std::vector<int> rated;
  resuming.on_rated = [&](int it, const std::vector<Eigen::VectorXd>&,
                          const std::vector<Evaluation>&) { rated.push_back(it); };
  const TuneResult resumed = RunStudy(spec, part, true, resuming, info);
  EXPECT_EQ(rated, (std::vector<int>{1, 2}));
  EXPECT_EQ(EvaluationsCsv(spec, resumed), EvaluationsCsv(spec, uninterrupted));
  EXPECT_EQ(BestParamsYaml(spec, resumed), BestParamsYaml(spec, uninterrupted));
  EXPECT_EQ(ReadText(d.dir.path / "part" / "evaluations.csv"),
            ReadText(d.dir.path / "whole" / "evaluations.csv"));
  EXPECT_EQ(ReadText(d.dir.path / "part" / "best.yaml"),
            ReadText(d.dir.path / "whole" / "best.yaml"));

  // a finished study extended by one generation: only that one is rated
  spec.pso.iterations = 4;
  rated.clear();
  const TuneResult extended = RunStudy(spec, part, true, resuming, info);
  EXPECT_EQ(rated, (std::vector<int>{3}));
  EXPECT_EQ(extended.evaluations.size(), 8u);
  // another seed is another study: its journal is refused
  spec.pso.seed = 6;
  EXPECT_THROW(RunStudy(spec, part, true, options, info), StudyError);
}

GTEST_TEST(TunerTest, CommandLineStopsOnSigintAndResumes) {
  const SpecDir d;
  const std::string tool = testing::Env("LIPMWALK_BINARY_DIR") + "/bin/lipmwalk-tune ";
  const std::string spec = d.Spec() + " --particles 4 --iterations 3 --threads 1";
  const std::string log = (d.dir.path / "log.txt").string();
  const std::string whole = (d.dir.path / "whole").string(), part = (d.dir.path / "part").string();
  ASSERT_EQ(std::system((tool + spec + " --out " + whole + " 2> " + log + " > /dev/null").c_str()),
            0)
      << ReadText(log);
  // SIGINT while generation 0 is rated (the header line is printed just before it)
  const std::string rc = (d.dir.path / "rc").string();
  const std::string script =
      tool + spec + " --out " + part + " 2> " + log +
      " > /dev/null & p=$!; until grep -q \" threads\" " + log +
      " 2> /dev/null; do sleep 0.005; done; kill -INT $p; wait $p; echo $? > " + rc;
  // (a shell without job control starts it with SIGINT ignored; the tool installs its handler)
  ASSERT_EQ(std::system(script.c_str()), 0);
  EXPECT_EQ(ReadText(rc), "130\n") << ReadText(log);
  EXPECT_NE(ReadText(log).find("continue with --resume"), std::string::npos) << ReadText(log);
  // without --resume the folder is refused (exit 1, naming --resume); with it the study ends
  EXPECT_EQ(WEXITSTATUS(std::system(
                (tool + spec + " --out " + part + " 2> " + log + " > /dev/null").c_str())),
            1);
  EXPECT_NE(ReadText(log).find("--resume"), std::string::npos) << ReadText(log);
  ASSERT_EQ(std::system(
                (tool + spec + " --out " + part + " --resume 2> " + log + " > /dev/null").c_str()),
            0)
      << ReadText(log);
  EXPECT_EQ(ReadText(d.dir.path / "part" / "evaluations.csv"),
            ReadText(d.dir.path / "whole" / "evaluations.csv"));
}

GTEST_TEST(TunerTest, SeedsAverageTheRatingOverNoiseSeeds) {
  const SpecDir d;
  const TuneSpec spec = LoadTuneSpec(d.Spec());
  const Eigen::VectorXd x = SearchBounds(spec).start;
  const TuneSpec two = WithNoiseSeeds(spec, 2);
  ASSERT_EQ(two.scenarios.size(), 2u);
  const Evaluation both = EvaluateParameterSet(two, x);
  // each seed alone: the scenario with that seed
  TuneSpec a = spec, b = spec;
  a.scenarios[0].noise_seed = 3;  // short.yaml's own seed
  b.scenarios[0].noise_seed = 4;
  const Evaluation ea = EvaluateParameterSet(a, x), eb = EvaluateParameterSet(b, x);
  EXPECT_NE(ea.com_error_y, eb.com_error_y);  // the seeds differ
  EXPECT_EQ(ea.com_error_y, EvaluateParameterSet(spec, x).com_error_y);
  EXPECT_NEAR(both.value, 0.5 * (ea.value + eb.value), 1e-12 * std::abs(both.value));
}

GTEST_TEST(TunerTest, EveryRunOfAStudyIsReportedOnceToTheProgress) {
  const SpecDir d;
  TuneSpec spec = LoadTuneSpec(d.Spec());
  spec.pso.iterations = 2;
  std::atomic<int> ran{0}, skipped{0};
  eval::RunObserver o;
  o.done = [&](int n, bool r) { (r ? ran : skipped) += n; };
  eval::SetRunObserver(o);
  TuneOptions options;
  options.threads = 2;
  std::vector<GenerationRecord> journal;
  options.on_rated = [&](int, const std::vector<Eigen::VectorXd>& xs,
                         const std::vector<Evaluation>& e) {
    journal.push_back({xs, e});
  };
  RunTune(spec, options);
  // particles x iterations x scenarios
  EXPECT_EQ(ran + skipped, 2 * 2 * 1);
  EXPECT_EQ(ran, 4);
  // resumed from the first generation: it is reported as done, not run
  ran = 0;
  skipped = 0;
  options.replay = {journal.front()};
  options.on_rated = {};
  RunTune(spec, options);
  EXPECT_EQ(ran, 2);
  EXPECT_EQ(skipped, 2);
  // a set the engine rejects (a negative pendulum height): its run counts as done, but not run
  ran = 0;
  skipped = 0;
  EvaluateGeneration(spec, {Eigen::Vector2d(0.262, 0.05), Eigen::Vector2d(-1.0, 0.05)}, 1);
  EXPECT_EQ(ran, 1);
  EXPECT_EQ(skipped, 1);
  eval::SetRunObserver({});
}

}  // namespace
}  // namespace lipmwalk::tune
