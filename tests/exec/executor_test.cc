#include "exec/executor.h"

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "exec/exec_test_util.h"
#include "exec/job_file.h"

namespace lipmwalk::exec {
namespace {
namespace fs = std::filesystem;

std::vector<eval::RunSpec> Study() {
  std::vector<eval::RunSpec> specs = {Walk("a", 0.1, 1), Walk("b", 0.15, 2), Walk("c", 0.05, 3),
                                      Walk("d", 0.1, 4)};
  specs[1].window_from_s = 1.0;
  specs[1].window_to_s = 1.8;
  specs[2].sample_time_s = 1.5;
  specs[3].keep_series = true;
  return specs;
}

ExecOptions Options(const std::string& executor, const std::string& dir) {
  ExecOptions o;
  o.executor = executor;
  o.jobs_dir = dir;
  o.worker = LIPMWALK_JOB_WORKER;
  o.wait_timeout_s = 240.0;  // never hang the test
  return o;
}

void ExpectSameOutcomes(const std::vector<eval::RunOutcome>& a,
                        const std::vector<eval::RunOutcome>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE("run " + std::to_string(i));
    ExpectSameOutcome(a[i], b[i], /*with_timing=*/false);
  }
}

GTEST_TEST(ExecutorTest, LocalFilesAndGnuParallelGiveTheThreadPoolsOutcomes) {
  const std::vector<eval::RunSpec> specs = Study();
  const std::vector<eval::RunOutcome> threads = eval::RunAllInProcess(specs, 2);
  ASSERT_EQ(threads.size(), specs.size());
  // the runs differ: the comparison below is not vacuous
  EXPECT_NE(threads[0].result.gt_final_pose.x, threads[1].result.gt_final_pose.x);
  EXPECT_EQ(threads[3].series.size(), static_cast<std::size_t>(threads[3].result.cycles));
  EXPECT_FALSE(std::isnan(threads[2].sampled_pose.x));
  EXPECT_EQ(threads[1].result.window.from_s, 1.0);

  const std::string local_dir = TempDir("exec_local");
  ExpectSameOutcomes(MakeExecutor(Options("local", local_dir))->Run(specs, 2), threads);

  // GNU parallel through its ssh login mechanism with ":" (this machine, no ssh): -S :
  const std::string dir = TempDir("exec_parallel");
  WriteFileAtomic(dir + "/hosts", "2/:\n");
  ExecOptions o = Options("parallel", dir);
  o.sshloginfile = dir + "/hosts";
  ExpectSameOutcomes(MakeExecutor(o)->Run(specs, 2), threads);
  // every run went through a job file and GNU parallel's job log
  std::string joblog;  // logs/parallel-<pid>-<call>.joblog
  for (const auto& e : fs::directory_iterator(dir + "/logs")) {
    if (e.path().extension() == ".joblog") joblog += ReadFile(e.path().string());
  }
  for (const eval::RunSpec& s : specs) {
    EXPECT_TRUE(IsComplete(JobPath(dir, s.name))) << s.name;
    EXPECT_NE(joblog.find(JobPath(dir, s.name)), std::string::npos) << joblog;
  }
  fs::remove_all(local_dir);
  fs::remove_all(dir);
}

GTEST_TEST(ExecutorTest, AFinishedJobIsNotRerun) {
  const std::string dir = TempDir("exec_rerun");
  std::vector<eval::RunSpec> specs = Study();
  specs.resize(2);
  ExecOptions o = Options("parallel", dir);
  const std::vector<eval::RunOutcome> first = MakeExecutor(o)->Run(specs, 2);
  const fs::file_time_type written = fs::last_write_time(ResultPath(dir, "a"));
  // a worker that fails on anything it is given: nothing may reach it
  o.worker = "/bin/false";
  const std::vector<eval::RunOutcome> second = MakeExecutor(o)->Run(specs, 2);
  ASSERT_EQ(second.size(), first.size());
  for (std::size_t i = 0; i < first.size(); ++i) ExpectSameOutcome(first[i], second[i]);
  EXPECT_EQ(fs::last_write_time(ResultPath(dir, "a")), written);
  // the worker itself skips a complete job
  EXPECT_EQ(RunProcess({LIPMWALK_JOB_WORKER, JobPath(dir, "a")}, dir + "/worker.log", 60.0), 0);
  EXPECT_NE(ReadFile(dir + "/worker.log").find("already complete"), std::string::npos);
  EXPECT_EQ(fs::last_write_time(ResultPath(dir, "a")), written);
  // a third job added to the study: only it runs (the failing worker proves it is tried)
  specs.push_back(Walk("e", 0.1, 5));
  try {
    MakeExecutor(o)->Run(specs, 2);
    FAIL() << "the new job did not reach the worker";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("run e: no complete result"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(fs::last_write_time(ResultPath(dir, "a")), written);
  fs::remove_all(dir);
}

// A counter in place of the progress line (progress.h installs itself the same way).
struct RunCounter {
  RunCounter() {
    eval::RunObserver o;
    o.planned = [this](int n) { planned += n; };
    o.done = [this](int n, bool ran) { (ran ? ran_ : skipped) += n; };
    eval::SetRunObserver(o);
  }
  ~RunCounter() { eval::SetRunObserver({}); }
  std::atomic<int> planned{0}, ran_{0}, skipped{0};
};

GTEST_TEST(ExecutorTest, EveryExecutorReportsItsRunsToTheProgressOnce) {
  std::vector<eval::RunSpec> specs = Study();
  specs.resize(3);
  {
    const RunCounter count;  // the thread pool through RunAll
    eval::RunAll(specs, 2);
    EXPECT_EQ(count.planned, 3);
    EXPECT_EQ(count.ran_, 3);
    EXPECT_EQ(count.skipped, 0);
  }
  for (const std::string kind : {"local", "parallel"}) {
    SCOPED_TRACE(kind);
    const std::string dir = TempDir("exec_progress");
    const std::unique_ptr<Executor> executor = MakeExecutor(Options(kind, dir));
    {
      const RunCounter count;
      executor->Run(specs, 2);
      EXPECT_EQ(count.ran_, 3);  // GNU parallel: the result files that appeared
      EXPECT_EQ(count.skipped, 0);
    }
    {
      const RunCounter count;  // again: every result is there, nothing runs
      executor->Run(specs, 2);
      EXPECT_EQ(count.ran_, 0);
      EXPECT_EQ(count.skipped, 3);
    }
    fs::remove_all(dir);
  }
}

GTEST_TEST(ExecutorTest, AFailedRunIsNamedWithItsMessageAndTheOthersFinish) {
  const std::string dir = TempDir("exec_fail");
  std::vector<eval::RunSpec> specs = {Walk("good", 0.1, 1), Walk("bad", 0.1, 2)};
  specs[1].yaml = "duration_s: [not, a, number]\n";
  try {
    MakeExecutor(Options("parallel", dir))->Run(specs, 2);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("run bad: ", 0), 0u) << what;
    EXPECT_NE(what.find("duration_s"), std::string::npos) << what;  // the scenario's own error
  }
  EXPECT_TRUE(IsComplete(JobPath(dir, "good")));
  fs::remove_all(dir);
}

GTEST_TEST(ExecutorTest, RunAllUsesTheInstalledExecutorUntilLocalIsRestored) {
  const std::string dir = TempDir("exec_install");
  std::vector<eval::RunSpec> specs = Study();
  specs.resize(2);
  InstallExecutor(Options("parallel", dir));
  const std::vector<eval::RunOutcome> via_files = eval::RunAll(specs, 2);
  EXPECT_TRUE(IsComplete(JobPath(dir, "a")));
  InstallExecutor(ExecOptions{});  // local, no jobs folder: the thread pool again
  fs::remove_all(dir);
  const std::vector<eval::RunOutcome> in_process = eval::RunAll(specs, 2);
  EXPECT_FALSE(fs::exists(dir));
  ExpectSameOutcomes(via_files, in_process);
  EXPECT_THROW(InstallExecutor(Options("slurm", "")), std::invalid_argument);
}

GTEST_TEST(ExecutorTest, CallsFromSeveralThreadsAtOnceKeepTheirOwnFiles) {
  // the population calls RunAll from one thread per robot: one executor, concurrent calls
  const std::string dir = TempDir("exec_threads");
  const std::vector<eval::RunSpec> specs = Study();
  const std::unique_ptr<Executor> executor = MakeExecutor(Options("parallel", dir));
  std::vector<std::vector<eval::RunOutcome>> got(specs.size());
  eval::ForEachInParallel(static_cast<int>(specs.size()), 4,
                          [&](int i) { got[i] = executor->Run({specs[i]}, 1); });
  const std::vector<eval::RunOutcome> threads = eval::RunAllInProcess(specs, 2);
  for (std::size_t i = 0; i < specs.size(); ++i) {
    ASSERT_EQ(got[i].size(), 1u);
    ExpectSameOutcome(got[i][0], threads[i], /*with_timing=*/false);
  }
  int lists = 0;
  for (const auto& e : fs::directory_iterator(dir + "/logs")) {
    lists += e.path().extension() == ".list" ? 1 : 0;
  }
  EXPECT_EQ(lists, 4);
  fs::remove_all(dir);
}

GTEST_TEST(ExecutorTest, ATimeoutKillsTheChild) {
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(RunProcess({"sleep", "30"}, "", 0.3), 128 + SIGTERM);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
  EXPECT_EQ(RunProcess({"no-such-program-lipmwalk"}, "", 5.0), -1);
  EXPECT_EQ(RunProcess({"sh", "-c", "exit 3"}, "", 5.0), 3);
}

}  // namespace
}  // namespace lipmwalk::exec
