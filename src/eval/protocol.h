// The evaluation protocol of paper section 4 in the simulator (apps/eval, `lipmwalk-eval`):
// maximum speed per direction, CoM y-error, push recovery with and without the observer,
// odometry and cost, with sensor noise on and several seeds per point (a point holds when no seed
// falls). RunProtocol runs it in rounds: each round collects the next runs of every unfinished
// experiment (a ramp point, a push trial, ...) and runs them in parallel (run_pool.h).
#pragma once

#include <array>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "eval/impulse_search.h"
#include "eval/odometry_error.h"
#include "eval/run_pool.h"
#include "eval/scenarios.h"
#include "eval/speed_ramp.h"
#include "sim/robot_variation.h"

namespace lipmwalk::eval {

/// Which measurements of the protocol run (all of the paper's by default). A measurement left
/// out keeps its place in EvalResult, empty (a ramp without points, a push not run: null in
/// metrics.json).
struct ProtocolSelection {
  std::array<bool, kNumDirections> ramps{true, true, true, true};
  bool com = true;       ///< CoM y-error on the spot and at com_speed
  bool odometry = true;  ///< the two courses
  std::array<bool, kNumPushAxes> push_axes{true, true, true};  ///< on the spot (and half speed)
  bool push_open_loop = true;     ///< the open-loop searches beside the closed-loop ones
  bool half_speed_pushes = true;  ///< at half the forward ramp's maximum (needs ramps[forward])
  /// A forward walk at ProtocolOptions::fixed_forward_request, closed and open loop: the speed
  /// and the CoM y-error at a fixed request (not in the paper's protocol; off by default).
  bool fixed_forward = false;
};

struct ProtocolOptions {
  bool quick = false;  ///< the reduced set (Quick()); recorded in the outputs
  int seeds = 3;       ///< runs per point, seeds 1..seeds
  /// Ramp request steps and hard caps per Direction: [m/s] x3, [rad/s].
  std::array<double, kNumDirections> ramp_step{0.02, 0.02, 0.02, 10.0 * kDegToRad};
  std::array<double, kNumDirections> ramp_cap{0.60, 0.50, 0.30, 180.0 * kDegToRad};
  int ramp_failures_to_stop = 2;  ///< consecutive points that do not hold end a ramp
  double push_first_Ns = 0.5;     ///< first impulse of the bracket [N s]
  double push_cap_Ns = 6.0;       ///< [N s]
  int push_bisection_steps = 5;
  double course_length_m = 5.0;  ///< both odometry courses [m]
  double course_speed = 0.2;     ///< [m/s]
  double com_speed = 0.10;       ///< the "10 cm/s forward" CoM point [m/s]
  int workers = DefaultWorkers();
  /// Parameter overlays applied after the defaults and the robot's overlay, in order (e.g. an
  /// ablation: the paper's observer alone).
  std::vector<std::string> param_files;
  ProtocolSelection selection;
  double fixed_forward_request = 0.30;  ///< [m/s] (selection.fixed_forward)
  /// The simulated robot of every run (robot_variation.h): the scenarios carry it as their
  /// `robot_variation` key, so the engine never sees it. Nominal by default.
  sim::RobotVariation variation;
  /// Prefix of the run names (e.g. "random_3__"), so that a failing run names its robot.
  std::string run_name_prefix;

  static constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

