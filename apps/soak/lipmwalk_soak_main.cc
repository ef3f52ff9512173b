// lipmwalk-soak --robots N --seeds K [--first-seed S] --minutes M [--pushes] [--out DIR]
//               [--jobs J] [--video] [--only NAME,...] [--params FILE ...]
// lipmwalk-soak --robots N --grid [--out DIR] [--jobs J] [--only ...] [--params FILE ...]
//
// --grid: the region grid (eval::RegionGridPoints, GridTimeline): 52 fixed speed requests over
// config/'s speed ellipsoid, each held 6 s from standing and then reversed for 6 s; the report's
// "seed" is the point's index + 1.
// --first-seed S: the games' seeds are S..S+K-1 (default 1), e.g. --first-seed 4 --seeds 1 replays
// seed 4's games alone.
// --params FILE: an overlay for the engine of every run; the requests are still drawn from the
// speed region of config/ (without the overlays), so that a narrower region (the planner clips)
// is measured against the same requests.
// The soak of issue 11 (src/eval/soak.h): K random-command games of M simulated minutes on each
// robot of the population (the nominal robot, the profiles of config/robot_variations/ and N
// random robots, src/eval/population.h; --only keeps the named ones, e.g. --only nominal),
// optionally with pushes of 0.5-1.5 N s while walking. Writes DIR/report.md, DIR/soak.json,
// DIR/params.yaml (the engine parameters every run got) and DIR/falls/<robot>_s<seed>_<n>.yaml
// (each fall's segment, repeatable with lipmwalk-sim); --video also DIR/falls/fall_*.mp4 (the 4 s
// before each fall; slow). Prints the falls per hour. Every argument is checked before DIR is
// created. Exit status: 0 done (falls or not), 1 a run failed, 2 bad arguments.
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli.h"
#include "config/params_yaml.h"
#include "eval/population.h"
#include "eval/report.h"
#include "eval/soak.h"
#include "sim/engine_controller.h"
#include "sim/robot_variation.h"
#include "sim/scenario.h"

namespace {

namespace fs = std::filesystem;
namespace ev = lipmwalk::eval;

std::string SourceDir() {
  const char* env = std::getenv("LIPMWALK_SOURCE_DIR");
  return env != nullptr && *env != '\0' ? env : LIPMWALK_SOURCE_DIR;
}

}  // namespace

