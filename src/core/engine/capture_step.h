// The capture step forward and backward (issue 12; doc/balance.md "The capture step that is not a
// pendulum re-plan").
//
// Why: pushed backward on the spot, the robot topples slowly over its heels while it keeps
// stepping where the plan has its feet; re-planning the pendulum from the moved step or from the
// measured CoM state makes the commanded CoM follow the fall (doc/balance.md, "What was tried").
// What catches a 3D-LIPM falling at velocity ẋ is a foot at its capture point x + ẋ/ω (ω =
// sqrt(g/h)), and nothing else moving: this module moves the landing point of the swing foot that
// is being commanded by the measured capture point's deviation from the planned one, and keeps the
// commanded CoM exactly where the plan had it until that foot lands (the moved step goes into the
// successor's pivot, eq. (7) depends on r̄ + s̄ only: engine::KeepStep); the paper's correction
// (Correct) holds for the in-sync phase whose landing was moved and for the prop phase after it;
// then the correction re-starts the pendulum from where the robot stands.
//
//   - detection: the measured CoM's deviation e = x_m − x_e − bias (x, Q of the in-sync phase; the
//     fast loop's PushReactionState, no filter, no observer delay) and its capture point deviation
//     ξ = e + capture.rate_weight ė / k_x (the engine passes it). A capture step starts when both
//     pass capture.threshold_x in the same direction (e alone: the robot's own deviations in plain
//     walks stay within 10-20 mm; ξ alone reaches 80-130 mm there on the imperfect robots,
//     doc/balance.md "The push gate"); backward always (capture.step), forward only with
//     capture.forward;
//   - the landing target: the step planned for the swing foot being commanded (slot 0's while the
//     commanded time is in the in-sync phase, slot 1's once it has crossed the support change)
//     plus capture.step_gain ξ, at most capture.max_shift from the planned step and within the
//     leg's reach (1.5 times planner.max_step_backward / max_step_forward, as ApplyPlan);
//   - while the swing's commanded progress is below capture.max_progress, the target follows ξ as
//     it grows (never back; in steps of kMinShiftChange), the swing path joined without a jump in
//     position or velocity (SwingCorrection), capture.extra_lift added at the first change;
//   - the prop phase: the phase after the capture step is planned from the plan's geometry
//     (UndoCaptureStep, then PlanAhead, then PropAfterCaptureStep): the old support foot's step
//     is minus the shift, so it stays where the plan had it (capture.prop_down: it stays down, a
//     double support), and the frame, pivot and CoM of the phase after it are the plan's; the
//     correction holds for the moved phase and the prop phase;
//   - the hand-over: two phases on (the capture foot's next swing brings it back) the correction
//     runs again and the state forgets the step;
//   - the faster swing (capture.move_share): the moved foot reaches its landing point within that
//     share of the swing left (SwingCorrection::u1), then comes down.
//
// Measured (doc/balance.md "The capture step that is not a pendulum re-plan"): a step at the full
// capture point lands early and short under a body tilted backward and the prop phase then drives
// the robot into a forward rebound (falls from 0.9 N s where the closed loop holds 1.5); with a
// small step (0.4 times the deviation) it holds 0.1 N s more on the nominal robot, most of it
// from the held correction, not from the landing point. Off by default; on the spot only
// (capture.max_speed): walking, it cost up to 1 N s.
//
// The braces on the spot (BraceWanted, UpdateBrace, BracedFeet; doc/balance.md): the paper's
// correction makes the imperfect robots lift their feet where the open loop shuffles on both, and
// a push tips a robot in single support over one heel (backward) or its toes (forward); while the
// measured CoM is pushed behind (capture.hold_threshold, 15 mm) or ahead
// (capture.hold_forward_threshold, 10 mm, brace14), on the spot for speed requests only
// (BraceOnTheSpot), the swing foot comes down (its lift faded to capture.hold_lift_scale) so that
// both ankles take the push, for capture.hold_time after the deviation is back. Both on by
// default. The start from the gyro's torso pitch rate (capture.hold_rate_threshold,
// hold_rate_deviation; off, config/ablations/brace14.yaml): the pitch rate passes 1 rad/s about
// 40 ms before the deviation passes 15 mm, but in a 10 min soak game random:4's pitch rate passed
// 1 rad/s at a late landing without a push and the game departed from main's.
//
// Allocation-free, noexcept, no I/O; knows nothing of the simulated robot. Closed loop only
// (the open loop does not observe the push).
#pragma once

