// The sensitivity table (`lipmwalk-eval --sensitivity`): one field of the robot's variation at a
// time, at each end of its documented range (doc/robot_variation.md), against the nominal robot.
// Per case a reduced protocol (SensitivityOptions): the forward walk at a fixed request (speed
// and CoM y-error, closed and open loop) and the largest lateral push held on the spot, closed
// and open loop. Everything is simulated.
#pragma once

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "eval/ablation.h"
#include "eval/protocol.h"
#include "eval/seed_stats.h"
#include "sim/robot_variation.h"

namespace lipmwalk::eval {

/// One row of the table: a single field changed from the nominal robot.
struct SensitivityCase {
  std::string field;  ///< the robot_variation key ("link_mass_scale.Torso"); "nominal" for none
  std::string value;  ///< the value in words, with unit ("x1.10", "+1.0 cm", "1.4 deg")
  sim::RobotVariation variation;
};

/// The nominal robot first, then for each field the ends of its range in DrawRandomVariation's
/// distributions (doc/robot_variation.md; about 2-3 sigma for the normal ones): torso mass
/// x0.9 / x1.1; torso CoM x and y -1 / +1 cm; leg encoder offsets -1.5 / +1.5 deg (3 sigma) on
/// LHipRoll, on LAnklePitch, and on every leg joint at once (the same signed offset); leg
/// backlash 0.5 / 1.4 deg; leg servo strength x0.92 / x1.08 and weak_knees' x0.7; leg armature
/// x0.9 / x1.1; leg friction x0.5 / x2; floor friction 0.5 / 0.9; IMU roll and pitch bias
/// -0.01 / +0.01 rad; extra latency 6 ms (the range is 0 .. 6 ms) and 24 ms (a stress).
std::vector<SensitivityCase> SensitivityCases();

/// The reduced protocol of each case: `seeds` seeds, only the fixed forward request (0.30 m/s)
/// and the lateral push on the spot (closed and open loop), 4 bisection steps.
ProtocolOptions SensitivityOptions(int seeds);

struct SensitivityRow {
  SensitivityCase c;
  EvalResult result;
};

/// Runs every case, options.workers cases at a time (each case's runs one after the other).
/// @throws std::exception if a run fails
std::vector<SensitivityRow> RunSensitivity(const std::vector<SensitivityCase>& cases,
                                           const ProtocolOptions& options,
                                           const std::function<void(const std::string&)>& log = {});

/// The six metrics of the table, each closed and open loop (index = 2 * kind + loop, loop 0 the
/// closed): forward speed at the request, CoM y-error there, largest lateral push held on the
/// spot.
inline constexpr int kNumSensitivityMetrics = 6;
struct SensitivityMetric {
  std::string key;    ///< metrics.json: "forward_speed_mps.closed_loop", ...
  std::string label;  ///< table header
  std::string unit;
  int digits = 3;
  bool push = false;  ///< per-seed values on the search's grid (its resolution)
};
const std::vector<SensitivityMetric>& SensitivityMetrics();

/// One value per seed (seed 1 first) of metric m of a case; a fall is a value: a seed that fell
/// at the forward request counts as 0 m/s and +inf mm, a seed that held no push of the search as
/// 0 N s. Empty when the metric was not run.
std::vector<double> SensitivityPerSeed(const EvalResult& r, int metric);

/// A cell of the table: the metric over the case's seeds (median, 95 % bootstrap interval,
/// seed_stats.h) and its paired difference against the nominal robot on the same seeds, with
/// the verdict (PairedVerdict, ablation.h: within noise when the interval of the difference
/// contains 0, or for a push comes within the search's resolution of it).
struct SensitivityCell {
  std::vector<double> per_seed;
  SampleStatistic value;
  SampleStatistic vs_nominal;  ///< n = 0 for the nominal row itself (or no nominal row)
  NoiseVerdict verdict = NoiseVerdict::kNotMeasured;
  double resolution = std::numeric_limits<double>::quiet_NaN();  ///< pushes [N s]
};
/// [row][metric], for the rows against the row whose field is "nominal".
std::vector<std::vector<SensitivityCell>> SensitivityCells(const std::vector<SensitivityRow>& rows);

/// The markdown tables: per case each metric's median over the seeds and its 95 % confidence
/// interval, the falls; then per case and metric the paired difference against the nominal
/// robot with its interval and whether it is within noise. Labelled simulated.
std::string FormatSensitivityTable(const std::vector<SensitivityRow>& rows);

}  // namespace lipmwalk::eval
