#include "eval/run_pool.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

#include "eval/odometry_error.h"
#include "sim/scenario.h"

namespace lipmwalk::eval {

RunOutcome RunOne(const RunSpec& spec, const sim::RunOptions& base) {
  const sim::Scenario scenario = sim::ParseScenario(spec.yaml, spec.name + ".yaml");
  sim::RunOptions options = base;
  options.write_files = false;
  options.window_from_s = spec.window_from_s;
  options.window_to_s = spec.window_to_s;
  RunOutcome outcome;
  GaitCyclePath path;
  bool sampled = false;
  options.on_cycle = [&](const sim::CycleRecord& c) {
    const int leg = static_cast<int>(c.output->support_leg);
    path.Add(Eigen::Vector2d(c.X_0T.x, c.X_0T.y), leg);
    // half a microsecond: cycle times are sums of the cycle
    if (!sampled && c.t + 5e-7 >= spec.sample_time_s) {
      outcome.sampled_pose = c.X_0T;
      sampled = true;
    }
    if (spec.keep_series) {
      outcome.series.push_back({c.t, c.output->debug.com_expected[1],
                                c.output->debug.com_measured[1], c.X_0T, c.output->odometry, leg});
    }
  };
  outcome.result = sim::RunScenario(scenario, options);
  outcome.gt_path_length_m = path.Length();
  return outcome;
}

namespace {
std::mutex executor_mutex;
RunAllExecutor& InstalledExecutor() {
  static RunAllExecutor executor;
  return executor;
}
std::mutex observer_mutex;
RunObserver& InstalledObserver() {
  static RunObserver observer;
  return observer;
}

void NotifyRunsPlanned(int n) {
  std::function<void(int)> planned;
  {
    const std::lock_guard<std::mutex> lock(observer_mutex);
    planned = InstalledObserver().planned;
  }
  if (planned && n > 0) planned(n);
}
}  // namespace

void SetRunObserver(RunObserver observer) {
  const std::lock_guard<std::mutex> lock(observer_mutex);
  InstalledObserver() = std::move(observer);
}

void NotifyRunsDone(int n, bool ran) {
  std::function<void(int, bool)> done;
  {
    const std::lock_guard<std::mutex> lock(observer_mutex);
    done = InstalledObserver().done;
  }
  if (done && n > 0) done(n, ran);
}

void SetRunAllExecutor(RunAllExecutor executor) {
  const std::lock_guard<std::mutex> lock(executor_mutex);
  InstalledExecutor() = std::move(executor);
}

bool HasRunAllExecutor() {
  const std::lock_guard<std::mutex> lock(executor_mutex);
  return static_cast<bool>(InstalledExecutor());
}

std::vector<RunOutcome> RunAll(const std::vector<RunSpec>& specs, int workers) {
  if (workers < 1) throw std::invalid_argument("RunAll: workers must be >= 1");
  RunAllExecutor executor;
  {
    const std::lock_guard<std::mutex> lock(executor_mutex);
    executor = InstalledExecutor();
  }
  NotifyRunsPlanned(static_cast<int>(specs.size()));
  if (!executor) return RunAllInProcess(specs, workers);
  std::vector<RunOutcome> outcomes = executor(specs, workers);
  if (outcomes.size() != specs.size()) {
    throw std::runtime_error("RunAll: the executor returned " + std::to_string(outcomes.size()) +
                             " outcomes for " + std::to_string(specs.size()) + " runs");
  }
  return outcomes;
}

std::vector<RunOutcome> RunAllInProcess(const std::vector<RunSpec>& specs, int workers) {
  if (workers < 1) throw std::invalid_argument("RunAll: workers must be >= 1");
  std::vector<RunOutcome> outcomes(specs.size());
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex error_mutex;
  std::string error;
  const auto work = [&] {
    for (std::size_t i = next++; i < specs.size() && !failed; i = next++) {
      try {
        outcomes[i] = RunOne(specs[i]);
        NotifyRunsDone(1, true);
      } catch (const std::exception& e) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!failed) error = "run " + specs[i].name + ": " + e.what();
        failed = true;
      }
    }
  };
  const int n = std::min<int>(workers, static_cast<int>(specs.size()));
  std::vector<std::thread> threads;
  for (int w = 1; w < n; ++w) threads.emplace_back(work);
  work();  // the calling thread is a worker too
  for (std::thread& t : threads) t.join();
  if (failed) throw std::runtime_error(error);
  return outcomes;
}

void ForEachInParallel(int n, int workers, const std::function<void(int)>& fn) {
  if (workers < 1) throw std::invalid_argument("ForEachInParallel: workers must be >= 1");
  std::atomic<int> next{0};
  std::atomic<bool> failed{false};
  std::mutex error_mutex;
  std::exception_ptr error;
  const auto work = [&] {
    for (int i = next++; i < n && !failed; i = next++) {
      try {
        fn(i);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!failed) error = std::current_exception();
        failed = true;
      }
    }
  };
  std::vector<std::thread> threads;
  for (int w = 1; w < std::min(workers, n); ++w) threads.emplace_back(work);
  work();
  for (std::thread& t : threads) t.join();
  if (error) std::rethrow_exception(error);
}

int DefaultWorkers() {
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
}

}  // namespace lipmwalk::eval
