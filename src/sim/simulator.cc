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
      gains_(ComputeServoGains(data_, options.model, options.servo)),
      steps_per_cycle_(StepsPerCycle(options)),
      noise_(options.noise, options.seed),
      actuator_line_(options.latency.actuator_frames, Command{}),
      sensor_line_(options.latency.sensor_frames, SensorFrame{}),
      extra_line_(ExtraLatencySteps(options), Command{}) {
  if (options.latency.actuator_frames < 0 || options.latency.sensor_frames < 0) {
    throw std::invalid_argument("Simulator: latency frames must be >= 0");
  }
  if (d_ == nullptr) throw std::runtime_error("Simulator: mj_makeData failed");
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
  mj_forward(m_.get(), d_.get());
  physics_steps_ = 0;
  noise_ = SensorNoiseModel(options_.noise, options_.seed);
  // the state's acceleration-level readings, as after a physics step
  for (int k = 0; k < 3; ++k) accelerometer_[k] = d_->sensordata[ix_.accelerometer_adr + k];
  for (int side = 0; side < 2; ++side) feet_[side] = CalcFootContact(m_.get(), d_.get(), ix_, side);
  for (int j = 0; j < kNumLolaJoints; ++j) applied_.target[j] = q[j];
  applied_.stiffness = stiffness;
  actuator_line_.Fill(applied_);
  extra_line_.Fill(applied_);
  frame_ = Measure();
  sensor_line_.Fill(frame_);
}

void Simulator::Step(const LolaJointArray& target, const LolaJointArray& stiffness) {
  const Command cycle_command = actuator_line_.Push(Command{target, stiffness});
  for (int i = 0; i < steps_per_cycle_; ++i) {
    // variation.extra_latency_s: the command reaches the servos this many physics steps later
    applied_ = extra_line_.Push(cycle_command);
    // invariant: mj_step1 has run for the current state (kinematics, contacts, pos/vel sensors)
    ApplyServoTorques();
    ApplyPushes();
    mj_step2(m_.get(), d_.get());
    if (i == steps_per_cycle_ - 1) {
      // acceleration-level readings: contact forces and efc rows still belong to this step
      for (int k = 0; k < 3; ++k) accelerometer_[k] = d_->sensordata[ix_.accelerometer_adr + k];
      for (int side = 0; side < 2; ++side) {
        feet_[side] = CalcFootContact(m_.get(), d_.get(), ix_, side);
      }
    }
    mj_step1(m_.get(), d_.get());
    ++physics_steps_;
  }
  frame_ = sensor_line_.Push(Measure());
  // the frame is stamped when the controller receives it
  frame_.time = d_->time;
}

void Simulator::ApplyServoTorques() {
  for (int j = 0; j < kNumLolaJoints; ++j) {
    const int a = ix_.actuator_id[j];
    if (a < 0) continue;
    const double q = d_->qpos[ix_.qpos_adr[j]], qd = d_->qvel[ix_.dof_adr[j]];
    d_->ctrl[a] = ComputeServoTorque(gains_[j], applied_.target[j], applied_.stiffness[j], q, qd);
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
  // the robot's own imperfect sensors: encoder calibration offsets and the IMU's mounting tilt
  AddEncoderOffsets(options_.variation.joint_offset_rad, &truth);
  TiltImu(options_.variation.imu_angle_bias_rad, &truth);
  SensorFrame measured = noise_.Corrupt(truth);
  measured.time = d_->time;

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
