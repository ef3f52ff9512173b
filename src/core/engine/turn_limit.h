// The turn rate the HipYawPitch can walk (issue 12: turning monotonic in the request up to the
// limit; doc/balance.md "Why turning is not monotonic").
//
// Why: turning on the spot, every phase the swing foot turns by the step's rotation θ relative to
// the support foot (the outer foot opens the feet by θ, the inner foot closes them), and the
// turn rate is θ / (2 T). The Nao's two legs share one HipYawPitch motor; the feet's relative yaw
// is yaw_per_hip_angle q (2 cos b, b the hip axes' tilt: sqrt 2). The swing's turn follows
// TurnBlend over its turn window w T (swing_trajectory.h CalcTurnWindow: the raised cosine at
// swing.turn_ramp_share 0.5, a trapezoid with sine ramps below), whose peak speed k Δq / (w T)
// (k = TurnPeakToMean(ramp): π/2 for the raised cosine) the window keeps within
// swing.turn_speed_share of the motor's no-load speed by stretching, at most to
// 1 − swing.move_delay. Beyond that the joint's rate limiter slows the
// target, the foot lands still turning and behind its plan, and the measured turn falls as the
// request rises (nominal robot, request 100 -> 180 deg/s: HipYawPitch rate-limited in 43 -> 73 %
// of the cycles, the measured rate 86 -> 64 deg/s while the robot still holds). The largest
// rotation a phase of duration T can turn is therefore
//   θ_max = w_max turn_speed_share hip_speed yaw_per_hip_angle T / k,
//   w_max = 1 − move_delay − turn_delay,
// and the largest turn rate θ_max / (2 T) does not depend on T:
//   ω_max = w_max turn_speed_share hip_speed yaw_per_hip_angle / (2 k)   [rad/s]
// (nominal V6 parameters, raised cosine: 0.95 · 0.9 · 4.50 · 1.414 / π = 1.73 rad/s, 99 deg/s;
// ramp 0.2: k = 1.17, 2.33 rad/s, 133 deg/s). The engine
// clips the request's turn rate to reaction.turn_rate_share of it: asking for more then gives the
// most the motor turns, not less.
//
// Allocation-free, noexcept; knows nothing of the simulated robot.
#pragma once

#include "lipmwalk/params.h"

namespace lipmwalk::engine {

/// ω_max above [rad/s] (>= 0; 0 for non-positive or non-finite inputs).
/// @param hip_speed         the HipYawPitch motor's no-load speed [rad/s]
/// @param yaw_per_hip_angle the feet's relative yaw per radian of HipYawPitch [-]
double HipTurnRate(const SwingParams& swing, double hip_speed, double yaw_per_hip_angle) noexcept;

/// The request's turn rate clipped to share · HipTurnRate (share <= 0: unchanged) [rad/s].
double ClipTurnRate(double theta_rate, double share, double hip_turn_rate) noexcept;

}  // namespace lipmwalk::engine
