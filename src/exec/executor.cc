#include "exec/executor.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <filesystem>
#include <functional>
#include <set>
#include <stdexcept>
#include <thread>

#include "exec/job_file.h"

extern char** environ;

namespace lipmwalk::exec {
namespace fs = std::filesystem;
namespace {

// Slurm's default MaxArraySize is 1001: task ids 0..1000
constexpr std::size_t kMaxArrayTasks = 1000;

// Calls may come from several threads at once (the population: one RunAll per robot thread):
// every call's list, log and script files are its own, named "<kind>-<pid>-<n>".
std::string CallTag(const char* kind) {
  static std::atomic<int> calls{0};
  return std::string(kind) + "-" + std::to_string(::getpid()) + "-" + std::to_string(calls++);
}

std::string Absolute(const std::string& path) { return fs::absolute(path).lexically_normal(); }

void CheckNames(const std::vector<eval::RunSpec>& specs) {
  std::set<std::string> names;
  for (const eval::RunSpec& s : specs) {
    if (!names.insert(s.name).second) {
      throw std::invalid_argument("executor: two runs are named " + s.name);
    }
  }
}

// Writes every job file; returns the absolute paths of those without a complete result. The
// complete ones are reported to the progress as done without running.
std::vector<std::string> PrepareJobs(const std::string& dir,
                                     const std::vector<eval::RunSpec>& specs) {
  CheckNames(specs);
  fs::create_directories(fs::path(dir) / "logs");
  fs::create_directories(fs::path(dir) / "results");
  std::vector<std::string> pending;
  for (const eval::RunSpec& s : specs) {
    const std::string job = Absolute(WriteJob(dir, s));
    if (!IsComplete(job)) pending.push_back(job);
  }
  eval::NotifyRunsDone(static_cast<int>(specs.size() - pending.size()), false);
  return pending;
}

// Counts the result files of `pending` that exist (a result is renamed into place whole) and
// reports the new ones to the progress. Called from RunProcess's poll, and once at the end.
class ResultCounter {
 public:
  explicit ResultCounter(const std::vector<std::string>& pending) {
    results_.reserve(pending.size());
    for (const std::string& job : pending) results_.push_back(ResultPathForJob(job));
    seen_.assign(results_.size(), false);
  }
  void operator()() {
    int found = 0;
    std::error_code ec;
    for (std::size_t i = 0; i < results_.size(); ++i) {
      if (!seen_[i] && fs::exists(results_[i], ec)) {
        seen_[i] = true;
        ++found;
      }
    }
    eval::NotifyRunsDone(found, true);
  }

 private:
  std::vector<std::string> results_;
  std::vector<bool> seen_;
};

std::vector<eval::RunOutcome> Collect(const std::string& dir,
                                      const std::vector<eval::RunSpec>& specs) {
  std::vector<eval::RunOutcome> out;
  out.reserve(specs.size());
  for (const eval::RunSpec& s : specs) out.push_back(CollectResult(dir, s.name));
  return out;
}

// The text of a file, "" if it cannot be read.
std::string ReadFileOrEmpty(const std::string& path) {
  try {
    return ReadFile(path);
  } catch (const std::exception&) {
    return "";
  }
}

// The job id that `sbatch --parsable` printed ("ID" or "ID;cluster" on a line of its own; other
// lines may be warnings): the digits of the last line that starts with one; "" if none.
std::string ParsableJobId(const std::string& output) {
  std::string id;
  std::size_t at = 0;
  while (at < output.size()) {
    std::size_t end = output.find('\n', at);
    if (end == std::string::npos) end = output.size();
    const std::string line = output.substr(at, end - at);
    const std::size_t digits = line.find_first_not_of("0123456789");
    if (digits != 0 && (digits == std::string::npos || line[digits] == ';' ||
                        line[digits] == '\r' || line[digits] == ' ')) {
      id = line.substr(0, digits);
    }
    at = end + 1;
  }
  return id;
}

// Whether every job of `jobs` has its result file.
bool AllResults(const std::vector<std::string>& jobs) {
  std::error_code ec;
  for (const std::string& job : jobs) {
    if (!fs::exists(ResultPathForJob(job), ec)) return false;
  }
  return true;
}

class ThreadExecutor : public Executor {
 public:
  std::vector<eval::RunOutcome> Run(const std::vector<eval::RunSpec>& specs, int workers) override {
    return eval::RunAllInProcess(specs, workers);
  }
};

// the local threads over job files: resumable
class LocalFileExecutor : public Executor {
 public:
  explicit LocalFileExecutor(std::string dir) : dir_(std::move(dir)) {}
  std::vector<eval::RunOutcome> Run(const std::vector<eval::RunSpec>& specs, int workers) override {
    if (workers < 1) throw std::invalid_argument("executor: workers must be >= 1");
    const std::vector<std::string> pending = PrepareJobs(dir_, specs);
    eval::ForEachInParallel(static_cast<int>(pending.size()), workers, [&](int i) {
      try {
        RunJobFile(pending[static_cast<std::size_t>(i)]);
        eval::NotifyRunsDone(1, true);
      } catch (const std::exception&) {
        // its .error file says why; Collect names the first failed run
      }
    });
    return Collect(dir_, specs);
  }

