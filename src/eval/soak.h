// The soak (`lipmwalk-soak`, issue 11): random-command games over the robot population, falls per
// hour with their causes, NaN and joint-limit checks on the engine's outputs, memory and the
// real-time factor.
//
// A game is a seeded random command timeline (DrawTimeline): stand for kSoakSettleS, then every
// 1-3 s a new command, drawn with these shares:
//   60 % speed: uniform inside the planner's speed ellipsoid (vx / vx_max)^2 + (vy / vy_max)^2 +
//        (vθ / vθ_max)^2 <= 1 (vx_max forward or backward by the sign; the limits of
//        config/default/walk.yaml, ReadSpeedLimits), every combination of directions; one draw in
//        five is an abrupt reversal (the previous speed request negated, rescaled into the
//        ellipsoid when backward and forward limits differ);
//   25 % target: a pose within kSoakTargetRadiusM, any heading, speed_ratio 0.3-1;
//   10 % stand;
//    5 % step list: 2-6 steps, each uniform inside the step-limit ellipsoid of
//        planner.max_step_forward/backward/sideways/turn.
// With pushes, a push of 0.5-1.5 N s (0.1 s, horizontal, uniform direction in the world frame)
// every 4-12 s, only while the command in force is not `stand` (while walking).
//
// A game runs as segments, each a scenario (src/sim/scenario.h) in memory run by the simulator's
// runner: the robot stands kSoakSettleS, then the timeline continues from the segment's start.
// When the robot falls (the runner's fall test: tilt > 45 deg or torso below 0.20 m), the fall is
// recorded (game time, the command in force and the one before, the state kSoakStateLeadS before
// the fall) and the next segment starts fresh at the next command of the timeline. The simulated
// time of a game is the sum of its segments' run times (settling included), so that falls per
// hour = falls / simulated hours. Every segment's scenario text is kept with its fall, so that a
// fall can be repeated alone with `lipmwalk-sim FILE.yaml --out DIR --video F.mp4`.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "eval/population.h"
#include "eval/scenarios.h"
#include "lipmwalk/params.h"
#include "lipmwalk/types.h"
#include "lipmwalk/walk_request.h"

