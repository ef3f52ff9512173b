// Sense: the first stage of a cycle (doc/engine.md "One cycle", step 1).
//
// Checks the sensor frame at the engine's boundary, replacing what is invalid by the model, and
// measures the centre of mass relative to each sole from the measured joint angles and the torso
// orientation (paper section 3.1): forward kinematics gives the CoM and the soles in the torso
// frame T; the torso's roll and pitch turn T into a gravity-aligned frame; the sole is assumed flat
// on the ground.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "core/body/body_model.h"
#include "core/body/kinematics.h"
#include "lipmwalk/joints.h"
#include "lipmwalk/motion_output.h"
#include "lipmwalk/sensor_frame.h"
#include "lipmwalk/types.h"

namespace lipmwalk::engine {

/// Where a sensor value is replaced when it is invalid.
struct SensorFallback {
  JointArray q{};        ///< e.g. the last joint targets [rad]
  double roll = 0.0;     ///< the commanded torso roll [rad]
  double pitch = 0.0;    ///< the commanded torso pitch [rad]
  double last_time = 0;  ///< time of the last accepted frame [s]
};

/// The checked sensor frame.
struct CheckedSensors {
  JointArray q{};                     ///< joint angles, RHipYawPitch = LHipYawPitch [rad]
  std::array<double, 3> gyroscope{};  ///< [rad/s] (zeros when invalid)
  std::array<double, 3> accelerometer{};
  std::array<double, 2> torso_angles{};  ///< roll, pitch [rad] (fallback when invalid)
  bool imu_valid = true;
  /// The FSRs, LoLA order (LFoot FL, FR, RL, RR, then RFoot) [kg]; all 0 when any is invalid
  /// (kFaultFsr).
  std::array<double, 8> fsr{};
  std::uint32_t faults = kFaultNone;  ///< SensorFault bits
};

/// Checks every value: finite and within plausible bounds (joints within their limits ± 0.2 rad,
/// |angles| < 1.5 rad, |gyro| < 30 rad/s, |acceleration| < 100 m/s^2, FSR in [-1, 30] kg, time
/// increasing). An invalid joint takes the fallback value; an invalid IMU reading makes the whole
/// IMU invalid (angles = fallback). Never throws, never allocates.
CheckedSensors CheckSensorFrame(const body::BodyModel& model, const SensorFrame& frame,
                                const SensorFallback& fallback);

/// The last frame's values that the frozen-frame check compares, and how often in a row they
/// came again.
struct FrameRepeatState {
  LolaJointArray joint_position{};
  std::array<double, 3> gyroscope{};
  std::array<double, 3> accelerometer{};
  std::array<double, 2> torso_angles{};
  int repeats = 0;         ///< consecutive frames bit-identical to their predecessor
  bool has_frame = false;  ///< a frame was seen
};

/// Counts the repeats of a frame: every joint angle, gyro, accelerometer and torso angle value
/// bit-identical to the previous frame's (the time and the FSRs are not compared: a frozen source
/// may still stamp its frames, and a foot in the air reads a constant 0) increments the count,
/// anything else resets it to 0. Returns the count (kFaultFrozenFrame, motion_output.h, says
/// when it is a fault). Per cycle, no allocation.
int CountFrameRepeats(const SensorFrame& frame, FrameRepeatState* state);

/// Drops the whole measurement of a checked frame that is stale (a frozen frame): the joints,
/// the IMU and the torso angles take the fallback, as if every one of them were invalid, and
/// kFaultFrozenFrame is set. The time and the FSRs stay as checked.
void DiscardStaleMeasurement(const SensorFallback& fallback, CheckedSensors* sensors);

/// The measured CoM relative to each sole.
struct MeasuredCom {
  /// CoM from the sole origin, in the gravity-aligned frame with the sole's heading (x along the
  /// sole, z up), [left, right] [m]. This is the paper's x_m seen from each foot (section 3.1).
  std::array<Eigen::Vector3d, 2> p_SC;
  Eigen::Vector3d p_TC;  ///< CoM in the torso frame [m]
  /// Each sole's z axis in the frame of p_SC (gravity-aligned, the sole's heading), [left, right]:
  /// (0, 0, 1) for a sole that the joints and the torso's tilt say is level (the sole tilt of
  /// core/observer/slow_loop.h) [-].
  std::array<Eigen::Vector3d, 2> z_S;
  /// The right sole in the left sole's ground frame (the left sole's heading, gravity-aligned,
  /// projected on the ground): the measured step between the feet [m], [rad].
  Pose2 X_LR;
};

/// The CoM relative to both soles from the measured joint angles and the torso roll/pitch
/// (R_GT = Ry(pitch) Rx(roll), yaw free). Per cycle, no allocation. `sole_axes` false leaves z_S
/// at (0, 0, 1) and skips their rotation (the engine asks for them only with the sole tilt on,
/// tilt14: its cost when off).
MeasuredCom MeasureCom(const body::BodyModel& model, const JointArray& q, double roll, double pitch,
                       bool sole_axes = true);

}  // namespace lipmwalk::engine
