// A single-node Slurm of the executor tests and the throughput measurement (slurm_test.cc,
// exec_throughput.cc): munged, slurmctld and slurmd started as child processes in a temporary
// folder, stopped by the destructor.
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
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
#include "tune/tuner.h"

namespace lipmwalk::exec::testing {
namespace fs = std::filesystem;

inline std::string Find(const std::string& name) {
  for (const char* dir : {"/usr/sbin", "/usr/bin", "/usr/local/sbin", "/usr/local/bin"}) {
    const fs::path p = fs::path(dir) / name;
    if (::access(p.c_str(), X_OK) == 0) return p.string();
  }
  return "";
}

// A daemon in the foreground, in its own process group (SpawnProcess, executor.h); stopped
// (SIGTERM, then SIGKILL after 5 s) when the object goes.
class Daemon {
 public:
  Daemon(const std::vector<std::string>& argv, const std::string& log)
      : pid_(SpawnProcess(argv, log)) {}
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;
  ~Daemon() { Stop(); }
  bool Running() {
    if (pid_ <= 0) return false;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) pid_ = -1;
    return pid_ > 0;
  }
  void Stop() {
    if (!Running()) return;
    ::kill(-pid_, SIGTERM);
    for (int i = 0; i < 100 && Running(); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    if (Running()) {
      ::kill(-pid_, SIGKILL);
      int status = 0;
      ::waitpid(pid_, &status, 0);
      pid_ = -1;
    }
  }

 private:
  pid_t pid_ = -1;
};

// Polls `what` (a command whose output ends up in log) until its output contains `want`.
bool WaitFor(const std::vector<std::string>& what, const std::string& log, const std::string& want,
             double timeout_s) {
  const auto start = std::chrono::steady_clock::now();
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() <
         timeout_s) {
    fs::remove(log);
    if (RunProcess(what, log, 5.0) == 0 && ReadFile(log).find(want) != std::string::npos) {
      return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
  }
  return false;
}

inline std::string Tail(const std::string& path) {
  try {
    const std::string s = ReadFile(path);
    return s.size() > 1500 ? s.substr(s.size() - 1500) : s;
  } catch (const std::exception&) {
    return "(no " + path + ")";
  }
}

// A one-node Slurm of this host in a temporary folder; Start says why not ("" when it runs).
// The daemons stop when the object goes.
struct LocalSlurm {
  std::string Start() {
    if (::geteuid() != 0) return std::string("slurmd must run as root to start jobs");
    const std::string munged = Find("munged"), mungekey = Find("mungekey"),
                      slurmctld = Find("slurmctld"), slurmd = Find("slurmd"),
                      sbatch = Find("sbatch"), sinfo = Find("sinfo");
    if (munged.empty() || mungekey.empty() || slurmctld.empty() || slurmd.empty() ||
        sbatch.empty() || sinfo.empty()) {
      return std::string(
          "munged, mungekey, slurmctld, slurmd, sbatch or sinfo not found "
          "(Debian packages slurm-wlm and munge; scripts/install-deps)");
    }
    char host[256] = {};
    ::gethostname(host, sizeof host - 1);
    dir = TempDir("slurm");
    for (const char* sub : {"state", "spool", "jobs"}) fs::create_directories(fs::path(dir) / sub);
    fs::permissions(dir, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                             fs::perms::others_read | fs::perms::others_exec);
    const std::string key = dir + "/munge.key", socket = dir + "/munge.sock";
    if (RunProcess({mungekey, "--create", "--keyfile=" + key}, dir + "/mungekey.log", 30.0) != 0) {
      return "mungekey failed: " + Tail(dir + "/mungekey.log");
    }
    // ports from the process id: two tests on one machine do not collide
    const int port = 21000 + static_cast<int>(::getpid() % 4000) * 2;
    const int cpus = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    const std::string conf = dir + "/slurm.conf";
    WriteFileAtomic(conf, "ClusterName=lipmwalktest\nSlurmctldHost=" + std::string(host) +
                              "\nSlurmUser=root\nSlurmdUser=root\nAuthType=auth/munge\n"
                              "CredType=cred/munge\nAuthInfo=socket=" +
                              socket + "\nSlurmctldPort=" + std::to_string(port) + "\nSlurmdPort=" +
                              std::to_string(port + 1) + "\nStateSaveLocation=" + dir +
                              "/state\nSlurmdSpoolDir=" + dir + "/spool\nSlurmctldPidFile=" + dir +
                              "/slurmctld.pid\nSlurmdPidFile=" + dir +
                              "/slurmd.pid\nProctrackType=proctrack/linuxproc\nTaskPlugin=task/"
                              "none\nMpiDefault=none\nReturnToService=2\nSchedulerType=sched/"
                              "builtin\nSelectType=select/cons_tres\nSelectTypeParameters=CR_Core\n"
                              // a CPU that a task frees is refilled at the next scheduling
                              // pass, by default up to 3 s later (doc/cluster.md)
                              "SchedulerParameters=batch_sched_delay=0\n"
                              "AccountingStorageType=accounting_storage/none\n"
                              "JobAcctGatherType=jobacct_gather/none\nJobCompType=jobcomp/none\n"
                              "PlugStackConfig=" +
                              dir + "/plugstack.conf\nSlurmctldLogFile=" + dir +
                              "/slurmctld.log\nSlurmdLogFile=" + dir +
                              "/slurmd.log\nNodeName=" + host + " CPUs=" + std::to_string(cpus) +
                              " State=UNKNOWN\nPartitionName=test Nodes=" + host +
                              " Default=YES MaxTime=INFINITE State=UP\n");
    WriteFileAtomic(dir + "/plugstack.conf", "");
    ::setenv("SLURM_CONF", conf.c_str(), 1);  // for sbatch and sinfo

    munge = std::make_unique<Daemon>(
        std::vector<std::string>{munged, "--foreground", "--force", "--key-file=" + key,
                                 "--socket=" + socket, "--pid-file=" + dir + "/munged.pid",
                                 "--log-file=" + dir + "/munged.log",
                                 "--seed-file=" + dir + "/munged.seed"},
        dir + "/munged.out");
    for (int i = 0; i < 100 && !fs::exists(socket); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    if (!fs::exists(socket)) {
      return "munged did not start: " + Tail(dir + "/munged.log") + Tail(dir + "/munged.out");
    }
    ctld = std::make_unique<Daemon>(std::vector<std::string>{slurmctld, "-D", "-i", "-f", conf},
                                    dir + "/slurmctld.out");
    node = std::make_unique<Daemon>(std::vector<std::string>{slurmd, "-D", "-f", conf, "-N", host},
                                    dir + "/slurmd.out");
    if (!WaitFor({sinfo, "-h", "-N", "-o", "%T"}, dir + "/sinfo.log", "idle", 60.0)) {
      return "the node did not come up idle within 60 s; slurmctld: " +
             Tail(dir + "/slurmctld.log") + Tail(dir + "/slurmctld.out") +
             "\nslurmd: " + Tail(dir + "/slurmd.log") + Tail(dir + "/slurmd.out");
    }
    return "";
  }
  ~LocalSlurm() {
    node.reset();
    ctld.reset();
    munge.reset();
    ::unsetenv("SLURM_CONF");
    if (!dir.empty() && !::testing::Test::HasFailure()) fs::remove_all(dir);
  }
  std::string dir;
  std::unique_ptr<Daemon> munge, ctld, node;
};

}  // namespace lipmwalk::exec::testing
