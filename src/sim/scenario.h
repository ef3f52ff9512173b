// Scenario files: what a simulated run does, as YAML.
//
//   robot: nao_v6           # nao_v6 | nao_v5
//   controller: stand       # which Controller drives the robot (controller_factory.h)
//   cycle_s: 0.012          # engine cycle [s]; default: the robot's (V6 0.012, V5 0.010)
//   physics_dt_s: 0.004     # physics step [s]; cycle_s must be a whole multiple of it; default:
//                           # DefaultPhysicsStep (V6 0.004, 0.002 with backlash; V5 0.002,
//                           # 0.001 with backlash)
//   duration_s: 20          # simulated time [s] (required)
//   seed: 1                 # seeds sensor noise and biases
//   noise: default          # default | none | {base: default|none, <SensorNoise field>: value}
//   closed_loop: true       # false = observer/correction off (for the engine)
//   latency: {actuator_frames: 1, sensor_frames: 1}   # default: DefaultLatency(cycle_s)
//   stop_on_fall: true      # end the run when the robot falls
//   fixed_base: false       # true: the torso welded 0.6 m above the floor (the robot held in
//                           # the air; ModelOptions::fixed_base), e.g. for `controller: excite`
//   params: {}              # engine parameter overrides, kept as a YAML node for the engine
//   commands:               # piecewise-constant walk requests, strictly increasing t
//     - {t: 0.0, mode: stand}
//     - {t: 1.0, mode: speed, vx: 0.20, vy: 0.0, vtheta: 0.0}      # m/s, m/s, rad/s
//     - {t: 8.0, mode: target, x: 1.0, y: 0.5, theta: 1.57}        # optional speed_ratio (0, 1]
//     - {t: 12.0, mode: steps, steps: [[0.05, 0, 0], [0.05, 0, 0]]}  # [x, y, theta] per step
//     - {t: 16.0, mode: speed, vx: 0.1, head: [0.5, 0.3]}  # any command: head yaw, pitch [rad]
//   pushes:                 # force impulse / duration at the torso CoM, world axes
//     - {t: 5.0, impulse_Ns: [0.0, 1.5, 0.0], duration_s: 0.1}
//   robot_variation:        # the simulated robot only, never the engine (robot_variation.h)
//     profile: worn         # config/robot_variations/worn.yaml (or a path ending in .yaml)
//     random: {seed: 7, spread: 1.0}
//     link_mass_scale: {Torso: 1.1}   # ... every field of RobotVariation; nominal if absent
//
// Noise fields (SensorNoise, SI): quantize_joints, joint_std, gyro_std, gyro_bias_std, accel_std,
// accel_bias_std, angle_std, angle_bias_std, fsr_std.
//
// Loading validates everything before anything runs: an unknown key, a wrong type, a value out of
// range or unsorted command times throw ScenarioError, whose message names the file, the line and
// column, and the key ("stand.yaml:7:3: commands[1].vx: expected a number, got 'fast'").
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/body/nao_data.h"
#include "lipmwalk/walk_request.h"
#include "sim/robot_variation.h"
#include "sim/sensors.h"
#include "sim/simulator.h"

namespace lipmwalk::sim {

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One entry of `commands`: the request holds from t until the next command's t.
struct ScenarioCommand {
  double t = 0.0;       ///< [s]
  WalkRequest request;  ///< mode and its fields; id = 1 + the entry's index (re-latches targets)
};

struct Scenario {
  std::string path;  ///< the file (or name) it was read from
  std::string robot = "nao_v6";
  body::RobotVersion version = body::RobotVersion::kV6;
  std::string controller = "walk";
  double cycle_s = 0.012;  ///< [s]
  /// [s]: the file's, else DefaultPhysicsStep(version, variation, cycle_s) of the file's robot
  /// (a program that replaces `variation` after parsing keeps this step; set it too)
  double physics_dt_s = 0.004;
  double duration_s = 0.0;  ///< [s]
  std::uint64_t seed = 1;
  std::string noise_name = "default";  ///< default | none | custom
  SensorNoise noise;
  bool closed_loop = true;
  LatencyOptions latency;
  bool stop_on_fall = true;
  bool fixed_base = false;  ///< ModelOptions::fixed_base
  YAML::Node params;        ///< the `params` node as written (a map; null if absent)
  std::vector<ScenarioCommand> commands;
  std::vector<Push> pushes;
  RobotVariation variation;  ///< `robot_variation` (robot_variation.h); nominal if absent
};

/// The physics step of a simulated robot when a scenario sets none [s]: the coarsest step that
/// divides the robot's cycle into whole steps and at which the closed loop stays converged
/// (speeds within 1.5 % of those at a quarter of the step, issue 10; doc/simulator.md "The
/// default physics step"). V6 (12 ms cycle): 0.004 (3 steps per cycle) for a robot without
/// backlash; 0.002 for one with play in any joint, whose dead band a 4 ms step does not resolve
/// (at 4 ms against 1 ms: worn forward +2.5 %, turning +5 %; weak_knees turning -1.9 %; new
/// forward +2.5 %), or with an extra_latency_s that is no whole multiple of 4 ms (simulated in
/// whole steps). V5 (10 ms): 0.002 (2.5 ms: forward +1.7 % against 0.625 ms, nominal robot);
/// 0.001 with play (worn turning at 2 ms: +2.2 % against 0.5 ms).
double DefaultPhysicsStep(body::RobotVersion version, const RobotVariation& variation);

/// The same for a cycle of cycle_s [s]: DefaultPhysicsStep(version, variation) if cycle_s is a
/// whole multiple of it, else the coarsest step below it that is, cycle_s / ceil(cycle_s / that)
/// (a V6 at a 10 ms cycle: 10 / 3 ms). Never coarser than the robot's converged step.
double DefaultPhysicsStep(body::RobotVersion version, const RobotVariation& variation,
                          double cycle_s);

/// Reads and validates a scenario file. @throws ScenarioError (file, line, key in the message).
Scenario LoadScenario(const std::string& path);

/// The same for text in memory; `name` stands for the file in messages.
Scenario ParseScenario(const std::string& text, const std::string& name);

/// The walk request in force at time t (a stand request before the first command).
WalkRequest RequestAt(const Scenario& scenario, double t);

/// Start of the commanded part of a run: the time of the first command that is not `stand`, or 0
/// if the scenario only stands [s].
double CommandedPartStart(const Scenario& scenario);

/// The simulator options a scenario asks for.
SimOptions MakeSimOptions(const Scenario& scenario);

}  // namespace lipmwalk::sim
