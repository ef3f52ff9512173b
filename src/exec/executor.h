// Executors: who runs the evaluation's runs (eval::RunSpec). One interface, three kinds:
//   local     the in-process thread pool (eval::RunAllInProcess; the default). With a jobs
//             folder, the threads run job files instead (job_file.h), so an interrupted
//             evaluation resumes where it stopped.
//   parallel  GNU parallel (Debian package `parallel`) runs the worker program `lipmwalk-job` on
//             each job file, on this machine (-j workers) or on the machines of --sshloginfile
//             (same paths on every machine: a shared file system).
//   slurm     one Slurm job array (sbatch --parsable --array=0-(n/K-1), chunks of at most 1000
//             tasks); task i runs lines iK+1..iK+K of the job list (K: runs per task); partition,
//             time limit and CPUs per task from the options. The executor waits for the array
//             itself: done when every result file is there (looked for every 0.25 s) or when
//             squeue (every 2 s) no longer lists the array; not `sbatch --wait`, which polls
//             after 2, 10, 42, 74, ... s (doc/cluster.md, "Throughput on this machine").
// Every kind returns the outcomes in the order of the specs, and the same outcomes: a run depends
// only on its spec (its own simulator and seed), and results are exact (job_file.h).
// Every kind reports its finished runs to eval::NotifyRunsDone (the progress line, progress.h):
// the threads as each run ends, GNU parallel and Slurm by the result files that appear (counted
// once a second while the child runs), and the runs whose result was there already as not run.
#pragma once

#include <sys/types.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "eval/run_pool.h"

namespace lipmwalk::exec {

struct ExecOptions {
  std::string executor = "local";  ///< local | parallel | slurm
  std::string jobs_dir;            ///< the jobs folder (job_file.h); needed by parallel, slurm
  std::string sshloginfile;        ///< parallel: GNU parallel's --sshloginfile; empty: this host
  std::string slurm_partition;     ///< slurm: --partition; empty: the cluster's default
  std::string slurm_time;          ///< slurm: --time per task (e.g. 00:10:00); empty: default
  int slurm_cpus = 1;              ///< slurm: --cpus-per-task (a run uses one core)
  /// slurm: runs per array task, one after another (fewer, longer tasks: less scheduling cost
  /// per run where runs are short).
  int slurm_runs_per_task = 1;
  /// The worker program; empty: lipmwalk-job beside this program, else lipmwalk-job on PATH.
  std::string worker;
  /// Kill the executor's child (parallel or sbatch) after this long; 0: wait as long as it takes.
  double wait_timeout_s = 0.0;
};

/// An empty string if the options are consistent, else what is wrong (for the usage message).
std::string CheckExecOptions(const ExecOptions& options);

class Executor {
 public:
  virtual ~Executor() = default;
  /// Runs every spec (workers: at most that many at a time where the executor decides it) and
  /// returns the outcomes in the order of the specs. Specs must have distinct names.
  /// @throws std::runtime_error naming the first run that has no result, after all stopped
  virtual std::vector<eval::RunOutcome> Run(const std::vector<eval::RunSpec>& specs,
                                            int workers) = 0;
};

/// @throws std::invalid_argument if CheckExecOptions fails
std::unique_ptr<Executor> MakeExecutor(const ExecOptions& options);

/// Makes eval::RunAll use the executor of the options for the rest of the process (the local
/// executor without a jobs folder restores the thread pool).
/// @throws std::invalid_argument if CheckExecOptions fails
void InstallExecutor(const ExecOptions& options);

/// The worker program's path the options name (ExecOptions::worker).
std::string WorkerPath(const ExecOptions& options);

/// Starts argv[0] (searched on PATH) with argv in a process group of its own, stdout and stderr
/// to `log` (appended; empty: inherited), and returns at once without waiting (RunProcess waits;
/// the test Slurm's daemons, tests/exec/local_slurm.h, are kept running).
/// @returns its process id (also its group's: kill(-pid, ...) reaches what it started), -1 if
/// it could not be started
pid_t SpawnProcess(const std::vector<std::string>& argv, const std::string& log);

/// Runs argv[0] (searched on PATH) with argv, stdout and stderr to `log` (appended; empty:
/// inherited); kills it (SIGTERM, then SIGKILL) after timeout_s > 0. `poll` (if set) is called
/// about once a second while it runs (the executors count the result files for the progress).
/// @returns its exit status, 128 + signal if it was killed, -1 if it could not be started
int RunProcess(const std::vector<std::string>& argv, const std::string& log, double timeout_s,
               const std::function<void()>& poll = {});

}  // namespace lipmwalk::exec