  static ProtocolOptions Full() { return ProtocolOptions{}; }
  /// One seed, ramp steps 4 cm/s and 20 deg/s, 3 bisection steps, 2 m courses.
  static ProtocolOptions Quick();
  /// Per robot of a population (lipmwalk-eval --robots): `seeds` seeds, ramp steps 4 cm/s and
  /// 20 deg/s, 4 bisection steps, 5 m courses, and the fixed forward request; see the report.
  static ProtocolOptions Population(int seeds);
};

/// The forward walk at a fixed request (ProtocolSelection::fixed_forward), one loop.
struct FixedRequestResult {
  bool closed_loop = true;
  double request = std::numeric_limits<double>::quiet_NaN();  ///< [m/s]
  int seeds = 0;
  int falls = 0;
  /// Mean over the seeds that did not fall: true forward speed and CoM y-error over the window
  /// [m/s], [mm]; NaN if every seed fell.
  double speed_mean = std::numeric_limits<double>::quiet_NaN();
  double com_error_y_mm = std::numeric_limits<double>::quiet_NaN();
  /// Per seed, in the order of the runs (seed 1 first): the same two, NaN for a seed that fell
  /// (the sensitivity table's statistics, sensitivity.h).
  std::vector<double> speed_per_seed;
  std::vector<double> com_error_y_mm_per_seed;
  bool run() const { return seeds > 0; }
  bool holds() const { return seeds > 0 && falls == 0; }
};

struct RampResult {
  RampResult(Direction d, double step, double cap, int failures_to_stop)
      : direction(d), ramp(step, cap, failures_to_stop) {}
  Direction direction;
  double limit_configured = 0.0;  ///< the engine's clip of this direction [m/s] or [rad/s]
  double limit_used = 0.0;        ///< what the ramp ran with (RampLimit)
  SpeedRamp ramp;
};

struct PushResult {
  PushResult(PushAxis a, bool closed, bool half, double speed, const ProtocolOptions& o)
      : axis(a),
        closed_loop(closed),
        half_speed(half),
        walk_speed(speed),
        search(o.push_first_Ns, o.push_cap_Ns, o.push_bisection_steps) {}
  PushAxis axis;
  bool closed_loop;
  bool half_speed;    ///< false: on the spot
  double walk_speed;  ///< forward request [m/s]
  ImpulseSearch search;
  double heading_at_push_max_deg = 0.0;  ///< max |true heading| at the push time over the runs
  /// Per trial of search.trials(), per seed in the order of the runs (seed 1 first): whether it
  /// fell (the seed statistics of the report, seed_stats.h).
  std::vector<std::vector<bool>> trial_fell_per_seed;
};

struct CourseResult {
  std::string name;  ///< "straight", "L"
  double nominal_length_m = 0.0;
  int runs = 0;
  int falls = 0;
  std::vector<OdometryError> errors;  ///< one per seed that did not fall
  double position_pct_mean = std::numeric_limits<double>::quiet_NaN();  ///< over errors
  double heading_deg_mean = std::numeric_limits<double>::quiet_NaN();
  double path_length_mean_m = std::numeric_limits<double>::quiet_NaN();
  /// Per seed, in the order of the runs (seed 1 first): the position and heading errors, NaN
  /// for a seed that fell (the seed statistics of the report, seed_stats.h).
  std::vector<double> position_pct_per_seed;
  std::vector<double> heading_deg_per_seed;
};

/// Mean |com_expected_y - com_measured_y| over the measured window, mean over seeds [mm]; NaN if
/// every seed fell (or, for max_forward, no forward point held).
struct ComErrorResult {
  double in_place_mm = std::numeric_limits<double>::quiet_NaN();
  double v10_mm = std::numeric_limits<double>::quiet_NaN();
  double max_forward_mm = std::numeric_limits<double>::quiet_NaN();
  double max_forward_request = std::numeric_limits<double>::quiet_NaN();  ///< [m/s]
  int in_place_falls = 0;
  int v10_falls = 0;
  /// Per seed, in the order of the runs (seed 1 first), NaN for a seed that fell (seed_stats.h).
  std::vector<double> in_place_per_seed;
  std::vector<double> v10_per_seed;
};

/// The series the plots need (tools/eval_plots.py).
struct PlotSeries {
  std::vector<SeriesSample> fig9;   ///< on the spot, seed 1, the last 3 s
  std::vector<SeriesSample> fig10;  ///< the largest holding lateral push on the spot, +-1.5 s
  double fig10_push_t = std::numeric_limits<double>::quiet_NaN();      ///< [s]
  double fig10_impulse_Ns = std::numeric_limits<double>::quiet_NaN();  ///< [N s]
  std::vector<SeriesSample> course_straight;                           ///< seed 1, whole run
  std::vector<SeriesSample> course_l;
};

/// A run to render (one per scenario class), after the protocol.
struct VideoSpec {
  std::string name;  ///< class: forward, backward, sideways, turning, push_lateral, odometry_L
  RunSpec run;
  double from_s = 0.0;  ///< rendered part [s]
  double to_s = 0.0;
  std::string what;  ///< a line for the report
};

struct EvalResult {
  ProtocolOptions options;
  SpeedLimits limits;
  std::vector<RampResult> ramps;  ///< one per Direction, in order
  ComErrorResult com;
  std::vector<PushResult> pushes;     ///< on the spot, then half speed (if a forward point held)
  std::vector<CourseResult> courses;  ///< straight, L
  std::array<FixedRequestResult, 2> fixed_forward;  ///< closed loop, open loop (if selected)
  int runs_total = 0;
  int falls_total = 0;
  std::map<std::string, int> runs_by_group;
  std::map<std::string, int> falls_by_group;
  double engine_cycle_us_median = std::numeric_limits<double>::quiet_NaN();  ///< over runs [us]
  double realtime_factor = std::numeric_limits<double>::quiet_NaN();         ///< over runs
  int rounds = 0;
  double wall_time_s = 0.0;  ///< of RunProtocol
  PlotSeries plots;
  std::vector<VideoSpec> videos;
  std::string params_yaml;  ///< the engine parameters the walk runs used (ParamsToYaml)
};

/// The text appended to every run's scenario for `variation`: "" for the nominal robot, else a
/// top-level `robot_variation:` map (FormatRobotVariationYaml) that reads back as `variation`.
std::string VariationScenarioText(const sim::RobotVariation& variation);

/// Runs the protocol. `log` gets one line per round (may be empty).
/// @throws std::exception if a run fails (an invalid scenario or parameter)
EvalResult RunProtocol(const ProtocolOptions& options,
                       const std::function<void(const std::string&)>& log = {});

/// The push result of `axis` with the given loop and walk speed; null if it was not run.
const PushResult* FindPush(const EvalResult& result, PushAxis axis, bool closed_loop,
                           bool half_speed);

/// Renders one VideoSpec to an MP4 (640x480, the runner's camera) in this thread.
/// @throws std::exception if the run or the video fails
sim::RunResult RenderVideo(const VideoSpec& video, const std::string& path);

}  // namespace lipmwalk::eval
