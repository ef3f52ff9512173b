// What lipmwalk-tune writes into its output folder:
//   evaluations.csv  one row per rated parameter set: iteration, particle, every tuned parameter,
//                    objective, its parts (com_error_y, speed_error, fall_penalty, weighted),
//                    valid, then per scenario <name>.com_error_y_mm, .speed_error_mm_s, .fell,
//                    .fall_time_s, .window_cycles (empty where not applicable). Numbers are the
//                    shortest text that reads back exactly; nothing depends on the clock, so the
//                    same spec and seed give the same file.
//   best.yaml        the best set as a parameter overlay (base_params with the tuned values), as
//                    lipmwalk's config loading and a scenario's `params:` accept it, under a
//                    comment header naming the spec, the objective value and the date.
//   report.md        the spec, the best value per iteration, the best parameters against the
//                    start values, the best set's rating per scenario, and the wall time; with
//                    several noise seeds the start's and the best's rating per seed, median and
//                    95 % confidence interval (RatingPerSeed).
#pragma once

#include <string>
#include <vector>

#include "tune/spec.h"
#include "tune/tuner.h"

namespace lipmwalk::tune {

/// How the run went, for the report and the header of best.yaml.
struct RunInfo {
  std::string command;  ///< the command line
  std::string date;     ///< UTC, ISO 8601 ("2024-05-01T12:00:00Z")
  double wall_time_s = 0.0;
  int threads = 1;
};

/// evaluations.csv.
std::string EvaluationsCsv(const TuneSpec& spec, const TuneResult& result);

/// The best set as a nested YAML map (no header): base_params overlaid by the tuned values.
std::string BestParamsYaml(const TuneSpec& spec, const TuneResult& result);

/// best.yaml: a comment header, then BestParamsYaml.
std::string BestFile(const TuneSpec& spec, const TuneResult& result, const RunInfo& info);

/// A set's rating per noise seed of a spec expanded by WithNoiseSeeds (K = spec.seeds): entry k
/// is sum_s weight_s share_s over the spec's scenarios on their k-th seed (their mean is
/// e.value). Empty for an invalid set or a spec whose scenarios are not K copies each.
std::vector<double> RatingPerSeed(const TuneSpec& spec, const Evaluation& e);

/// report.md (with --seeds K > 1 also the start's and the best set's rating per seed, their
/// medians and 95 % bootstrap intervals, and the paired difference).
std::string ReportMarkdown(const TuneSpec& spec, const TuneResult& result, const RunInfo& info);

/// Writes the three files into dir (created if missing).
/// @throws std::runtime_error if a file cannot be written
void WriteTuneOutputs(const std::string& dir, const TuneSpec& spec, const TuneResult& result,
                      const RunInfo& info);

/// The current time, UTC, ISO 8601.
std::string UtcNow();

}  // namespace lipmwalk::tune
