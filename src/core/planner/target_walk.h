// The target mode's approach (WalkRequest::Mode::kTarget; issue 13): the speed the planner asks
// for to reach the remaining target, closing the loop on the odometry (the remaining target is
// taken from the planning frame, which follows the executed and measured steps each step).
//
// Forward motion happens every phase; sideways motion and turning only every other phase (the
// outer foot, step_planner.h), a step of them covering the speed times 2 T. Far from the target
// the speed is the fastest that still stops within the remaining distance with the acceleration
// limits. The last step takes what remains: once the remaining sideways distance or rotation is
// within one acceleration step (planner.max_accel_sideways or max_accel_turn times 2 T, e.g.
// 0.25 rad at the defaults), the speed is remaining / (2 T), one outer-foot step to the target.
// Before issue 13 each sideways or turning step took half of what remained (the speed capped at
// remaining / (4 T)), so the walk reached the edge of the tolerance (0.025-0.05 rad of the
// 0.05 rad planner.target_tolerance_theta) and not the target.
//
// A target may be updated every cycle (a ball tracker's output): the planner latches it relative
// to the robot's walking frame each time it changes (step_planner.h LatchRequest) and the speed
// below depends on the remaining target alone, with the planner's acceleration limits after it:
// a moving target changes the steps no faster than those limits.
#pragma once

#include "lipmwalk/params.h"
#include "lipmwalk/types.h"

namespace lipmwalk::planner {

/// The largest speed that still stops within `distance` when the speed falls by `accel_per_step`
/// per step of `duration`: the steps v, v - a, v - 2a, ... cover T (v^2 / (2 a) + v / 2), so
/// v = a (sqrt(1/4 + 2 d / (a T)) - 1/2); never more than `distance / duration` (no overshoot)
/// [m/s] or [rad/s], with the sign of `distance`.
double ApproachSpeed(double distance, double accel_per_step, double duration);

/// The target mode's speed for the remaining target X_QG (the goal in the planning frame Q) with
/// single support phases of `duration` T [s] (see above), before the speed limits, the target
/// speed ratio and the acceleration limits [m/s, m/s, rad/s].
Pose2 TargetApproachSpeed(const PlannerParams& params, const Pose2& X_QG, double duration);

/// A target sent again changed by less than this from the latched goal is jitter (a tracker's
/// noise, a slowly moving ball): it moves the goal by kTargetUpdateWeight of the change per update
/// [m], [rad]; a larger change is a new target, taken at once.
inline constexpr double kTargetJitterXy = 0.10;
inline constexpr double kTargetJitterTheta = 0.20;
/// The share of a jitter-sized change taken per update [-]: a running mean over about 20 updates
/// (0.24 s at the V6's 12 ms cycle). A tracker's 1 cm of white noise becomes about 1.6 mm
/// (sqrt(w / (2 − w))); a target moving at 0.3 m/s is followed 6 cm behind until it has moved
/// kTargetJitterXy from the goal, then taken at once.
inline constexpr double kTargetUpdateWeight = 0.05;

/// The goal after an update of the target: `X_WG_new` (the new target in the odometry frame)
/// smoothed into `X_WG` when within the jitter band of it, else X_WG_new.
Pose2 UpdateTargetGoal(const Pose2& X_WG, const Pose2& X_WG_new);

/// TargetApproachSpeed clipped into the speed limits and region scaled by `ratio` (the target
/// speed ratio, (0, 1]; the centripetal limit by ratio²): a cap, so that a last step slower than
/// the cap is taken as it is. Before issue 13 the speed was clipped to the full limits and then
/// scaled by the ratio, so the last step took only `ratio` (0.7) of what remained.
Pose2 TargetSpeed(const PlannerParams& params, const Pose2& X_QG, double duration, double ratio);

}  // namespace lipmwalk::planner
