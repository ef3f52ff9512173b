// Runs the protocol's scenarios in process, several at a time: one run per worker thread, each
// with its own Simulator (MuJoCo is safe with separate mjModel/mjData; model compilation is
// serialised inside MuJoCo). No files are written. RunAll can be handed to another executor
// (SetRunAllExecutor; src/exec): job files run by GNU parallel or Slurm.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "eval/scenarios.h"
#include "lipmwalk/types.h"
#include "sim/runner.h"

namespace lipmwalk::eval {

/// One cycle of a kept series (RunSpec::keep_series).
struct SeriesSample {
  double t = 0.0;               ///< [s]
  double com_expected_y = 0.0;  ///< MotionOutput::debug, walking frame Q [m]
  double com_measured_y = 0.0;  ///< [m]
  Pose2 X_0T;                   ///< true torso ground pose, start frame [m, m, rad]
  Pose2 odometry;               ///< MotionOutput::odometry [m, m, rad]
  int support_leg = 0;          ///< 0 both, 1 left, 2 right
};

struct RunOutcome {
  sim::RunResult result;
  /// The true pose at RunSpec::sample_time_s; NaN if none was asked for or the run ended before.
  Pose2 sampled_pose{std::numeric_limits<double>::quiet_NaN(),
                     std::numeric_limits<double>::quiet_NaN(),
                     std::numeric_limits<double>::quiet_NaN()};
  /// Length of the true torso ground path, sampled once per gait cycle (GaitCyclePath) [m].
  double gt_path_length_m = 0.0;
  std::vector<SeriesSample> series;  ///< every cycle, if RunSpec::keep_series
};

/// Runs one spec. `base` supplies the video settings (video_path, video, video_from_s/to_s);
/// files are never written.
/// @throws std::exception if the scenario is invalid or the run fails
RunOutcome RunOne(const RunSpec& spec, const sim::RunOptions& base = sim::RunOptions{});

/// Runs every spec, at most `workers` at a time (>= 1). Outcomes come in the order of the specs.
/// Runs them with the executor SetRunAllExecutor installed, else RunAllInProcess.
/// @throws std::runtime_error naming the spec, after all workers stopped, if any run failed
std::vector<RunOutcome> RunAll(const std::vector<RunSpec>& specs, int workers);

/// The thread pool: every spec in this process, at most `workers` (>= 1) at a time.
/// @throws std::runtime_error naming the spec, after all workers stopped, if any run failed
std::vector<RunOutcome> RunAllInProcess(const std::vector<RunSpec>& specs, int workers);

/// Who runs RunAll's specs (src/exec/executor.h: GNU parallel, Slurm, job files); it must return
/// one outcome per spec in their order. An empty function restores RunAllInProcess (the default).
/// Set it once, before runs start (a process-wide setting: the tools' --executor option).
using RunAllExecutor =
    std::function<std::vector<RunOutcome>(const std::vector<RunSpec>&, int workers)>;
void SetRunAllExecutor(RunAllExecutor executor);
/// True while an executor is installed (callers that have a faster in-process path ask).
bool HasRunAllExecutor();

/// Observes the simulated runs of the process, for a progress line (src/exec/progress.h):
/// `planned(n)` when RunAll is handed n runs; `done(n, ran)` as runs finish (ran = false: counted
/// without running here, e.g. a result found in a jobs folder). RunAllInProcess reports each run;
/// an installed executor (src/exec) and the tuner's own threads (src/tune) report theirs through
/// NotifyRunsDone. Either function may be empty. Set it before runs start.
struct RunObserver {
  std::function<void(int n)> planned;
  std::function<void(int n, bool ran)> done;
};
void SetRunObserver(RunObserver observer);
/// Tell the installed observer (if any) that n runs finished (ran: they ran here).
void NotifyRunsDone(int n, bool ran);

/// Calls fn(0) .. fn(n - 1), at most `workers` (>= 1) at a time, each index once, on worker
/// threads (the calling thread is one). After all stopped, rethrows the first exception.
void ForEachInParallel(int n, int workers, const std::function<void(int)>& fn);

/// The default number of workers: std::thread::hardware_concurrency(), at least 1.
int DefaultWorkers();

}  // namespace lipmwalk::eval
