// The simulator runs of the evaluation protocol, as scenario text (src/sim/scenario.h): every run
// can be repeated alone with `lipmwalk-sim FILE.yaml --out DIR`.
//
// Timing of a walk run: stand for kStandS, then the walk request for kAccelS + kMeasureS; the
// measured window is the last kMeasureS. A push run walks the same way and is pushed kPushAfterS
// after the walk request began, for kPushDurationS, at the torso CoM; it ends kAfterPushS after
// the push.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string>

#include "eval/speed_ramp.h"
#include "lipmwalk/params.h"
#include "lipmwalk/types.h"

namespace lipmwalk::eval {

inline constexpr double kStandS = 1.0;         ///< standing before the walk request [s]
inline constexpr double kAccelS = 3.0;         ///< accelerating, not measured [s]
inline constexpr double kMeasureS = 10.0;      ///< the measured window [s]
inline constexpr double kPushAfterS = 5.0;     ///< walk request begin to push [s]
inline constexpr double kPushDurationS = 0.1;  ///< [s]
/// Every push starts at the same gait phase, so that the closed and the open loop (whose step
/// timings differ) are pushed alike: the first cycle from kPushAfterS on in which the engine
/// reports the right support leg at this phase. A lateral (+y) push then comes while the left
/// foot swings, and can be caught by stepping.
inline constexpr const char* kPushAtSupport = "right";
inline constexpr double kPushAtPhase = 0.2;
inline constexpr double kPushTriggerWindowS = 0.6;  ///< longest wait for that phase [s]
inline constexpr double kAfterPushS = 4.0;          ///< push end to the end of the run [s]
/// "Walking on the spot": a speed request of zero steps in place [m/s].
inline constexpr double kOnTheSpotSpeed = 0.0;

/// One simulator run of the protocol.
struct RunSpec {
  std::string name;   ///< unique within the protocol, usable as a file name
  std::string group;  ///< what it belongs to, for the fall counts (ramp_forward, push, ...)
  std::string yaml;   ///< the scenario text
  /// Measured window [window_from_s, window_to_s) (RunOptions); NaN: none [s].
  double window_from_s = std::numeric_limits<double>::quiet_NaN();
  double window_to_s = std::numeric_limits<double>::infinity();
  /// The true pose at the first cycle at or after this time is kept; NaN: none [s].
  double sample_time_s = std::numeric_limits<double>::quiet_NaN();
  bool keep_series = false;  ///< keep the per-cycle series (plots)
};

/// The engine's speed limit of each direction (the planner clips requests to it) and the
/// largest value its parameter accepts. Forward, backward, sideways [m/s]; turning [rad/s].
struct SpeedLimits {
  std::array<double, kNumDirections> configured{};
  std::array<double, kNumDirections> range_max{};
};

/// The parameter key of a direction's limit ("planner.max_speed_forward", ...).
const char* LimitKey(Direction direction);

/// Reads the limits from engine parameters (by key, through VisitParams).
/// @throws std::runtime_error if a key of LimitKey is not a parameter
SpeedLimits ReadSpeedLimits(const Params& params);

/// The limit a ramp runs with: twice the configured one, at most the parameter's range maximum,
/// so that the ramp measures what the walk holds rather than the configured clip.
double RampLimit(const SpeedLimits& limits, Direction direction);

/// The step-size limit that caps a direction's speed (e.g. "planner.max_step_forward").
const char* StepLimitKey(Direction direction);

/// The parameters a ramp runs with: `params` with the direction's step-size limit
/// (StepLimitKey) at twice its value, at most the parameter's range maximum. Raising the speed
/// limit alone (RampLimit) leaves the speed capped by the step size times the step rate: a
/// maximum must be where the walk stops holding, not the value of a cap.
Params RampParams(const Params& params, Direction direction);

/// The speed request of a direction at magnitude v [m/s] or [rad/s]: forward (+x), backward
/// (-x), sideways (+y), turning (+theta).
Pose2 DirectionSpeed(Direction direction, double v);

/// A `params:` value (flow YAML) that sets every engine parameter to its value in `params`, and
/// the parameter `key` (e.g. "planner.max_speed_forward") to `value` when key is not empty. A run
/// made with it does not depend on what config/ holds when it runs: the protocol takes one
/// snapshot of the parameters and every run uses it, while the gait is tuned in parallel.
/// @throws std::runtime_error if `key` is not a parameter
std::string ParamsYaml(const Params& params, const std::string& key = "", double value = 0.0);

/// A number as scenario text: up to 12 significant digits ("0.3", "1e-05").
std::string YamlNumber(double v);

/// A walk run: stand kStandS, request `speed` for kAccelS + kMeasureS; window: the last
/// kMeasureS. `params_yaml` is the `params:` value ("{}" for none, ParamsYaml).
RunSpec WalkRun(const std::string& name, const std::string& group, const Pose2& speed,
                const std::string& params_yaml, std::uint64_t seed);

/// Push directions in the world frame at t = 0 (the robot walks straight, heading about 0):
/// lateral +y, forward +x, backward -x.
enum class PushAxis : int { kLateral = 0, kForward = 1, kBackward = 2 };
inline constexpr int kNumPushAxes = 3;
const char* PushAxisName(PushAxis axis);  ///< "lateral", "forward", "backward"

/// A push run: walk forward at walk_speed [m/s] (kOnTheSpotSpeed for "on the spot"), pushed
/// kPushAfterS after the request began with `impulse_Ns` along `axis`; sample_time_s is the push
/// time (the heading there is kept).
RunSpec PushRun(const std::string& name, PushAxis axis, double impulse_Ns, double walk_speed,
                bool closed_loop, const std::string& params_yaml, std::uint64_t seed);

/// The push time of PushRun [s].
double PushTime();

/// The straight course: `speed` forward until `length` is done (length / speed), then a stand
/// request and 3 s to stop. [m], [m/s]
RunSpec StraightCourse(const std::string& name, double length, double speed,
                       const std::string& params_yaml, std::uint64_t seed);

/// The L course: target requests in sequence, 0.6 length forward, a 90 degree turn on the spot
/// (counter-clockwise), 0.4 length forward, then stand. The targets are walked at `speed`
/// (speed_ratio = speed / the configured forward limit, at most 1); each target gets
/// 1.5 times its nominal duration at the limits plus 3 s before the next one is sent.
/// @param limits  the configured limits (ReadSpeedLimits)
RunSpec LCourse(const std::string& name, double length, double speed, const SpeedLimits& limits,
                const std::string& params_yaml, std::uint64_t seed);

/// Times [s] at which the L course sends its second and third target (the turn, the last leg);
/// the video of the course shows the turn.
std::array<double, 2> LCourseTimes(double length, double speed, const SpeedLimits& limits);

}  // namespace lipmwalk::eval
