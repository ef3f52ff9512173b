// The balance measurement of issue 12 (`lipmwalk-eval --balance`): every target of the issue,
// measured over the robot population (population.h), with the observer's feedback on (closed
// loop, the scenario's `closed_loop: true`) and off (open loop) side by side. Everything here is
// simulated; the perturbations are the simulated robot's (robot_variation.h), the engine never
// sees them.
//
// What it measures (doc/balance.md has the costs and the baseline):
//   - pushes: the largest impulse held (ImpulseSearch: doubling bracket, then bisection), along
//     +y (lateral_left), -y (lateral_right), +x (forward), -x (backward), on the spot and at half
//     speed (0.15 m/s forward), at the gait phases `push_phases` of either support leg. The push
//     waits, from `push_walk_in_s` after the walk request on, for the first cycle in which the
//     engine reports that support leg with its phase (MotionOutput::phase) rising past the wanted
//     value (the simulator's gait trigger, scenario keys at_support / at_phase); the engine is
//     told nothing. The phase at which the push actually began is measured afterwards from the
//     run's support-leg series (MeasuredPhase) and reported.
//   - calibration: encoder offsets of +-calibration_offset_rad on each single leg joint and on
//     the pairs of CalibrationPairs(), walking calibration_speed forward for calibration_walk_s.
//   - no divergence: torso CoM +-3 cm in x and y, leg servo strength x0.5, leg backlash 1.5 deg,
//     on the spot and at divergence_speed: a case where the closed loop falls and the open loop
//     does not is a divergence.
//   - speed tracking: measured / requested speed at fixed requests (TrackingRequests()).
//   - maximum speeds: the speed ramps of the protocol (speed_ramp.h) with the speed limit and the
//     step-size limit raised (RampLimit, RampParams), so that the maximum is a stability limit;
//     turning monotonic in the request (TurningDrop).
//   - CoM y-error (mean |expected - measured| over the window): on the spot, and at the highest
//     holding request of the forward ramp ("full speed").
// Per robot a push figure is the mean of the searches' largest holding impulses over the phases
// and support legs (and, for "lateral", both sides); over the population the median, the 10th
// percentile and the minimum (Quantile, population.h). The closed/open ratio is taken per robot,
// then its median.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "eval/impulse_search.h"
#include "eval/population.h"
#include "eval/run_pool.h"
#include "eval/scenarios.h"
#include "eval/seed_stats.h"
#include "eval/speed_ramp.h"
#include "lipmwalk/joints.h"
#include "sim/robot_variation.h"

