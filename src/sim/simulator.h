// The simulated Nao: MuJoCo physics at 2 ms, servos, sensors and latency, exchanged with a
// controller once per engine cycle (12 ms on the V6, 10 ms selectable).
//
// The cycle. At cycle k (time t_k = k * cycle_s) the controller reads frame() and computes a
// command u_k, then calls Step(u_k). Step enters u_k into the actuator delay line and runs the
// physics over [t_k, t_k+1) with the command u_(k - N_a), one servo torque per physics step; at
// t_k+1 it measures (sensors.h) and enters the measurement into the sensor delay line, whose output
// m_(k+1 - N_s) is the next frame(). A command thus shows in the frames N_a + N_s + 1 cycles after
// it was computed: the cycle in which the servo acts, plus the two delays. Frames carry the time
// at which the controller receives them (the robot's adapter stamps LoLA frames on arrival), so
// the latency is only observable, as on the robot.
//
// Default latency (DefaultLatency): N_a + N_s + 1 = round(40 ms / cycle_s) cycles, the paper's
// "40 ms or 4 cycles" (section 3.3) at its 10 ms. The split is an assumption, not a measurement:
// N_s = 1 (a frame is one cycle old when the engine gets it: the boards sample during the cycle
// before LoLA delivers) and N_a = the rest (a command leaves at the end of the cycle and the
// boards apply it from the next one on). 12 ms -> N_a = 1, N_s = 1 (36 ms, the nearest whole number
// of cycles to 40 ms); 10 ms -> N_a = 2, N_s = 1 (40 ms).
//
// An imperfect robot (SimOptions::variation, robot_variation.h): the MJCF is built from the varied
// body data and floor friction; extra_latency_s delays the command by that many whole physics
// steps more (a per-physics-step delay line after the actuator line); Measure adds the encoder
// offsets and sees the IMU through its tilted mount before the noise.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "core/body/nao_data.h"
#include "lipmwalk/joints.h"
#include "lipmwalk/sensor_frame.h"
#include "sim/delay_line.h"
#include "sim/mjcf.h"
#include "sim/mujoco_model.h"
#include "sim/robot_variation.h"
#include "sim/sensors.h"
#include "sim/servo.h"
#include "sim/thermal.h"

namespace lipmwalk::sim {

/// Latency in engine cycles.
struct LatencyOptions {
  int actuator_frames = 1;  ///< N_a: a command acts this many cycles after it was computed
  int sensor_frames = 1;    ///< N_s: the frame a controller gets was measured this long ago
};

/// The default split for a cycle time (see the file comment).
LatencyOptions DefaultLatency(double cycle_s);

/// A push on the torso: force impulse / duration at the torso CoM, in world axes, during
/// [t, t + duration).
struct Push {
  double t = 0.0;                   ///< [s]; with a gait trigger: not before this time
  std::array<double, 3> impulse{};  ///< [N s]
  double duration = 0.1;            ///< [s], > 0
  /// Gait trigger (the runner): 0 = none, the push starts at t; 1 / 2 = it starts at the first
  /// cycle at or after t in which the engine's reported phase (MotionOutput::support_leg, phase)
  /// of the left / right support leg passes trigger_phase. Pushes at the same gait phase make
  /// runs comparable whatever the timing of the walk.
  int trigger_support = 0;
  double trigger_phase = 0.0;  ///< [0, 1]
};

struct SimOptions {
  body::RobotVersion version = body::RobotVersion::kV6;
  double cycle_s = 0.012;  ///< engine cycle [s]; a whole multiple of model.timestep
  ModelOptions model;
  ServoOptions servo;
  ThermalOptions thermal;  ///< motor heat (thermal.h): ambient and initial temperature
  SensorNoise noise;       ///< NoNoise() by default
  LatencyOptions latency;
  std::uint64_t seed = 1;  ///< seeds the sensor noise and biases
  /// How this simulated robot differs from the body data and the nominal servo (never shown to
  /// the engine); RobotVariation{} is the nominal robot.
  RobotVariation variation;
};

/// The true state at the current time, for logs and checks (never shown to a controller).
struct GroundTruth {
  double time = 0.0;                                   ///< [s]
  Eigen::Vector3d p_WT = Eigen::Vector3d::Zero();      ///< torso origin in the world [m]
  Eigen::Matrix3d R_WT = Eigen::Matrix3d::Identity();  ///< torso orientation
  Eigen::Vector3d p_WC = Eigen::Vector3d::Zero();      ///< whole-body CoM in the world [m]
  JointArray q{};                      ///< joint angles [rad] (hands: the applied targets)
  std::array<double, 2> foot_force{};  ///< [left, right] normal force on the soles [N]
  /// Sole frame origins (foot_height below the ankle along the foot's z) in the world, [left,
  /// right] [m].
  std::array<Eigen::Vector3d, 2> p_WS{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
};

class Simulator {
 public:
  /// Builds the model from ApplyToBodyData(NaoData(options.version), options.variation) (the
  /// varied robot; robot_data() is that body data) with the variation's floor friction.
  /// @throws std::exception on a bad option or if MuJoCo does not compile the model.
  explicit Simulator(const SimOptions& options);

