// The heading hold of the speed mode (issue 13, observer.heading_hold_gain): walking straight
// (a speed request with no turn), the gait keeps the heading it had when the straight walk began,
// by the odometry's (gyro-fused) heading.
//
// Why: a robot whose legs are not where the engine thinks (encoder offsets, backlash, a weak
// joint) turns while it is asked to walk straight: the population's true heading rate walking
// straight at 0.2 m/s was 0.30 deg/s as the median and up to 7 deg/s (doc/odometry.md), against
// issue 13's 0.2 deg/s. The gait cannot see the cause, but the odometry sees the turn (the gyro:
// its heading is exact up to the bias estimate's error, 0.0008 rad/s after a 1 s stand, 0.05
// deg/s), so the hold closes the loop on it: the commanded turn rate is
//   ω = clamp(k wrap(ψ_hold − ψ), ±kMaxHoldTurnRate),
// a proportional hold: under a constant disturbance d [rad/s] the heading settles at d / k off
// ψ_hold and stops turning (the drift measured is the rate, which goes to zero; the offset is
// 1.6 deg for 0.8 deg/s at k = 0.5 1/s). The loop's delay is about a step (the turn is planned
// per step and the odometry's heading follows the executed steps): k = 0.5 1/s (a 2 s time
// constant) is far below the 1/delay where a delayed proportional loop starts to ring.
//
// The hold is on only while a speed request asks for no turn (|ω| < kMinRequestedTurn) and for
// some translation (walking in place is left alone: the gyro's bias is learnt from steps in
// place, which a correcting turn would spoil); it latches ψ_hold when it begins, and forgets it
// when the request turns, stops, changes mode or the robot stands. Targets and step lists close
// their own loop on the odometry (target_walk.h) and are not touched. The engine holds only in
// the closed loop (observer.enabled; open loop is the model alone, no gyro feedback: the seed of
// the gyro's noise must not change an open-loop walk, tests/sim/walk_scenarios_test).
#pragma once

#include "lipmwalk/types.h"

namespace lipmwalk::odometry {

/// Below this the requested turn rate counts as none [rad/s].
inline constexpr double kMinRequestedTurn = 1e-4;
/// Below this the requested translation counts as none (walking in place) [m/s].
inline constexpr double kMinRequestedSpeed = 1e-4;
/// The hold's largest turn rate [rad/s] (*estimated*: 5 times the worst drift measured, 7 deg/s;
/// a bound so that a heading that jumped, a gyro step rejected say, is not turned back at once).
inline constexpr double kMaxHoldTurnRate = 0.6;

struct HeadingHoldState {
  bool holding = false;
  double heading = 0.0;  ///< ψ_hold, the odometry's heading when the hold began [rad]
};

/// The turn rate the speed request walks with this cycle [rad/s]: `requested_turn` unless the
/// hold is on (above), then the hold's.
/// @param gain k [1/s]; <= 0: off (the request's turn, the state reset)
/// @param speed_mode the request is a speed request
/// @param walking the robot walks (not standing)
/// @param requested the request's speed [m/s, m/s, rad/s]
/// @param heading the odometry's heading now [rad]
double HeadingHoldTurn(double gain, bool speed_mode, bool walking, const Pose2& requested,
                       double heading, HeadingHoldState* state);

}  // namespace lipmwalk::odometry
