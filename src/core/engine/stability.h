// The engine's balance signal (MotionOutput::stability): what a team's behaviour needs to start a
// fall protection or a get-up motion, or to stop asking for speed. The engine itself does not act
// on it; it keeps walking on its model.
//
// From this cycle's measurement: the torso's tilt away from the posture the gait holds (the
// measured roll, and the measured pitch less stance.torso_pitch; from the IMU's angles or the
// engine's orientation filter, whichever observer.orientation_source selects) and the measured
// CoM's distance from the expected one (WalkDebug::com_measured - com_expected, in Q).
//   kFallen:   tilt > kFallenTiltRad (46 deg): no step recovers it; the robot is falling or down.
//   kUnstable: tilt > kUnstableTiltRad (17 deg) or the CoM error > kUnstableComErrorM (30 mm):
//              far outside a walk (the simulated Nao walking at the planner's 0.30 m/s limit,
//              closed loop, tilts by at most 0.081 rad and its CoM error reaches 12.8 mm,
//              engine_stability_test), as after a push that it may or may not hold. After a
//              lateral 7 N s push on the spot the signal turns unstable 92 ms after the push and
//              fallen 84 ms before the torso is 70 deg over (the same test).
//   kStable:   otherwise.
// Without a valid IMU frame the tilt is unknown: the CoM error alone decides (kStable or
// kUnstable), and without a valid joint measurement the CoM error too (kStable).
#pragma once

#include <Eigen/Core>

#include "lipmwalk/motion_output.h"

namespace lipmwalk::engine {

inline constexpr double kUnstableTiltRad = 0.3;
inline constexpr double kFallenTiltRad = 0.8;
inline constexpr double kUnstableComErrorM = 0.03;

struct StabilityInput {
  bool imu_valid = true;
  double roll = 0.0;         ///< measured torso roll [rad]
  double pitch = 0.0;        ///< measured torso pitch [rad]
  double pitch_held = 0.0;   ///< the pitch the gait holds (stance.torso_pitch) [rad]
  bool joints_valid = true;  ///< the CoM error is a measurement
  Eigen::Vector2d com_error = Eigen::Vector2d::Zero();  ///< measured - expected CoM [m]
};

/// The classification of the file comment.
/// The torso's tilt away from the posture the gait holds, hypot(roll, pitch - pitch_held) [rad];
/// NaN (unknown) without a valid, finite IMU angle.
double TorsoTilt(const StabilityInput& in) noexcept;

Stability ClassifyStability(const StabilityInput& in) noexcept;

}  // namespace lipmwalk::engine