#include "core/engine/phase_queue.h"
#include "lipmwalk/params.h"

namespace lipmwalk::engine {

/// The capture step's state (one step at a time).
struct CaptureStepState {
  /// Phase id (the engine's phase_id numbering) of the phase whose landing point was moved;
  /// −1: none.
  int moved_phase = -1;
  double planned_x = 0.0;  ///< that landing's planned step x before the capture step [m]
  double applied_x = 0.0;  ///< the shift taken so far [m]
  int steps = 0;           ///< capture steps started since the walk began (for tests, the log)
};

/// Whether the deviation e and its capture point deviation xi (x axis, [m]) start a capture step:
/// both beyond capture.threshold_x backward (e, xi < 0) with capture.step, or forward with
/// capture.forward too. Non-finite input: false.
bool CaptureStepWanted(const CaptureParams& params, double e, double xi) noexcept;

/// The landing step x [m] for the planned step x `planned_x` and the capture point deviation xi:
/// planned_x + step_gain xi, at most max_shift from planned_x, within the leg's reach
/// [−1.5 planner.max_step_backward, 1.5 planner.max_step_forward].
double CaptureLandingX(const Params& params, double planned_x, double xi) noexcept;

/// Moves the landing point (x) of the swing of slot c (0 or 1, c + 1 < queue->count, a walk
/// phase that swings) to `step_x` at the commanded progress u of that slot: the commanded CoM
/// unchanged (KeepStep: the successor's pivot takes the difference), the swing foot's path
/// joined without a jump in position or velocity, `extra_lift` added. Returns false, nothing
/// changed, where the slot does not swing or u >= 1.
bool MoveLandingX(const Params& params, int c, double step_x, double u, double extra_lift,
                  PhaseQueue* queue) noexcept;

/// One cycle of the capture step, after the fast loop (e, xi of PushReactionState) and the
/// planning (slot 2 exists once the commanded time has crossed the support change): `phase_id`
/// is the in-sync phase's id, `valid` a good measurement in a walk phase of the closed loop.
/// Returns true when it moved a landing point in this cycle.
bool UpdateCaptureStep(const Params& params, double e_x, double xi_x, bool valid, int phase_id,
                       PhaseQueue* queue, CaptureStepState* state) noexcept;

/// Whether the paper's correction holds in this cycle: the in-sync phase's landing point was
/// moved by a capture step, or the in-sync phase is the prop phase after it (the commanded CoM
/// stays where the plan had it until the gait is back on its plan).
bool CaptureStepHoldsCorrection(const CaptureStepState& state, int phase_id) noexcept;

/// Whether the walk steps on the spot for the capture step and the braces: the planned
/// and the asked speed (m/s, m/s, rad/s) both within capture.max_speed in x and y and within
/// capture.max_turn_rate in the turn (walking, they cost more than they gained; turning, the
/// turn's own x deviation started them). Non-finite speeds: false.
bool StepsOnTheSpot(const CaptureParams& params, const Pose2& planned, const Pose2& asked) noexcept;

/// Whether a brace may hold: a speed request (`speed_request`) that steps on the spot
/// (StepsOnTheSpot). A target or a step list is never on the spot for it: walking off from rest
/// or arriving, its planned speed is near zero too (StepsOnTheSpot takes the planned speed as the
/// asked one there), and in the soak with pushes the brace counted that as on the spot and fell
/// 26 times in 3.0 simulated hours against 9 without it (doc/balance.md "The backward brace over
/// the population and in the soak"). When this is false UpdateBrace lets a running hold go at
/// once (the lift fades back within kBraceFadeTime).
bool BraceOnTheSpot(const CaptureParams& params, bool speed_request, const Pose2& planned,
                    const Pose2& asked) noexcept;

/// The braces' state (CaptureParams::hold_threshold, hold_forward_threshold).
struct BraceState {
  double hold_s = 0.0;      ///< how long the brace still holds [s]
  double lift_scale = 1.0;  ///< the share of the planned swing lift commanded now [-]
};

/// The time over which the swing lift's share fades to hold_lift_scale and back [s]: 0.06 s, five
/// cycles (a swing foot 17 mm up comes down at about 0.3 m/s instead of landing in one cycle; a
/// prototype with the instant drop held 1.83 N s backward on the nominal robot against 1.78 with
/// the fade, doc/balance.md "The backward brace").
constexpr double kBraceFadeTime = 0.06;

/// Which brace this cycle's signals start (brace14; doc/balance.md "(brace14)"): −1 the backward
/// brace (capture.hold_threshold > 0 and e_x < −hold_threshold, or hold_rate_threshold > 0,
/// pitch_rate < −hold_rate_threshold and e_x <= −hold_rate_deviation), +1 the forward brace (the
/// same mirrored, with capture.hold_forward_threshold > 0 in place of hold_threshold), 0 none.
/// e_x [m]: measured minus expected minus bias (x of Q); pitch_rate [rad/s]: the gyro's torso
/// pitch rate (positive tipping forward; NaN where the IMU is not valid: no rate start).
/// Non-finite e_x: 0.
int BraceWanted(const CaptureParams& params, double e_x, double pitch_rate) noexcept;

/// One cycle dt [s] of the braces (CaptureParams::hold_threshold, hold_forward_threshold;
/// doc/balance.md "The backward brace", "(brace14)"): with the deviation e_x [m] (measured minus
/// expected minus bias, x of Q), the gyro's torso pitch rate [rad/s] (NaN: no rate start),
/// `on_the_spot` (BraceOnTheSpot) and `valid` (a walk phase of the closed loop with a last
/// deviation). Not on the spot: a running hold ends at once (a walk or a turn asked inside it is
/// not walked with the swing foot down). Otherwise, when valid and BraceWanted starts a brace the
/// hold restarts at max(hold_time, dt); else it runs down by dt. The lift share moves towards
/// hold_lift_scale while it holds and towards 1 after, by at most dt / kBraceFadeTime per cycle.
/// Returns true while it holds (the engine holds the paper's correction then, unless
/// hold_keeps_correction). Both directions off (hold_threshold and hold_forward_threshold <= 0):
/// never, the state back to {0, 1}; a non-finite e_x or an invalid cycle starts no hold (a
/// running one runs down). Allocation-free, noexcept.
bool UpdateBrace(const CaptureParams& params, double e_x, double pitch_rate, bool on_the_spot,
                 bool valid, double dt, BraceState* state) noexcept;

/// The swing of `feet` with its lift (the planned step_height and a swing correction's extra
/// lift) times lift_scale (BraceState::lift_scale, clamped to [0, 1]); the path in x, y
/// and the yaw are unchanged. Lift scale 0: the swing foot stays on the ground.
PhaseFeet BracedFeet(const PhaseFeet& feet, double lift_scale) noexcept;

/// Whether the in-sync phase is the one whose landing point was moved (its successor's planning,
/// PlanAhead, is to be wrapped in UndoCaptureStep and PropAfterCaptureStep).
bool CaptureStepPlanning(const CaptureStepState& state, int phase_id) noexcept;

/// Before the planning of the phase after the prop phase: slot 0's landing put back to the
/// planned step (KeepStep), so that the planner and system (9) plan from the plan's geometry.
void UndoCaptureStep(const CaptureStepState& state, PhaseQueue* queue) noexcept;

/// After that planning: slot 0's landing moved again by the capture step's shift, and slot 1's
/// (the prop phase's: the old support foot) by minus that shift, both with KeepStep: the commanded
/// CoM over the three phases is the plan's, and the old support foot lands where the plan had it;
/// only the capture foot stands behind (ahead) for the prop phase, until its next swing.
void PropAfterCaptureStep(const CaptureStepState& state, bool prop_down,
                          PhaseQueue* queue) noexcept;

}  // namespace lipmwalk::engine
