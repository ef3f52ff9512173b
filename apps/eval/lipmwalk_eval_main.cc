// lipmwalk-eval [--quick] --out DIR [--video | --no-video] [--jobs N] [--params FILE ...]
//               [--seeds K] [--robots N [--no-game-half] | --sensitivity] [--balance]
//               [--odometry]
//
// Runs the evaluation protocol of paper section 4 in the simulator (src/eval/protocol.h), in
// parallel over the available cores, and writes DIR/report.md, DIR/metrics.json, the plots
// (DIR/*.png, by tools/eval_plots.py), one MP4 per scenario class (DIR/video_<class>.mp4; by
// default in the full run only), DIR/params.yaml, DIR/scenarios/<class>.yaml and DIR/series/.
//
// --robots N: the population (src/eval/population.h): the nominal robot, the shipped profiles
// and N random robots, each through the population protocol (ProtocolOptions::Population, K
// seeds, default 2), then the game half (scenarios/game_half.yaml) per robot; DIR/report.md and
// DIR/metrics.json summarise the population, DIR/robots/NAME/ hold each robot's metrics.json,
// report.md and scenarios. No videos.
// --balance [--quick]: issue 12's balance targets over the population (--robots N, default 8),
// open and closed loop (src/eval/balance_protocol.h, doc/balance.md); DIR/report.md,
// DIR/metrics.json, DIR/fig10_push.svg, DIR/series/fig10_push.csv.
// --compare BASE DIR...: the ablation table of evaluation folders (src/eval/ablation.h),
// DIR/ablation.md; runs nothing.
// --odometry [--quick] [--robots N] [--seeds K]: issue 13's odometry courses, target accuracy
// and heading drift (src/eval/odometry_courses.h, doc/odometry.md), the nominal robot alone or
// with --robots N the population; DIR/report.md, DIR/metrics.json, DIR/odometry_paths.svg.
// --sensitivity: one variation field at a time (src/eval/sensitivity.h), K seeds (default 2);
// DIR/report.md, DIR/metrics.json, DIR/sensitivity.md (the table).
// Every argument and every input file (the --params overlays onto the engine's parameters, the
// game half's scenario) is read and checked before DIR is created.
// Exit status: 0 done, 1 a run, a plot or a video failed, 2 bad arguments. Command line:
// src/cli/cli.h (--help, --version, --opt=value).
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "cli/cli.h"
#include "config/params_yaml.h"
#include "eval/ablation.h"
#include "eval/balance_protocol.h"
#include "eval/odometry_courses.h"
#include "eval/population.h"
#include "eval/protocol.h"
#include "eval/report.h"
#include "eval/sensitivity.h"
#include "exec/exec_cli11.h"
#include "exec/progress.h"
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

std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

using Log = std::function<void(const std::string&)>;
using TimePoint = std::chrono::steady_clock::time_point;

