// The slow loop beyond the paper (issue 12): what a robot does persistently differently from the
// engine's model, estimated slowly and saturated, so that the fast corrections (the refit, the
// re-timing, system 9) answer only deviations.
//
// Why: on an imperfect robot the measured CoM sits a constant 2-11 mm from the model's (masses,
// encoder offsets, servo sag), its phases end earlier than planned because every cycle's refit
// moves the support change forward (0.23-0.24 s instead of 0.25 s), and its servos lag, so that a
// commanded 50 mm step is a measured 55 mm one. The paper's loop takes all three for transient
// deviations: the robot walks 1.14-1.24 times the requested speed (doc/balance.md, "The slow
// loop") and falls where the model alone walks.
//
// Three estimates, each switched by its own time constant (0 = off; ObserverParams):
// - the CoM offset (observer.offset_time_constant, observer.max_offset): an integrator on the
//   measured minus expected CoM whose value the commanded CoM absorbs (the target moves by −offset,
//   so that the measured CoM sits where the pendulum wants it); saturated per axis so that a
//   constant bias the robot cannot follow cannot drive the commanded CoM away;
// - the phase duration ratio (observer.duration_ratio_time_constant, observer.max_duration_change):
//   executed over planned single support duration, per phase; the planner sizes the steps with the
//   duration that will really be executed (planned × ratio);
// - the step ratio (observer.step_ratio_time_constant, observer.max_step_ratio_change): measured
//   (from the joint angles at the support change) over commanded forward step, per step; the
//   planner's forward step is divided by it (the servo lag compensated).
// And one persistent state of the robot that is measured, not estimated (issue 11): the heat
// relief (observer.heat_relief_*, off at height 0), the commanded CoM raised while a knee motor
// is hot (HeatReliefTarget below).
// Every function is allocation-free and noexcept; units SI (temperatures in degrees C, as LoLA's).
#pragma once

#include <Eigen/Core>
#include <array>

#include "lipmwalk/joints.h"
#include "lipmwalk/params.h"
#include "lipmwalk/types.h"

