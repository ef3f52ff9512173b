// The single robot's metrics over the noise seeds (issue 15): every metric of the report as one
// value per seed, their median and the 95 % percentile-bootstrap interval of that median
// (bootstrap.h), for metrics.json ("seed_statistics") and report.md.
//
// One value per seed (seed s = 1..K, in the protocol's order):
//   maximum speed of a direction  the highest speed seed s measured on a ramp point it did not
//                                 fall on (the ramp itself stops where points stop holding on
//                                 every seed, so a seed's value never lies beyond the ramp)
//   CoM y-error on the spot, at 10 cm/s: seed s's mean |expected - measured| over the window;
//                                 at full speed: seed s's at the ramp point the report takes
//   largest push held              the largest impulse of the search's trials that seed s held
//                                 (the search bisects on "no seed falls", so every seed's value
//                                 is at least the reported one, and on the search's grid)
//   odometry error                 the mean over the two courses of seed s's error
// A seed without a value (it fell at every point, on a course, ...) is left out (NaN in
// per_seed); the statistics are over the seeds that have one.
//
// What the interval means with K seeds: the bootstrap of a median of K values can only return
// those values (or midpoints of two); for K = 3 and K = 5 the 95 % interval is their whole range
// (min .. max). The exact, distribution-free probability that the order statistics x(i) .. x(j)
// of K seeds enclose the true median is P(i <= B <= j - 1), B ~ Binomial(K, 1/2)
// (`coverage`): 75 % for the range of 3 seeds, 93.8 % for 5. With more seeds the percentile
// bootstrap cuts inside the range, and its exact coverage swings with K between about 78 % and
// 97 % (6 seeds: x(2) .. x(5), 78 %; 9 seeds: 96 %; 12 seeds: x(4) .. x(9), 85 %): the interval
// is not a 95 % one for few values, and `coverage` says what it is. So with the default 3 seeds
// the "95 %" interval is the seeds' range and covers the median three times in four; 5 seeds
// (93.8 %) or 9 (96 %) come close to 95 %. Where values tie (the pushes' bisection grid) the
// coverage is not stated (NaN).
//
// The same statistic serves the reports whose values are over robots and seeds (SampleStatistic:
// `lipmwalk-eval --balance`, `--odometry`, `--sensitivity`): MakeSampleStatistic keeps a fall as
// a value (+inf for an error, 0 for a speed or a push, as the caller puts it) and counts it, and
// PairedDifference gives the difference of two robots on the same seeds with its interval.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "eval/protocol.h"

namespace lipmwalk::eval {

struct SeedStatistic {
  std::string key;    ///< the metrics.json key ("forward_max_mps", "push_max_Ns.lateral", ...)
  std::string label;  ///< in words, for report.md
  std::string unit;
  double reported = std::numeric_limits<double>::quiet_NaN();  ///< the metric as the report has it
  std::vector<double> per_seed;  ///< seed 1 first; NaN where the seed has no value
  int n = 0;                     ///< seeds with a value
  double median = std::numeric_limits<double>::quiet_NaN();
  double ci95_lo = std::numeric_limits<double>::quiet_NaN();  ///< BootstrapMedianCi95
  double ci95_hi = std::numeric_limits<double>::quiet_NaN();
  double coverage = std::numeric_limits<double>::quiet_NaN();  ///< see the file comment
  /// A push search's resolution (ImpulseSearch::Resolution, the width of its last bisection
  /// interval) [N s]: per-seed values on its grid cannot tell smaller differences; NaN for the
  /// other metrics.
  double resolution = std::numeric_limits<double>::quiet_NaN();
};

/// P(x(i) <= median <= x(j)) for the order statistics of n values of a continuous distribution
/// (1 <= i <= j <= n): the probability that i <= B <= j - 1, B ~ Binomial(n, 1/2).
double OrderStatisticCoverage(int n, int i, int j);

/// The statistic of one metric from its per-seed values (NaN: no value): median, interval and
/// its coverage over the finite values.
SeedStatistic MakeSeedStatistic(std::string key, std::string label, std::string unit,
                                double reported, std::vector<double> per_seed);

/// A metric over a sample (robots x seeds, robots, or seeds): its median, the 95 % percentile-
/// bootstrap interval of the median (BootstrapMedianCi95) and that interval's exact coverage
/// (as SeedStatistic's; NaN where values tie).
struct SampleStatistic {
  int n = 0;      ///< values in the sample (falls included)
  int falls = 0;  ///< of them +-inf: a fall counted as the worst value
  double median = std::numeric_limits<double>::quiet_NaN();
  double ci95_lo = std::numeric_limits<double>::quiet_NaN();
  double ci95_hi = std::numeric_limits<double>::quiet_NaN();
  double coverage = std::numeric_limits<double>::quiet_NaN();
};

/// The statistic of `values`: NaN entries are not measured and left out; +-inf entries (a fall
/// as the worst value: +inf for an error) stay in the sample, are ordered as numbers and counted
/// in `falls` (a median or bound that reaches one is +-inf).
SampleStatistic MakeSampleStatistic(const std::vector<double>& values);

/// The paired difference x[s] - base[s] (the same seed on two robots; s over the shorter of the
/// two): the statistic of the differences. A pair with a NaN side is left out, and so is a pair
/// where both sides are the same infinity (both fell: no difference can be told); a pair where
/// one side fell is +-inf.
SampleStatistic PairedDifference(const std::vector<double>& x, const std::vector<double>& base);

/// "lo .. hi" of the interval with `digits` decimals ("n/a" for none; "inf" for a fall).
std::string IntervalText(const SampleStatistic& s, int digits);
/// The coverage in per cent ("75.0 %"), "ties" where it is not stated, "one value" for one (its
/// interval [v, v] has coverage 0), "-" for no values.
std::string CoverageText(const SampleStatistic& s);

/// Per seed: the largest impulse of a push search's trials that the seed held (the file
/// comment); NaN where the seed held none or p is null.
std::vector<double> PushPerSeed(const PushResult* p, int seeds);
/// Per seed: the highest speed the seed measured on a ramp point it did not fall on, times
/// `scale`; NaN where it has none.
std::vector<double> RampPerSeed(const SpeedRamp& ramp, int seeds, double scale);

/// Every metric of the single-robot report (the file comment): the four maximum speeds, the
/// three CoM y-errors, the pushes on the spot and at half speed (closed and open loop), the
/// odometry's position and heading error. A metric the protocol did not measure has n = 0.
std::vector<SeedStatistic> SeedStatistics(const EvalResult& result);

}  // namespace lipmwalk::eval
