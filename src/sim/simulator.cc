#include "sim/simulator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace lipmwalk::sim {
namespace {

constexpr double kLatencyGoal = 0.040;  // command to measured response, the paper's 40 ms [s]

int StepsPerCycle(const SimOptions& o) {
  if (!(o.model.timestep > 0.0) || !(o.cycle_s > 0.0)) {
    throw std::invalid_argument("Simulator: cycle and physics step must be > 0");
  }
  const double ratio = o.cycle_s / o.model.timestep;
  const long n = std::lround(ratio);
  if (n < 1 || std::abs(ratio - static_cast<double>(n)) > 1e-6) {
    throw std::invalid_argument("Simulator: cycle " + std::to_string(o.cycle_s) +
                                " s is not a whole multiple of the physics step " +
                                std::to_string(o.model.timestep) + " s");
  }
  return static_cast<int>(n);
}

/// The model options of the varied robot: the foot-floor friction (every geom carries the value;
/// MuJoCo takes the larger of the two geoms').
ModelOptions VariedModelOptions(const SimOptions& o) {
  ModelOptions m = o.model;
  if (!std::isnan(o.variation.floor_friction)) m.friction = o.variation.floor_friction;
  return m;
}

/// extra_latency_s in whole physics steps.
int ExtraLatencySteps(const SimOptions& o) {
  const double s = o.variation.extra_latency_s;
  if (!(s >= 0.0) || !std::isfinite(s)) {
    throw std::invalid_argument("Simulator: variation.extra_latency_s must be >= 0");
  }
  return static_cast<int>(std::lround(s / o.model.timestep));
}

}  // namespace

LatencyOptions DefaultLatency(double cycle_s) {
  const long total = std::max(1L, std::lround(kLatencyGoal / cycle_s));
  LatencyOptions l;
  l.sensor_frames = total >= 2 ? 1 : 0;
  l.actuator_frames = static_cast<int>(std::max(0L, total - 1 - l.sensor_frames));
  return l;
}

Simulator::Simulator(const SimOptions& options)
    : options_(options),
      data_(ApplyToBodyData(body::NaoData(options.version), options.variation)),
      m_(LoadModelFromString(GenerateNaoMjcf(data_, VariedModelOptions(options)))),
      d_(mj_makeData(m_.get())),
      ix_(BuildModelIndex(m_.get())),
      servo_(ComputeServoParams(data_, options.model, options.servo, options.variation)),
      thermal_(ComputeThermalParams(data_, options.servo, options.thermal), options.thermal),
      steps_per_cycle_(StepsPerCycle(options)),
      noise_(options.noise, options.seed),
      actuator_line_(options.latency.actuator_frames, Command{}),
      sensor_line_(options.latency.sensor_frames, SensorFrame{}),
      extra_line_(ExtraLatencySteps(options), Command{}) {
  if (options.latency.actuator_frames < 0 || options.latency.sensor_frames < 0) {
    throw std::invalid_argument("Simulator: latency frames must be >= 0");
  }
  if (d_ == nullptr) throw std::runtime_error("Simulator: mj_makeData failed");
  // the servo's joint-side properties: gear friction, reflected rotor inertia, torque range
  for (int j = 0; j < kNumLolaJoints; ++j) {
    const int dof = ix_.dof_adr[j];
    if (dof < 0) continue;
    const ServoParams& p = servo_[j];
    m_->dof_frictionloss[dof] = p.coulomb;
    // the viscous friction is an explicit torque (ApplyServoTorques): with dof_damping MuJoCo's
    // Euler step treats it implicitly, one more factorisation of the mass matrix per step (4.8 %
    // of a walking run's instructions) for a damping 50 times smaller than the motor's back-EMF
    // slope, which the servo applies explicitly anyway (doc/simulator.md, "Cost")
    m_->dof_damping[dof] = 0.0;
    m_->dof_armature[dof] = p.armature;
    if (p.backlash > 0.0) has_backlash_ = true;
    const int a = ix_.actuator_id[j];
    if (a >= 0) {
      m_->actuator_ctrlrange[2 * a] = -p.tau_stall;
      m_->actuator_ctrlrange[2 * a + 1] = p.tau_stall;
    }
  }
  JointArray zero{};
  Reset(zero, LolaJointArray{});
}

