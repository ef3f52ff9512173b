// Issue 13's odometry measurement (`lipmwalk-eval --odometry`, doc/odometry.md): courses, the
// target mode's accuracy and the heading drift, over robots of the population (population.h) and
// noise seeds, in the simulator (closed loop, default sensor noise and bias).
//
// - Courses: "straight" (5 m ahead), "L" (3 m, a 90 deg turn on the spot, 2 m), "square" (2 m
//   sides, a 90 deg turn on the spot after each, back to the start), "sideways" (2 m left),
//   each a sequence of targets (WalkRequest kTarget); "spot720" (two turns on the spot, 4 pi at
//   1 rad/s, a speed request). The next target is sent only once the robot has stood for
//   kLegSettleS after the previous one (CourseController): the L's second leg starts after a
//   real 90 deg turn, not while the robot is still turning.
//   Per run: the odometry's end pose against ground truth (odometry_error.h), the position error
//   in % of the true path length (sampled once per gait cycle) and the heading error in deg; the
//   odometry's own covariance at the end (MotionOutput::odometry_covariance) beside them.
// - Target accuracy: targets up to 2 m away with any heading (TargetAccuracyTargets), each
//   walked from rest; the true end pose's distance [m] and heading error [rad] to the target.
// - Heading drift: walking straight at 0.2 and 0.3 m/s for kDriftWalkS; the true heading's rate
//   [deg/s] (least squares over the cycles from kDriftSettleS after the request to its end).
// Every figure is over the runs (robot x seed): median and p90 (Quantile, population.h), and
// the median's 95 % bootstrap confidence interval (seed_stats.h).
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "eval/population.h"
#include "lipmwalk/types.h"
#include "sim/controller.h"

namespace lipmwalk::eval {

inline constexpr double kLegSettleS = 0.5;    ///< standing this long ends a target leg [s]
inline constexpr double kLegTimeoutS = 60.0;  ///< a target leg not done by then is given up [s]
inline constexpr double kDriftWalkS = 20.0;   ///< the drift runs' walk [s]
inline constexpr double kDriftSettleS = 3.0;  ///< the drift's fit starts this long after it [s]
inline constexpr double kCourseStandS = 1.0;  ///< every run stands this long first [s]

/// One leg of a course: a target (relative to the robot when sent) or a speed for a duration
/// (then a stand until the robot stands).
struct CourseLeg {
  bool speed = false;
  Pose2 value;              ///< the target [m, m, rad] or the speed [m/s, m/s, rad/s]
  double duration_s = 0.0;  ///< speed legs [s]
};

struct CourseSpec {
  std::string name;
  std::vector<CourseLeg> legs;
  double length_m = 0.0;  ///< nominal distance (0: on the spot, heading error only) [m]
  double turn_rad = 0.0;  ///< nominal total turn [rad]
};

/// The courses (file comment); `quick`: the same courses.
std::vector<CourseSpec> OdometryCourses();

/// The target-accuracy targets: up to 2 m away, headings over the whole circle [m, m, rad].
std::vector<Pose2> TargetAccuracyTargets();

/// Drives the walking engine (the wrapped controller) through the legs, ignoring the scenario's
/// requests: a target leg ends once the robot has stood kLegSettleS after walking (or after
/// kLegTimeoutS), a speed leg after its duration and the stand that follows. Each target is
/// sent with a new WalkRequest::id.
class CourseController : public sim::Controller {
 public:
  CourseController(std::unique_ptr<sim::Controller> engine, std::vector<CourseLeg> legs,
                   double start_s, double cycle_s);
  void Update(const SensorFrame& frame, const WalkRequest& request, MotionOutput* out) override;
  /// All legs done (the robot stands after the last).
  bool done() const { return leg_ >= static_cast<int>(legs_.size()); }
  int leg() const { return leg_; }
  /// The time each leg started [s] (for the plots).
  const std::vector<double>& leg_starts() const { return leg_starts_; }

