// The odometry's rotation from the gyroscope (ObserverParams::gyro_odometry).
//
// Why: a loaded sole turns on the floor (the elliptic contact cone of a real foot), and the joint
// angles do not see it: the feet's relative yaw from the joints stays what was commanded. Only the
// IMU sees the robot turn. The gyro's rate of the torso T is rotated into the gravity-aligned
// world W by the estimated torso tilt and its vertical component integrated over each step (a
// support change to the next); the step's rotation in the odometry is the commanded one plus the
// difference between that angle and the torso's commanded turn over the phase (the engine,
// walking_engine.cc ExecutedStep). Integrating the rate about the torso's own z axis instead misses
// the share of a turn that a tilted torso sees on its x and y axes.
//
// The gyro's bias about the vertical is estimated while the robot stands (a running mean over at
// most `bias_time_constant`); a step during which an IMU frame was invalid gives no measurement
// (the caller keeps the commanded rotation).
//
// Convention (as the Nao's "Angles"): R_WT = Rz(yaw) Ry(pitch) Rx(roll).
#pragma once

#include <array>

namespace lipmwalk::observer {

/// The vertical (world z) component of the torso's angular velocity, ω_W·e_z = e_zᵀ R_WT ω_T
/// = −sin(pitch) ω_x + sin(roll) cos(pitch) ω_y + cos(roll) cos(pitch) ω_z (independent of yaw).
/// @param gyroscope angular velocity of T in T [rad/s]
/// @param roll, pitch torso tilt [rad]
/// @retval [rad/s]
double CalcVerticalYawRate(const std::array<double, 3>& gyroscope, double roll, double pitch);

struct GyroYawState {
  double bias = 0.0;        ///< estimated bias of the vertical rate [rad/s]
  int bias_samples = 0;     ///< frames in the bias mean so far
  double step_yaw = 0.0;    ///< bias-corrected vertical rotation since the last step [rad]
  bool step_valid = false;  ///< every frame since the last step was valid
};

/// One cycle. `valid`: the IMU frame (gyro and the tilt) is usable; `standing`: the robot stands
/// still, the frame enters the bias mean (with weight 1/min(n, bias_time_constant/dt)) and adds no
/// rotation.
/// @param dt cycle time [s]; bias_time_constant [s] (> 0)
void UpdateGyroYaw(const std::array<double, 3>& gyroscope, double roll, double pitch, double dt,
                   bool valid, bool standing, double bias_time_constant, GyroYawState* state);

/// Starts a step: the rotation integrates from 0, valid until an invalid frame.
void StartGyroStep(GyroYawState* state);

/// The step's rotation: the gyro's when every frame of the step was valid and it is within
/// `max_deviation` of the expected (commanded) rotation, else the expected one. Starts the next
/// step.
/// @param commanded the expected rotation [rad]; max_deviation [rad]
/// @param used_gyro set to whether the gyro's rotation was taken (may be null)
/// @retval [rad]
double TakeStepYaw(double commanded, double max_deviation, GyroYawState* state,
                   bool* used_gyro = nullptr);

}  // namespace lipmwalk::observer
