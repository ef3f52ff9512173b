// The tuning run: the swarm of pso.h over the spec's search box, each position rated by
// objective.h on all of the spec's scenarios, a generation's runs spread over threads.
//
// Every run of the study is reported once to eval::NotifyRunsDone (the progress line,
// src/exec/progress.h): as it finishes, or as not run for a rejected set, a position that
// coincides with another in the generation, and a generation replayed from a journal, so that a
// study reports particles x iterations x scenarios runs in all.
//
// Deterministic: the swarm draws its random numbers on the calling thread, and each run depends
// only on its scenario (with its own noise seed) and the position, so the evaluations are the same
// for a given seed whatever the thread count or the scheduling.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "tune/objective.h"
#include "tune/pso.h"
#include "tune/spec.h"

namespace lipmwalk::tune {

struct TuneResult {
  PsoResult pso;
  std::vector<Evaluation> evaluations;  ///< one per pso.evaluations entry, in the same order
  const Evaluation& best() const { return evaluations[pso.best_index]; }
  const Evaluation& start() const { return evaluations.front(); }  ///< generation 0, particle 0
};

/// One rated generation: the positions the swarm proposed and their ratings, in particle order.
struct GenerationRecord {
  std::vector<Eigen::VectorXd> xs;
  std::vector<Evaluation> evaluations;
};

struct TuneOptions {
  int threads = 1;  ///< runs in parallel (>= 1)
  /// Called after each generation with everything rated so far.
  std::function<void(int iteration, const TuneResult& so_far)> on_generation;
  /// Generations rated before (a resumed study's journal, study.h): generation k < replay.size()
  /// takes these ratings instead of running, after checking that the swarm proposed exactly
  /// replay[k].xs (else std::runtime_error: the record is not this study's).
  std::vector<GenerationRecord> replay;
  /// Called once per newly rated generation (not for replayed ones), before on_generation: the
  /// place to write it to the journal.
  std::function<void(int iteration, const std::vector<Eigen::VectorXd>& xs,
                     const std::vector<Evaluation>& evaluations)>
      on_rated;
  /// Asked after each generation (replayed ones too); true ends the study there with
  /// TuneInterrupted (e.g. after SIGINT).
  std::function<bool()> stop_requested;
};

/// The study stopped at stop_requested after `generations` complete generations.
class TuneInterrupted : public std::runtime_error {
 public:
  explicit TuneInterrupted(int generations)
      : std::runtime_error("interrupted after " + std::to_string(generations) + " generations"),
        generations_done(generations) {}
  int generations_done;
};

/// Runs the tuning of the spec (spec.pso: particles x iterations rated parameter sets, each on
/// every scenario).
/// @throws std::exception if a run fails
TuneResult RunTune(const TuneSpec& spec, const TuneOptions& options);

/// Rates one generation: the positions' validity first, then (position, scenario) runs in
/// parallel, combined per position in order.
/// @throws std::exception if a run fails
std::vector<Evaluation> EvaluateGeneration(const TuneSpec& spec,
                                           const std::vector<Eigen::VectorXd>& xs, int threads);

}  // namespace lipmwalk::tune
