// The odometry's rotation from the gyroscope (ObserverParams::gyro_odometry).
//
// Why: a loaded sole turns on the floor (the elliptic contact cone of a real foot), and the joint
// angles do not see it: the feet's relative yaw from the joints stays what was commanded. Only the
// IMU sees the robot turn. The gyro's rate of the torso T is turned into the rate of the torso's
// heading (the yaw of R_WT = Rz(yaw) Ry(pitch) Rx(roll), the direction of the torso's x axis
// projected onto the floor) with the estimated torso tilt and integrated over each step (a support
// change to the next); the engine fuses the step's rotation with the kinematic one
// (core/odometry/odometry_model.h, walking_engine.cc ExecutedStep).
//
// The heading rate is ψ̇ = (sin φ ω_y + cos φ ω_z) / cos θ (the ZYX Euler kinematics), exact for a
// tilt that changes. Neither the torso's own z rate ω_z (a tilted torso sees only cos φ cos θ of a
// turn) nor the vertical component of the angular velocity e_zᵀ R_WT ω_T is the heading's rate:
// the latter differs from ψ̇ by −sin θ φ̇, whose integral does not vanish when roll and pitch
// oscillate out of phase while turning (a coning motion): walking, the torso rolls and pitches
// every step, and on the simulated Nao turning 3 rad on a target walk the vertical component
// integrated 0.11 rad (3.6 %) less than the true turn (doc/odometry.md).
//
// The gyro's bias about the heading is estimated (a) while the robot stands still: a running mean
// over at most `stand_time_constant`, once the walk has settled (`settle_time` after the stop;
// before the first walk from the first frame: there is no walk's tail to wait for, and the
// courses' 1 s stand gives 83 frames instead of 42, the estimate's error 0.00055 instead of
// 0.00077 rad/s, 1.9 instead of 2.6 deg over a minute of walking, 1σ)
// and only from frames within `max_still_rate` of the estimate (a robot being turned is not a
// bias), and (b) while it walks in place (every commanded step zero): at each support change the
// phase's mean rate enters a running mean over `walk_time_constant` (the torso does not turn
// walking in place; what the soles creep enters the estimate, which is why the window is long),
// from the kMinInPlaceSteps-th step in place on (the torso still turns a step after a turning
// step: the servos lag) and only a mean within `max_still_rate` of the estimate.
// While standing the rotation is integrated too (the walk's last turn arrives after the stop
// phase, the servos lag 40-60 ms): the caller adds it to the odometry at once (UpdateGyroYaw's
// return value). A step during which an IMU frame was invalid gives no measurement.
//
// Convention (as the Nao's "Angles"): R_WT = Rz(yaw) Ry(pitch) Rx(roll).
#pragma once

#include <array>

