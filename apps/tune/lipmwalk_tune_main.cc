// lipmwalk-tune SPEC.yaml --out DIR [--resume] [--threads N] [--seed S] [--particles N]
//               [--iterations N] [--seeds K]
//
// Tunes engine parameters with a Particle Swarm Optimization in the simulator (paper section 4;
// the spec format: src/tune/spec.h, the rating: src/tune/objective.h) and writes
// DIR/evaluations.csv, DIR/best.yaml and DIR/report.md (src/tune/output.h). --seed, --particles
// and --iterations override the spec's pso settings. Progress goes to stderr, one line per
// iteration, and one progress line (src/exec/progress.h: done / total runs, the best rating so far,
// the ETA; in place on a terminal, every 10 % or 30 s in a log). --seeds K rates every scenario on
// K noise seeds (their mean). The study's state is DIR/journal.txt, written after every generation
// with best.yaml (src/tune/study.h): after an interruption (SIGINT, SIGTERM) `--resume` continues
// it and ends with exactly the result of an uninterrupted run; without --resume DIR must be new or
// empty. Exit status: 0 done, 1 the spec, the folder or a run failed, 2 bad arguments, 130
// interrupted (the generations done are kept). Command line: src/cli/cli.h (--help, --version,
// --opt=value).
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <exception>
#include <iostream>
#include <limits>
#include <string>

#include "cli/cli.h"
#include "exec/exec_cli11.h"
#include "exec/progress.h"
#include "tune/output.h"
#include "tune/parallel_for.h"
#include "tune/spec.h"
#include "tune/study.h"
#include "tune/tuner.h"

namespace tn = lipmwalk::tune;

namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void OnSignal(int sig) {
  g_stop = 1;
  std::signal(sig, SIG_DFL);  // a second one ends the program at once
}

}  // namespace

int main(int argc, char** argv) {
  namespace cli = lipmwalk::cli;
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  std::string spec_path, out_dir, command = "lipmwalk-tune";
  for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
  int threads = tn::DefaultThreads();
  long long seed = -1, particles = -1, iterations = -1, seeds = -1;
  bool resume = false;
  CLI::App app(
      "Tunes engine parameters with a Particle Swarm Optimization in the simulator and writes "
      "DIR/evaluations.csv, DIR/best.yaml and DIR/report.md. Progress goes to stderr.",
      "lipmwalk-tune");
  cli::Setup(&app,
             "Exit status: 0 done, 1 the spec, the folder or a run failed, 2 bad arguments, 130 "
             "interrupted (continue with --resume).");
  app.add_option("SPEC", spec_path, "The tuning spec (YAML, src/tune/spec.h)")
      ->required()
      ->type_name("FILE");
  app.add_option("--out", out_dir, "Output directory (new or empty, unless --resume)")
      ->required()
      ->type_name("DIR");
  app.add_flag("--resume", resume,
               "Continue the interrupted (or finished, with more --iterations) study in DIR");
  app.add_option("--threads", threads, "Runs in parallel (default: the number of cores)")
      ->transform(cli::Integer(1, 1024));
  app.add_option("--seed", seed, "The swarm's seed (default: the spec's pso.seed)")
      ->transform(cli::Integer(0, std::numeric_limits<long long>::max()))
      ->default_str("spec");
  app.add_option("--particles", particles, "Swarm size (default: the spec's pso.particles)")
      ->transform(cli::Integer(1, 10000))
      ->default_str("spec");
  app.add_option("--iterations", iterations, "Generations (default: the spec's pso.iterations)")
      ->transform(cli::Integer(1, 100000))
      ->default_str("spec");
  app.add_option("--seeds", seeds,
                 "Noise seeds per scenario, the rating their mean (default: the spec's seeds)")
      ->transform(cli::Integer(1, 100))
      ->default_str("spec");
  lipmwalk::exec::ExecOptions exec_options;  // --executor ... (src/exec, doc/cluster.md)
  lipmwalk::exec::AddExecOptions(app, &exec_options);
  if (const int status = cli::Parse(app, argc, argv); status >= 0) return status;
  if (const std::string e = lipmwalk::exec::CheckExecOptions(exec_options); !e.empty()) {
    return cli::UsageError(app, e);
  }
  lipmwalk::exec::InstallExecutor(exec_options);
  if (out_dir.empty()) return cli::UsageError(app, "--out needs a directory");

  try {
    tn::TuneSpec spec = tn::LoadTuneSpec(spec_path);
    if (seed >= 0) spec.pso.seed = static_cast<std::uint64_t>(seed);
    if (particles > 0) spec.pso.particles = static_cast<int>(particles);
    if (iterations > 0) spec.pso.iterations = static_cast<int>(iterations);
    spec = tn::WithNoiseSeeds(spec, seeds > 0 ? static_cast<int>(seeds) : spec.seeds);
    // SIGINT / SIGTERM end the study after the generation being rated (a second one kills)
    std::signal(SIGINT, OnSignal);
    std::signal(SIGTERM, OnSignal);
    std::fprintf(stderr,
                 "lipmwalk-tune: %zu parameters, %zu scenarios, %d x %d evaluations, %d threads\n",
                 spec.parameters.size(), spec.scenarios.size(), spec.pso.particles,
                 spec.pso.iterations, threads);
    // every run of the study: particles x iterations x scenarios (tuner.h reports each once)
    lipmwalk::exec::ProgressLine progress(std::cerr, ::isatty(STDERR_FILENO) != 0, "lipmwalk-tune",
                                          lipmwalk::exec::SteadySeconds);
    progress.SetTotal(static_cast<std::int64_t>(spec.pso.particles) * spec.pso.iterations *
                          static_cast<std::int64_t>(spec.scenarios.size()),
                      false);
    const lipmwalk::exec::ScopedProgress installed(&progress, false);
    tn::TuneOptions options;
    options.threads = threads;
    options.on_generation = [&](int it, const tn::TuneResult& r) {
      const double s = std::chrono::duration<double>(Clock::now() - start).count();
      const double best = r.pso.best_value_per_iteration.back();
      char line[128];
      std::snprintf(line, sizeof line, "iteration %d/%d: best %.4f (%.0f s)", it + 1,
                    spec.pso.iterations, best, s);
      progress.SetBest(best);
      progress.Log(line);
    };
    options.stop_requested = [] { return g_stop != 0; };
    tn::RunInfo info;
    info.command = command;
    info.date = tn::UtcNow();
    info.threads = threads;
    try {
      const tn::TuneResult result = tn::RunStudy(spec, out_dir, resume, options, info);
      progress.Finish();
      std::printf("best objective %.4f (start %.4f) after %zu evaluations: %s/best.yaml\n",
                  result.best().value, result.start().value, result.evaluations.size(),
                  out_dir.c_str());
    } catch (const tn::TuneInterrupted& e) {
      progress.Finish();
      std::fprintf(stderr,
                   "lipmwalk-tune: interrupted after %d of %d generations (journal and best.yaml "
                   "in %s); continue with --resume\n",
                   e.generations_done, spec.pso.iterations, out_dir.c_str());
      return 130;
    }
  } catch (const std::exception& e) {
    return cli::Failure(app, e.what());
  }
  return 0;
}
