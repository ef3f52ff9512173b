// The fast loop against pushes (beyond the paper; issue 12, doc/engine.md "The fast loop").
//
// Why: the paper's correction (observe, refit, re-time) acts through a Kalman filter whose gains
// move the estimate by at most a millimetre per cycle, and it changes the next phase only; a push
// lands the running swing foot where it was planned before the estimate has moved (doc/balance.md,
// "Why the closed loop holds no larger push"). This module reads the deviation of the *measured*
// CoM (joint angles and torso tilt, no filter, no waiting for observer.delay) from the expected
// one every cycle and acts within the swing that is running:
//
//   - the deviation e = x_m − x_e − bias (Q of the in-sync phase) [m] and its rate ė, low-passed
//     (reaction.velocity_filter), give the deviation of the capture point
//       ξ = e + ė / k,   k = sqrt(g / h) the pendulum constant (Q axes x, y) [m];
//   - the capture step: when ξ leaves by more than reaction.threshold_y sideways towards the
//     swing foot's side (with reaction.step_x: reaction.threshold_x forward/backward), the landing
//     point of the running swing moves by reaction.step_gain ξ (outwards at most
//     reaction.max_widening, never inwards: the feet would collide; forward/backward at most
//     reaction.max_shift_x), the support change is re-timed by Algorithm 1 for the moved step
//     (engine::ReplanSuccessor: the wider step lands later, which gives the foot the time to get
//     there), the phase's progress rate changes so that the commanded progress does not jump, and
//     the swing path is joined to the new one by a SwingCorrection (swing_trajectory.h: position
//     and velocity continuous). The phases after it are planned from the moved step (the capture
//     steps), the planner goes on from there;
//   - the hip strategy: when ξ leaves towards the support foot's outside (the foot being tipped
//     over cannot step; the swing foot on the other side cannot reach), both hip rolls get
//     reaction.hip_roll_gain times the torso's roll rate (at most reaction.max_hip_roll), fading
//     out (×0.8 per cycle) when ξ is back;
//   - the push gate (on by default): while the deviation e is beyond reaction.gate_threshold,
//     and for reaction.gate_hold after, the slow loop's integrators hold (UpdatePushGate).
//
// Everything here is allocation-free and noexcept, and knows nothing of the simulated robot.
#pragma once

#include <Eigen/Core>

#include "core/engine/phase_queue.h"
#include "lipmwalk/params.h"

