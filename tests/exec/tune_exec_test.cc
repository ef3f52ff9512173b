// The tuner's generation through the file executors (tuner.cc EvaluateGeneration with an
// installed executor): the same evaluations as its in-process threads, and a resumed generation
// reuses the results of the runs that finished.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "exec/executor.h"
#include "exec/job_file.h"
#include "tune/test_files.h"
#include "tune/tuner.h"

namespace lipmwalk::exec {
namespace {
namespace fs = std::filesystem;

const char* kSpec =
    "parameters:\n"
    "  - {key: pendulum.height_y, min: 0.24, max: 0.30}\n"
    "  - {key: pendulum.pivot_y, min: 0.045, max: 0.055}\n"
    "scenarios:\n"
    "  - {file: short.yaml, window_start_s: 1.0}\n"
    "objective: {com_error_y: 1.0, fall_penalty: 100.0}\n"
    "pso: {particles: 3, iterations: 1, seed: 5}\n";

void ExpectSameEvaluations(const std::vector<tune::Evaluation>& a,
                           const std::vector<tune::Evaluation>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE("position " + std::to_string(i));
    EXPECT_EQ(a[i].valid, b[i].valid);
    EXPECT_EQ(a[i].value, b[i].value);  // bit for bit
    ASSERT_EQ(a[i].ratings.size(), b[i].ratings.size());
    for (std::size_t s = 0; s < a[i].ratings.size(); ++s) {
      EXPECT_EQ(a[i].ratings[s].window_cycles, b[i].ratings[s].window_cycles);
      EXPECT_EQ(a[i].ratings[s].com_error_y_mm, b[i].ratings[s].com_error_y_mm);
      EXPECT_EQ(a[i].ratings[s].fell, b[i].ratings[s].fell);
    }
  }
}

GTEST_TEST(TuneExecTest, AGenerationThroughGnuParallelEqualsTheThreadsAndResumes) {
  const tune::testing::TempDir d("tune_exec");
  tune::testing::WriteText(d.path / "short.yaml", tune::testing::kShortScenario);
  tune::testing::WriteText(d.path / "spec.yaml", kSpec);
  const tune::TuneSpec spec = tune::LoadTuneSpec((d.path / "spec.yaml").string());
  // two positions and a repeat of the first (one job, rated twice)
  const std::vector<Eigen::VectorXd> xs = {
      Eigen::Vector2d(0.262, 0.05), Eigen::Vector2d(0.28, 0.046), Eigen::Vector2d(0.262, 0.05)};
  const std::vector<tune::Evaluation> threads = tune::EvaluateGeneration(spec, xs, 2);
  ASSERT_TRUE(threads[0].valid);
  EXPECT_NE(threads[0].value, threads[1].value);  // the positions differ: not vacuous

  ExecOptions o;
  o.executor = "parallel";
  o.jobs_dir = (d.path / "jobs").string();
  o.worker = LIPMWALK_JOB_WORKER;
  o.wait_timeout_s = 240.0;
  InstallExecutor(o);
  const std::vector<tune::Evaluation> via_parallel = tune::EvaluateGeneration(spec, xs, 2);
  ExpectSameEvaluations(via_parallel, threads);
  int jobs = 0;
  for (const auto& e : fs::directory_iterator(fs::path(o.jobs_dir) / "jobs")) {
    jobs += e.path().extension() == ".job" ? 1 : 0;
  }
  EXPECT_EQ(jobs, 2);  // the repeated position ran once
  // the generation again (a resumed study): every run is found, none reaches the worker
  o.worker = "/bin/false";
  InstallExecutor(o);
  ExpectSameEvaluations(tune::EvaluateGeneration(spec, xs, 2), threads);
  InstallExecutor(ExecOptions{});
}

// --seeds K through an executor: each seed's run is its own job with its own seed (on main
// 781481a the job text kept the scenario's seed, so the K copies were one job on one seed and the
// rating differed from the threads')
GTEST_TEST(TuneExecTest, NoiseSeedsThroughAnExecutorAreTheirOwnRunsAsInTheThreads) {
  const tune::testing::TempDir d("tune_exec_seeds");
  tune::testing::WriteText(d.path / "short.yaml", tune::testing::kShortScenario);
  tune::testing::WriteText(d.path / "spec.yaml", kSpec);
  const tune::TuneSpec spec =
      tune::WithNoiseSeeds(tune::LoadTuneSpec((d.path / "spec.yaml").string()), 2);
  ASSERT_EQ(spec.scenarios.size(), 2u);
  const std::vector<Eigen::VectorXd> xs = {Eigen::Vector2d(0.262, 0.05)};
  const std::vector<tune::Evaluation> threads = tune::EvaluateGeneration(spec, xs, 2);
  ASSERT_TRUE(threads[0].valid);
  // the two seeds measure different errors: not vacuous
  EXPECT_NE(threads[0].ratings[0].com_error_y_mm, threads[0].ratings[1].com_error_y_mm);

  ExecOptions o;
  o.executor = "local";
  o.jobs_dir = (d.path / "jobs").string();
  InstallExecutor(o);
  const std::vector<tune::Evaluation> via_files = tune::EvaluateGeneration(spec, xs, 2);
  InstallExecutor(ExecOptions{});
  ExpectSameEvaluations(via_files, threads);
  int jobs = 0;
  for (const auto& e : fs::directory_iterator(fs::path(o.jobs_dir) / "jobs")) {
    jobs += e.path().extension() == ".job" ? 1 : 0;
  }
  EXPECT_EQ(jobs, 2);  // one per seed
}

}  // namespace
}  // namespace lipmwalk::exec
