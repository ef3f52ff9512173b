// lipmwalk-lola-emulator as a process, with lipmwalk-lola against it as on the robot: the two
// exchange packets every 12 ms for a few seconds and both exit cleanly (status 0, every cycle
// answered by a valid packet). With the simulator behind the socket the robot walks forward.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>

#include "lola/lola_test_util.h"

extern char** environ;

namespace lipmwalk {
namespace {

std::string Bin(const std::string& name) {
  const char* dir = std::getenv("LIPMWALK_BINARY_DIR");
  return std::string(dir != nullptr ? dir : "build") + "/bin/" + name;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs a shell command; returns its exit status and its output (stdout and stderr).
int RunShell(const std::string& command, std::string* out) {
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return -1;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) out->append(buf, n);
  const int status = ::pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The emulator in the background (its output into a file); Wait() returns its exit status.
class Background {
 public:
  Background(const std::string& command, const std::string& log) {
    const std::string line = "exec " + command + " >" + log + " 2>&1";
    const char* argv[] = {"/bin/sh", "-c", line.c_str(), nullptr};
    if (posix_spawn(&pid_, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ) != 0) {
      pid_ = -1;
    }
  }
  ~Background() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  bool running() const { return pid_ > 0; }
  int Wait(double timeout_s) {
    const auto t0 = std::chrono::steady_clock::now();
    while (pid_ > 0) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      }
      if (std::chrono::steady_clock::now() - t0 > std::chrono::duration<double>(timeout_s)) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return -2;  // still running (killed by the destructor)
  }

 private:
  pid_t pid_ = -1;
};

bool WaitForFile(const std::string& path, double timeout_s) {
  const auto t0 = std::chrono::steady_clock::now();
  struct stat st;
  while (::stat(path.c_str(), &st) != 0) {
    if (std::chrono::steady_clock::now() - t0 > std::chrono::duration<double>(timeout_s)) {
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

// The emulator's summary line: clients, cycles, actuator packets, rejected, cycles without one.
struct Summary {
  int clients = -1, cycles = -1, packets = -1, rejected = -1, without = -1;
  double x = 0.0, z = 0.0;  // torso position at the end [m] (sim only)
};

Summary ParseSummary(const std::string& log) {
  Summary s;
  std::smatch m;
  if (std::regex_search(log, m,
                        std::regex("stopped: (\\d+) client\\(s\\), (\\d+) cycles, (\\d+) actuator "
                                   "packets \\((\\d+) rejected\\), (\\d+) cycles without one"))) {
    s.clients = std::stoi(m[1]);
    s.cycles = std::stoi(m[2]);
    s.packets = std::stoi(m[3]);
    s.rejected = std::stoi(m[4]);
    s.without = std::stoi(m[5]);
  }
  const std::string end = log.substr(std::min(log.find("stopped: "), log.size()));
  if (std::regex_search(end, m, std::regex("torso at \\((-?[0-9.]+), -?[0-9.]+, (-?[0-9.]+)\\)"))) {
    s.x = std::stod(m[1]);
    s.z = std::stod(m[2]);
  }
  return s;
}

// 250 cycles (3 s) walking at 0.1 m/s, then lipmwalk-lola stands and exits; the emulator (--once)
// exits after it. Returns the emulator's log.
// lipmwalk-lola's cycle count includes its sensor timeouts (a cycle on the engine's model alone
// when no packet came in time, which a loaded machine causes now and then); `*lola_timeouts` is
// their number.
std::string Exchange(const std::string& robot, Summary* summary, int* lola_cycles,
                     int* lola_timeouts) {
  const lola::testing::TempSocket socket(robot == "sim" ? "emulator_sim" : "emulator_kin");
  const std::string log = socket.path + ".log";
  Background emulator(Bin("lipmwalk-lola-emulator") + " --robot " + robot +
                          " --socket=" + socket.path + " --once --accept-timeout 60",
                      log);
  EXPECT_TRUE(emulator.running());
  EXPECT_TRUE(WaitForFile(socket.path, 30.0)) << ReadFile(log);
  std::string out;
  EXPECT_EQ(RunShell(Bin("lipmwalk-lola") + " --socket " + socket.path +
                         " --request 'speed 0.1 0 0' --no-stdin --quiet --max-cycles 250 "
                         "--connect-timeout 10 </dev/null",
                     &out),
            0)
      << out;
  EXPECT_EQ(emulator.Wait(10.0), 0) << ReadFile(log);
  std::smatch m;
  *lola_cycles = -1;
  *lola_timeouts = -1;
  if (std::regex_search(out, m,
                        std::regex("stopped, standing after (\\d+) cycles \\(\\d+ late, "
                                   "(\\d+) sensor timeouts\\)"))) {
    *lola_cycles = std::stoi(m[1]);
    *lola_timeouts = std::stoi(m[2]);
  }
  EXPECT_GE(*lola_cycles, 250) << out;
  const std::string text = ReadFile(log);
  std::remove(log.c_str());
  const std::size_t end = text.find("stopped: ");
  std::printf("lipmwalk-lola: %d cycles; %s", *lola_cycles,
              end == std::string::npos ? text.c_str() : text.substr(end).c_str());
  *summary = ParseSummary(text);
  return text;
}

void ExpectCleanExchange(const Summary& s, int lola_cycles, int lola_timeouts,
                         const std::string& log) {
  EXPECT_EQ(s.clients, 1) << log;
  // every cycle lipmwalk-lola ran on a packet was a packet of the emulator, answered by a valid
  // packet; a loaded machine may make a few cycles time out
  ASSERT_GE(lola_timeouts, 0) << log;
  EXPECT_LE(lola_timeouts, lola_cycles / 10) << log;
  EXPECT_GE(s.cycles, lola_cycles - lola_timeouts) << log;
  EXPECT_LE(s.cycles, lola_cycles + 1) << log;
  EXPECT_GE(s.packets, lola_cycles - lola_timeouts) << log;
  EXPECT_EQ(s.rejected, 0) << log;
  // a loaded machine may move an answer into the next cycle: a few, not many
  EXPECT_LE(s.without, lola_cycles / 10) << log;
}

TEST(LolaEmulatorProgramTest, KinematicRobotExchangesCleanlyWithLipmwalkLola) {
  Summary s;
  int lola_cycles = 0;
  int lola_timeouts = 0;
  const std::string log = Exchange("kinematic", &s, &lola_cycles, &lola_timeouts);
  ExpectCleanExchange(s, lola_cycles, lola_timeouts, log);
  EXPECT_NE(log.find("kinematic robot, listening on"), std::string::npos) << log;
}

#if LIPMWALK_EMULATOR_HAS_SIM
// The simulated robot walks: 3 s at a requested 0.1 m/s (the speed rises by at most 0.05 m/s per
// step) take its torso forward by more than 0.1 m; it does not fall (torso above 0.25 m).
TEST(LolaEmulatorProgramTest, SimulatedRobotWalksForwardUnderLipmwalkLola) {
  Summary s;
  int lola_cycles = 0;
  int lola_timeouts = 0;
  const std::string log = Exchange("sim", &s, &lola_cycles, &lola_timeouts);
  ExpectCleanExchange(s, lola_cycles, lola_timeouts, log);
  EXPECT_GT(s.x, 0.1) << log;
  EXPECT_GT(s.z, 0.25) << log;
}
#endif

// Nobody connects: --accept-timeout ends the emulator with status 0 and no cycle.
TEST(LolaEmulatorProgramTest, AcceptTimeoutWithoutClient) {
  const lola::testing::TempSocket socket("emulator_idle");
  std::string out;
  EXPECT_EQ(RunShell(Bin("lipmwalk-lola-emulator") + " --robot kinematic --socket " + socket.path +
                         " --once --accept-timeout 0.2",
                     &out),
            0)
      << out;
  EXPECT_NE(out.find("stopped: 0 client(s), 0 cycles"), std::string::npos) << out;
}

}  // namespace
}  // namespace lipmwalk