void Simulator::Reset(const JointArray& q, const LolaJointArray& stiffness) {
  mj_resetData(m_.get(), d_.get());
  for (int j = 0; j < kNumJoints; ++j) {
    if (ix_.qpos_adr[j] >= 0) d_->qpos[ix_.qpos_adr[j]] = q[j];
  }
  if (ix_.root_qpos_adr >= 0) {
    // torso upright above the origin; lower it until the lower sole touches the floor
    mjtNum* root = d_->qpos + ix_.root_qpos_adr;
    root[0] = root[1] = 0.0;
    root[2] = 1.0;
    root[3] = 1.0;
    root[4] = root[5] = root[6] = 0.0;
    mj_kinematics(m_.get(), d_.get());
    double z_min = std::numeric_limits<double>::infinity();
    for (int side = 0; side < 2; ++side) {
      const int g = ix_.sole_geom[side];
      const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(d_->geom_xmat + 9 * g);
      const Eigen::Vector3d c(d_->geom_xpos + 3 * g);
      const Eigen::Vector3d half(m_->geom_size + 3 * g);
      for (int corner = 0; corner < 8; ++corner) {
        const Eigen::Vector3d s((corner & 1) ? 1.0 : -1.0, (corner & 2) ? 1.0 : -1.0,
                                (corner & 4) ? 1.0 : -1.0);
        z_min = std::min(z_min, (c + R * half.cwiseProduct(s)).z());
      }
    }
    root[2] -= z_min;
  }
  for (int j = 0; j < kNumLolaJoints; ++j) {
    motor_[j] = MotorSide{ix_.qpos_adr[j] >= 0 ? d_->qpos[ix_.qpos_adr[j]] : 0.0, 0.0};
    gear_edge_[j] = 1;
  }
  current_a_.fill(0.0);
  thermal_.Reset();
  for (int j = 0; j < kNumLolaJoints; ++j) applied_.target[j] = q[j];
  applied_.stiffness = stiffness;
  DecideGears(applied_);
  mj_forward(m_.get(), d_.get());
  physics_steps_ = 0;
  position_stages_ = 0;
  noise_ = SensorNoiseModel(options_.noise, options_.seed);
  // the state's acceleration-level readings, as after a physics step
  for (int k = 0; k < 3; ++k) accelerometer_[k] = d_->sensordata[ix_.accelerometer_adr + k];
  for (int side = 0; side < 2; ++side) feet_[side] = CalcFootContact(m_.get(), d_.get(), ix_, side);
  actuator_line_.Fill(applied_);
  extra_line_.Fill(applied_);
  frame_ = Measure();
  sensor_line_.Fill(frame_);
}