 private:
  std::string dir_;
};

void WriteList(const std::string& path, const std::vector<std::string>& jobs, std::size_t from,
               std::size_t to) {
  std::string text;
  for (std::size_t i = from; i < to; ++i) text += jobs[i] + "\n";
  WriteFileAtomic(path, text);
}

class ParallelExecutor : public Executor {
 public:
  explicit ParallelExecutor(ExecOptions o) : o_(std::move(o)) {}
  std::vector<eval::RunOutcome> Run(const std::vector<eval::RunSpec>& specs, int workers) override {
    if (workers < 1) throw std::invalid_argument("executor: workers must be >= 1");
    const std::vector<std::string> pending = PrepareJobs(o_.jobs_dir, specs);
    if (!pending.empty()) {
      const std::string base = Absolute(o_.jobs_dir) + "/logs/" + CallTag("parallel");
      const std::string list = base + ".list";
      WriteList(list, pending, 0, pending.size());
      std::vector<std::string> argv = {"parallel", "--will-cite", "--halt",
                                       "never",    "--joblog",    base + ".joblog"};
      if (o_.sshloginfile.empty()) {
        argv.insert(argv.end(), {"-j", std::to_string(workers)});
      } else {
        // each machine's job slots: its core count, or "N/host" in the file
        argv.insert(argv.end(), {"--sshloginfile", Absolute(o_.sshloginfile)});
      }
      argv.insert(argv.end(), {WorkerPath(o_), "{}", "::::", list});
      ResultCounter count(pending);
      const int rc = RunProcess(argv, base + ".log", o_.wait_timeout_s, std::ref(count));
      count();
      if (rc < 0) throw std::runtime_error("executor parallel: cannot start GNU parallel");
      // rc > 0: some jobs failed; Collect names the first and its message
    }
    return Collect(o_.jobs_dir, specs);
  }