double Since(TimePoint start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

int RunPlots(const std::string& out_dir, const std::vector<std::string>& expected,
             ev::ReportContext* ctx) {
  const std::string plot_cmd = "/usr/bin/python3 " +
                               ShellQuote(SourceDir() + "/tools/eval_plots.py") + " " +
                               ShellQuote(out_dir);
  if (std::system(plot_cmd.c_str()) != 0) {
    std::fprintf(stderr, "lipmwalk-eval: the plots failed: %s\n", plot_cmd.c_str());
    return 1;
  }
  for (const std::string& png : expected) {
    if (!fs::exists(fs::path(out_dir) / png)) {
      std::fprintf(stderr, "lipmwalk-eval: the plots did not write %s\n", png.c_str());
      return 1;
    }
    ctx->plots.push_back(png);
  }
  return 0;
}

int RunSensitivityMode(const ev::ProtocolOptions& options, const std::string& out_dir,
                       ev::ReportContext* ctx, TimePoint start, const Log& log,
                       const std::function<void()>& finish) {
  try {
    const std::vector<ev::SensitivityCase> cases = ev::SensitivityCases();
    fs::create_directories(out_dir);
    std::fprintf(stderr, "lipmwalk-eval: sensitivity, %zu cases, %d seed(s), %d worker(s)\n",
                 cases.size(), options.seeds, options.workers);
    const std::vector<ev::SensitivityRow> rows = ev::RunSensitivity(cases, options, log);
    finish();
    ctx->total_wall_s = Since(start);
    const fs::path dir(out_dir);
    ev::WriteTextFile((dir / "metrics.json").string(), ev::FormatSensitivityJson(rows, *ctx));
    ev::WriteTextFile((dir / "report.md").string(), ev::FormatSensitivityReport(rows, *ctx));
    ev::WriteTextFile((dir / "sensitivity.md").string(), ev::FormatSensitivityTable(rows));
    int runs = 0;
    for (const ev::SensitivityRow& r : rows) runs += r.result.runs_total;
    std::printf("lipmwalk-eval: sensitivity, %zu cases, %d runs in %.1f s\n", rows.size(), runs,
                ctx->total_wall_s);
  } catch (const std::exception& e) {
    finish();
    std::fprintf(stderr, "lipmwalk-eval: %s\n", e.what());
    return 1;
  }
  std::printf("wrote %s/report.md, %s/metrics.json, %s/sensitivity.md\n", out_dir.c_str(),
              out_dir.c_str(), out_dir.c_str());
  return 0;
}

int RunPopulationMode(const ev::ProtocolOptions& options, int random_robots, bool game_half,
                      const std::string& out_dir, ev::ReportContext* ctx, TimePoint start,
                      const Log& log, const std::function<void()>& finish) {
  ev::PopulationResult pop;
  try {
    // the profiles are read (and checked) before anything is written
    const std::vector<ev::PopulationRobot> robots =
        ev::BuildPopulation(random_robots, lipmwalk::sim::DefaultProfileDir());
    fs::create_directories(out_dir);
    std::fprintf(stderr, "lipmwalk-eval: population, %zu robots, %d seed(s), %d worker(s)\n",
                 robots.size(), options.seeds, options.workers);
    pop = ev::RunPopulation(robots, options, log);
    if (game_half) {
      const std::string scenario = SourceDir() + "/scenarios/game_half.yaml";
      pop.game_half = ev::RunGameHalves(scenario, robots, options.workers, log);
    }
    finish();
    const fs::path dir(out_dir);
    for (std::size_t i = 0; i < pop.robots.size(); ++i) {
      const fs::path rdir = dir / "robots" / ev::RobotSlug(pop.robots[i].name);
      const ev::EvalResult& r = pop.results[i];
      fs::create_directories(rdir / "scenarios");
      for (const ev::VideoSpec& v : r.videos) {
        ev::WriteTextFile((rdir / "scenarios" / (v.name + ".yaml")).string(), v.run.yaml);
      }
      ev::ReportContext rctx = *ctx;
      ev::WriteTextFile((rdir / "metrics.json").string(), ev::FormatMetricsJson(r, rctx));
      ev::WriteTextFile((rdir / "report.md").string(), ev::FormatReport(r, rctx));
    }
    ev::WriteTextFile((dir / "params.yaml").string(),
                      pop.results.empty() ? std::string() : pop.results.front().params_yaml);
    ev::WriteTextFile((dir / "metrics.json").string(), ev::FormatPopulationMetricsJson(pop, *ctx));
    if (RunPlots(out_dir, {"population_spread.png"}, ctx) != 0) return 1;
    ctx->total_wall_s = Since(start);
    ev::WriteTextFile((dir / "metrics.json").string(), ev::FormatPopulationMetricsJson(pop, *ctx));
    ev::WriteTextFile((dir / "report.md").string(), ev::FormatPopulationReport(pop, *ctx));
  } catch (const std::exception& e) {
    finish();
    std::fprintf(stderr, "lipmwalk-eval: %s\n", e.what());
    return 1;
  }
  int runs = 0, falls = 0;
  for (const ev::EvalResult& r : pop.results) {
    runs += r.runs_total;
    falls += r.falls_total;
  }
  std::printf("lipmwalk-eval: population of %zu robots, %d runs (%d fell) in %.1f s\n",
              pop.robots.size(), runs, falls, ctx->total_wall_s);
  std::printf("wrote %s/report.md, %s/metrics.json\n", out_dir.c_str(), out_dir.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  namespace cli = lipmwalk::cli;
  bool quick = false, video_on = false, video_off = false;
  int jobs = 0;
  int seeds = 0;    // 0: the mode's default
  int robots = -1;  // -1: the single nominal robot
  bool sensitivity = false, no_game_half = false;
  bool balance = false;                      // --balance: src/eval/balance_protocol.h
  bool pushes_only = false;                  // --pushes-only: the balance mode's pushes alone
  bool odometry = false;                     // --odometry: src/eval/odometry_courses.h
  std::vector<std::string> odometry_items;   // --odometry-items: a subset of them
  std::vector<std::string> odometry_robots;  // --odometry-robot: of the population
  std::string out_dir;
  std::vector<std::string> param_files;
  std::vector<std::string> compare_dirs;  // --compare: src/eval/ablation.h
  std::string command = "lipmwalk-eval";
  for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
  CLI::App app(
      "Runs the evaluation protocol of paper section 4 in the simulator, in parallel, and writes "
      "DIR/report.md, DIR/metrics.json, the plots, the videos, DIR/params.yaml, DIR/scenarios/ "
      "and DIR/series/. Every argument and input file is checked before DIR is created.",
      "lipmwalk-eval");
  cli::Setup(&app, "Exit status: 0 done, 1 a run, a plot or a video failed, 2 bad arguments.");
  app.add_flag("--quick", quick, "The reduced set (1 seed, coarser ramps, 2 m courses; no videos)");
  app.add_option("--out", out_dir, "Output directory")->required()->type_name("DIR");
  CLI::Option* video_opt =
      app.add_flag("--video", video_on, "Render the videos (default in the full run)");
  app.add_flag("--no-video", video_off, "Do not render them")->excludes(video_opt);
  app.add_option("--jobs", jobs, "Runs in parallel (default: the number of cores)")
      ->transform(cli::Integer(1, 1024))
      ->default_str("cores");
  app.add_option("--params", param_files, "A parameter overlay applied to every run (repeatable)")
      ->allow_extra_args(false)
      ->check(CLI::ExistingFile)
      ->type_name("FILE");
  app.add_option("--seeds", seeds,
                 "Noise seeds per point (default 3; 2 with --robots and --sensitivity)")
      ->transform(cli::Integer(1, 20))
      ->default_str("mode");
  CLI::Option* robots_opt =
      app.add_option("--robots", robots,
                     "The population: nominal, the profiles and N random robots")
          ->transform(cli::Integer(0, 200))
          ->default_str("none");
  app.add_flag("--no-game-half", no_game_half,
               "With --robots: skip the 10-minute game half per robot")
      ->needs(robots_opt);
  app.add_flag("--sensitivity", sensitivity,
               "One robot variation field at a time (the sensitivity table)")
      ->excludes(robots_opt);
  app.add_flag("--balance", balance,
               "Issue 12's balance targets over the population (--robots N, default 8; --quick; "
               "doc/balance.md)")
      ->excludes("--sensitivity")
      ->excludes(video_opt);
  app.add_option("--compare", compare_dirs,
                 "The ablation table: evaluation folders, the baseline first; writes "
                 "DIR/ablation.md (each metric's median and 95 % interval over the seeds, and "
                 "whether it differs from the baseline beyond noise). Runs nothing")
      ->type_name("DIR...");
  app.add_flag(
         "--pushes-only", pushes_only,
         "With --balance: the pushes alone (no calibration, divergence, tracking, ramps, CoM)")
      ->needs("--balance");
  app.add_flag("--odometry", odometry,
               "Issue 13's odometry courses, target accuracy and heading drift (the nominal robot, "
               "or --robots N; --seeds, --quick; doc/odometry.md)")
      ->excludes("--sensitivity")
      ->excludes("--balance")
      ->excludes(video_opt);
  app.add_option("--odometry-items", odometry_items,
                 "With --odometry: only these (course names, targets, drift_0.20, drift_0.30)")
      ->delimiter(',')
      ->needs("--odometry")
      ->type_name("ITEM,...");
  app.add_option("--odometry-robot", odometry_robots,
                 "With --odometry: only these robots of the population (nominal, worn, random:2)")
      ->delimiter(',')
      ->needs("--odometry")
      ->type_name("NAME,...");
  lipmwalk::exec::ExecOptions exec_options;  // --executor ... (src/exec, doc/cluster.md)
  lipmwalk::exec::AddExecOptions(app, &exec_options);
  if (const int status = cli::Parse(app, argc, argv); status >= 0) return status;
  if (!compare_dirs.empty()) {
    if (compare_dirs.size() < 2) {
      return cli::UsageError(app, "--compare needs the baseline folder and at least one more");
    }
    try {
      std::vector<std::string> names;
      std::vector<std::map<std::string, ev::MetricOverSeeds>> runs;
      for (const std::string& d : compare_dirs) {
        names.push_back(fs::path(d).lexically_normal().filename().string());
        if (names.back().empty())
          names.back() = fs::path(d).lexically_normal().parent_path().filename().string();
        runs.push_back(ev::ReadSeedStatistics((fs::path(d) / "metrics.json").string()));
      }
      const std::string table = "# Ablation against " + names[0] + " (simulated)\n\n" +
                                ev::FormatAblationTable(names, runs) + "\nCommand: `" + command +
                                "`\n";
      fs::create_directories(out_dir);
      ev::WriteTextFile((fs::path(out_dir) / "ablation.md").string(), table);
      std::printf("%s", table.c_str());
    } catch (const std::exception& e) {
      return cli::InputError(app, e.what());
    }
    return 0;
  }
  if (const std::string e = lipmwalk::exec::CheckExecOptions(exec_options); !e.empty()) {
    return cli::UsageError(app, e);
  }
  lipmwalk::exec::InstallExecutor(exec_options);
  if (out_dir.empty()) return cli::UsageError(app, "--out needs a directory");
  const int video = video_on ? 1 : video_off ? 0 : -1;  // -1: the mode's default
  const bool game_half = !no_game_half;
  if ((sensitivity || robots >= 0) && quick && !balance && !odometry) {
    return cli::UsageError(
        app, "--quick is for the single robot (use --seeds for a cheaper population)");
  }
  if ((sensitivity || robots >= 0) && video == 1) {
    return cli::UsageError(app, "--video is for the single robot");
  }
  // the input files, read as the runs will read them, before DIR exists (issue 11: a bad overlay
  // used to fail the first run, after DIR was created)
  try {
    const lipmwalk::sim::Scenario plain =
        lipmwalk::sim::ParseScenario("duration_s: 1\n", "eval_params.yaml");
    lipmwalk::Params params = lipmwalk::sim::MakeEngineParams(plain);
    for (const std::string& f : param_files) lipmwalk::config::ApplyParamsFile(f, &params);
    if (robots >= 0 && game_half) {
      lipmwalk::sim::LoadScenario(SourceDir() + "/scenarios/game_half.yaml");
    }
  } catch (const std::exception& e) {
    return cli::InputError(app, e.what());
  }
  // one progress line on stderr over every run, whatever the mode and the executor
  // (src/exec/progress.h): in place on a terminal, every 10 % or 30 s in a log; the rounds' lines
  // go between
  lipmwalk::exec::ProgressLine progress(std::cerr, ::isatty(STDERR_FILENO) != 0, "lipmwalk-eval",
                                        lipmwalk::exec::SteadySeconds);
  const lipmwalk::exec::ScopedProgress installed(&progress, true);
  if (balance) {
    return ev::RunBalanceMode(robots >= 0 ? robots : 8, seeds, quick, jobs, param_files, out_dir,
                              command, ev::GitCommit(SourceDir()), pushes_only);
  }
  if (odometry) {
    return ev::RunOdometryMode(robots, seeds, quick, jobs, param_files, out_dir, command,
                               ev::GitCommit(SourceDir()), odometry_items, odometry_robots);
  }
  const bool render = video < 0 ? !quick && robots < 0 && !sensitivity : video == 1;

  ev::ProtocolOptions options = sensitivity ? ev::SensitivityOptions(seeds > 0 ? seeds : 2)
                                : robots >= 0
                                    ? ev::ProtocolOptions::Population(seeds > 0 ? seeds : 2)
                                : quick ? ev::ProtocolOptions::Quick()
                                        : ev::ProtocolOptions::Full();
  if (seeds > 0) options.seeds = seeds;
  if (jobs > 0) options.workers = jobs;
  options.param_files = param_files;
  // a dead ffmpeg must surface as a write error, not kill the process
  std::signal(SIGPIPE, SIG_IGN);

  ev::ReportContext ctx;
  ctx.command = command;
  ctx.git_commit = ev::GitCommit(SourceDir());
  ctx.cpu_model = ev::CpuModel();
  ctx.nproc = static_cast<int>(std::thread::hardware_concurrency());
  const auto log = [&progress](const std::string& line) { progress.Log("  " + line); };
  const auto finish = [&progress] { progress.Finish(); };
  if (sensitivity) return RunSensitivityMode(options, out_dir, &ctx, start, log, finish);
  if (robots >= 0) {
    return RunPopulationMode(options, robots, game_half, out_dir, &ctx, start, log, finish);
  }
  ev::EvalResult result;
  try {
    fs::create_directories(out_dir);
    std::fprintf(stderr, "lipmwalk-eval: %s protocol, %d seed(s), %d worker(s)\n",
                 quick ? "quick" : "full", options.seeds, options.workers);
    result = ev::RunProtocol(options, log);
    progress.Finish();
    const fs::path dir(out_dir);
    ev::WriteSeries(result, out_dir);
    ev::WriteTextFile((dir / "params.yaml").string(), result.params_yaml);
    fs::create_directories(dir / "scenarios");
    for (const ev::VideoSpec& v : result.videos) {
      ev::WriteTextFile((dir / "scenarios" / (v.name + ".yaml")).string(), v.run.yaml);
    }
    // videos, one after the other in this thread (EGL is per process)
    if (render) {
      for (const ev::VideoSpec& v : result.videos) {
        const std::string file = "video_" + v.name + ".mp4";
        log("video " + file);
        ev::RenderVideo(v, (dir / file).string());
        ctx.videos.push_back(file);
      }
    }
    // plots: the script reads metrics.json and series/
    ev::WriteTextFile((dir / "metrics.json").string(), ev::FormatMetricsJson(result, ctx));
    if (RunPlots(out_dir,
                 {"fig9_com_y_on_the_spot.png", "fig10_com_y_push.png", "speed_per_direction.png",
                  "odometry_paths.png"},
                 &ctx) != 0) {
      return 1;
    }
    ctx.total_wall_s = std::chrono::duration<double>(Clock::now() - start).count();
    ev::WriteTextFile((dir / "metrics.json").string(), ev::FormatMetricsJson(result, ctx));
    ev::WriteTextFile((dir / "report.md").string(), ev::FormatReport(result, ctx));
  } catch (const std::exception& e) {
    progress.Finish();
    std::fprintf(stderr, "lipmwalk-eval: %s\n", e.what());
    return 1;
  }
  std::printf("lipmwalk-eval: %d runs (%d fell) in %.1f s\n", result.runs_total, result.falls_total,
              ctx.total_wall_s);
  std::printf("wrote %s/report.md, %s/metrics.json\n", out_dir.c_str(), out_dir.c_str());
  return 0;
}