namespace lipmwalk::observer {

/// The rate of the torso's heading ψ (the yaw of R_WT = Rz(ψ) Ry(θ) Rx(φ)) from the gyro:
/// ψ̇ = (sin φ ω_y + cos φ ω_z) / cos θ (independent of ψ; |θ| is taken at most 1.2 rad).
/// @param gyroscope angular velocity of T in T [rad/s]
/// @param roll, pitch torso tilt φ, θ [rad]
/// @retval [rad/s]
double CalcHeadingRate(const std::array<double, 3>& gyroscope, double roll, double pitch);

/// The vertical (world z) component of the torso's angular velocity, ω_W·e_z = e_zᵀ R_WT ω_T
/// = −sin θ ω_x + sin φ cos θ ω_y + cos φ cos θ ω_z = ψ̇ − sin θ φ̇ (what the engine integrated
/// before issue 13; kept for the comparison in the tests and doc/odometry.md).
/// @retval [rad/s]
double CalcVerticalYawRate(const std::array<double, 3>& gyroscope, double roll, double pitch);

/// The bias estimate's constants (documented in doc/odometry.md).
struct GyroBiasParams {
  double stand_time_constant = 5.0;  ///< standing: mean over at most this long [s]
  double walk_time_constant = 20.0;  ///< walking in place: running mean over this long [s]
  double settle_time = 0.5;          ///< after a walk stops, the bias waits this long [s]
  /// A standing frame further than this from the estimate is motion, not bias [rad/s]
  double max_still_rate = 0.05;
};

/// How the robot moves this cycle, for the bias estimate.
enum class GyroMotion : int {
  kStanding = 0,        ///< both feet down at rest
  kWalkingInPlace = 1,  ///< walking, this phase's commanded step and rotation zero
  kWalking = 2,         ///< any other phase (start, stop, a step)
};

struct GyroYawState {
  double bias = 0.0;  ///< estimated bias of the heading rate [rad/s]
  /// Variance of the bias estimate [rad²/s²]: the rate's variance over the frames in the mean
  /// (the prior, kInitialBiasStd², before any)
  double bias_var = 0.0;
  int bias_samples = 0;       ///< standing frames in the bias mean so far
  double rate_var = 0.0;      ///< running variance of the standing rate about the mean [rad²/s²]
  double step_yaw = 0.0;      ///< bias-corrected heading change since the last step [rad]
  double step_raw = 0.0;      ///< the same without the bias correction [rad]
  double step_time = 0.0;     ///< time since the last step [s]
  bool step_valid = false;    ///< every frame since the last step was valid
  bool step_in_place = true;  ///< every frame since the last step walked in place
  double still_time = 0.0;    ///< time standing since the walk stopped [s]
  bool walked = false;        ///< a walk began since construction (settle_time applies)
  int in_place_steps = 0;     ///< consecutive steps walked in place, the last one included
  /// Time walked on the bias estimate's current error (shrunk as the estimate learns) [s]
  double bias_walk_time = 0.0;
  bool initialized = false;  ///< bias_var holds the prior
  /// The tilt of the last valid frame (the rate over a cycle is taken at the cycle's mid tilt)
  double last_roll = 0.0, last_pitch = 0.0;
  bool has_last_tilt = false;
};

/// Walking in place, the bias is learnt from this many consecutive steps in place on [-].
inline constexpr int kMinInPlaceSteps = 3;

/// The bias estimate's standard deviation before any measurement [rad/s]: the simulator's and
/// *estimated* a MEMS gyro's turn-on bias, 0.005 rad/s (0.3 deg/s; range 0.002-0.01).
inline constexpr double kInitialBiasStd = 0.005;

/// One cycle. `valid`: the IMU frame (gyro and the tilt) is usable. Walking, the bias-corrected
/// heading rate is integrated into the step; standing, the frame enters the bias mean once the
/// robot has stood `settle_time` and the rate is within `max_still_rate` of the estimate, else
/// its bias-corrected rotation is returned for the caller to add to the odometry at once.
/// @param dt cycle time [s]
/// @retval the rotation to add to the odometry now (standing only, else 0) [rad]
double UpdateGyroYaw(const std::array<double, 3>& gyroscope, double roll, double pitch, double dt,
                     bool valid, GyroMotion motion, const GyroBiasParams& params,
                     GyroYawState* state);

/// Starts a step: the rotation integrates from 0, valid until an invalid frame.
void StartGyroStep(GyroYawState* state);

/// The gyro's rotation over the step that just ended, and its variance from the bias estimate's
/// variance and the rate's white noise, var = bias_var ((t + T)² − t²) + rate_var dt T for a step
/// of duration T after t walked on the same bias estimate: the bias error is the same in every
/// step, so the heading's variance from it grows with the square of the time walked (bias_var
/// t²), and each step adds the increment [rad], [rad²]. A frame learnt standing replaces 1/n of
/// the estimate (n frames in its mean), a step walked in place w of it: t shrinks by that share
/// (a short stand between two walks leaves the bias error, and t, almost as it was). `valid` is
/// false if an IMU frame of the step was invalid (or none was begun).
struct GyroStep {
  double yaw = 0.0;
  double var = 0.0;
  /// The variance of the step's own error, bias_var T² + rate_var dt T (what the fusion with the
  /// kinematic step weighs, core/odometry/odometry_model.h) [rad²]
  double step_var = 0.0;
  double duration = 0.0;
  bool valid = false;
};

/// Ends the step: returns its rotation, learns the bias from it when the whole step walked in
/// place (walk_time_constant), and starts the next step.
/// @param dt cycle time [s]
GyroStep TakeGyroStep(double dt, const GyroBiasParams& params, GyroYawState* state);

/// The step's rotation: the gyro's when every frame of the step was valid and it is within
/// `max_deviation` of the expected (commanded) rotation, else the expected one. Starts the next
/// step (no bias learning: TakeGyroStep).
/// @param commanded the expected rotation [rad]; max_deviation [rad]
/// @param used_gyro set to whether the gyro's rotation was taken (may be null)
/// @retval [rad]
double TakeStepYaw(double commanded, double max_deviation, GyroYawState* state,
                   bool* used_gyro = nullptr);

}  // namespace lipmwalk::observer
