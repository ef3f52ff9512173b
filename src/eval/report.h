// The outputs of the evaluation: metrics.json (the keys of the issue and the details),
// report.md (a table next to the paper's section 4 figures, then the details), and the series
// the plots read (DIR/series/*.csv, tools/eval_plots.py).
#pragma once

#include <string>
#include <vector>

#include "eval/population.h"
#include "eval/protocol.h"
#include "eval/sensitivity.h"

namespace lipmwalk::eval {

/// Where and how the evaluation ran, for the report.
struct ReportContext {
  std::string command;              ///< the exact command line
  std::string git_commit;           ///< "unknown" if not available
  std::string cpu_model;            ///< /proc/cpuinfo "model name"
  int nproc = 0;                    ///< logical processors
  double total_wall_s = 0.0;        ///< protocol, plots and videos [s]
  std::vector<std::string> plots;   ///< PNG file names written (relative to DIR)
  std::vector<std::string> videos;  ///< MP4 file names written (relative to DIR)
};

/// One line of the report's summary: a simulated figure. For the pushes also the open loop's
/// figure and whether the closed loop holds clearly larger pushes (ClearlyLarger), a comparison of
/// two simulated figures.
struct SummaryLine {
  std::string key;        ///< the metrics.json key ("forward_max_mps", "push_max_Ns.lateral")
  std::string metric;     ///< what it is, in words
  double measured = 0.0;  ///< NaN if it could not be measured
  std::string unit;
  bool is_push = false;    ///< a push line: open_loop and clearly_larger are set
  double open_loop = 0.0;  ///< the open loop's figure (NaN: nothing held) [unit]
  bool clearly_larger = false;
};

/// The summary's simulated figures: the maximum speeds, the CoM y-errors, and per push axis the
/// closed against the open loop on the spot.
std::vector<SummaryLine> SummaryLines(const EvalResult& result);

/// One of the paper's figures (Graf & Roefer 2010, section 4): measured on a real Nao with the
/// authors' walk, so not of the same kind as the simulated ones; the report lists them apart.
struct PaperFigure {
  std::string key;  ///< the simulated metric it corresponds to (SummaryLine::key)
  std::string metric;
  double value = 0.0;
  std::string unit;
};

/// The paper's section 4 figures.
std::vector<PaperFigure> PaperFigures();

/// The closed loop holds "clearly larger" pushes than the open loop: it held something and
/// either the open loop held nothing or closed >= 1.2 open and closed - open exceeds the search
/// resolution (the width of the final bisection interval) [N s].
bool ClearlyLarger(double closed_Ns, double open_Ns, double resolution_Ns);

/// metrics.json: forward_max_mps, backward_max_mps, sideways_max_mps, turn_max_dps,
/// com_error_y_mm {in_place, v10, max_forward}, push_max_Ns {lateral, forward, backward},
/// push_max_Ns_open_loop, push_max_Ns_half_speed, push_max_Ns_half_speed_open_loop (same keys),
/// odometry_error_pct, odometry_error_deg, engine_cycle_us_median, realtime_factor, falls_total,
/// then the details (ramps, pushes, courses, falls by group, the closed against the open loop's
/// pushes, the paper's real-robot figures apart, machine). A value that could not be measured is
/// null. "seed_statistics": per metric key above (dotted for the nested ones:
/// "com_error_y_mm.in_place", "push_max_Ns_half_speed_open_loop.lateral", ...) the metric over
/// the noise seeds (seed_stats.h): reported, median, ci95_lo, ci95_hi (the 95 % percentile-
/// bootstrap interval of the median), coverage (its exact probability of enclosing the median;
/// null where values tie), resolution (a push search's, null for the others), seeds (with a
/// value), per_seed (null where a seed has none).
/// report.md's section "Over the seeds: median and 95 % confidence" shows the same.
std::string FormatMetricsJson(const EvalResult& result, const ReportContext& context);

/// Text of a number with `digits` decimals, "n/a" for NaN or infinity, never "-0.00".
std::string FormatFixed(double v, int digits);

/// report.md.
std::string FormatReport(const EvalResult& result, const ReportContext& context);

/// metrics.json of a population run (lipmwalk-eval --robots): "mode": "population", the robots
/// (name, kind, draw seed, variation as YAML), "metrics": per key of PopulationMetrics() its
/// label, unit, "better" ("higher" / "lower"), the median, the bad-end percentile ("p10" for
/// higher-is-better, "p90" for lower-is-better), the worst robot ("min" / "max"), "falls",
/// "robots" and "per_robot" (name -> value; null where the robot fell), then "per_robot" (name
/// -> every metric, its runs and falls), "game_half", the protocol's settings, the cost and the
/// machine. Values that are a fall (+inf) are null.
std::string FormatPopulationMetricsJson(const PopulationResult& pop, const ReportContext& context);

/// report.md of a population run: the population table (simulated), per-robot values, the game
/// half's motor temperatures, the paper's real-robot figures in a separate section.
std::string FormatPopulationReport(const PopulationResult& pop, const ReportContext& context);

/// metrics.json and report.md of `lipmwalk-eval --sensitivity`.
std::string FormatSensitivityJson(const std::vector<SensitivityRow>& rows,
                                  const ReportContext& context);
std::string FormatSensitivityReport(const std::vector<SensitivityRow>& rows,
                                    const ReportContext& context);

/// The game half's section of a report (markdown), knee temperatures against the Nao's limits.
std::string FormatGameHalf(const std::vector<GameHalfResult>& game_half);

/// Writes DIR/series/fig9_on_the_spot.csv, fig10_push.csv, course_straight.csv, course_L.csv
/// (header row; t, com_expected_y, com_measured_y, gt_x, gt_y, gt_yaw, odom_x, odom_y,
/// odom_theta, support_leg; SI).
/// @throws std::runtime_error if a file cannot be written
void WriteSeries(const EvalResult& result, const std::string& dir);

/// Writes `text` to `path`. @throws std::runtime_error if it cannot
void WriteTextFile(const std::string& path, const std::string& text);

/// The "model name" of /proc/cpuinfo; "unknown" if none.
std::string CpuModel();

/// `git rev-parse HEAD` of the repository at source_dir, with " (uncommitted changes)" when
/// tracked files differ from it; "unknown" if git or the repository is not available.
std::string GitCommit(const std::string& source_dir);

}  // namespace lipmwalk::eval
