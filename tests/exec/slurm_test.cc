// The Slurm executor against a real one-node Slurm that the test starts itself: a munge key and a
// slurm.conf for this host in a temporary folder, munged, slurmctld and slurmd as foreground
// processes the test owns (killed at the end, whatever happens), then the study of
// executor_test through `sbatch --parsable --array`. A Slurm that does not start is a failure,
// with the reason; CMake registers the test only where one can (root, the Debian packages
// slurm-wlm and munge installed: tests/exec/CMakeLists.txt).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "exec/exec_test_util.h"
#include "exec/executor.h"
#include "exec/job_file.h"
#include "local_slurm.h"
#include "tune/tuner.h"

extern char** environ;

namespace lipmwalk::exec {
namespace {
namespace fs = std::filesystem;
using namespace lipmwalk::exec::testing;  // NOLINT: the local Slurm of local_slurm.h

GTEST_TEST(SlurmTest, AJobArrayOnAOneNodeSlurmGivesTheThreadPoolsOutcomes) {
  LocalSlurm slurm;
  ASSERT_EQ(slurm.Start(), "") << "the one-node Slurm did not start";
  const std::string& dir = slurm.dir;
  std::vector<eval::RunSpec> specs = {Walk("a", 0.1, 1), Walk("b", 0.15, 2), Walk("c", 0.05, 3)};
  specs[1].window_from_s = 1.0;
  specs[2].keep_series = true;
  ExecOptions o;
  o.executor = "slurm";
  o.jobs_dir = dir + "/study";
  o.worker = LIPMWALK_JOB_WORKER;
  o.slurm_partition = "test";
  o.slurm_time = "00:05:00";
  o.slurm_cpus = 1;
  o.slurm_runs_per_task = 2;  // 3 runs: a task of two and a task of one
  o.wait_timeout_s = 240.0;
  std::vector<eval::RunOutcome> via_slurm;
  try {
    via_slurm = MakeExecutor(o)->Run(specs, 1);
  } catch (const std::exception& e) {
    FAIL() << e.what() << "\n(sbatch's output: " << o.jobs_dir << "/logs/slurm-*.sbatch.log)"
           << "\nslurmctld: " << Tail(dir + "/slurmctld.log")
           << "\nslurmd: " << Tail(dir + "/slurmd.log");
  }
  const std::vector<eval::RunOutcome> threads = eval::RunAllInProcess(specs, 2);
  ASSERT_EQ(via_slurm.size(), threads.size());
  for (std::size_t i = 0; i < threads.size(); ++i) {
    SCOPED_TRACE(specs[i].name);
    ExpectSameOutcome(via_slurm[i], threads[i], /*with_timing=*/false);
  }
  // it went through one array: one task output per run
  int task_logs = 0, sbatch_logs = 0;
  for (const auto& e : fs::directory_iterator(o.jobs_dir + "/logs")) {
    const std::string name = e.path().filename().string();
    task_logs += e.path().extension() == ".out" ? 1 : 0;  // slurm-<array>_<task>.out
    if (name.size() > 11 && name.substr(name.size() - 11) == ".sbatch.log") {
      ++sbatch_logs;
      // sbatch --parsable: the job id
      EXPECT_NE(ReadFile(e.path().string()).find_first_of("0123456789"), std::string::npos);
    }
  }
  EXPECT_EQ(sbatch_logs, 1);
  EXPECT_EQ(task_logs, 2);

  // an array that outlives the wait: the array is cancelled (scancel), nothing keeps running
  eval::RunSpec slow = Walk("slow", 0.1, 9);
  slow.yaml.replace(slow.yaml.find("duration_s: 2"), 13, "duration_s: 600");
  o.wait_timeout_s = 6.0;
  try {
    MakeExecutor(o)->Run({slow}, 1);
    FAIL() << "no timeout";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("did not finish within 6"), std::string::npos) << e.what();
  }
  bool drained = false;
  for (int i = 0; i < 60 && !drained; ++i) {
    fs::remove(dir + "/squeue.log");
    drained = RunProcess({Find("squeue"), "-h", "-o", "%i"}, dir + "/squeue.log", 5.0) == 0 &&
              ReadFile(dir + "/squeue.log").empty();
    if (!drained) std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  EXPECT_TRUE(drained) << "still queued or running: " << ReadFile(dir + "/squeue.log");
  EXPECT_FALSE(IsComplete(JobPath(o.jobs_dir, "slow")));
}

// The executor watches its array itself. Through `sbatch --wait` (main 318aef7) it saw an array
// done only at sbatch's next poll, 2, 10, 42, ... s after the submission (its sleep grows x4 up to
// 32 s): runs done after 4 s were collected after 10 s, after 11 s after 42 s (doc/cluster.md).
GTEST_TEST(SlurmTest, TheExecutorReturnsWithinSecondsOfItsArraysLastResult) {
  LocalSlurm slurm;
  ASSERT_EQ(slurm.Start(), "") << "the one-node Slurm did not start";
  const std::string& dir = slurm.dir;
  // a worker that takes 3 s longer: the results come after sbatch's first poll (2 s)
  const std::string worker = dir + "/slow_worker.sh";
  WriteFileAtomic(worker,
                  std::string("#!/bin/sh\nsleep 3\nexec \"") + LIPMWALK_JOB_WORKER + "\" \"$@\"\n");
  fs::permissions(worker, fs::perms::owner_all, fs::perm_options::replace);
  ExecOptions o;
  o.executor = "slurm";
  o.jobs_dir = dir + "/latency";
  o.worker = worker;
  o.slurm_partition = "test";
  o.wait_timeout_s = 240.0;
  const std::vector<eval::RunSpec> specs = {Walk("p", 0.1, 4), Walk("q", 0.1, 5)};
  const auto start = std::chrono::steady_clock::now();
  const std::vector<eval::RunOutcome> out = MakeExecutor(o)->Run(specs, 1);
  const auto returned = fs::file_time_type::clock::now();
  const double total_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(out.size(), specs.size());
  fs::file_time_type newest = fs::file_time_type::min();
  for (const eval::RunSpec& s : specs) {
    newest = std::max(newest, fs::last_write_time(ResultPathForJob(JobPath(o.jobs_dir, s.name))));
  }
  const double gap_s = std::chrono::duration<double>(returned - newest).count();
  EXPECT_LT(gap_s, 2.0) << "returned " << gap_s << " s after the last result (" << total_s
                        << " s in all)";
}

}  // namespace
}  // namespace lipmwalk::exec
