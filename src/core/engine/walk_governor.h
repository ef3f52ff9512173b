// The walk governor (issue 11, the soak: doc/soak.md): an instability reaction in the manner of
// B-Human's walk. When the balance the engine measures says the robot is far from the gait it
// holds, the speed the request asks for is scaled down, to walking in place at the strongest,
// until it has settled; then the speed comes back at a bounded rate.
//
// Why: the soak's remaining falls without pushes (doc/soak.md, fifth round) come after a
// disturbance the gait did not absorb within a few steps (a tilt building over 0.5-1.5 s while
// the robot keeps walking at the requested speed). Smaller steps leave the balance control
// (the observer's corrections, the push reaction) more reach per step to bring the CoM back.
//
// The signal, from this cycle's measurement (engine::StabilityInput, the same as the balance
// signal's): the torso's tilt away from the posture the gait holds,
// tilt = hypot(roll, pitch − pitch_held) [rad]. The instability u = clamp((tilt − tilt_start) /
// (tilt_full − tilt_start), 0, 1). Without a valid IMU frame the tilt is unknown: u = 0 (the
// governor does not act on what it cannot measure). The CoM error is not used: on the imperfect
// robots it carries a constant offset of 7-11 mm (doc/soak.md), which the tilt does not.
//
// The speed scale s in [min_scale, 1]: s_target = 1 − u (1 − min_scale); s drops to s_target at
// once (s = min(s, s_target)), is held for hold_s after the last cycle with u > 0, and then rises
// by (1 − min_scale) dt / recovery_s per cycle (from min_scale back to 1 in recovery_s).
//
// A push (doc/soak.md, sixth round): while the push gate holds (the CoM's deviation beyond
// reaction.gate_threshold(_x) and gate_hold after, engine::UpdatePushGate) s is at most
// governor_push_scale, with the same hold and recovery after it: the walk slows after a push that
// the tilt does not show yet (the tilt passes 0.10 rad only 1-4 s before a fall, if at all).
// governor_push_scale = 1: off.
//
// The scale multiplies a speed request's speed and a target's speed ratio (GovernRequest); step
// lists and the stand are not changed. The planner's acceleration limits still apply, so the
// walk slows down over a few steps, never abruptly. min_scale = 1: off (no change at all).
#pragma once

#include "core/engine/stability.h"
#include "core/planner/step_planner.h"
#include "lipmwalk/params.h"

namespace lipmwalk::engine {

struct WalkGovernorState {
  double scale = 1.0;   ///< the speed scale s [-]
  double held_s = 0.0;  ///< time since the last cycle with u > 0 [s]
};

/// The instability u in [0, 1] of the file comment (0 without a valid, finite IMU tilt).
double GovernorInstability(const PlannerParams& params, const StabilityInput& in) noexcept;

/// One cycle of dt [s]: the scale s of the file comment; `push`: the push gate holds this cycle.
/// With governor_min_scale >= 1 and governor_push_scale >= 1 the scale stays 1.
void UpdateWalkGovernor(const PlannerParams& params, const StabilityInput& in, double dt,
                        WalkGovernorState* state, bool push = false) noexcept;

/// The request with the scale applied: a speed request's speed and a target's speed ratio times
/// s (the ratio not below kMinTargetSpeedRatio, LatchRequest's floor); other modes unchanged.
planner::RequestState GovernRequest(const WalkGovernorState& state,
                                    const planner::RequestState& request) noexcept;

}  // namespace lipmwalk::engine
