// The Nao's sensors in simulation: joint encoders, IMU, torso angles and foot FSRs, with
// configurable, seeded noise and bias.
//
// What is measured, from the MuJoCo state of one instant:
//   - joint angles: the hinge positions (12-bit quantisation 2 pi / 4096 as an option). The hands
//     have no body: a hand's measured position is its applied target.
//   - accelerometer, gyro: MuJoCo <accelerometer>/<gyro> sensors on sites at the published
//     positions (NaoData().p_TAccelerometer, p_TGyrometer), axes of the torso frame T; specific
//     force, (0, 0, +9.81) upright at rest (sensor_frame.h).
//   - torso angles: roll and pitch of T relative to gravity (what LoLA's "Angles" report).
//   - FSRs: MuJoCo's touch sensors miss box-corner contacts, so each foot's four values are derived
//     from the foot's contact forces against the floor: the total force along the sole normal and
//     its centre of pressure, distributed to the four published FSR positions with bilinear weights
//     (DistributeFootForce), in kg (N / 9.81) as LoLA reports, each limited to the FSR range
//     (NaoData().fsr_max_force).
// Gyro filter: the simulator reports the gyro's mean over the cycle's physics steps (Simulator;
// the first frame after a reset: the instant's rate), a model of a MEMS gyro's low-pass ahead of
// its decimation (*estimated*: the Nao V6 IMU's filter is not published; a box over the 12 ms
// cycle is the simplest anti-aliasing filter). Point samples at the 83 Hz cycle alias the gait's
// torso rotation: their sum is 93.8 % of the true yaw turning on the spot at 1 rad/s, and drifts
// -0.0065 rad/s against a true -0.0026 rad/s walking straight (doc/engine.md).
// Timing: angles, gyro (before its filter) and torso orientation are exact at the measurement
// instant; the
// accelerometer and the contact forces come from the physics step just before it (they need the
// step's accelerations), i.e. they are one physics step (2 ms) older.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <random>

#include "core/body/nao_data.h"
#include "lipmwalk/sensor_frame.h"
#include "sim/mujoco_model.h"

namespace lipmwalk::sim {

/// LoLA reports FSR loads in kg: N / this [m/s^2].
inline constexpr double kFsrNewtonsPerKg = 9.81;

/// Noise (one sigma, white, per reading) and bias (one sigma, drawn once per run and held) of the
/// simulated sensors. All zero and no quantisation: NoNoise().
struct SensorNoise {
  bool quantize_joints = false;  ///< round joint angles to the 12-bit encoder step 2 pi / 4096
  double joint_std = 0.0;        ///< [rad]
  double gyro_std = 0.0;         ///< [rad/s]
  double gyro_bias_std = 0.0;    ///< [rad/s]
  double accel_std = 0.0;        ///< [m/s^2]
  double accel_bias_std = 0.0;   ///< [m/s^2]
  double angle_std = 0.0;        ///< torso roll and pitch [rad]
  double angle_bias_std = 0.0;   ///< [rad]
  double fsr_std = 0.0;          ///< per FSR [kg]
};

/// Every sensor exact.
SensorNoise NoNoise();

/// `noise: default` of a scenario:
///   - joints: 12-bit quantisation (1.53 mrad steps), no further noise;
///   - gyro: 0.005 rad/s noise, 0.005 rad/s bias (0.3 deg/s);
///   - accelerometer: 0.05 m/s^2 noise, 0.1 m/s^2 bias (1 % of g);
///   - torso angles: 0.002 rad noise, 0.005 rad bias (0.3 deg: an IMU mounted slightly off);
///   - FSRs: 0.02 kg noise per sensor (half the datasheet's 40 g sensitivity).
/// These are plausible magnitudes for the Nao V6's MEMS IMU and FSRs, not measured ones.
SensorNoise DefaultNoise();

/// Roll (about x) and pitch (about y) of T relative to gravity, from the rotation R_WT: the
/// Z-Y-X Euler angles without the yaw, 0 upright, pitch > 0 leaning forward [rad].
std::array<double, 2> TorsoAngles(const Eigen::Matrix3d& R_WT);

/// Splits a foot's normal force among its four FSRs (LoLA order FL, FR, RL, RR): bilinear weights
/// over the rectangle whose edges are the mean x of the front pair / rear pair and the mean y of
/// the left pair / right pair, with the centre of pressure clipped into that rectangle. The four
/// forces sum to force_n and, for a CoP inside the rectangle, reproduce the CoP.
/// @param force_n normal force on the sole, >= 0 [N]
/// @param p_ACop centre of pressure in the ankle frame A, (x, y) [m]
/// @param p_AFsr the four FSR positions of this foot, in A [m] (NaoData().p_AFsr)
std::array<double, 4> DistributeFootForce(double force_n, const Eigen::Vector2d& p_ACop,
                                          const std::array<body::Vec3, 4>& p_AFsr);

/// Force and centre of pressure of one foot's floor contacts.
struct FootContact {
  double force_n = 0.0;                              ///< along the sole normal (foot z) [N]
  Eigen::Vector2d p_ACop = Eigen::Vector2d::Zero();  ///< in the ankle frame [m]; 0 without force
};

/// Sums the contacts between the floor and the given foot body (mj_contactForce), after mj_step2.
FootContact CalcFootContact(const mjModel* m, const mjData* d, const ModelIndex& ix, int side);

/// True (noise-free) sensor values of the current MuJoCo state, in SensorFrame form (time 0).
/// @param hand_targets applied LHand, RHand targets (reported as their measured positions)
/// @param accelerometer the accelerometer sensor's value after the last mj_step2 [m/s^2]
/// @param feet CalcFootContact of [left, right] after the last mj_step2
SensorFrame ReadTrueSensors(const body::RobotData& data, const mjData* d, const ModelIndex& ix,
                            const std::array<double, 2>& hand_targets,
                            const std::array<double, 3>& accelerometer,
                            const std::array<FootContact, 2>& feet);

/// The encoders of a miscalibrated robot (RobotVariation::joint_offset_rad): each joint reads
/// q_true + offset (the hands, which have no encoder, are left alone). LHipYawPitch is the one
/// motor of both HipYawPitch joints: its encoder is the left one.
void AddEncoderOffsets(const LolaJointArray& offset_rad, SensorFrame* frame);

/// The rotation of an IMU mounted tilted by (roll, pitch) in the torso: R_TI = R_y(pitch)
/// R_x(roll), the convention of TorsoAngles, so that an upright torso reads exactly (roll, pitch).
Eigen::Matrix3d ImuMountRotation(const std::array<double, 2>& roll_pitch_rad);

/// An IMU mounted tilted (RobotVariation::imu_angle_bias_rad): the accelerometer and the gyro
/// measure in the tilted frame I (a_I = R_TI^T a_T, w_I = R_TI^T w_T), and the torso angles are
/// those of I relative to gravity. `frame` holds the true torso-frame values on entry.
void TiltImu(const std::array<double, 2>& roll_pitch_rad, SensorFrame* frame);

/// Adds seeded noise and bias to true sensor values. The biases are drawn in the constructor; each
/// Corrupt() draws the per-reading noise in a fixed order, so a seed fixes the whole sequence.
class SensorNoiseModel {
 public:
  SensorNoiseModel(const SensorNoise& noise, std::uint64_t seed);
  SensorFrame Corrupt(const SensorFrame& truth);

 private:
  double Gauss(double sigma);

  SensorNoise noise_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::array<double, 3> gyro_bias_{};
  std::array<double, 3> accel_bias_{};
  std::array<double, 2> angle_bias_{};
};

}  // namespace lipmwalk::sim
