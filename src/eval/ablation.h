// The ablation table (issue 15, doc/parameters.md): evaluations of parameter overlays against a
// baseline evaluation, metric by metric, each difference marked as within the noise or not.
// `lipmwalk-eval --compare BASE OVERLAY... --out DIR` writes DIR/ablation.md from the folders'
// metrics.json (their "seed_statistics", seed_stats.h).
//
// A difference is *within noise* when the two medians' 95 % confidence intervals over the seeds
// overlap (the seed-to-seed spread: with 3 seeds each interval is the seeds' range) or, for a
// push, lie no more than the search's resolution apart, and *beyond noise* when they do not. With
// one seed there is no interval: the verdict is "one seed", not a difference (a one-seed figure can
// sit 30 % off the others, issue 15).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "eval/seed_stats.h"

namespace lipmwalk::eval {

/// One metric of one evaluation (metrics.json "seed_statistics").
struct MetricOverSeeds {
  double reported = 0.0;  ///< NaN where null
  double median = 0.0;
  double ci95_lo = 0.0;
  double ci95_hi = 0.0;
  int seeds = 0;
  double resolution = 0.0;  ///< a push search's resolution [N s]; NaN for the other metrics
};

/// Metric key -> its statistic, from a metrics.json file: its "seed_statistics", or, for an
/// evaluation of `--balance`, its "balance.statistics" as "balance.<key>" (the closed loop's
/// median and interval over the metric's sample, robots or robots x seeds; `seeds` is the sample's
/// size).
/// @throws std::runtime_error naming the file if it cannot be read or has no seed_statistics
std::map<std::string, MetricOverSeeds> ReadSeedStatistics(const std::string& metrics_json);

enum class NoiseVerdict { kWithinNoise, kHigher, kLower, kOneSeed, kNotMeasured };

/// `x` against `base`: intervals that overlap, or lie apart by no more than the larger of the two
/// search resolutions (a push: per-seed values on a bisection grid), are within noise; kHigher /
/// kLower when x's whole interval lies above / below base's beyond that; kOneSeed when either
/// has fewer than 2 seeds.
NoiseVerdict CompareToBaseline(const MetricOverSeeds& base, const MetricOverSeeds& x);

/// A paired difference x - base over the same seeds (PairedDifference, seed_stats.h; the
/// sensitivity table): within noise when its 95 % interval reaches 0, or comes within
/// `resolution` of it (a push search's grid; NaN or 0: none); kHigher / kLower when the whole
/// interval lies above / below that; kOneSeed with a single pair; kNotMeasured with none.
NoiseVerdict PairedVerdict(const SampleStatistic& diff, double resolution = 0.0);

/// "within noise", "higher (beyond noise)", "lower (beyond noise)", "one seed", "not measured".
const char* VerdictText(NoiseVerdict v);

/// The table (markdown): one row per metric key that at least one evaluation has, one column per
/// evaluation (names[0] is the
/// baseline) with "median [lo .. hi]", and the verdict of each overlay against the baseline.
std::string FormatAblationTable(const std::vector<std::string>& names,
                                const std::vector<std::map<std::string, MetricOverSeeds>>& runs);

/// The metric keys of the table, in order (speeds, CoM errors, pushes on the spot, odometry; then
/// the balance evaluation's).
const std::vector<std::string>& AblationKeys();

}  // namespace lipmwalk::eval