  /// Restarts at t = 0 with the robot at rest in posture q: torso upright, heading 0, above the
  /// world origin, and (free base) lowered until the lower sole touches the floor. Every latency
  /// slot holds the command (q, stiffness) and the measurement of this state; the noise model is
  /// reseeded.
  void Reset(const JointArray& q, const LolaJointArray& stiffness);

  /// The sensor frame the controller gets this cycle.
  const SensorFrame& frame() const { return frame_; }

  /// One engine cycle (see the file comment).
  void Step(const LolaJointArray& target, const LolaJointArray& stiffness);

  /// Pushes applied from now on (replaces the previous list).
  void SetPushes(const std::vector<Push>& pushes) { pushes_ = pushes; }

  const GroundTruth& ground_truth() const { return truth_; }
  /// The command the servos are executing now (after the actuator delay and the variation's
  /// extra_latency_s).
  const LolaJointArray& applied_target() const { return applied_.target; }
  double time() const { return d_->time; }
  long physics_steps() const { return physics_steps_; }
  /// MuJoCo position-and-velocity stages (mj_step1 / mj_forward) run since the last Reset (for
  /// tests of the cost: one per physics step, where the gears' commands are foreseen).
  long position_stages() const { return position_stages_; }
  int steps_per_cycle() const { return steps_per_cycle_; }
  const SimOptions& options() const { return options_; }
  /// The simulated (varied) robot's body data; never the engine's model.
  const body::RobotData& robot_data() const { return data_; }
  const mjModel* model() const { return m_.get(); }
  const mjData* data() const { return d_.get(); }
  const ModelIndex& index() const { return ix_; }
  /// The servo of every joint, the variation included (servo.h).
  const std::array<ServoParams, kNumJoints>& servo_params() const { return servo_; }
  /// Motor winding temperature [C], LoLA order (thermal.h; ambient for the hands, which have no
  /// simulated motor), as LoLA's Temperature.
  const LolaJointArray& joint_temperature_c() const { return thermal_.winding_c(); }
  /// Winding current [A], absolute, mean over the last cycle, as LoLA's Current.
  const LolaJointArray& joint_current_a() const { return current_a_; }
  /// The motor board's temperature status per joint (0 regular .. 3 off; thermal.h), as LoLA's
  /// Status.
  const std::array<int, kNumLolaJoints>& joint_temperature_status() const {
    return thermal_.status();
  }
  /// The thermal model (for tests and tools).
  const ThermalModel& thermal() const { return thermal_; }
  /// Occurrences of each MuJoCo warning (mjWARN_*) since the last Reset.
  int warning_count(int warning) const { return d_->warning[warning].number; }

 private:
  struct Command {
    LolaJointArray target{};
    LolaJointArray stiffness{};
    bool operator==(const Command& o) const {
      return target == o.target && stiffness == o.stiffness;
    }
  };

  /// Sets each geared joint's engagement for the coming physics step under `command`, and its
  /// armature (which mj_step1 puts into the mass matrix); returns whether an armature changed.
  /// Remembers the command (gears_command_).
  bool DecideGears(const Command& command);
  /// The command the coming physics step applies, where the delay lines already hold it: the
  /// extra-latency line's next output, or (without extra latency) the cycle's command within the
  /// cycle and the actuator line's next output after the cycle's last step; nullptr where it is
  /// not known yet (no delay at all: the controller has not computed it).
  const Command* UpcomingCommand(int step_in_cycle, const Command& cycle_command) const;
  /// The servo torques of one physics step (free motors advance inside their dead band).
  void ApplyServoTorques();
  /// After the physics step: motor sides follow their joints; copper loss accumulates.
  void FinishServoStep();
  void ApplyPushes();
  /// Measures the current state (updates the ground truth) and returns the noisy frame.
  SensorFrame Measure();

  SimOptions options_;
  body::RobotData data_;  ///< the varied robot (ApplyToBodyData)
  MjModelPtr m_;
  MjDataPtr d_;
  ModelIndex ix_;
  std::array<ServoParams, kNumJoints> servo_{};
  bool has_backlash_ = false;
  std::array<MotorSide, kNumLolaJoints> motor_{};
  std::array<int, kNumLolaJoints> gear_edge_{};  ///< GearEngagedEdge for the coming step
  Command gears_command_;                        ///< the command gear_edge_ was decided under
  LolaJointArray motor_torque_{};                ///< the motors' torque this step [N m]
  LolaJointArray current_sq_sum_{}, current_abs_sum_{};  ///< over the cycle's steps
  LolaJointArray current_a_{};
  ThermalModel thermal_;
  int steps_per_cycle_ = 0;
  SensorNoiseModel noise_;
  DelayLine<Command> actuator_line_;
  DelayLine<SensorFrame> sensor_line_;
  /// variation.extra_latency_s: the cycle's command, delayed by whole physics steps
  DelayLine<Command> extra_line_;
  Command applied_;
  SensorFrame frame_;
  GroundTruth truth_;
  std::array<FootContact, 2> feet_{};
  std::array<double, 3> accelerometer_{};
  /// the gyro's mean over the last cycle's physics steps (what the frame reports, sensors.h)
  std::array<double, 3> gyro_cycle_mean_{};
  std::vector<Push> pushes_;
  long physics_steps_ = 0;
  long position_stages_ = 0;
};

}  // namespace lipmwalk::sim
