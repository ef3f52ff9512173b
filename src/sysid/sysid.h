// System identification: fits the simulated robot's servo and variation parameters to a cycle
// record (record/record.h) so that the simulator, driven by the record's commands, reproduces the
// record's measurements. lipmwalk-sysid (apps/sysid) is a command line around it; doc/sysid.md
// explains the method, what each log identifies and what it cannot.
//
// Replay (open loop). A Simulator with the candidate RobotVariation and no sensor noise starts at
// rest in the record's first measured posture less the candidate encoder offsets (the true joint
// angles), the record's base (fixed: torso welded in the air; free: on the floor), and is driven
// row by row: at row k its frame is compared with the record's row k, then it steps with row k's
// targets and stiffness. The record's commands came from whatever controlled the robot (the
// walking engine's closed loop, the excitation); the replay does not close any loop, so it shows
// the robot's response to exactly those commands.
//
// Residual. Per row, the leg joints' measured angles [rad] divided by joint_std, and on a free
// base also the torso angles divided by angle_std and the 8 FSRs divided by fsr_std: a weighted
// least squares whose weights are the inverse of each channel's noise (maximum likelihood for
// Gaussian noise). Reported as the unweighted RMS per group: left leg, right leg [rad], torso
// angles [rad], FSRs [kg].
//
// Fit. Stages on the parameters each log identifies (doc/sysid.md), alternated `rounds` times
// (each warm-started from the other's last values). Where the free-base logs hold enough
// quasi-static postures (a floor excitation, record::FloorExcitation), stage 0, the static solve
// (static_fit.h), replaces stage 2: after stage 1 where there is an air log (stage 1 fits the
// servo with the offsets free), else first; it sets the offsets and the IMU tilt along the
// directions the holds determine (the others at 0), and `polish_iterations` > 0 fits those others
// by Levenberg-Marquardt on the replays of every log. Without it:
//   1. fixed base (robot held in the air, record::ExcitationTargets): the delay by a grid over
//      whole physics steps, then the leg servos' armature, friction, backlash and strength scales
//      (one value per parameter for all leg joints) and the leg offsets by Levenberg-Marquardt
//      (forward differences of 1 % of each range, a weak prior of one range around the nominal
//      value) at each delay of a profile that walks from the nominal servo's best delay downhill in
//      both directions (a slow servo looks like a delay, so the servo must be fitted at each
//      delay); then (1c) the backlash by a scan of its range on the air logs' chirp, the others
//      refitted with it held (FitOptions::backlash_passes, ProfileBacklash);
//   2. every log, fixed and free base: the leg joints' encoder offsets and the IMU's mount tilt by
//      Levenberg-Marquardt with a Gaussian prior (offset_prior_std), the servo
//      parameters and the delay held at stage 1's values. A fixed-base log contributes its joint
//      angles only (a robot held by hand has no known torso orientation), a free-base log also
//      its torso angles and FSRs.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "lipmwalk/joints.h"
#include "record/record.h"
#include "sim/robot_variation.h"
#include "sim/simulator.h"
#include "sysid/static_fit.h"