namespace lipmwalk::eval {

/// The four push directions of the balance measurement (world frame at t = 0).
enum class BalancePush : int { kLateralLeft = 0, kLateralRight = 1, kForward = 2, kBackward = 3 };
inline constexpr int kNumBalancePushes = 4;
/// "lateral_left" (+y), "lateral_right" (-y), "forward" (+x), "backward" (-x).
const char* BalancePushName(BalancePush push);
/// The impulse vector of a push of magnitude impulse_Ns [N s].
std::array<double, 3> BalancePushImpulse(BalancePush push, double impulse_Ns);

/// The three reported push axes: lateral (both sides), forward, backward (as PushAxis).
inline constexpr int kNumBalanceAxes = 3;
/// The reported axis of a push direction (both lateral sides -> PushAxis::kLateral).
PushAxis AxisOf(BalancePush push);

/// The two gaits of the push measurement.
inline constexpr int kNumGaits = 2;  ///< 0 on the spot, 1 at half speed
const char* GaitName(int gait);      ///< "on_the_spot", "half_speed"

/// One fixed speed request of the tracking measurement.
struct TrackingRequest {
  std::string key;  ///< "forward_0.10", "sideways_0.10", "turning_1.00"
  Direction direction = Direction::kForward;
  double request = 0.0;  ///< magnitude [m/s] or [rad/s]
};
/// 0.10, 0.20, 0.30 m/s forward, 0.10 m/s sideways, 1.0 rad/s turning.
std::vector<TrackingRequest> TrackingRequests();

/// One encoder calibration case: offsets on one or two joints.
struct CalibrationCase {
  std::string name;  ///< "LHipRoll+2.0deg", "LHipRoll+2.0deg,LAnklePitch+2.0deg"
  std::vector<std::pair<Joint, double>> offsets_rad;
};
/// The documented joint pairs: of each leg hip roll + ankle pitch (the failing case), knee
/// + ankle pitch, hip pitch + knee, hip roll + ankle roll; and the two hip rolls together.
std::vector<std::pair<Joint, Joint>> CalibrationPairs();
/// The leg joints of LoLA (LHipYawPitch stands for the coupled pair).
std::vector<Joint> LegJoints();
/// The reference case of CalibrationCases: no offset (the same walk on the robot as it is).
inline constexpr const char* kCalibrationReference = "no_offset";
/// The reference (kCalibrationReference, no offset), every single leg joint at +offset and
/// -offset, then every pair of CalibrationPairs() with both
/// at +offset and both at -offset. [rad]
std::vector<CalibrationCase> CalibrationCases(double offset_rad);

/// One no-divergence case: a change of the simulated robot.
struct DivergenceCase {
  std::string name;  ///< "torso_com_x+0.03m", "servo_strength_legs_x0.5", "backlash_legs_1.5deg"
  sim::RobotVariation variation;  ///< applied on top of the robot's own (ApplyDivergence)
};
/// torso CoM +-com_offset_m in x and y, leg servo strength x servo_scale, leg backlash
/// backlash_rad.
std::vector<DivergenceCase> DivergenceCases(double com_offset_m, double servo_scale,
                                            double backlash_rad);

/// `base` with the case's changes: CoM offsets and backlash added, strength scales multiplied.
sim::RobotVariation Combine(const sim::RobotVariation& base, const sim::RobotVariation& change);

struct BalanceOptions {
  bool quick = false;
  int seeds = 3;  ///< runs per point (seeds 1..seeds); a point holds when none falls
  // pushes
  std::vector<double> push_phases{0.2, 0.5, 0.8};  ///< of a single support phase, [0, 1)
  std::vector<SupportLeg> push_legs{SupportLeg::kLeft, SupportLeg::kRight};
  std::vector<BalancePush> push_dirs{BalancePush::kLateralLeft, BalancePush::kLateralRight,
                                     BalancePush::kForward, BalancePush::kBackward};
  std::vector<double> push_speeds{0.0, 0.15};  ///< gait 0, 1: forward request [m/s]
  double push_first_Ns = 1.0;
  double push_cap_Ns = 6.0;
  int push_bisection_steps = 4;
  double push_walk_in_s = kPushAfterS;  ///< walk request to the earliest push [s]
  double push_trigger_window_s = kPushTriggerWindowS;
  double push_after_s = kAfterPushS;  ///< push end to the end of the run [s]
  // calibration
  bool calibration = true;
  bool calibration_all_robots = true;      ///< false: the nominal robot only
  double calibration_offset_rad = 0.0349;  ///< 2 deg
  double calibration_speed = 0.30;         ///< [m/s]
  double calibration_walk_s = 20.0;        ///< [s]
  /// The cases; empty: CalibrationCases(calibration_offset_rad).
  std::vector<CalibrationCase> calibration_cases;
  // no divergence
  bool divergence = true;
  bool divergence_all_robots = true;
  std::vector<double> divergence_speeds{0.0, 0.30};  ///< [m/s] forward
  double divergence_com_offset_m = 0.03;
  double divergence_servo_scale = 0.5;
  double divergence_backlash_rad = 1.5 * 3.14159265358979323846 / 180.0;
  /// The cases; empty: DivergenceCases(divergence_com_offset_m, _servo_scale, _backlash_rad).
  std::vector<DivergenceCase> divergence_cases;
  // tracking, ramps, CoM
  bool tracking = true;
  std::array<bool, kNumDirections> ramps{true, true, true, true};
  std::array<double, kNumDirections> ramp_step{0.02, 0.02, 0.02,
                                               10.0 * 3.14159265358979323846 / 180.0};
  std::array<double, kNumDirections> ramp_cap{0.60, 0.50, 0.40,
                                              200.0 * 3.14159265358979323846 / 180.0};
  int ramp_failures_to_stop = 2;
  /// Turning counts as monotonic when no holding point's measured rate is more than this
  /// fraction below an earlier holding point's (the +-5 % of the tracking target) [-].
  double monotonic_tolerance = 0.05;
  bool com = true;
  int workers = DefaultWorkers();
  std::vector<std::string> param_files;  ///< overlays after the defaults (protocol.h)