void Simulator::Step(const LolaJointArray& target, const LolaJointArray& stiffness) {
  const Command cycle_command = actuator_line_.Push(Command{target, stiffness});
  current_sq_sum_.fill(0.0);
  current_abs_sum_.fill(0.0);
  gyro_cycle_mean_.fill(0.0);
  for (int i = 0; i < steps_per_cycle_; ++i) {
    // variation.extra_latency_s: the command reaches the servos this many physics steps later
    applied_ = extra_line_.Push(cycle_command);
    // the gears' engagement and armature belong into this step's mass matrix (mj_step1). They
    // were decided at the end of the last step for this step's command where the delay lines
    // held it (UpcomingCommand); only an unforeseen command (no delay) decides them again here,
    // with a second mj_step1 if an armature changed (before, 12-25 % more mj_step1 calls)
    if (has_backlash_ && !(gears_command_ == applied_) && DecideGears(applied_)) {
      mj_step1(m_.get(), d_.get());
      ++position_stages_;
    }
    // invariant: mj_step1 has run for the current state (kinematics, contacts, pos/vel sensors)
    ApplyServoTorques();
    ApplyPushes();
    const bool last_step = i == steps_per_cycle_ - 1;
    // the acceleration-level sensors (the accelerometer, and the mj_rnePostConstraint it needs:
    // 7 % of a step) are read after the cycle's last step only; they do not act on the motion
    const int flags = m_->opt.disableflags;
    if (!last_step) m_->opt.disableflags = flags | mjDSBL_SENSOR;
    mj_step2(m_.get(), d_.get());
    m_->opt.disableflags = flags;
    FinishServoStep();
    if (last_step) {
      // acceleration-level readings: contact forces and efc rows still belong to this step
      for (int k = 0; k < 3; ++k) accelerometer_[k] = d_->sensordata[ix_.accelerometer_adr + k];
      for (int side = 0; side < 2; ++side) {
        feet_[side] = CalcFootContact(m_.get(), d_.get(), ix_, side);
      }
      // motor heat over the cycle; the board derates the next cycle's current limit (before the
      // gears are decided for the next cycle's first step, which that limit acts in)
      LolaJointArray current_sq_mean{};
      for (int j = 0; j < kNumLolaJoints; ++j) {
        current_sq_mean[j] = current_sq_sum_[j] / steps_per_cycle_;
        current_a_[j] = current_abs_sum_[j] / steps_per_cycle_;
      }
      thermal_.Step(current_sq_mean, options_.cycle_s);
    }
    if (has_backlash_) {
      const Command* upcoming = UpcomingCommand(i, cycle_command);
      DecideGears(upcoming != nullptr ? *upcoming : applied_);
    }
    mj_step1(m_.get(), d_.get());
    ++position_stages_;
    for (int k = 0; k < 3; ++k) {
      gyro_cycle_mean_[k] += d_->sensordata[ix_.gyrometer_adr + k] / steps_per_cycle_;
    }
    ++physics_steps_;
  }
  frame_ = sensor_line_.Push(Measure());
  // the frame is stamped when the controller receives it
  frame_.time = d_->time;
}

const Simulator::Command* Simulator::UpcomingCommand(int step_in_cycle,
                                                     const Command& cycle_command) const {
  if (extra_line_.delay() > 0) return extra_line_.Next();
  if (step_in_cycle + 1 < steps_per_cycle_) return &cycle_command;
  return actuator_line_.Next();  // the next cycle's command; nullptr without actuator delay
}

bool Simulator::DecideGears(const Command& command) {
  gears_command_ = command;
  bool changed = false;
  for (int j = 0; j < kNumLolaJoints; ++j) {
    const ServoParams& p = servo_[j];
    if (ix_.actuator_id[j] < 0 || p.backlash <= 0.0) continue;
    const double q = d_->qpos[ix_.qpos_adr[j]], qd = d_->qvel[ix_.dof_adr[j]];
    const double s = command.stiffness[j] * thermal_.stiffness_factor(j);
    const double tau =
        ComputeServoTorque(p, command.target[j], s, q + p.encoder_offset, motor_[j].speed);
    gear_edge_[j] = GearEngagedEdge(p, motor_[j], q, qd, tau, m_->opt.timestep);
    // the rotor's inertia is the joint's only while the gear is engaged
    const double armature = gear_edge_[j] != 0 ? p.armature : 0.0;
    mjtNum& dof_armature = m_->dof_armature[ix_.dof_adr[j]];
    if (dof_armature != armature) {
      dof_armature = armature;
      changed = true;
    }
  }
  return changed;
}