namespace lipmwalk::engine {

struct PushReactionState {
  Eigen::Vector2d e = Eigen::Vector2d::Zero();        ///< last deviation x_m − x_e − bias [m]
  Eigen::Vector2d e_rate = Eigen::Vector2d::Zero();   ///< its low-passed rate [m/s]
  Eigen::Vector2d xi = Eigen::Vector2d::Zero();       ///< capture point deviation [m]
  bool have_last = false;                             ///< e holds a sample of the walk
  int phase_id = -1;                                  ///< the phase `applied` belongs to
  Eigen::Vector2d applied = Eigen::Vector2d::Zero();  ///< landing shift taken in it [m]
  int reactions = 0;      ///< capture step changes since the walk began (for tests, the log)
  double hip_roll = 0.0;  ///< the hip strategy's current offset [rad]
};

/// The push gate's state: how long the slow estimates still hold [s].
struct PushGateState {
  double hold_s = 0.0;
};

/// The push gate (issue 12: a push is not an offset). The slow loop (observer/slow_loop.h: the
/// CoM offset the commanded CoM absorbs, the duration and step ratios) and the observer's
/// innovation bias integrate the measured minus expected CoM as if it were the robot's own; a
/// push makes that deviation 15-80 mm for a second, and the offset integrator carries it into the
/// steps after the push (it saturates at observer.max_offset within about 0.5 s). The gate holds
/// them: when the deviation e (PushReactionState::e: measured minus expected minus the innovation
/// bias, no filter, no observer delay) leaves by more than reaction.gate_threshold on either axis,
/// and for reaction.gate_hold after it is back. Returns true while they hold. gate_threshold <= 0
/// (off): never holds; a non-finite e starts no hold. Why e and not the capture point ξ: on the
/// imperfect robots ξ's rate term reaches 40-130 mm in plain walks (no threshold separates a
/// push), e stays within 10-20 mm but in two sideways-backward walks (doc/balance.md).
/// Allocation-free, noexcept.
/// @param e   deviation (x, y) in Q [m]
/// @param dt  cycle time [s]
bool UpdatePushGate(const ReactionParams& params, const Eigen::Vector2d& e, double dt,
                    PushGateState* state) noexcept;

/// The push damping (issue 12: the closed loop acts on a push): the support ankle's offsets
/// (pitch, roll) [rad] this cycle, damping_pitch_gain times the torso's pitch rate and
/// damping_roll_gain times its roll rate, each within ±damping_max, while `holding` (the push
/// gate holds: a push was detected, UpdatePushGate) and the IMU is valid; zeros otherwise. Why
/// only then: rate feedback into the ankles damps the rocking that follows a push (the robot
/// rocks for seconds and falls on a rebound), but in every walk it costs odometry and turning
/// (observer.gyro_ankle_pitch_gain, doc/parameters.md); the gate does not start in a plain walk.
/// Non-finite rates give zeros. Allocation-free, noexcept.
/// @param gyro_xy the torso's roll and pitch rates [rad/s]
Eigen::Vector2d PushDampingOffset(const ReactionParams& params, bool holding, bool imu_valid,
                                  const Eigen::Vector2d& gyro_xy) noexcept;

/// The capture point's deviation ξ = e + ė / k per axis [m] (k > 0 per axis [1/s]).
Eigen::Vector2d CapturePointDeviation(const Eigen::Vector2d& e, const Eigen::Vector2d& e_rate,
                                      const Eigen::Vector2d& k);

/// One cycle of the deviation's rate: ė ← ė + alpha ((e − e_last) / dt − ė). An invalid sample
/// (no walk, a sensor fault) forgets the last one and the rate.
void UpdateDeviation(const Eigen::Vector2d& e, double dt, double alpha, bool valid,
                     PushReactionState* state);

/// The landing shift (x, y, the walking frame) the capture step wants for the capture point
/// deviation xi, with swing_sign +1 for a left swing foot, −1 for a right one: sideways
/// step_gain ξ_y when ξ_y leaves towards the swing side by more than threshold_y (at most
/// max_widening), else 0 (inwards the feet would collide); forward/backward (with step_x)
/// step_gain ξ_x beyond threshold_x, within ±max_shift_x [m].
Eigen::Vector2d WantedLandingShift(const ReactionParams& params, const Eigen::Vector2d& xi,
                                   double swing_sign);

/// The swing foot's path in its end frame at progress u and its slope d/du (x, y, z) [m].
void SwingPathAndSlope(const Params& params, const PhaseFeet& feet, double u, double p[3],
                       double dp[3]);

/// The capture step for the in-sync phase (slot 0): moves its landing point to `shift` (x, y)
/// from the planned one (`already` is what an earlier change of this phase moved it by) at the
/// commanded progress u0 = progress at t + observer.delay, re-times the support change and joins
/// the swing path (see the file comment). Returns false, the queue unchanged, when slot 0 is no
/// walk phase with a walk phase after it, the commanded time is past u0 > reaction.max_progress
/// or the support change, or no plan is found for the moved step.
bool MoveLandingPoint(const Params& params, const Eigen::Vector2d& shift,
                      const Eigen::Vector2d& already, double extra_lift, PhaseQueue* queue);

/// One cycle of the fast loop's capture step: the deviation `e` (x_m − x_e − bias in Q of slot
/// 0, valid = a walk phase with a good measurement), the in-sync phase's id (phase_id of the
/// engine). Moves the landing point when the wanted shift grows by 5 mm or more over what this
/// phase already took (never back). Returns true when it changed the queue.
bool ReactToPush(const Params& params, const Eigen::Vector2d& e, bool valid, int phase_id,
                 PhaseQueue* queue, PushReactionState* state);

/// The hip strategy's offset for both hip rolls this cycle [rad] (see the file comment):
/// roll_rate the torso's roll rate [rad/s]; support_sign +1 for the left support foot.
double HipRollOffset(const ReactionParams& params, double support_sign, double roll_rate,
                     bool valid, PushReactionState* state);

}  // namespace lipmwalk::engine