  static BalanceOptions Full() { return BalanceOptions{}; }
  /// 1 seed; pushes at phase 0.5 only, from 1 N s, 2 bisection steps, 3 s walk-in and 3 s after;
  /// calibration and divergence on the nominal robot only; ramp steps 0.04 m/s and 20 deg/s.
  static BalanceOptions Quick();
  /// These options with the pushes only (`--pushes-only`): no calibration, divergence, tracking,
  /// ramps or CoM runs.
  BalanceOptions PushesOnly() const;
};

/// One push search: a robot, a loop, a gait, a direction, a support leg and a phase.
struct BalancePushSearch {
  BalancePushSearch(int robot_, bool closed, int gait_, BalancePush dir_, SupportLeg leg_,
                    double phase_, const BalanceOptions& o)
      : robot(robot_),
        closed_loop(closed),
        gait(gait_),
        dir(dir_),
        leg(leg_),
        phase(phase_),
        search(o.push_first_Ns, o.push_cap_Ns, o.push_bisection_steps) {}
  int robot;
  bool closed_loop;
  int gait;
  BalancePush dir;
  SupportLeg leg;
  double phase;
  ImpulseSearch search;
  int untriggered = 0;  ///< runs whose push never found its phase (counted as falls)
  /// Over the seed-1 runs: the mean of the phase at which the push began, measured from the
  /// support-leg series (MeasuredPhase); NaN if none could be measured.
  double measured_phase_mean = std::numeric_limits<double>::quiet_NaN();
  int measured_phase_n = 0;
  /// The largest holding impulse, 0 when none held (a robot that holds nothing enters as 0).
  double Held() const;
};

/// Falls of one case (calibration or divergence) of one robot, per loop (0 closed, 1 open).
struct CaseFalls {
  std::string robot;
  std::string name;
  double speed = 0.0;  ///< [m/s]
  std::array<int, 2> runs{};
  std::array<int, 2> falls{};
  /// The closed loop fell and the open loop walked (every seed): the divergence of the issue.
  bool Diverges() const { return falls[0] > 0 && runs[1] > 0 && falls[1] == 0; }
};

/// Everything measured of one robot, per loop (index 0 closed, 1 open).
struct RobotBalance {
  std::string name;
  /// Mean of Held() over phases, legs (and both lateral sides) [loop][gait][axis]; NaN: not run.
  std::array<std::array<std::array<double, kNumBalanceAxes>, kNumGaits>, 2> push_mean_Ns;
  std::array<std::vector<SpeedRamp>, 2> ramps;        ///< per Direction (empty if not run)
  std::array<std::vector<double>, 2> tracking_ratio;  ///< per TrackingRequests(); NaN: fell
  std::array<double, 2> com_spot_mm;
  std::array<double, 2> com_full_mm;       ///< at the forward ramp's highest holding request
  std::array<double, 2> turning_drop_dps;  ///< TurningDrop of the turning ramp
  std::array<bool, 2> turning_monotonic{};
  /// Per seed (seed 1 first) of tracking_ratio [loop][request][seed] (a seed that fell: 0) and
  /// of com_spot_mm [loop][seed] (a seed that fell: +inf): the statistics over the population x
  /// seeds (BalanceStatistics).
  std::array<std::vector<std::vector<double>>, 2> tracking_ratio_per_seed;
  std::array<std::vector<double>, 2> com_spot_mm_per_seed;
  RobotBalance();
};

/// One line of the target table.
struct BalanceTarget {
  std::string key;     ///< metrics.json key under "balance.targets"
  std::string what;    ///< in words
  std::string target;  ///< the criterion ("ratio >= 1.3", ">= 3.25 N s", "0 cases")
  double open = std::numeric_limits<double>::quiet_NaN();
  double closed = std::numeric_limits<double>::quiet_NaN();
  /// Push rows: the population median of closed/open; divergence: the diverging cases.
  double ratio = std::numeric_limits<double>::quiet_NaN();
  std::string note;  ///< e.g. how many cases
  std::string unit;
  bool reached = false;
  bool measured = false;  ///< false: not run in this measurement (reached is false)
};

struct BalanceResult {
  BalanceOptions options;
  std::vector<PopulationRobot> robots;
  std::vector<BalancePushSearch> pushes;
  std::vector<RobotBalance> per_robot;  ///< same order as robots
  std::vector<CaseFalls> calibration;
  std::vector<CaseFalls> divergence;
  std::vector<BalanceTarget> targets;
  /// Fig. 10: the nominal robot, closed loop, on the spot, lateral_left push at the first phase
  /// with the right leg supporting: the largest holding trial's series, +-1.5 s around the push.
  std::vector<SeriesSample> fig10;
  double fig10_push_t = std::numeric_limits<double>::quiet_NaN();
  double fig10_impulse_Ns = std::numeric_limits<double>::quiet_NaN();
  int runs_total = 0;
  int falls_total = 0;
  double simulated_s = 0.0;  ///< over every run
  /// Runs and simulated time per RunSpec::group (push, ramp_forward, calibration, ...) [s].
  std::map<std::string, int> runs_by_group;
  std::map<std::string, double> simulated_s_by_group;
  double wall_time_s = 0.0;
  double cpu_time_s = 0.0;  ///< process CPU time of RunBalance, every thread (std::clock) [s]
  int rounds = 0;
};

// --- the logic (unit tested) ---

/// The phase at which a push starting at t_push_s began, from a series' support legs: (t_push -
/// t_b) / (t_e - t_b), where [t_b, t_e) is the run of consecutive cycles with the support leg of
/// the cycle at t_push (t_e: the first cycle with another leg). NaN when t_push is not in the
/// series, its cycle is double support, or the phase has no end in the series.
double MeasuredPhase(const std::vector<SeriesSample>& series, double t_push_s);

/// The largest drop of a ramp's measured speed below an earlier holding point's, over its
/// holding points in request order up to the highest holding request, as a fraction of that
/// earlier point's speed [-] (0: monotonic). NaN if no point holds.
double TurningDrop(const SpeedRamp& ramp);

/// Mean of Held() over the searches of `robot`, loop, gait and axis; NaN if there are none.
double PushMean(const std::vector<BalancePushSearch>& searches, int robot, bool closed_loop,
                int gait, PushAxis axis);

/// Median, 10th percentile and minimum of finite values (NaN for none).
struct Spread {
  double median = std::numeric_limits<double>::quiet_NaN();
  double p10 = std::numeric_limits<double>::quiet_NaN();
  double min = std::numeric_limits<double>::quiet_NaN();
  double p90 = std::numeric_limits<double>::quiet_NaN();
  double max = std::numeric_limits<double>::quiet_NaN();
  int n = 0;
};
Spread SpreadOf(const std::vector<double>& values);

/// Fills per_robot from pushes (and leaves what the runs filled) and the target table from
/// per_robot, calibration and divergence.
void Summarise(BalanceResult* result);

/// The target table of issue 12 from a summarised result (Summarise calls it).
std::vector<BalanceTarget> BalanceTargets(const BalanceResult& result);

/// One metric of the balance report over the population (and the seeds where the measurement
/// has one value per seed), per loop (0 closed, 1 open; n = 0 where a loop has none): its median
/// and 95 % bootstrap interval (MakeSampleStatistic, seed_stats.h).
struct BalanceStatistic {
  std::string key;   ///< metrics.json "balance.statistics[].key" (the target keys' names)
  std::string what;  ///< in words
  std::string unit;
  std::string sample;  ///< "robots x seeds" or "robots" (a search over every seed at once)
  std::string falls;   ///< how a fall enters the sample, in words
  std::array<SampleStatistic, 2> loop;
};
/// Every metric: the pushes per gait and axis (per robot, the mean over phases and legs, 0 where
/// nothing held) and their closed/open ratio (per robot, +inf where the open loop held nothing;
/// in loop 0); calibration and divergence (per robot the per cent of its cases with a fall);
/// tracking (per robot x seed, a seed that fell tracks 0); maximum speeds (per robot x seed: the
/// highest speed the seed measured on a point it did not fall on, 0 if none); the turning drop
/// (per robot, 1 where nothing held); the CoM y-error on the spot and at full speed (per robot x
/// seed, a fall or no holding forward point +inf).
std::vector<BalanceStatistic> BalanceStatistics(const BalanceResult& result);

// --- the runs ---

/// A walk run: stand kStandS, then `speed` for walk_s; window: the last min(kMeasureS,
/// walk_s - kAccelS) s. The variation is the scenario's robot_variation.
RunSpec BalanceWalkRun(const std::string& name, const std::string& group, const Pose2& speed,
                       double walk_s, bool closed_loop, const std::string& params_yaml,
                       const sim::RobotVariation& variation, std::uint64_t seed);

/// A push run: walk forward at walk_speed, pushed at the first cycle from push_walk_in_s after
/// the walk request on in which the engine reports `leg` with its phase rising past `phase`.
RunSpec BalancePushRun(const std::string& name, BalancePush dir, double impulse_Ns,
                       double walk_speed, SupportLeg leg, double phase, bool closed_loop,
                       const std::string& params_yaml, const sim::RobotVariation& variation,
                       std::uint64_t seed, const BalanceOptions& options);

/// Runs everything over the robots (round by round, every robot's runs in one pool).
/// @throws std::exception if a run fails
BalanceResult RunBalance(const std::vector<PopulationRobot>& robots, const BalanceOptions& options,
                         const std::function<void(const std::string&)>& log = {});

// --- the outputs ---

/// metrics.json: "mode": "balance", "balance": {targets, per_robot, pushes, calibration,
/// divergence, options, cost}; keys in doc/balance.md and report.md.
std::string FormatBalanceJson(const BalanceResult& result, const std::string& command,
                              const std::string& commit);
/// report.md: the "Balance (issue 12)" section (the target table), per-robot tables, keys.
std::string FormatBalanceReport(const BalanceResult& result, const std::string& command,
                                const std::string& commit);
/// Fig. 10 as SVG: expected and measured CoM y [mm] over time [s] around the push.
std::string FormatFig10Svg(const std::vector<SeriesSample>& series, double push_t_s,
                           double impulse_Ns);

/// `lipmwalk-eval --balance`: builds the population, runs, writes DIR/metrics.json, report.md,
/// fig10_push.svg and series/fig10_push.csv. Returns the exit status (0 done, 1 a run failed).
/// pushes_only: BalanceOptions::PushesOnly.
int RunBalanceMode(int random_robots, int seeds, bool quick, int jobs,
                   const std::vector<std::string>& param_files, const std::string& out_dir,
                   const std::string& command, const std::string& commit, bool pushes_only = false);

}  // namespace lipmwalk::eval