int main(int argc, char** argv) {
  namespace cli = lipmwalk::cli;
  int robots = -1, seeds = -1, jobs = 1, first_seed = 1;
  double minutes = -1.0;
  bool pushes = false, video = false;
  std::string out_dir = "out/soak", only;
  std::vector<std::string> param_files;
  CLI::App app(
      "The soak of issue 11 (src/eval/soak.h): K random-command games of M simulated minutes on "
      "each robot of the population, optionally with pushes; writes DIR/report.md, DIR/soak.json "
      "and DIR/falls/, and prints the falls per hour.",
      "lipmwalk-soak");
  cli::Setup(&app, "Exit status: 0 done (falls or not), 1 a run failed, 2 bad arguments.");
  app.add_option("--robots", robots, "The population: nominal, the 4 profiles and N random robots")
      ->required()
      ->transform(cli::Integer(0, 200));
  app.add_option("--seeds", seeds, "Games per robot, seeds 1..K (not with --grid)")
      ->transform(cli::Integer(1, 100));
  app.add_option("--first-seed", first_seed,
                 "The first game seed: seeds S..S+K-1 (not with --grid)")
      ->transform(cli::Integer(1, 1000000));
  app.add_option("--minutes", minutes, "Simulated minutes per game (not with --grid)")
      ->check(cli::RealAbove(0.0, 600.0, "min"));
  bool grid = false;
  app.add_flag("--grid", grid,
               "The region grid instead of random games: 52 fixed requests over the speed "
               "ellipsoid, each held 6 s and then reversed (src/eval/soak.h)");
  app.add_flag("--pushes", pushes, "Pushes of 0.5-1.5 N s every 4-12 s while walking");
  app.add_option("--out", out_dir, "Output directory")->type_name("DIR");
  app.add_option("--jobs", jobs, "Games in parallel")->transform(cli::Integer(1, 1024));
  app.add_flag("--video", video, "A video of the 4 s before each fall (slow)");
  app.add_option("--only", only, "Only these robots of the population (comma separated names)")
      ->type_name("LIST");
  app.add_option("--params", param_files, "A parameter overlay for every run (repeatable)")
      ->allow_extra_args(false)
      ->check(CLI::ExistingFile)
      ->type_name("FILE");
  if (const int status = cli::Parse(app, argc, argv); status >= 0) return status;
  if (out_dir.empty()) return cli::UsageError(app, "--out needs a directory");
  if (grid && (seeds > 0 || minutes > 0.0 || pushes || first_seed != 1)) {
    return cli::UsageError(app, "--grid takes no --seeds, --first-seed, --minutes or --pushes");
  }
  if (!grid && (seeds < 0 || minutes < 0.0)) {
    return cli::UsageError(app, "--seeds and --minutes are required (or --grid)");
  }
  if (grid) {
    seeds = 1;
    minutes = 2.0 * ev::kGridHoldS / 60.0;
  }
  std::signal(SIGPIPE, SIG_IGN);  // a dead ffmpeg must surface as a write error
  try {
    std::vector<ev::PopulationRobot> population =
        ev::BuildPopulation(robots, lipmwalk::sim::DefaultProfileDir());
    if (!only.empty()) {
      std::vector<ev::PopulationRobot> kept;
      std::stringstream list(only);
      std::string name;
      while (std::getline(list, name, ',')) {
        bool found = false;
        for (const ev::PopulationRobot& r : population) {
          if (r.name == name) {
            kept.push_back(r);
            found = true;
          }
        }
        if (!found) return cli::UsageError(app, "--only: no robot " + name + " in the population");
      }
      population = kept;
    }
    ev::SoakOptions options;
    options.minutes = minutes;
    options.seeds = seeds;
    options.first_seed = first_seed;
    options.pushes = pushes;
    options.jobs = jobs;
    options.video = video;
    options.grid = grid;
    // one snapshot of the parameters: later edits of config/ do not reach the running soak
    const lipmwalk::sim::Scenario plain =
        lipmwalk::sim::ParseScenario("duration_s: 1\n", "soak_params.yaml");
    options.params = lipmwalk::sim::MakeEngineParams(plain);
    options.draw_params = options.params;  // requests: from config/'s limits, overlays aside
    for (const std::string& f : param_files) lipmwalk::config::ApplyParamsFile(f, &options.params);
    const fs::path dir(out_dir);
    fs::create_directories(dir / "falls");
    options.video_dir = (dir / "falls").string();
    std::fprintf(stderr,
                 "lipmwalk-soak: %zu robot(s) x %d seed(s), %.1f min each, pushes %s, %d job(s)\n",
                 population.size(), seeds, minutes, pushes ? "on" : "off", jobs);
    const std::string commit = ev::GitCommit(SourceDir());  // the code that runs, not later
    ev::SoakResult result = ev::RunSoak(population, options, [](const std::string& line) {
      std::fprintf(stderr, "  %s\n", line.c_str());
    });
    result.git_commit = commit;
    ev::WriteTextFile((dir / "params.yaml").string(),
                      lipmwalk::config::ParamsToYaml(options.params));
    for (const ev::SoakGameResult& g : result.games) {
      for (std::size_t k = 0; k < g.falls.size(); ++k) {
        ev::WriteTextFile((dir / "falls" /
                           (ev::RobotSlug(g.robot) + "_s" + std::to_string(g.seed) + "_" +
                            std::to_string(k + 1) + ".yaml"))
                              .string(),
                          g.falls[k].scenario_yaml);
      }
    }
    ev::WriteTextFile((dir / "soak.json").string(), ev::FormatSoakJson(result));
    ev::WriteTextFile((dir / "report.md").string(), ev::FormatSoakReport(result));
    const ev::SoakRates rates = ev::ComputeRates(result);
    std::printf(
        "lipmwalk-soak: %.3f simulated h, %d falls, %.2f falls/h (per robot median %.2f, worst "
        "%.2f %s); %.1f s wall\nwrote %s/report.md, %s/soak.json\n",
        result.simulated_s() / 3600.0, result.falls(), rates.total_per_hour, rates.median,
        rates.worst, rates.worst_robot.c_str(), result.wall_s, out_dir.c_str(), out_dir.c_str());
  } catch (const std::exception& e) {
    return cli::Failure(app, e.what());
  }
  return 0;
}