 private:
  ExecOptions o_;
};

class SlurmExecutor : public Executor {
 public:
  explicit SlurmExecutor(ExecOptions o) : o_(std::move(o)) {}
  std::vector<eval::RunOutcome> Run(const std::vector<eval::RunSpec>& specs, int) override {
    const std::vector<std::string> pending = PrepareJobs(o_.jobs_dir, specs);
    if (pending.empty()) return Collect(o_.jobs_dir, specs);
    const std::string dir = Absolute(o_.jobs_dir);
    const std::string base = dir + "/logs/" + CallTag("slurm");
    const std::string script = base + ".sh";
    // task i of the array runs lines i*K + 1 .. i*K + K of the list given as its argument
    const std::size_t k = static_cast<std::size_t>(o_.slurm_runs_per_task);
    WriteFileAtomic(script,
                    "#!/bin/sh\n"
                    "# one task of a lipmwalk job array (src/exec/executor.h)\n"
                    "first=$((SLURM_ARRAY_TASK_ID * " +
                        std::to_string(k) +
                        " + 1))\n"
                        "sed -n \"${first},$((first + " +
                        std::to_string(k - 1) + "))p\" \"$1\" | tr '\\n' '\\0' | xargs -r -0 \"" +
                        WorkerPath(o_) + "\"\n");
    fs::permissions(script, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec,
                    fs::perm_options::replace);
    ResultCounter count(pending);
    for (std::size_t from = 0, chunk = 0; from < pending.size();
         from += kMaxArrayTasks * k, ++chunk) {
      const std::size_t to = std::min(pending.size(), from + kMaxArrayTasks * k);
      const std::size_t tasks = (to - from + k - 1) / k;
      const std::string tag = base + "." + std::to_string(chunk);
      const std::string list = tag + ".list";
      WriteList(list, pending, from, to);
      // not `sbatch --wait`: it polls the job after 2, 8, 32, 32, ... s (its sleep grows x4 up to
      // 32 s while below MinJobAge / 2), so an array that is done after 3 s is seen after 10 s,
      // one done after 11 s after 42 s (doc/cluster.md). Submit, then watch the result files
      // (every 0.25 s) and the queue (squeue, every 2 s) ourselves.
      std::vector<std::string> argv = {"sbatch",
                                       "--parsable",
                                       "--job-name=lipmwalk",
                                       "--array=0-" + std::to_string(tasks - 1),
                                       "--cpus-per-task=" + std::to_string(o_.slurm_cpus),
                                       "--output=" + dir + "/logs/slurm-%A_%a.out",
                                       "--chdir=" + dir};
      if (!o_.slurm_partition.empty()) argv.push_back("--partition=" + o_.slurm_partition);
      if (!o_.slurm_time.empty()) argv.push_back("--time=" + o_.slurm_time);
      argv.insert(argv.end(), {script, list});
      const std::string log = tag + ".sbatch.log";
      const int rc = RunProcess(argv, log, 120.0);
      if (rc < 0) throw std::runtime_error("executor slurm: cannot start sbatch");
      const std::string id = ParsableJobId(ReadFileOrEmpty(log));
      if (rc != 0 || id.empty()) {
        throw std::runtime_error("executor slurm: sbatch failed (exit status " +
                                 std::to_string(rc) + "): " + ReadFileOrEmpty(log));
      }
      const std::vector<std::string> chunk_jobs(pending.begin() + static_cast<std::ptrdiff_t>(from),
                                                pending.begin() + static_cast<std::ptrdiff_t>(to));
      WaitForArray(id, chunk_jobs, tag + ".squeue.log", &count);
    }
    count();
    return Collect(o_.jobs_dir, specs);
  }