 private:
  std::unique_ptr<sim::Controller> engine_;
  std::vector<CourseLeg> legs_;
  double start_s_, cycle_s_;
  double t_ = 0.0;
  int leg_ = -1;
  double leg_t_ = 0.0;
  double stood_s_ = 0.0;
  bool walked_ = false;
  std::uint32_t id_ = 0;
  std::vector<double> leg_starts_;
};

/// Run options that drive the scenario's engine through `legs` (a CourseController starting at
/// kCourseStandS) without writing files; *course points to the controller once the run has made
/// it (nullptr before). The caller adds its own on_cycle.
sim::RunOptions CourseRunOptions(std::vector<CourseLeg> legs, CourseController** course);

/// One point of a path plot: the true torso ground pose and the odometry, start frame.
struct PathSample {
  double t = 0.0;
  Pose2 truth;
  Pose2 odometry;
};

enum class OdometryRunKind : int { kCourse = 0, kTarget = 1, kDrift = 2 };

struct OdometryRun {
  OdometryRunKind kind = OdometryRunKind::kCourse;
  std::string item;   ///< course name, "target_<i>", "drift_0.20"
  std::string robot;  ///< PopulationRobot::name
  std::uint64_t seed = 1;
  bool fell = false;
  bool completed = false;  ///< every leg done before the run's end
  Pose2 truth_end, odometry_end;
  double path_length_m = 0.0;  ///< true path, once per gait cycle [m]
  double position_error_m = std::numeric_limits<double>::quiet_NaN();
  double position_error_pct = std::numeric_limits<double>::quiet_NaN();
  double heading_error_deg = std::numeric_limits<double>::quiet_NaN();
  /// The odometry's covariance at the end: sqrt(σ_xx² + σ_yy²) [m] and σ_θ [deg]
  double predicted_position_std_m = std::numeric_limits<double>::quiet_NaN();
  double predicted_heading_std_deg = std::numeric_limits<double>::quiet_NaN();
  /// kTarget: the target and the true end's distance to it [m], heading error [rad]
  Pose2 target;
  double target_distance_m = std::numeric_limits<double>::quiet_NaN();
  double target_heading_rad = std::numeric_limits<double>::quiet_NaN();
  /// kDrift: the request [m/s] and the true heading's rate [deg/s]
  double drift_speed = 0.0;
  double drift_deg_per_s = std::numeric_limits<double>::quiet_NaN();
  std::vector<PathSample> path;  ///< courses, seed 1, nominal robot: every 5th cycle
};

/// Median and p90 of a list (Quantile); n values, f of them non-finite (falls: +inf). The
/// median's 95 % percentile-bootstrap interval over the runs (robot x seed) and its exact
/// coverage (MakeSampleStatistic, seed_stats.h; a fall stays in the sample as +inf).
struct OdometrySpread {
  int n = 0;
  int falls = 0;
  double median = std::numeric_limits<double>::quiet_NaN();
  double p90 = std::numeric_limits<double>::quiet_NaN();
  double max = std::numeric_limits<double>::quiet_NaN();
  double ci95_lo = std::numeric_limits<double>::quiet_NaN();
  double ci95_hi = std::numeric_limits<double>::quiet_NaN();
  double coverage = std::numeric_limits<double>::quiet_NaN();  ///< NaN where values tie
};
OdometrySpread OdometrySpreadOf(const std::vector<double>& values);

struct OdometryOptions {
  int seeds = 3;
  int workers = 2;
  bool quick = false;  ///< 1 seed, 4 targets, the drift at 0.2 m/s only
  std::vector<std::string> param_files;
  /// Only these items (empty: all): course names, "targets" (every target_<i>), "drift_0.20",
  /// "drift_0.30" (a subset sized to a shared machine; the report's tables hold what ran)
  std::vector<std::string> items;
  /// Only the robots of these names (PopulationRobot::name; empty: all)
  std::vector<std::string> robot_names;
};

struct OdometryResult {
  OdometryOptions options;
  std::vector<std::string> robots;
  std::vector<OdometryRun> runs;
  double wall_time_s = 0.0;
  double simulated_s = 0.0;
};

/// Runs everything for the robots (each run on its own worker).
/// @throws std::exception if a run fails
OdometryResult RunOdometry(const std::vector<PopulationRobot>& robots,
                           const OdometryOptions& options,
                           const std::function<void(const std::string&)>& log = {});

/// Fills a run's errors from its end poses and path (CalcOdometryError; the target's errors).
void ComputeRunErrors(OdometryRun* run);

/// metrics.json: "mode": "odometry", "odometry": {courses, targets, drift, runs}; keys in
/// report.md and doc/odometry.md.
std::string FormatOdometryJson(const OdometryResult& result, const std::string& command,
                               const std::string& commit);
/// report.md: the targets, the per-course table, the keys.
std::string FormatOdometryReport(const OdometryResult& result, const std::string& command,
                                 const std::string& commit);
/// An SVG of the course paths: the odometry (dashed) against ground truth (solid), one colour
/// per course, the start frame's x/y in metres.
std::string FormatCoursePathsSvg(const OdometryResult& result);

/// `lipmwalk-eval --odometry`: robots (random_robots < 0: the nominal robot alone; else the
/// population with that many random robots), writes DIR/metrics.json, report.md,
/// odometry_paths.svg. Returns the exit status (0 done, 1 a run failed).
/// `items`, `robot_names`: OdometryOptions::items, ::robot_names.
int RunOdometryMode(int random_robots, int seeds, bool quick, int jobs,
                    const std::vector<std::string>& param_files, const std::string& out_dir,
                    const std::string& command, const std::string& commit,
                    const std::vector<std::string>& items = {},
                    const std::vector<std::string>& robot_names = {});

}  // namespace lipmwalk::eval
