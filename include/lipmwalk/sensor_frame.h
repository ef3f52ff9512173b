// One cycle's sensor readings, as the Nao reports them (LoLA on the V6, the DCM on the V5).
#pragma once

#include <array>
#include <limits>

#include "lipmwalk/joints.h"

namespace lipmwalk {

/// Sensor readings of one control cycle. Values that a robot does not provide may be NaN: the
/// engine checks every field at its boundary and falls back to its model for what is invalid,
/// reporting the fault in MotionOutput::debug (a NaN never reaches a joint target).
struct SensorFrame {
  double time = 0.0;                ///< monotonic time of the measurement [s]
  LolaJointArray joint_position{};  ///< measured joint angles, LoLA order [rad]
  /// Specific force at the accelerometer in the torso frame T [m/s^2]: (0, 0, +9.81) when the
  /// robot stands upright at rest. (LoLA's raw sign convention is converted by the adapter.)
  std::array<double, 3> accelerometer{0.0, 0.0, 9.81};
  std::array<double, 3> gyroscope{};  ///< angular velocity of the torso, in T [rad/s]
  /// The Nao's own torso orientation estimate (LoLA "Angles"): roll about x, pitch about y of T
  /// relative to gravity [rad], 0 upright.
  std::array<double, 2> torso_angles{};
  /// Force sensitive resistors, LoLA order (LFoot FL, FR, RL, RR, then RFoot) [kg].
  std::array<double, 8> fsr{};
  /// Motor winding temperatures, LoLA order (LoLA "Temperature") [deg C]; NaN where the robot does
  /// not report them. Only the slow loop's heat relief reads them (observer.heat_relief_*,
  /// core/observer/slow_loop.h): the Nao's motor board derates a hot joint's current from 76 C.
  LolaJointArray joint_temperature = UnknownJointArray();

  static constexpr LolaJointArray UnknownJointArray() {
    LolaJointArray a{};
    for (double& x : a) x = std::numeric_limits<double>::quiet_NaN();
    return a;
  }
};

}  // namespace lipmwalk