 private:
  // Until every job of the array has its result, or the array has left the queue (a task that
  // failed leaves no result: Collect names it), or wait_timeout_s (then the array is cancelled).
  void WaitForArray(const std::string& id, const std::vector<std::string>& jobs,
                    const std::string& squeue_log, ResultCounter* count) const {
    const auto start = std::chrono::steady_clock::now();
    auto counted = start, queried = start;
    for (;;) {
      if (AllResults(jobs)) return;
      const auto now = std::chrono::steady_clock::now();
      if (now - counted >= std::chrono::seconds(1)) {
        (*count)();
        counted = now;
      }
      if (now - queried >= std::chrono::seconds(2)) {
        queried = now;
        std::error_code ec;
        fs::remove(squeue_log, ec);
        // the array's tasks still pending, running or completing; nothing: it has ended
        const int rc = RunProcess({"squeue", "-h", "-j", id, "-o", "%i"}, squeue_log, 60.0);
        const std::string out = ReadFileOrEmpty(squeue_log);
        const bool gone = (rc == 0 && out.find_first_not_of(" \n") == std::string::npos) ||
                          (rc != 0 && out.find("Invalid job id") != std::string::npos);
        if (gone) return;
      }
      const double waited = std::chrono::duration<double>(now - start).count();
      if (o_.wait_timeout_s > 0.0 && waited > o_.wait_timeout_s) {
        RunProcess({"scancel", id}, squeue_log, 30.0);
        throw std::runtime_error("executor slurm: the array did not finish within " +
                                 std::to_string(o_.wait_timeout_s) + " s (cancelled job " + id +
                                 "; see " + squeue_log + ")");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
    }
  }

  ExecOptions o_;
};

}  // namespace

std::string CheckExecOptions(const ExecOptions& o) {
  if (o.executor != "local" && o.executor != "parallel" && o.executor != "slurm") {
    return "--executor must be local, parallel or slurm, not '" + o.executor + "'";
  }
  if (o.executor != "local" && o.jobs_dir.empty()) {
    return "--executor " + o.executor + " needs --jobs-dir DIR";
  }
  if (!o.sshloginfile.empty() && o.executor != "parallel") {
    return "--sshloginfile is for --executor parallel";
  }
  if ((!o.slurm_partition.empty() || !o.slurm_time.empty() || o.slurm_cpus != 1 ||
       o.slurm_runs_per_task != 1) &&
      o.executor != "slurm") {
    return "--slurm-partition, --slurm-time, --slurm-cpus and --slurm-runs-per-task are for "
           "--executor slurm";
  }
  if (o.slurm_cpus < 1) return "--slurm-cpus must be >= 1";
  if (o.slurm_runs_per_task < 1) return "--slurm-runs-per-task must be >= 1";
  if (!(o.wait_timeout_s >= 0.0)) return "the wait timeout must be >= 0";
  return "";
}

std::unique_ptr<Executor> MakeExecutor(const ExecOptions& o) {
  const std::string problem = CheckExecOptions(o);
  if (!problem.empty()) throw std::invalid_argument(problem);
  if (o.executor == "parallel") return std::make_unique<ParallelExecutor>(o);
  if (o.executor == "slurm") return std::make_unique<SlurmExecutor>(o);
  if (!o.jobs_dir.empty()) return std::make_unique<LocalFileExecutor>(o.jobs_dir);
  return std::make_unique<ThreadExecutor>();
}

void InstallExecutor(const ExecOptions& o) {
  if (o.executor == "local" && o.jobs_dir.empty()) {
    const std::string problem = CheckExecOptions(o);
    if (!problem.empty()) throw std::invalid_argument(problem);
    eval::SetRunAllExecutor(nullptr);
    return;
  }
  std::shared_ptr<Executor> executor = MakeExecutor(o);
  eval::SetRunAllExecutor([executor](const std::vector<eval::RunSpec>& specs, int workers) {
    return executor->Run(specs, workers);
  });
}

std::string WorkerPath(const ExecOptions& o) {
  if (!o.worker.empty()) return Absolute(o.worker);
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path beside = self.parent_path() / "lipmwalk-job";
    if (fs::is_regular_file(beside, ec)) return beside.string();
  }
  return "lipmwalk-job";
}

pid_t SpawnProcess(const std::vector<std::string>& argv, const std::string& log) {
  if (argv.empty()) return -1;
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (!log.empty()) {
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
  }
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  // its own process group: a timeout (or the caller) kills it and everything it started
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  pid_t pid = 0;
  const int err = posix_spawnp(&pid, args[0], &actions, &attr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  return err != 0 ? -1 : pid;
}

int RunProcess(const std::vector<std::string>& argv, const std::string& log, double timeout_s,
               const std::function<void()>& poll) {
  const pid_t pid = SpawnProcess(argv, log);
  if (pid < 0) return -1;
  const auto start = std::chrono::steady_clock::now();
  auto polled = start;
  bool terminated = false;
  for (;;) {
    int status = 0;
    const pid_t r = ::waitpid(pid, &status, timeout_s > 0.0 || poll ? WNOHANG : 0);
    if (r == pid) {
      if (WIFEXITED(status)) return WEXITSTATUS(status) == 127 ? -1 : WEXITSTATUS(status);
      return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : 1;
    }
    if (r < 0 && errno != EINTR) return -1;
    const auto now = std::chrono::steady_clock::now();
    if (poll && now - polled >= std::chrono::seconds(1)) {
      poll();
      polled = now;
    }
    const double waited = std::chrono::duration<double>(now - start).count();
    if (timeout_s > 0.0 && waited > timeout_s) {
      ::kill(-pid, terminated ? SIGKILL : SIGTERM);
      if (terminated) {
        ::waitpid(pid, &status, 0);
        return 128 + SIGKILL;
      }
      terminated = true;
      timeout_s += 5.0;  // 5 s to stop after SIGTERM
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

}  // namespace lipmwalk::exec