void Simulator::ApplyServoTorques() {
  const double dt = m_->opt.timestep;
  for (int j = 0; j < kNumLolaJoints; ++j) {
    // the gear's viscous friction, at the joint speed (with and without backlash)
    if (ix_.dof_adr[j] >= 0) {
      d_->qfrc_applied[ix_.dof_adr[j]] = -servo_[j].viscous * d_->qvel[ix_.dof_adr[j]];
    }
    const int a = ix_.actuator_id[j];
    if (a < 0) continue;
    const ServoParams& p = servo_[j];
    const double q = d_->qpos[ix_.qpos_adr[j]], qd = d_->qvel[ix_.dof_adr[j]];
    // the board closes its loop on the encoder (joint side, with its calibration offset) and
    // limits the current to the commanded stiffness, derated when the motor is hot
    const double duty = ServoDuty(p, applied_.target[j], q + p.encoder_offset);
    const double s = applied_.stiffness[j] * thermal_.stiffness_factor(j);
    double tau = 0.0;
    if (p.backlash <= 0.0) {
      tau = MotorTorque(p, duty, s, qd);
      d_->ctrl[a] = tau;
    } else if (gear_edge_[j] != 0) {
      tau = MotorTorque(p, duty, s, motor_[j].speed);
      d_->ctrl[a] = tau;
    } else {
      // inside the dead band: the motor turns its rotor alone
      tau = StepFreeMotor(p, duty, s, dt, &motor_[j]);
      d_->ctrl[a] = 0.0;
    }
    const double i = std::abs(tau) * p.amps_per_nm;
    current_abs_sum_[j] += i;
    current_sq_sum_[j] += i * i;
  }
}

void Simulator::FinishServoStep() {
  if (!has_backlash_) return;
  for (int j = 0; j < kNumLolaJoints; ++j) {
    const ServoParams& p = servo_[j];
    if (ix_.actuator_id[j] < 0 || p.backlash <= 0.0) continue;
    FollowJoint(p, gear_edge_[j], d_->qpos[ix_.qpos_adr[j]], d_->qvel[ix_.dof_adr[j]], &motor_[j]);
  }
}

void Simulator::ApplyPushes() {
  mjtNum* f = d_->xfrc_applied + 6 * ix_.torso_body;
  for (int k = 0; k < 6; ++k) f[k] = 0.0;
  const double t = d_->time;
  for (const Push& p : pushes_) {
    // half a step of tolerance: physics times are sums of dt
    const double eps = 0.5 * m_->opt.timestep;
    if (t + eps >= p.t && t + eps < p.t + p.duration) {
      for (int k = 0; k < 3; ++k) f[k] += p.impulse[k] / p.duration;
    }
  }
}

SensorFrame Simulator::Measure() {
  const std::array<double, 2> hands = {applied_.target[Index(Joint::kLHand)],
                                       applied_.target[Index(Joint::kRHand)]};
  SensorFrame truth = ReadTrueSensors(data_, d_.get(), ix_, hands, accelerometer_, feet_);
  // the gyro integrates over the cycle (sensors.h): point samples at the cycle rate alias the
  // gait's fast torso rotation (turning on the spot they sum to 94 % of the true yaw)
  if (physics_steps_ > 0) truth.gyroscope = gyro_cycle_mean_;
  // the robot's own imperfect sensors: encoder calibration offsets and the IMU's mounting tilt
  AddEncoderOffsets(options_.variation.joint_offset_rad, &truth);
  TiltImu(options_.variation.imu_angle_bias_rad, &truth);
  SensorFrame measured = noise_.Corrupt(truth);
  measured.time = d_->time;
  measured.joint_temperature = thermal_.winding_c();  // LoLA's "Temperature" (thermal.h)

  truth_.time = d_->time;
  truth_.p_WT = Eigen::Vector3d(d_->xpos + 3 * ix_.torso_body);
  truth_.R_WT =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d_->xmat + 9 * ix_.torso_body);
  truth_.p_WC = Eigen::Vector3d(d_->subtree_com + 3 * ix_.torso_body);
  for (int j = 0; j < kNumJoints; ++j) {
    truth_.q[j] = ix_.qpos_adr[j] >= 0 ? d_->qpos[ix_.qpos_adr[j]] : 0.0;
  }
  truth_.q[Index(Joint::kLHand)] = hands[0];
  truth_.q[Index(Joint::kRHand)] = hands[1];
  for (int side = 0; side < 2; ++side) {
    truth_.foot_force[side] = feet_[side].force_n;
    const int b = ix_.foot_body[side];
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(d_->xmat + 9 * b);
    truth_.p_WS[side] = Eigen::Vector3d(d_->xpos + 3 * b) - R.col(2) * data_.sole.foot_height;
  }
  return measured;
}

}  // namespace lipmwalk::sim