namespace lipmwalk::eval {

inline constexpr double kSoakSettleS = 2.0;        ///< stand at the start of a segment [s]
inline constexpr double kSoakCommandMinS = 1.0;    ///< shortest time between commands [s]
inline constexpr double kSoakCommandMaxS = 3.0;    ///< longest [s]
inline constexpr double kSoakPushMinS = 4.0;       ///< shortest time between pushes [s]
inline constexpr double kSoakPushMaxS = 12.0;      ///< longest [s]
inline constexpr double kSoakPushMinNs = 0.5;      ///< [N s]
inline constexpr double kSoakPushMaxNs = 1.5;      ///< [N s]
inline constexpr double kSoakPushDurationS = 0.1;  ///< [s]
inline constexpr double kSoakTargetRadiusM = 2.0;  ///< targets lie within this distance [m]
inline constexpr double kSoakReversalShare = 0.2;  ///< of the speed draws: the last one negated
inline constexpr double kSoakStateLeadS = 0.5;     ///< the state is taken this long before a fall
inline constexpr double kSoakSignificantShare = 0.25;  ///< a component counts above this share
                                                       ///< of its direction's limit (CommandClass)

/// The step-size limits of step lists [m, m, m, rad].
struct StepLimits {
  double forward = 0.0;
  double backward = 0.0;
  double sideways = 0.0;
  double turn = 0.0;
};

/// planner.max_step_forward / backward / sideways / turn of `params`.
StepLimits ReadStepLimits(const Params& params);

/// One command of the timeline: the request holds from t (game time) until the next one's t.
struct SoakCommand {
  double t = 0.0;  ///< [s]
  WalkRequest request;
  bool reversal = false;  ///< a speed draw that negated the previous speed request
};

struct SoakTimeline {
  double duration_s = 0.0;
  std::vector<SoakCommand> commands;  ///< strictly increasing t; the first is a stand at 0
  std::vector<sim::Push> pushes;      ///< game time; t strictly increasing
};

/// Draws a game of duration_s [s] from `seed` (the file comment). The same arguments give the
/// same timeline.
SoakTimeline DrawTimeline(const SpeedLimits& limits, const StepLimits& steps, double duration_s,
                          bool pushes, std::uint64_t seed);

/// The region grid (lipmwalk-soak --grid, doc/soak.md): where in the speed region a robot falls,
/// on fixed requests instead of random games. The points: the 26 directions (a, b, c) with
/// a, b, c in {-1, 0, 1} (not all 0) of the normalised space (vx / vx_max, vy / vy_max,
/// vθ / vθ_max), scaled to the ellipsoid norms kGridRadii (vx_max forward or backward by the sign):
/// 52 points, in that order (direction-major, a slowest, then b, then c; radius fastest).
inline constexpr std::array<double, 2> kGridRadii = {0.6, 1.0};
inline constexpr double kGridHoldS = 6.0;  ///< each grid point's request is held this long [s]

/// The grid's speeds for the limits (the comment above).
std::vector<Pose2> RegionGridPoints(const SpeedLimits& limits);

/// A grid point's game: the speed v from t = 0 for kGridHoldS, then its reversal −v for
/// kGridHoldS, scaled down to v's ellipsoid norm where −v's is larger (a forward point reversed
/// backward; a backward point reversed is the exact negation, of smaller norm); the second command
/// is flagged as a reversal. After a fall during v, the next segment starts
/// from standing at −v.
SoakTimeline GridTimeline(const SpeedLimits& limits, const Pose2& v);

/// The ellipsoid norm of a speed: sqrt((vx / vx_max)^2 + (vy / vy_max)^2 + (vθ / vθ_max)^2) with
/// the configured limits (<= 1: inside the planner's speed ellipsoid).
double SpeedRegionNorm(const SpeedLimits& limits, const Pose2& speed);

/// A command in words for the fall classes: "stand", "target", "steps" or "speed " and the
/// significant components (above kSoakSignificantShare of their limit: fwd / back, left / right,
/// turn; "~0" if none), e.g. "speed back+left+turn".
std::string CommandClass(const SpeedLimits& limits, const WalkRequest& request);

/// True for a speed request that reverses a significant component of the previous speed request.
bool IsReversal(const SpeedLimits& limits, const WalkRequest& previous, const WalkRequest& request);

/// The index of the command in force at game time t (the last with command.t <= t).
int CommandIndexAt(const SoakTimeline& timeline, double t);

/// The scenario text of the segment that starts at game time from_s: stand kSoakSettleS, then
/// the timeline's commands and pushes with t >= from_s, shifted by kSoakSettleS - from_s, until
/// the timeline's end. `variation_yaml` is the `robot_variation:` value ("" for none),
/// `params_yaml` the `params:` value (ParamsYaml).
std::string SegmentScenarioYaml(const SoakTimeline& timeline, double from_s,
                                const std::string& variation_yaml, const std::string& params_yaml,
                                std::uint64_t noise_seed);

/// The `robot_variation:` value that gives a population robot ("" for the nominal one).
std::string VariationYaml(const PopulationRobot& robot);

/// The robot's state before a fall (kSoakStateLeadS before the runner's fall time).
struct SoakFallState {
  double t = std::numeric_limits<double>::quiet_NaN();  ///< segment time of the sample [s]
  /// True mean velocity over the 0.5 s before the sample, in the torso's heading frame
  /// [m/s, m/s, rad/s].
  Pose2 measured_speed;
  int support_leg = 0;                   ///< 0 both, 1 left, 2 right (MotionOutput)
  double phase = 0.0;                    ///< MotionOutput::phase
  int walk_state = 0;                    ///< WalkState
  std::array<double, 2> com_error_m{};   ///< debug.com_measured - com_expected, Q [m]
  std::array<double, 2> torso_angles{};  ///< measured roll, pitch [rad]
};

struct SoakFall {
  std::string robot;
  std::uint64_t seed = 0;
  int segment = 0;
  double game_time_s = 0.0;      ///< the runner's fall time, in game time [s]
  double since_command_s = 0.0;  ///< time since the command in force began [s]
  SoakCommand command;           ///< in force at the fall
  SoakCommand previous;          ///< the one before it
  std::string command_class;     ///< CommandClass of command
  std::string previous_class;    ///< of previous
  bool reversal = false;         ///< IsReversal(previous, command)
  bool pushed_before = false;    ///< a push began within 2 s before the fall
  SoakFallState before;
  std::string scenario_yaml;         ///< the segment's scenario (repeatable with lipmwalk-sim)
  double segment_fall_time_s = 0.0;  ///< the fall time in the segment's scenario [s]
  std::string video;                 ///< file name of the fall's video (--video), else empty
  /// Motor heat (sim/thermal.h): the hottest joint of the fall's segment and its largest winding
  /// temperature [C] (the segment ends at the fall, so this is the heat the robot fell with; a
  /// segment starts cold). From 76 C the simulated motor board derates the joint's current limit.
  std::string hottest_joint;
  double max_joint_temperature_c = 0.0;
  /// The last push that began within 2 s before the fall (pushed_before), NaN / 0 without one:
  /// its impulse [N s], its direction in the torso's heading frame at the push [rad] (0 pushes
  /// forward, +pi/2 to the left; the scenario's frame is the start frame, in which the robot
  /// starts facing +x), how long before the fall it began [s], and the support leg (0 both,
  /// 1 left, 2 right) and MotionOutput::phase at its start.
  double push_impulse_ns = std::numeric_limits<double>::quiet_NaN();
  double push_direction_rad = std::numeric_limits<double>::quiet_NaN();
  double push_before_s = std::numeric_limits<double>::quiet_NaN();
  int push_support_leg = 0;
  double push_phase = std::numeric_limits<double>::quiet_NaN();
};

/// "forward", "backward", "left" or "right": the 90-degree sector of a push direction in the
/// torso's heading frame [rad] (0 forward, +pi/2 left; a sector's edges go to forward / backward).
std::string PushSector(double direction_rad);

struct SoakGameResult {
  std::string robot;
  std::string robot_kind;
  std::uint64_t seed = 0;
  double simulated_s = 0.0;  ///< sum of the segments' run times [s]
  int segments = 0;
  long cycles = 0;
  long nonfinite_outputs = 0;         ///< cycles with a non-finite joint target or stiffness
  long limit_violations = 0;          ///< cycles with a joint target outside the joint's range
  double max_limit_excess_rad = 0.0;  ///< largest excess over a joint's range [rad]
  long planning_failures = 0;         ///< debug.planning_failures summed over the segments
  /// Motor heat: the hottest joint over the game's segments and its largest winding temperature
  /// [C] (RunResult::hottest_joint, max_joint_temperature_c).
  std::string hottest_joint;
  double max_joint_temperature_c = 0.0;
  std::vector<SoakFall> falls;
  double falls_per_hour() const;
};

struct SoakOptions {
  double minutes = 10.0;  ///< simulated minutes per game
  int seeds = 1;          ///< games per robot: seeds first_seed..first_seed + seeds - 1
  int first_seed = 1;     ///< the first game seed (>= 1; a single game: first_seed, seeds 1)
  bool pushes = false;
  int jobs = 1;
  /// RunSoak: the region grid instead of random games: each robot plays the GridTimeline of
  /// every RegionGridPoints point of draw_params' limits; the game's seed is the point's index + 1
  /// (`seeds` is ignored).
  bool grid = false;
  bool video = false;  ///< RunSoak: render each fall again with video into video_dir
  std::string video_dir;
  Params params;  ///< the engine parameters every run gets (a snapshot)
  /// The parameters whose limits the requests are drawn from (ReadSpeedLimits, ReadStepLimits)
  /// and classified by. lipmwalk-soak passes the defaults of config/ here and the --params
  /// overlays only in `params`, so that a narrower speed region is measured against the same
  /// requests (the planner clips them).
  Params draw_params;
};

/// Plays one game (the file comment). `game_seed` draws the timeline; segment k gets noise seed
/// game_seed * 1000 + k.
/// @throws std::exception if a run fails
SoakGameResult RunSoakGame(const PopulationRobot& robot, std::uint64_t game_seed,
                           const SoakOptions& options);

/// The same for a given timeline (RunSoakGame draws it; tests pass their own).
SoakGameResult RunSoakTimeline(const PopulationRobot& robot, const SoakTimeline& timeline,
                               std::uint64_t game_seed, const SoakOptions& options);

struct SoakResult {
  SoakOptions options;
  std::vector<PopulationRobot> robots;
  std::vector<SoakGameResult> games;  ///< robot-major, seeds 1..K per robot
  double wall_s = 0.0;
  double cpu_s = 0.0;    ///< process CPU time (user + system) of RunSoak [s]
  long peak_rss_kb = 0;  ///< getrusage's ru_maxrss at the end [KiB]
  std::string git_commit;
  double simulated_s() const;
  int falls() const;
};

/// Plays every robot's games, options.jobs at a time. `log` gets a line per game.
/// @throws std::exception if a run fails
SoakResult RunSoak(const std::vector<PopulationRobot>& robots, const SoakOptions& options,
                   const std::function<void(const std::string&)>& log = {});

/// Falls per hour of each robot (over its games): the median, p10 and p90 and the worst.
struct SoakRates {
  double total_per_hour = 0.0;  ///< all falls / all simulated hours
  double median = 0.0;
  double p90 = 0.0;  ///< the bad end (more falls)
  double p10 = 0.0;
  double worst = 0.0;
  std::string worst_robot;
};
SoakRates ComputeRates(const SoakResult& result);

/// soak.json: options, totals, rates, per game, every fall.
std::string FormatSoakJson(const SoakResult& result);

/// report.md: the table of falls per hour, falls by class and by robot, checks, cost.
std::string FormatSoakReport(const SoakResult& result);

}  // namespace lipmwalk::eval
