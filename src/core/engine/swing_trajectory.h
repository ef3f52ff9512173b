// The swing foot's path during a single support phase.
//
// Shape: the foot moves from its start to its target ground pose along a raised-cosine blend
// b(u) = (1 − cos πu) / 2 of the phase progress u ∈ [0, 1], and is lifted by a raised-cosine bump
// ℓ(u) = (1 − cos 2πu) / 2 times the step height. Both have zero velocity at lift-off and at
// touch-down (b'(0) = b'(1) = ℓ'(0) = ℓ'(1) = 0), so the foot lands without an impact velocity in
// the plan; the bump peaks at mid-phase. With a move delay d the horizontal blend runs over
// [d, 1 − d] only: the foot first rises, moves, and finally descends vertically.
#pragma once

#include "lipmwalk/params.h"
#include "lipmwalk/types.h"

namespace lipmwalk::engine {

/// Raised-cosine blend, clamped to [0, 1] outside.
double Blend(double u);
/// Raised-cosine bump: 0 at u = 0 and 1, 1 at u = 1/2; 0 outside [0, 1].
double LiftProfile(double u);
/// Blend of the horizontal motion with the move delay d: b((u − d) / (1 − 2d)).
double MoveProfile(double u, double move_delay);

/// The share [begin, end] of a swing phase over which the swing foot turns (0 <= begin < end <=
/// 1), and the share of it each of the turn's two speed ramps takes (TurnBlend; 0.5: the raised
/// cosine).
struct TurnWindow {
  double begin = 0.0;
  double end = 1.0;
  double ramp = 0.5;
};

/// The smallest ramp share TurnBlend accepts (shorter ramps are clamped to it) [-].
inline constexpr double kMinTurnRamp = 0.05;

/// Beyond the paper (issue 12, turning; doc/balance.md "The trapezoidal turn (turn13)"): the
/// foot's rotation over its turn window, s ∈ [0, 1] the window's progress, clamped outside. Its
/// speed rises from 0 to a constant V along a quarter sine over the first `ramp` share of the
/// window, stays at V, and falls back to 0 over the last `ramp` share (a trapezoid with sine
/// ramps):
///   P(s) = V (2r/π) (1 − cos(π s / 2r))   for s <= r,
///   P(s) = V (2r/π + s − r)               for r <= s <= 1 − r,
///   P(s) = 1 − P(1 − s)                    for s >= 1 − r,
/// V = TurnPeakToMean(r). P(0) = 0, P(1) = 1, P'(0) = P'(1) = 0, P and P' continuous (P'' too at
/// s = r and 1 − r), point-symmetric about (1/2, 1/2) (its mean over the window is 1/2). At r =
/// 0.5 it is the raised cosine Blend(s) (returned as such). r in [kMinTurnRamp, 0.5].
double TurnBlend(double s, double ramp);

/// The peak-to-mean speed ratio of TurnBlend: 1 / (1 − 2r (1 − 2/π)) (π/2 at r = 0.5, the raised
/// cosine; 1.17 at r = 0.2) [-]. The one formula the turn window and the turn limit size the
/// HipYawPitch's peak speed with. r clamped to [kMinTurnRamp, 0.5].
double TurnPeakToMean(double ramp);

/// The inverse of TurnPeakToMean: the ramp share whose peak-to-mean ratio is k, clamped to
/// [kMinTurnRamp, 0.5] (0.5 for k >= π/2, kMinTurnRamp near k = 1) [-].
double TurnRampForPeakToMean(double peak_to_mean);

/// Blend of the foot's rotation: TurnBlend((u − begin) / (end − begin), ramp), 0 before the
/// window, 1 after it.
double TurnProfile(double u, const TurnWindow& window);

/// The widest window a swing may turn over: from swing.turn_delay (at most 0.9) to
/// 1 − swing.move_delay (where the horizontal motion ends), at least 0.05 wide, with the shortest
/// ramps, swing.turn_ramp_share: the fastest turn a phase may make.
TurnWindow WidestTurnWindow(const SwingParams& params);

/// The turn window of a swing phase: a raised cosine from swing.turn_delay to swing.turn_end,
/// stretched where the HipYawPitch would be too fast: the profile's peak speed
/// TurnPeakToMean(ramp) Δq / (w T) over the window w T must stay within swing.turn_speed_share of
/// the motor's no-load speed, with Δq = Δψ / yaw_per_hip_angle the HipYawPitch travel for the
/// feet's relative rotation Δψ. The window never reaches beyond 1 − swing.move_delay (where the
/// horizontal motion ends); where the raised cosine does not fit even there, the ramps shorten
/// (TurnBlend, a lower peak for the same mean) to the longest that fits, no shorter than
/// swing.turn_ramp_share (0.5: never, the old raised cosine). So every turn the raised cosine
/// could make keeps its profile and only the faster ones get the trapezoid (the trapezoid in
/// every window turned slower, *likely* the support foot slipping: doc/balance.md "The
/// trapezoidal turn (turn13)").
/// @param rotation          |Δψ|, the swing foot's rotation relative to the support foot [rad]
/// @param duration          the phase's duration T [s], > 0
/// @param hip_speed         the HipYawPitch motor's no-load speed [rad/s]
/// @param yaw_per_hip_angle relative yaw of the feet per radian of HipYawPitch (2 cos b, b the
///                          hip axes' tilt from the vertical: sqrt 2 on the Nao) [-]
TurnWindow CalcTurnWindow(const SwingParams& params, double rotation, double duration,
                          double hip_speed, double yaw_per_hip_angle);

/// The mean of TurnProfile over the phase: 1 − (begin + end) / 2 (any ramp: TurnBlend is
/// point-symmetric) [-].
double MeanTurnProgress(const TurnWindow& window);

/// A sole pose relative to the ground frame of a phase.
struct SolePose {
  double x = 0.0, y = 0.0, z = 0.0;           ///< [m]
  double roll = 0.0, pitch = 0.0, yaw = 0.0;  ///< [rad], applied as Rz(yaw) Ry(pitch) Rx(roll)
};

/// The swing sole at progress u.
/// @param start   ground pose where the foot lifted off, in the phase frame
/// @param target  ground pose where it will land, in the phase frame
/// @param height  lift at mid-phase [m]
/// @param outward lateral shift at mid-lift, positive away from the support foot [m]
/// @param outward_sign +1 for the left swing foot (outward = +y), −1 for the right
/// @param pitch   sole pitch at mid-lift [rad]
/// @param move_delay share of the phase before the horizontal motion starts (and after it ends)
/// @param turn    the window of the rotation
SolePose CalcSwingPose(double u, const Pose2& start, const Pose2& target, double height,
                       double outward, double outward_sign, double pitch, double move_delay,
                       const TurnWindow& turn);

/// A change of the swing foot's path during the swing (beyond the paper: the capture steps of
/// push_reaction.h and capture_step.h). Added to the path in the phase's end frame from u0 on: a
/// cubic Hermite offset h(σ), σ = (u − u0) / (u1 − u0) (at most 1), from p0 with slope m0 (per
/// unit of u) at u0 to zero offset and zero slope at u = u1 (1 but for capture_step.h's faster
/// swing), plus an extra lift `lift` LiftProfile(σ). So the foot lands
/// where the (new) path lands, with zero velocity, and, with p0 and m0 from StartSwingCorrection,
/// position and velocity are continuous at the change.
struct SwingCorrection {
  bool active = false;
  double u0 = 0.0;                 ///< progress where it begins [-], < 1
  double u1 = 1.0;                 ///< progress where it ends [-], u0 < u1 <= 1
  double p0[3] = {0.0, 0.0, 0.0};  ///< offset at u0 (x, y, z) [m]
  double m0[3] = {0.0, 0.0, 0.0};  ///< d offset / du at u0 [m]
  double lift = 0.0;               ///< extra lift at σ = 1/2 [m]
};

/// The offset (x, y, z) of a correction at progress u [m]; zeros when inactive or u < u0.
void EvalSwingCorrection(const SwingCorrection& c, double u, double offset[3]);
/// d offset / du of a correction at progress u (x, y, z) [m]; zeros when inactive.
void EvalSwingCorrectionSlope(const SwingCorrection& c, double u, double slope[3]);

/// The correction that joins a new swing path to the old one at progress u0 < 1 without a jump in
/// position or velocity, when the path changes (its landing point) and the phase's progress rate
/// du/dt changes from rate_old to rate_new (a re-timed support change):
///   p0 = P_old(u0) − B_new(u0),  m0 = P_old'(u0) rate_old / rate_new − B_new'(u0),
/// P_old the old path including its correction, B_new the new path without one (positions and
/// slopes per unit of u, x y z) [m]. `lift` is the added lift. Returns an inactive correction when
/// u0 >= 1 or a rate is not positive.
SwingCorrection StartSwingCorrection(double u0, const double p_old[3], const double dp_old[3],
                                     const double b_new[3], const double db_new[3], double rate_old,
                                     double rate_new, double lift);

}  // namespace lipmwalk::engine