namespace lipmwalk::sysid {

/// What a parameter changes in a RobotVariation.
enum class Field : int {
  kArmatureScale = 0,  ///< armature_scale of `joints`
  kFrictionScale,      ///< joint_friction_scale of `joints`
  kBacklash,           ///< backlash_rad of `joints` [rad]
  kStrengthScale,      ///< servo_strength_scale of `joints`
  kLatency,            ///< extra_latency_s [s]
  kJointOffset,        ///< joint_offset_rad of `joints` [rad]
  kImuBias,            ///< imu_angle_bias_rad[index] [rad]
};

struct Parameter {
  std::string name;  ///< e.g. "legs.armature_scale", "LHipRoll.joint_offset_rad"
  Field field = Field::kArmatureScale;
  std::vector<int> joints;    ///< LoLA indices (per-joint fields)
  int index = 0;              ///< kImuBias: 0 roll, 1 pitch
  double lo = 0.0, hi = 1.0;  ///< bounds
  double nominal = 0.0;       ///< the nominal robot's value
};

/// Sets the parameter's field in *v to `value`.
void Apply(const Parameter& p, double value, sim::RobotVariation* v);
/// The parameter's value in v (the first joint's, for a group).
double Value(const Parameter& p, const sim::RobotVariation& v);

/// LoLA indices of the leg joints the record drives (LHipYawPitch .. RAnkleRoll: 7..17).
std::vector<int> LegJoints();

/// Stage 1's continuous parameters: legs.armature_scale [0.2, 4], legs.joint_friction_scale
/// [0, 5], legs.backlash_rad [0, 0.03], legs.servo_strength_scale [0.3, 1.5].
std::vector<Parameter> AirParameters();
/// Stage 2's: joint_offset_rad of the 11 leg joints [-0.1, 0.1] and imu roll, pitch [-0.1, 0.1].
std::vector<Parameter> FloorParameters();

/// The replay's physics step [s]: 2 ms, fixed, not a scenario's coarser default
/// (sim::DefaultPhysicsStep): the fit resolves the delay in whole steps (stage 1's grid), which at
/// 4 ms would be too coarse for the Nao's few-ms latencies, and 2 ms divides both robots' cycles
/// (10 and 12 ms). Simulated logs that the fit is to recover come from the same step
/// (scenarios/sysid/*.yaml set physics_dt_s: 0.002).
inline constexpr double kReplayPhysicsStep_s = 0.002;

struct ReplayOptions {
  body::RobotVersion version = body::RobotVersion::kV6;
  double cycle_s = 0.012;  ///< the record's cycle [s]
  bool fixed_base = true;
  double fixed_base_height = 0.6;  ///< [m] (ModelOptions)
  /// The simulator's frame latency; default: sim::DefaultLatency(cycle_s).
  bool default_latency = true;
  sim::LatencyOptions latency;
  int max_rows = -1;  ///< replay at most this many rows (< 0: all)
  /// Added to the replay's initial joint angles [rad] (LoLA order; PredictMean's draw of the
  /// initial posture within the encoder's quantisation). Zero by default.
  LolaJointArray initial_perturbation_rad{};
};

/// The replayed measurements, one entry per record row.
struct Replay {
  std::vector<LolaJointArray> q;                    ///< measured joint angles [rad]
  std::vector<std::array<double, 2>> torso_angles;  ///< [rad]
  std::vector<std::array<double, 8>> fsr;           ///< [kg]
  bool fell = false;  ///< torso tilt beyond 45 deg (free base): the rest is not comparable
};

/// Replays the record's commands on the simulated robot with variation v (see the file comment).
Replay RunReplay(const record::Record& rec, const sim::RobotVariation& v, const ReplayOptions& o);

struct ResidualOptions {
  double joint_std = 0.002;  ///< [rad]: encoder step 2 pi / 4096 = 1.5 mrad, plus model error
  double angle_std = 0.005;  ///< [rad]: the IMU angle's noise and drift
  double fsr_std = 0.1;      ///< [kg]
  bool use_angles = false;   ///< add the torso angles (free base)
  bool use_fsr = false;      ///< add the FSRs (free base)
  int skip_rows = 0;         ///< rows left out at the start (a settling transient)
};

/// Unweighted RMS per group and the weighted cost.
struct Residual {
  double cost = 0.0;  ///< mean of the squared weighted residuals
  double left_leg_rad = 0.0, right_leg_rad = 0.0, legs_rad = 0.0;  ///< joint angle RMS
  double torso_angles_rad = 0.0;
  double fsr_kg = 0.0;
  int rows = 0;
};

Residual Evaluate(const record::Record& rec, const Replay& r, const ResidualOptions& o);
/// The weighted residual vector (for Gauss-Newton).
std::vector<double> ResidualVector(const record::Record& rec, const Replay& r,
                                   const ResidualOptions& o);

struct FitOptions {
  ReplayOptions replay;              ///< fixed_base and cycle_s are set per log
  int max_latency_steps = 10;        ///< stage 1 grid: 0 .. this many physics steps
  bool fit_servo = true;             ///< stage 1b (AirParameters)
  bool fit_offsets = true;           ///< stage 2 (FloorParameters)
  int servo_iterations = 8;          ///< stage 1: Levenberg-Marquardt iterations per delay
  int rounds = 1;                    ///< stages 1 and 2 alternated this often
  int gauss_newton_iterations = 15;  ///< stage 2: Levenberg-Marquardt iterations
  double offset_prior_std = 0.03;    ///< [rad] prior on every offset and the IMU tilt
  double offset_step = 0.002;        ///< finite-difference step [rad]
  /// Stage 0: the static solve (static_fit.h) of the offsets and the IMU tilt on the holds of the
  /// free-base logs (a floor excitation, record::FloorExcitation), where they have at least
  /// min_static_windows holds. With it, stage 0 (after stage 1, from 0) sets the offsets and the
  /// IMU tilt in place of stage 2, and stage 2 runs only as the polish below.
  bool fit_static = true;
  int min_static_windows = 8;
  StaticWindowOptions static_windows;
  StaticFitOptions static_fit;
  /// Stage 1c, the dead band's profile (doc/sysid.md, run 5): after stage 1's polish, the legs'
  /// backlash is set by a scan of its range on the air logs' smooth rows (SmoothRowsStart: the
  /// chirp and the last hold, after the square waves) with every other parameter held: the cost
  /// in the backlash is rough on the square waves (where each step's stick-slip rest inside the
  /// dead band jumps with it) and Levenberg-Marquardt's local steps stall in one of its dips. The
  /// scan: the range in coarse steps, then fine steps around the coarse minimum, the minimum of a
  /// parabola fitted by least squares to the fine points (ProfileMinimum); then stage 1's other
  /// parameters are polished again with the backlash held. `backlash_passes` times (0: off).
  int backlash_passes = 2;
  double backlash_coarse_step = 0.001;  ///< [rad]
  double backlash_fine_step = 0.00025;  ///< [rad]
  int backlash_fine_points = 6;         ///< fine points on each side of the coarse minimum
  /// After stage 0: Levenberg-Marquardt iterations of stage 2 on the replays of every log, along
  /// the directions stage 0 leaves at the prior (StaticFitOptions::min_singular_value) only; 0:
  /// none (those directions stay at the prior's mean).
  int polish_iterations = 15;
  /// Progress lines (may be empty).
  std::function<void(const std::string&)> log;
};

/// One fitted parameter, for fit.json / fit.md.
struct FittedValue {
  std::string name;
  double nominal = 0.0;
  double value = 0.0;
  double std = -1.0;  ///< posterior standard deviation where computed (Gauss-Newton), else -1
};

struct StageReport {
  std::string stage;  ///< "air" or "floor"
  std::string log;    ///< the record's path or name
  Residual before;    ///< nominal robot
  Residual after;     ///< fitted robot
  int evaluations = 0;
  std::vector<FittedValue> values;
};

struct FitResult {
  sim::RobotVariation variation;  ///< the fitted robot (name "sysid")
  std::vector<StageReport> stages;
  bool has_static = false;     ///< stage 0 ran
  StaticFitResult static_fit;  ///< its result (with the Jacobian's singular values)
};

/// A record with its name (for the report) and its base.
struct Log {
  std::string name;
  record::Record rec;
  bool fixed_base = true;
};

/// Fits stage 1 on the fixed-base logs (skipped without one), stage 2 on all logs.
FitResult Fit(const std::vector<Log>& logs, const FitOptions& o);

/// The residual of a log replayed on a variation (prediction check of a held-out log).
Residual Predict(const Log& log, const sim::RobotVariation& v, const FitOptions& o);

/// The held-out prediction as an expectation over the replay's initial state: the record's first
/// measured posture is known only to the encoder's step (2 pi / 4096), so each of `replays`
/// replays starts from it plus an independent uniform draw in +-half a step per leg joint (a
/// fixed seed: reproducible). Returns the residual whose group RMS values are the root of the mean
/// squared error over the replays (cost: the mean cost; rows: one replay's). A walk's contacts
/// switch a cycle earlier or later for an initial difference of a fraction of a milliradian
/// (doc/sysid.md, run 5), so one replay's FSR error scatters; the mean is the fit's measure.
Residual PredictMean(const Log& log, const sim::RobotVariation& v, const FitOptions& o, int replays,
                     unsigned seed = 1);

/// The first row of a fixed-base excitation record's smooth part: 0.5 s (settle_s) after the
/// last cycle in which a leg joint's target jumps by more than jump_rad. The square waves of
/// record::ExcitationTargets switch by 2 A (0.15 to 0.3 rad) and end with a jump of A (0.075 to
/// 0.15 rad) to the chirp's start at q0; the chirp moves at most 17 mrad per 12 ms cycle and ends
/// with a jump back to q0 of at most its amplitude A chirp_scale (0.075 rad). -1 when no target
/// jumps (no square waves: no such segment).
int SmoothRowsStart(const record::Record& rec, double jump_rad = 0.1, double settle_s = 0.5);

/// Stage 1c's scan (FitOptions::backlash_*): the cost of the air logs' smooth rows along the
/// backlash `p`, everything else at v's values.
struct BacklashProfile {
  double backlash_rad = 0.0;        ///< ProfileMinimum of the fine points
  double coarse_minimum_rad = 0.0;  ///< the coarse scan's best
  std::vector<double> b_rad, cost;  ///< the fine points and their costs
  int evaluations = 0;              ///< replays
};
/// @param air fixed-base logs; those without smooth rows (SmoothRowsStart -1) are left out
/// @returns backlash_rad = v's value where no log has smooth rows (evaluations 0)
BacklashProfile ProfileBacklash(const std::vector<const Log*>& air, const sim::RobotVariation& v,
                                const Parameter& p, const FitOptions& o);

/// The minimum of a cost sampled at x: the vertex of the parabola fitted by least squares to all
/// the points, when it opens upwards and its vertex lies within [x.front(), x.back()] (x sorted);
/// else the sampled minimum's x.
/// @throws std::invalid_argument for fewer than 3 points or sizes that differ
double ProfileMinimum(const std::vector<double>& x, const std::vector<double>& cost);

/// The base of a record: its `base` metadata ("fixed" or "free"); `fallback` when absent.
/// @throws record::RecordError on another value
bool IsFixedBase(const record::Record& rec, const std::string& name, const std::string& fallback);
/// The cycle of a record: its `cycle_s` metadata, else the median row interval, else 0.012 s.
double CycleOf(const record::Record& rec);

/// The fitted variation's YAML: the fields of a `robot_variation` map
/// (sim::FormatRobotVariationYaml, readable by sim::LoadRobotVariationFile and as a scenario's
/// `robot_variation: {profile: FILE}`).
std::string VariationYaml(const sim::RobotVariation& v);
/// fit.json and fit.md texts.
std::string FitJson(const FitResult& r,
                    const std::vector<std::pair<std::string, Residual>>& heldout,
                    const std::vector<std::pair<std::string, Residual>>& heldout_nominal);
std::string FitMarkdown(const FitResult& r,
                        const std::vector<std::pair<std::string, Residual>>& heldout,
                        const std::vector<std::pair<std::string, Residual>>& heldout_nominal);

}  // namespace lipmwalk::sysid
