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

FreeMotorMotion FreeMotorAfter(const ServoParams& p, double duty, double stiffness,
                               const MotorSide& m, double t) {
  FreeMotorMotion r;
  r.end = m;
  const double limit = std::clamp(stiffness, 0.0, 1.0) * p.tau_stall;
  if (!(limit > 0.0)) {  // no current: no torque, not even the back-EMF's; the rotor coasts
    r.end.angle += t * m.speed;
    return r;
  }
  const double w_inf = duty * p.no_load_speed;     // where the DC line's torque is 0
  const double c = p.tau_stall / p.no_load_speed;  // the back-EMF slope
  if (!(p.armature > 0.0)) {  // a massless rotor runs at once where its torque vanishes
    r.end.speed = w_inf;
    r.end.angle += t * w_inf;
    return r;
  }
  double w = m.speed, angle = m.angle, rest = t;
  const double line = c * (w_inf - w);  // the DC line's torque at the start
  if (std::abs(line) > limit) {
    // current-limited: a constant torque until the line falls to the limit, at w_l
    const double tau = std::copysign(limit, line);
    r.torque = tau;
    const double w_l = w_inf - tau / c;
    const double t1 = std::min(rest, p.armature * (w_l - w) / tau);
    const double a = tau / p.armature;
    angle += w * t1 + 0.5 * a * t1 * t1;
    w = t1 < rest ? w_l : w + a * t1;
    r.abs_int += limit * t1;
    r.sq_int += limit * limit * t1;
    rest -= t1;
  } else {
    r.torque = line;
  }
  if (rest > 0.0) {
    // the DC line: w -> w_inf exponentially with tm = J / c, the torque c (w_inf - w) with it
    const double tm = p.armature / c;
    const double e = std::exp(-rest / tm);
    const double tau0 = c * (w_inf - w);
    angle += w_inf * rest + (w - w_inf) * tm * (1.0 - e);
    w = w_inf + (w - w_inf) * e;
    r.abs_int += std::abs(tau0) * tm * (1.0 - e);
    r.sq_int += tau0 * tau0 * 0.5 * tm * (1.0 - e * e);
  }
  r.end.angle = angle;
  r.end.speed = w;
  return r;
}

GearStep PlanGearStep(const ServoParams& p, double q_target, double stiffness, const MotorSide& m,
                      double q_joint, double qd_joint, double dt) {
  GearStep g;
  // the board's duty, held for the step as the plain servo's
  const double u = ServoDuty(p, q_target, q_joint + p.encoder_offset);
  if (p.backlash <= 0.0) {  // the plain servo
    g.torque = MotorTorque(p, u, stiffness, qd_joint);
    g.abs_mean = std::abs(g.torque);
    g.sq_mean = g.torque * g.torque;
    return g;
  }
  const double half = 0.5 * p.backlash;
  // FollowJoint puts a motor at an edge exactly; the tolerance covers rounding of angle - q
  const double eps = 1e-9 * (1.0 + std::abs(q_joint));
  // the motor's offset from the edge e (> 0 inside the band) at time t, the joint at q + qd t
  auto inside = [&](const MotorSide& s, double t, int e) {
    return half - e * (s.angle - q_joint - qd_joint * t);
  };
  // at an edge e the gear is closed while the motor's torque pushes into it
  auto presses = [](double tau, int e) { return e * tau > 0.0; };
  double t = 0.0, engaged = 0.0, impulse = 0.0, abs_int = 0.0, sq_int = 0.0;
  MotorSide s = m;
  int edge = 0;
  // at most: reach an edge whose torque pulls away, cross to the other one, engage there
  for (int event = 0; event < 4 && t < dt; ++event) {
    const int at_edge = inside(s, t, 1) <= eps ? 1 : inside(s, t, -1) <= eps ? -1 : 0;
    if (at_edge != 0) {
      // at an edge the motor moves with the joint (FollowJoint, or the impact just resolved)
      s.speed = qd_joint;
      const double tau = MotorTorque(p, u, stiffness, qd_joint);
      if (presses(tau, at_edge)) {
        // engaged for the rest of the step, with the plain servo's torque of this step
        const double rest = dt - t;
        engaged += rest;
        impulse += tau * rest;
        abs_int += std::abs(tau) * rest;
        sq_int += tau * tau * rest;
        edge = at_edge;
        break;
      }
    }
    // free: the motor runs under its own torque; does it reach the edge ahead of it within the
    // step?
    const FreeMotorMotion whole = FreeMotorAfter(p, u, stiffness, s, dt - t);
    const int e = whole.torque > 0.0 ? 1 : whole.torque < 0.0 ? -1 : 0;
    if (e == 0 || e == at_edge || inside(whole.end, dt, e) > 0.0) {
      // no torque, or it stays inside the band: free for the rest of the step (a band the joint
      // pushes the motor out of is kept by FollowJoint after the step)
      abs_int += whole.abs_int;
      sq_int += whole.sq_int;
      s = whole.end;
      t = dt;
      break;
    }
    // the offset to the edge is convex in time (the motor's acceleration keeps its sign): one
    // root in (0, dt - t]; bisection to a nanosecond of the step
    double lo = 0.0, tc = dt - t;
    for (int k = 0; k < 60 && tc - lo > 1e-9 * dt; ++k) {
      const double mid = 0.5 * (lo + tc);
      (inside(FreeMotorAfter(p, u, stiffness, s, mid).end, t + mid, e) > 0.0 ? lo : tc) = mid;
    }
    const FreeMotorMotion part = FreeMotorAfter(p, u, stiffness, s, tc);
    abs_int += part.abs_int;
    sq_int += part.sq_int;
    t += tc;
    // the impact: the motor at the edge, at the joint's speed (inelastic)
    s.angle = q_joint + qd_joint * t + e * half;
    s.speed = qd_joint;
  }
  g.edge = edge;
  g.engaged = engaged / dt;
  g.torque = impulse / dt;
  g.abs_mean = abs_int / dt;
  g.sq_mean = sq_int / dt;
  g.free_end = s;
  return g;
}

SplitStep SplitStepInertia(double engaged, double M, double J) {
  SplitStep r;
  if (engaged >= 1.0) {
    r.armature = J;
    return r;
  }
  if (engaged <= 0.0 || J <= 0.0) return r;
  if (!(M > 0.0)) {
    r.armature = engaged * J;
    return r;
  }
  const double inertia = 1.0 / ((1.0 - engaged) / M + engaged / (M + J));
  r.armature = inertia - M;
  r.torque_factor = inertia / (M + J);
  return r;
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
