#include "sim/servo.h"

#include <algorithm>
#include <cmath>

namespace lipmwalk::sim {

std::array<ServoParams, kNumJoints> ComputeServoParams(const body::RobotData& data,
                                                       const ModelOptions& model,
                                                       const ServoOptions& options,
                                                       const RobotVariation& variation) {
  std::array<ServoParams, kNumJoints> params{};
  for (int i = 0; i < kNumJoints; ++i) {
    const Joint joint = static_cast<Joint>(i);
    const body::JointData& jd = data.joints[i];
    // the variation is per LoLA joint; the coupled right hip has the left one's motor
    const int v = joint == Joint::kRHipYawPitch ? Index(Joint::kLHipYawPitch) : i;
    ServoParams& p = params[i];
    switch (GroupOf(joint)) {
      case JointGroup::kHead:
        p.e_sat = options.saturation_error_head;
        break;
      case JointGroup::kLeg:
        p.e_sat = options.saturation_error_legs;
        break;
      case JointGroup::kArm:
      case JointGroup::kHand:  // no simulated servo; the arms' value, as before
        p.e_sat = options.saturation_error_arms;
        break;
    }
    const double k = variation.servo_strength_scale[v];
    const double tau_nominal = JointTorqueLimit(jd, model);
    p.tau_stall = tau_nominal * k;
    p.no_load_speed = jd.motor.no_load_speed / k;
    // nominal friction from the nominal motor (the gear does not weaken with the magnet)
    const double friction_scale = variation.joint_friction_scale[v];
    const bool coulomb = GroupOf(joint) == JointGroup::kLeg || !options.coulomb_friction_legs_only;
    p.coulomb = coulomb ? options.coulomb_friction_share * tau_nominal * friction_scale : 0.0;
    p.viscous =
        options.viscous_friction_share * tau_nominal / jd.motor.no_load_speed * friction_scale;
    p.armature = JointArmature(jd) * variation.armature_scale[v];
    p.backlash = variation.backlash_rad[v];
    p.encoder_offset = variation.joint_offset_rad[v];
    // k_t (joint side, ideal gear) = V / w0; i_stall = stall torque / k_t; tau_stall is eta times
    // the ideal stall torque (and both times k): i / tau = 1 / (eta k_t) = w0 / (eta V)
    p.amps_per_nm =
        jd.motor.stall_torque > 0.0
            ? jd.motor.no_load_speed / (model.gear_efficiency * options.motor_voltage) / k
            : 0.0;
  }
  return params;
}

double ServoDuty(const ServoParams& p, double q_target, double q_encoder) {
  return std::clamp((q_target - q_encoder) / p.e_sat, -1.0, 1.0);
}

double MotorTorque(const ServoParams& p, double duty, double stiffness, double w_motor) {
  const double s = std::clamp(stiffness, 0.0, 1.0);
  // the DC line of a voltage-driven motor
  double tau = p.tau_stall * (duty - w_motor / p.no_load_speed);
  // the current limit: stiffness scales the board's maximum current
  const double limit = s * p.tau_stall;
  tau = std::clamp(tau, -limit, limit);
  // never accelerate beyond the no-load speed
  const double along = p.tau_stall * std::max(0.0, 1.0 - std::abs(w_motor) / p.no_load_speed);
  if (w_motor >= 0.0) {
    tau = std::min(tau, along);
  } else {
    tau = std::max(tau, -along);
  }
  return tau;
}

double ComputeServoTorque(const ServoParams& p, double q_target, double stiffness, double q_encoder,
                          double w_motor) {
  return MotorTorque(p, ServoDuty(p, q_target, q_encoder), stiffness, w_motor);
}

int GearEngagedEdge(const ServoParams& p, const MotorSide& m, double q_joint, double qd_joint,
                    double tau, double dt) {
  if (p.backlash <= 0.0) return 1;
  const double half = 0.5 * p.backlash;
  const double delta = m.angle - q_joint;
  // FollowJoint puts a motor at an edge exactly; the tolerance covers rounding of angle - q
  const double eps = 1e-9 * (1.0 + std::abs(q_joint));
  if (delta >= half - eps && tau > 0.0) return 1;
  if (delta <= -half + eps && tau < 0.0) return -1;
  if (tau == 0.0) return 0;
  // a free motor that reaches the edge ahead of it within this step
  if (p.armature <= 0.0) return tau > 0.0 ? 1 : -1;
  const double travel = (m.speed - qd_joint) * dt + 0.5 * tau / p.armature * dt * dt;
  if (tau > 0.0 && delta + travel >= half) return 1;
  if (tau < 0.0 && delta + travel <= -half) return -1;
  return 0;
}

double StepFreeMotor(const ServoParams& p, double duty, double stiffness, double dt, MotorSide* m) {
  const double s = std::clamp(stiffness, 0.0, 1.0);
  const double limit = s * p.tau_stall;
  double tau = 0.0;
  if (limit > 0.0) {
    // J dw/dt = tau_stall (u - w / w0), the back-EMF implicit: stable for any J >= 0
    const double c = p.tau_stall / p.no_load_speed;
    const double w = (p.armature * m->speed + dt * p.tau_stall * duty) / (p.armature + dt * c);
    tau = p.tau_stall * (duty - w / p.no_load_speed);
    if (std::abs(tau) <= limit) {
      m->speed = w;
    } else if (p.armature > 0.0) {
      // current-limited: a constant torque
      tau = std::copysign(limit, tau);
      m->speed += dt * tau / p.armature;
    } else {
      // a massless rotor at its current limit: the speed where the DC line meets the limit
      tau = std::copysign(limit, tau);
      m->speed = p.no_load_speed * (duty - tau / p.tau_stall);
    }
  }
  m->angle += dt * m->speed;
  return tau;
}

void FollowJoint(const ServoParams& p, int edge, double q_joint, double qd_joint, MotorSide* m) {
  if (p.backlash <= 0.0) {
    m->angle = q_joint;
    m->speed = qd_joint;
    return;
  }
  const double half = 0.5 * p.backlash;
  const double delta = m->angle - q_joint;
  if (edge != 0) {
    m->angle = q_joint + edge * half;
    m->speed = qd_joint;
  } else if (delta > half || delta < -half) {
    // the motor reached an edge (or the joint pushed it there): it stops against the gear
    m->angle = q_joint + (delta > 0.0 ? half : -half);
    m->speed = qd_joint;
  }
}

}  // namespace lipmwalk::sim
