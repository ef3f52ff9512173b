// lipmwalk-sim SCENARIO.yaml --out DIR [--video FILE.mp4] [--record FILE] [--realtime]
//              [--no-timing]
//
// Runs a scenario headless and writes DIR/log.csv and DIR/summary.json (src/sim/runner.h);
// --record FILE also writes the cycle record (doc/record.md) for lipmwalk-sysid.
// Exit status: 0 done (whether or not the robot fell), 1 run failed, 2 bad arguments or scenario.
#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "sim/runner.h"
#include "sim/scenario.h"

namespace {

int Usage(const char* why) {
  std::fprintf(stderr,
               "lipmwalk-sim: %s\n"
               "usage: lipmwalk-sim SCENARIO.yaml --out DIR [--video FILE.mp4] [--record FILE] "
               "[--realtime] [--no-timing]\n",
               why);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario_path;
  lipmwalk::sim::RunOptions options;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--out" || arg == "--video" || arg == "--record") {
      if (i + 1 >= argc) return Usage((arg + " needs a value").c_str());
      (arg == "--out"     ? options.out_dir
       : arg == "--video" ? options.video_path
                          : options.record_path) = argv[++i];
    } else if (arg == "--realtime") {
      options.realtime = true;
    } else if (arg == "--no-timing") {
      options.write_timing = false;
    } else if (arg == "-h" || arg == "--help") {
      Usage("help");
      return 0;
    } else if (!arg.empty() && arg[0] == '-') {
      return Usage(("unknown option " + arg).c_str());
    } else if (scenario_path.empty()) {
      scenario_path = arg;
    } else {
      return Usage("more than one scenario given");
    }
  }
  if (scenario_path.empty()) return Usage("no scenario given");
  if (options.out_dir.empty()) return Usage("--out DIR is required");

  lipmwalk::sim::Scenario scenario;
  try {
    scenario = lipmwalk::sim::LoadScenario(scenario_path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lipmwalk-sim: %s\n", e.what());
    return 2;
  }
  // a dead ffmpeg must surface as a write error, not kill the process
  std::signal(SIGPIPE, SIG_IGN);
  try {
    const lipmwalk::sim::RunResult r = lipmwalk::sim::RunScenario(scenario, options);
    std::printf("%s: %.2f s simulated, %s, %.1fx real time, %.0f physics steps/s\n",
                scenario_path.c_str(), r.duration_s, r.fell ? "FELL" : "did not fall",
                r.realtime_factor, r.physics_steps_per_s);
    std::printf("wrote %s/log.csv, %s/summary.json%s%s%s%s\n", options.out_dir.c_str(),
                options.out_dir.c_str(), options.video_path.empty() ? "" : ", ",
                options.video_path.c_str(), options.record_path.empty() ? "" : ", ",
                options.record_path.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lipmwalk-sim: %s\n", e.what());
    return 1;
  }
  return 0;
}
