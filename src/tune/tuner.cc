#include "tune/tuner.h"

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <stdexcept>

#include "eval/run_pool.h"
#include "tune/objective.h"
#include "tune/parallel_for.h"

namespace lipmwalk::tune {
namespace {

// A (position, scenario) run as a self-contained eval::RunSpec for the executors (src/exec): the
// scenario's text with `params` replaced by what MakeRunScenario merges (its own params, then
// base_params, then the particle) and `seed` by the noise seed of --seeds (WithNoiseSeeds). Named
// by a hash of that text: the same run in another generation, or after a restart, is the same job
// and is not repeated.
eval::RunSpec MakeRunSpec(const TuneSpec& spec, int scenario, const Eigen::VectorXd& x) {
  const TuneScenario& s = spec.scenarios.at(static_cast<std::size_t>(scenario));
  YAML::Node root = YAML::Load(s.text);
  const sim::Scenario run_scenario = MakeRunScenario(spec, scenario, x);
  root["params"] = run_scenario.params;
  // the noise seed of --seeds K (WithNoiseSeeds), as MakeRunScenario's runs in the threads have it
  if (s.noise_seed >= 0) root["seed"] = s.noise_seed;
  YAML::Emitter out;
  out << root;
  eval::RunSpec run;
  run.yaml = std::string(out.c_str()) + "\n";
  std::uint64_t h = 14695981039346656037ull;  // FNV-1a of the text
  for (const char c : run.yaml) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  char hash[24];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(h));
  run.name = "tune_" + s.name + "_" + hash;
  run.group = "tune";
  run.window_from_s = s.window_from_s;
  run.window_to_s = s.window_to_s;
  return run;
}

}  // namespace

std::vector<Evaluation> EvaluateGeneration(const TuneSpec& spec,
                                           const std::vector<Eigen::VectorXd>& xs, int threads) {
  const int n_x = static_cast<int>(xs.size());
  const int n_s = static_cast<int>(spec.scenarios.size());
  // validity: a rejected set runs nothing
  std::vector<std::string> problems(xs.size());
  for (int i = 0; i < n_x; ++i) {
    for (int s = 0; s < n_s && problems[i].empty(); ++s) {
      problems[i] = CheckParameterSet(spec, s, xs[i]);
    }
  }
  // runs: one job per (valid position, scenario), each writing its own slot
  std::vector<std::pair<int, int>> jobs;
  for (int i = 0; i < n_x; ++i) {
    if (!problems[i].empty()) {
      eval::NotifyRunsDone(n_s, false);  // the progress counts its runs as done, none ran
      continue;
    }
    for (int s = 0; s < n_s; ++s) jobs.emplace_back(i, s);
  }
  std::vector<std::vector<ScenarioRating>> ratings(
      xs.size(), std::vector<ScenarioRating>(spec.scenarios.size()));
  if (eval::HasRunAllExecutor()) {
    // --executor parallel | slurm | local --jobs-dir: the runs as job files (src/exec)
    std::vector<eval::RunSpec> specs;
    for (const auto& [i, s] : jobs) specs.push_back(MakeRunSpec(spec, s, xs[i]));
    // two positions may coincide: one job, rated twice
    std::vector<eval::RunSpec> unique;
    std::vector<std::size_t> slot(specs.size());
    for (std::size_t j = 0; j < specs.size(); ++j) {
      std::size_t k = 0;
      while (k < unique.size() && unique[k].name != specs[j].name) ++k;
      if (k == unique.size()) unique.push_back(specs[j]);
      slot[j] = k;
    }
    eval::NotifyRunsDone(static_cast<int>(specs.size() - unique.size()), false);
    const std::vector<eval::RunOutcome> outcomes = eval::RunAll(unique, threads);
    for (std::size_t j = 0; j < jobs.size(); ++j) {
      const auto [i, s] = jobs[j];
      ratings[i][s] = RateRun(spec.scenarios[s], spec.objective, outcomes[slot[j]].result);
    }
  } else {
    ParallelFor(static_cast<int>(jobs.size()), threads, [&](int j) {
      const auto [i, s] = jobs[static_cast<std::size_t>(j)];
      ratings[i][s] = RunAndRate(spec, s, xs[i]);
      eval::NotifyRunsDone(1, true);
    });
  }
  std::vector<Evaluation> out;
  out.reserve(xs.size());
  for (int i = 0; i < n_x; ++i) {
    out.push_back(problems[i].empty() ? CombineRatings(spec, std::move(ratings[i]))
                                      : InvalidEvaluation(spec, problems[i]));
  }
  return out;
}

TuneResult RunTune(const TuneSpec& spec, const TuneOptions& options) {
  if (options.threads < 1) throw std::invalid_argument("RunTune: threads must be >= 1");
  TuneResult result;
  const GenerationObjective objective = [&](int it, const std::vector<Eigen::VectorXd>& xs) {
    std::vector<Evaluation> generation;
    if (it < static_cast<int>(options.replay.size())) {
      const GenerationRecord& done = options.replay[static_cast<std::size_t>(it)];
      bool same = done.xs.size() == xs.size() && done.evaluations.size() == xs.size();
      for (std::size_t i = 0; same && i < xs.size(); ++i) {
        same = done.xs[i].size() == xs[i].size() && (done.xs[i].array() == xs[i].array()).all();
      }
      if (!same) {
        throw std::runtime_error(
            "generation " + std::to_string(it) +
            " of the journal holds other positions than the swarm proposes: it is "
            "not this study's");
      }
      generation = done.evaluations;
      eval::NotifyRunsDone(static_cast<int>(xs.size() * spec.scenarios.size()), false);
    } else {
      generation = EvaluateGeneration(spec, xs, options.threads);
      if (options.on_rated) options.on_rated(it, xs, generation);
    }
    std::vector<double> values;
    values.reserve(generation.size());
    for (Evaluation& e : generation) {
      values.push_back(e.value);
      result.evaluations.push_back(std::move(e));
    }
    return values;
  };
  const GenerationCallback on_generation = [&](int iteration, const PsoResult& so_far) {
    result.pso = so_far;
    if (options.on_generation) options.on_generation(iteration, result);
    if (options.stop_requested && options.stop_requested() && iteration + 1 < spec.pso.iterations) {
      throw TuneInterrupted(iteration + 1);
    }
  };
  result.pso = MinimizePso(SearchBounds(spec), spec.pso, objective, on_generation);
  return result;
}

}  // namespace lipmwalk::tune