namespace lipmwalk::observer {

/// The persistent CoM offset: measured minus expected CoM, in the walking frame Q [m].
struct ComOffsetState {
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();  ///< [m], what the commanded CoM absorbs
};

/// One cycle of the offset integrator: offset += min(1, dt/tau) · residual, then each axis clamped
/// to ±max_offset. `residual` is measured minus expected CoM with the offset already commanded
/// (the robot's CoM moved by −offset), so that with a constant error d the closed loop
/// offset' = (d − offset) / tau converges to d with the time constant tau, and the residual to 0.
/// tau <= 0 leaves the state unchanged.
/// @param residual   measured − expected CoM (x, y) in Q [m]
/// @param dt         cycle time [s]
/// @param tau        time constant [s]
/// @param max_offset saturation per axis [m], >= 0
void UpdateComOffset(const Eigen::Vector2d& residual, double dt, double tau, double max_offset,
                     ComOffsetState* state) noexcept;

/// A slow, saturated ratio (executed over planned), updated once per event (a phase, a step).
struct RatioEstimate {
  double ratio = 1.0;  ///< [-], always within [1 − max_change, 1 + max_change]
};

/// One event: the sample is first clamped to [1 − max_change, 1 + max_change] (a single pushed
/// phase cannot move the estimate far), then ratio += min(1, weight/tau) · (sample − ratio), and
/// the ratio clamped to the same bound. With a constant sample inside the bound and events of
/// weight w the estimate approaches it as 1 − (1 − w/tau)^n, a time constant of tau (in the
/// events' weight, e.g. seconds of phase). tau <= 0 or a non-finite sample leaves it unchanged.
/// @param sample     executed / planned [-]
/// @param weight     the event's length [s] (e.g. the phase's executed duration)
/// @param tau        time constant [s]
/// @param max_change bound on |ratio − 1| [-], in [0, 1)
void UpdateRatio(double sample, double weight, double tau, double max_change,
                 RatioEstimate* state) noexcept;

/// The lateral rhythm (observer.rhythm_time_constant, observer.min_lateral_tracking,
/// observer.max_rhythm_change; issue 12, doc/balance.md "The lateral rhythm"): how well the
/// measured CoM follows the expected one's lateral swing, and the phase duration stretched where it
/// does not. On the simulated worn and weak_knees robots walking on the spot at the 0.25 s phase
/// the measured CoM y moves with the expected one by a regression slope of 0.1-0.4 (nominal 1.0):
/// the swing foot lifts 7-8 mm instead of 12 mm and lands at 60-70 % of the phase, the robot
/// rocks in double support and the CoM y-error is 4.4-4.7 mm. At 0.27-0.28 s the same robots
/// swing with a slope of 0.9-1.2 (error 2.1-2.9 mm): the gait has a second, stable mode that the
/// slower rhythm reaches (measured, doc/balance.md).

/// One phase's sums of the expected and measured CoM y (in the in-sync frame Q) [m, m^2].
struct LateralSums {
  int n = 0;
  double e = 0.0, m = 0.0, ee = 0.0, em = 0.0;
};

/// Adds one cycle's expected and measured CoM y [m] (non-finite values are skipped).
void AccumulateLateral(double expected_y, double measured_y, LateralSums* sums) noexcept;

/// The phase's regression slope of the measured on the expected CoM y, cov(e, m) / var(e): 1 when
/// the robot swings as the pendulum does (a constant offset does not count), 0 when it does not
/// swing, above 1 when it swings further. NaN when the phase had fewer than kMinLateralCycles
/// cycles or the expected swing's standard deviation was below kMinLateralSwing (nothing to
/// compare).
inline constexpr int kMinLateralCycles = 8;
inline constexpr double kMinLateralSwing = 0.002;  ///< [m]
double LateralSlope(const LateralSums& sums) noexcept;

/// The tracking estimate and the phase duration factor it drives.
struct RhythmState {
  double tracking = 1.0;  ///< low-passed LateralSlope [-]
  double factor = 1.0;    ///< the nominal phase duration's factor, in [1, 1 + max_change] [-]
};

/// The tracking estimate's time constant, as a share of the factor's (tau / 8: the estimate
/// settles within two phases, the factor over several) [-].
inline constexpr double kRhythmTrackingShare = 0.125;

/// One walk phase: the slope sample (clamped to [-1, 2]) enters the tracking estimate with weight
/// min(1, weight / (kRhythmTrackingShare tau)); then, while the estimate is below min_tracking the
/// factor grows by min(1, weight / tau) (min_tracking − tracking), while it is above
/// 2 − min_tracking it shrinks by min(1, weight / tau) (tracking − (2 − min_tracking)), and in
/// between it holds (the band keeps a robot that swings from drifting back over the edge of its
/// second mode); the factor is clamped to [1, 1 + max_change]. tau <= 0, weight <= 0 or a
/// non-finite sample leave the state unchanged.
/// @param slope      LateralSlope of the phase [-]
/// @param weight     the phase's executed duration [s]
/// @param tau        time constant of the factor [s] (observer.rhythm_time_constant)
/// @param min_tracking slope below which the rhythm slows (observer.min_lateral_tracking), in (0,
/// 1]
/// @param max_change largest |factor − 1| (observer.max_rhythm_change), >= 0
void UpdateRhythm(double slope, double weight, double tau, double min_tracking, double max_change,
                  RhythmState* state) noexcept;

/// The rhythm never costs speed: the factor is capped where the planner's step for the current
/// speed would reach kRhythmStepMargin of a step limit at the nominal duration T0 f: a forward
/// step is about v_x T, a sideways or turning step of the outer foot 2 v T, so the cap is
/// f <= margin max_step / (v T0) per axis (forward or backward by the sign of v_x; 2 v T0 for y and
/// the turn). The speed per axis is the larger of the planned one and the requested one (speed
/// mode; zero otherwise). The cap leaves out the duration and step ratios, with which the planner
/// sizes the steps (their product is below 1 where the phases run short and the servos lag): with
/// them the cap moved the phase duration from phase to phase as the ratios did, and the worn robot
/// fell at 0.30 m/s (seeds 1 and 2 of 3, lipmwalk-sim, 20 s); with the planned speed alone it fed
/// back on itself (a walk that slowed released the cap, the longer phase that followed could not
/// achieve its step, the planner slowed further). Returns the capped factor, never below 1; the
/// factor itself where no axis binds (or a speed is 0 or non-finite).
/// Turning keeps the nominal duration: above kRhythmMaxTurnRate (planned or requested) the factor
/// is 1, and a phase whose step turns by more than kRhythmMaxTurnStep gives no sample (measured:
/// with the rhythm on while turning, the nominal robot turned on the spot at 0.86 of a 1.0 rad/s
/// request, lipmwalk-sim, seed 1; the duration ratio leaves turning out likewise).
inline constexpr double kRhythmStepMargin = 0.95;   ///< [-]
inline constexpr double kRhythmMaxTurnRate = 0.1;   ///< [rad/s]
inline constexpr double kRhythmMaxTurnStep = 0.02;  ///< [rad]
double CapRhythmFactor(double factor, double nominal_duration, const Pose2& planned_speed,
                       const Pose2& requested_speed, const PlannerParams& limits) noexcept;

/// The sole tilt (observer.sole_tilt_time_constant, observer.max_sole_tilt; issue 12,
/// doc/balance.md "The sole tilt"): an encoder that reads q_true + o makes its servo hold q_target
/// − o while the engine reads q_target; on a leg with offsets on its roll joints (hip roll, ankle
/// roll) the true sole-to-torso roll differs from the commanded one by their sum, and in that leg's
/// support (the sole flat on the floor) the whole body leans by it: on the simulated random:2
/// (LHipRoll +0.90, LAnkleRoll +0.99 deg) the right swing foot touches down at 50-60 % of the left
/// support phase and the walk at 0.30 m/s makes 0.19 m/s. The lean shows in the measurement: the
/// support sole's orientation from the measured joints and the torso's measured tilt, R_GT
/// R_TS(q_measured), which is level for a flat sole on a flat floor, is tilted by the offsets' sum
/// (R_TS(q_true)^-1 R_TS(q_true + o), the roll and the pitch axes each). It is a measurement, not a
/// residual: the correction (the estimate added to the leg's ankle targets) does not change what is
/// measured, so the estimate is a low-pass of the measurement and no loop can run away.

/// The tilt (roll, pitch) [rad] of a sole whose z axis is `z_S` in a gravity-aligned frame with
/// the sole's heading (x along the sole's x axis projected on the ground): the rotation
/// R_y(pitch) R_x(roll) that takes the vertical to z_S; roll = atan2(−z_y, hypot(z_x, z_z)),
/// pitch = atan2(z_x, z_z). (0, 0) for a non-finite or zero vector.
Eigen::Vector2d SoleTilt(const Eigen::Vector3d& z_S) noexcept;

/// Each leg's support-sole tilt estimate [left, right], (roll, pitch) [rad].
struct SoleTiltState {
  std::array<Eigen::Vector2d, 2> tilt{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
};

/// The part of a support phase whose cycles measure the sole tilt: mid single support, progress
/// in [kSoleTiltPhaseBegin, kSoleTiltPhaseEnd] (the swing foot is off the floor; at the phase's
/// ends the feet share the weight).
inline constexpr double kSoleTiltPhaseBegin = 0.2;
inline constexpr double kSoleTiltPhaseEnd = 0.7;
/// Nor while the phase's step turns by more than this (tilt14): a turn's steps taught a tilt that
/// cost the turning maximum (quick protocol's ramp points as single runs, 1.75 rad/s requested:
/// nominal 81.2 -> 77.2, miscalibrated 85.6 -> 78.2, weak_knees 91.4 -> 79.4 deg/s with turns
/// sampled; doc/balance.md "(tilt14)"). The rhythm's threshold (kRhythmMaxTurnStep), for the same
/// reason: straight walking is where the estimate is meant to be learnt.
inline constexpr double kSoleTiltMaxTurnStep = 0.02;  ///< [rad]

/// What the support foot's FSRs say: the share of its load on its left edge (FL + RL) and on its
/// front (FL + FR), of a total of at least kSoleTiltMinLoad; `valid` false below it (no FSRs, the
/// foot not loaded).
struct SoleLoad {
  double left_share = 0.5;   ///< [-]
  double front_share = 0.5;  ///< [-]
  bool valid = false;
};
inline constexpr double kSoleTiltMinLoad = 1.0;  ///< [kg], a fifth of the Nao's weight
/// One foot's FSRs [kg] in LoLA order (FL, FR, RL, RR); negative readings count 0.
SoleLoad SoleLoadShares(double fl, double fr, double rl, double rr) noexcept;

/// The FSRs' veto (observer.sole_tilt_edge_share, `edge_share` below): the measured tilt is the
/// offsets' sum only while the sole is flat on the floor. A foot on its edge is tilted on the floor
/// itself, and the tilt that the ankle's correction adds then shows in the measurement as the
/// foot's own (measured on the simulated weak_knees robot walking on the spot, no veto: the left
/// foot carried 96 % of its load on its outer edge, the correction rolled it onto its inner edge,
/// 93-98 %, and the measured roll followed the estimate to 0.051 rad within 12 s; CoM y-error 1.98
/// -> 7.74 mm). So an axis's update that would roll the foot further onto the edge that carries
/// more than 1 − edge_share of its load is not taken: a roll increase (the ankle roll lifts the
/// sole's left edge) while the left edge carries less than edge_share, a decrease while it carries
/// more than 1 − edge_share; a pitch increase (the toe down) while the front carries more than
/// 1 − edge_share, a decrease while it carries less than edge_share. edge_share 0: no veto, and
/// the FSRs are not read.

/// One cycle of the support leg `side` (0 left, 1 right): per axis (the pitch only with `pitch`;
/// otherwise it stays), unless the FSRs veto it, tilt += min(1, dt/tau) (measured − tilt), then
/// clamped to ±max_tilt. A measured tilt beyond 2 max_tilt per axis is no calibration (a foot on
/// its edge, a fall) and is skipped, as is, with edge_share > 0, a sample without valid FSRs.
/// tau <= 0, dt <= 0 or a non-finite sample leave the state unchanged.
/// @param edge_share the veto's share [-], in [0, 0.5) (observer.sole_tilt_edge_share)
void UpdateSoleTilt(int side, const Eigen::Vector2d& measured, const SoleLoad& load, double dt,
                    double tau, double max_tilt, double edge_share, bool pitch,
                    SoleTiltState* state) noexcept;

/// The flat-sole gate (tilt14, observer.sole_tilt_flat_share): true while the sole is flat by its
/// FSRs, each of its two edges (left FL + RL, right FR + RR) carrying at least `flat_share` of the
/// load; always true for flat_share <= 0 (no gate), false without valid FSRs otherwise.
bool SoleIsFlat(const SoleLoad& load, double flat_share) noexcept;

/// The sole tilt correction (tilt14, observer.sole_tilt_common_deadband; doc/balance.md
/// "(tilt14)"): the measured sole tilt is R_GT R_TS(q): the torso angle's bias b (an IMU mounted
/// tilted, the simulator's per-seed angle bias) enters both legs' measurement alike, m_i = o_i + b
/// with o_i the leg's offsets' sum (measured standing, both feet flat, nominal robot, seed 1: both
/// legs +0.0098 rad; the miscalibrated profile, IMU roll bias +0.0087 rad more: left 0.0349, right
/// 0.0177). Added to both ankles, b tilts the body by b against a level torso. So the correction
/// is split into the legs' half difference d = (t_L − t_R)/2, which b does not enter, and the
/// common part c = (t_L + t_R)/2, which is b plus the legs' mean offset and is taken only beyond
/// `deadband`: c' = sign(c) max(0, |c| − deadband); left c' + d, right c' − d, per axis, each
/// clamped to ±max_tilt. deadband 0 (or not finite or negative): the estimates as they are.
std::array<Eigen::Vector2d, 2> SoleTiltCorrection(const SoleTiltState& state, double deadband,
                                                  double max_tilt) noexcept;

/// The heat relief (issue 11, doc/soak.md "Fourth round"): how far the commanded CoM is raised
/// because a knee motor is hot. A bent knee carries the body's weight on a lever that grows with
/// its flexion; its copper loss grows with the torque squared. The soak's weak_knees robot (knee
/// servos at 0.7 of the nominal stall torque) reached 80-82 C after 300 s of random commands,
/// where the Nao's motor board derates the current limit (from 76 C), and its knees collapsed;
/// with the CoM 10 mm higher (mean knee 1.03 -> 0.74 rad) its knees were at 58 C at 300 s.
struct HeatReliefState {
  double raise_m = 0.0;  ///< [m], the commanded CoM's rise, in [0, max_raise]
};

/// The raise this temperature asks for: max_raise · clamp((T − start) / (full − start), 0, 1)
/// [m]; 0 for a non-finite T (not reported), max_raise <= 0 or full <= start.
double HeatReliefTarget(double hottest_c, double start_c, double full_c, double max_raise) noexcept;

/// One cycle: the raise moves toward HeatReliefTarget by at most kHeatReliefRate · dt (a 1 C
/// step of LoLA's temperature moves the stance smoothly; motor heat changes over minutes).
inline constexpr double kHeatReliefRate = 0.002;  ///< [m/s]
void UpdateHeatRelief(double hottest_c, double dt, double start_c, double full_c, double max_raise,
                      HeatReliefState* state) noexcept;

/// The hotter of the two knee pitch motors' temperatures [C] (LoLA order), ignoring non-finite
/// and implausible values (outside (−50, 200) C); NaN if neither is usable.
double HottestKnee(const LolaJointArray& temperature_c) noexcept;

}  // namespace lipmwalk::observer
