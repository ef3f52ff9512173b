// The Nao's joint servo as the motor board runs it: a position loop driving a DC motor through a
// gear with friction and play, the stiffness a limit on the motor current. Parameters, values and
// sources: data/nao/actuators.md; the model and its choices: doc/simulator.md, "The servo".
//
// Per joint, every physics step (SI, joint side: torques at the joint, speeds of the joint):
//
//   duty      u   = clamp((q_target - q_encoder) / e_sat, -1, 1)      on-board position loop
//   DC line   tau = tau_stall (u - w_motor / w0)                      back-EMF
//   current   |tau| <= s tau_stall,  s = stiffness clamped to [0, 1]   "stiffness is a torque
//                                                                       limitation" (Aldebaran)
//   no-load   in the direction of motion tau <= tau_stall max(0, 1 - |w| / w0): the motor never
//             accelerates a joint beyond the no-load speed (implied by the DC line for |u| <= 1;
//             kept as an explicit bound)
//
// with tau_stall = gear_efficiency * stall torque * k (k the servo_strength_scale of the robot's
// variation, k_t = k_e: a weaker motor has k times the torque and w0 / k the no-load speed),
// q_encoder = q_joint + the encoder offset (the encoder sits on the joint side), w_motor the
// speed of the motor side of the gear (the joint's speed when the gear is engaged).
//
// Gear friction (Coulomb F_c and viscous b at the joint) and the reflected rotor inertia
// (armature): F_c and the armature are MuJoCo joint properties (dof_frictionloss, dof_armature):
// MuJoCo's friction-loss constraint holds a joint still below the breakaway torque F_c without the
// stiffness of an explicit stick-slip law. The viscous -b qd is an explicit joint torque each
// physics step (Simulator; not dof_damping, whose implicit treatment costs a mass-matrix
// factorisation per step).
//
// Backlash (play b_l): the motor side has its own state (angle, speed; MotorSide). While the motor
// is within +-b_l/2 of the joint no torque passes the gear: the joint is free (no actuator torque,
// no armature) and the motor turns its rotor, of inertia `armature`, under its own torque. At an
// edge of the band, pushing into it, the gear is engaged: the motor's torque passes to the joint,
// the armature is the joint's, and the motor side follows the joint. At b_l = 0 the gear is always
// engaged and the servo is the plain one (w_motor = the joint's speed), exactly.
//
// The motor's winding current (thermal.h, Simulator::joint_current_a) is |tau| amps_per_nm, with
// amps_per_nm = i_stall / tau_stall = 1 / (k_t eta N): the current the motor's torque needs
// (k_t = V / w0_motor the motor's torque constant, eta the gear efficiency, N the ratio).
#pragma once

#include <array>

#include "core/body/nao_data.h"
#include "lipmwalk/joints.h"
#include "sim/mjcf.h"
#include "sim/robot_variation.h"

namespace lipmwalk::sim {

/// The servo model's choices that are not motor data (data/nao/actuators.md has the ranges).
struct ServoOptions {
  /// Position error at which each joint group's duty saturates [rad] (*estimated*; the board's
  /// gains are not published). Legs 0.1 rad: Kp = tau_stall / e_sat = 60 N m/rad at the pitch
  /// joints, a 0.6 deg knee sag standing; arms and head 0.2 rad (light loads).
  double saturation_error_legs = 0.1;
  double saturation_error_arms = 0.2;
  double saturation_error_head = 0.2;
  /// Coulomb gear friction at the joint as a share of tau_stall [-] (*estimated*, 0.5-5 %):
  /// the motor's no-load friction (its no-load current) reflected through the gear plus the
  /// gear's load-independent losses. 1.5 %: 0.089 N m at the knee, 0.14 N m at the hip roll.
  double coulomb_friction_share = 0.015;
  /// Coulomb gear friction on the leg joints only; the arms and head keep their viscous friction.
  /// MuJoCo's friction loss adds a constraint row per joint: the 13 arm and head rows cost a
  /// quarter of a walking run's CPU time (60 s at 0.20 m/s: 2.84 -> 2.14 s) and change the forward
  /// speed by 0.14 % and the CoM y-error by 0.03 mm (measured; doc/simulator.md, "Cost").
  bool coulomb_friction_legs_only = true;
  /// Viscous gear friction at the joint as a share of the back-EMF slope tau_stall / w0 [-]
  /// (*estimated*, 0.5-10 %): the motor's speed-proportional losses and the grease's drag.
  /// 2 %: 0.017 N m s/rad at the knee.
  double viscous_friction_share = 0.02;
  /// Supply voltage the no-load speed refers to [V] (*estimated*, 12-24 V): sets the torque
  /// constant, k_t = V / w0_motor, hence the current in A; the copper loss at a given torque does
  /// not depend on it (thermal.h).
  double motor_voltage = 12.0;
};

/// The servo of one joint, the robot's variation included.
struct ServoParams {
  double tau_stall = 0.0;       ///< gear_efficiency * stall torque * strength [N m]
  double no_load_speed = 0.0;   ///< w0 = data / strength [rad/s]
  double e_sat = 0.1;           ///< duty saturation error [rad]
  double armature = 0.0;        ///< reflected rotor inertia [kg m^2]
  double coulomb = 0.0;         ///< Coulomb friction at the joint F_c [N m]
  double viscous = 0.0;         ///< viscous friction at the joint [N m s/rad]
  double backlash = 0.0;        ///< width of the dead band [rad], >= 0
  double encoder_offset = 0.0;  ///< the encoder reads q_joint + this [rad]
  /// Winding current per joint torque, i_stall / tau_stall [A / (N m)].
  double amps_per_nm = 0.0;
  /// Kp at stiffness 1 (the duty's slope) [N m / rad] and the back-EMF slope [N m s / rad].
  double kp() const { return tau_stall / e_sat; }
  double kd() const { return tau_stall / no_load_speed; }
};

/// The servo of every joint (hands included; RHipYawPitch gets LHipYawPitch's, though the
/// simulation drives the coupled pair through the left joint). `variation`'s servo fields
/// (servo_strength_scale, joint_friction_scale, armature_scale, backlash_rad, joint_offset_rad)
/// are applied; RHipYawPitch takes LHipYawPitch's variation.
std::array<ServoParams, kNumJoints> ComputeServoParams(const body::RobotData& data,
                                                       const ModelOptions& model,
                                                       const ServoOptions& options,
                                                       const RobotVariation& variation);

/// The duty of the on-board position loop, clamp((q_target - q_encoder) / e_sat, -1, 1).
double ServoDuty(const ServoParams& p, double q_target, double q_encoder);

/// The motor's torque at the joint for a duty u at motor speed w, stiffness s (clamped to [0, 1]):
/// the DC line, clipped by the current limit s tau_stall and the no-load bound [N m].
double MotorTorque(const ServoParams& p, double duty, double stiffness, double w_motor);

/// MotorTorque(ServoDuty(q_target, q_encoder), stiffness, w_motor) [N m].
double ComputeServoTorque(const ServoParams& p, double q_target, double stiffness, double q_encoder,
                          double w_motor);

/// The motor side of a gear with play, in joint coordinates.
struct MotorSide {
  double angle = 0.0;  ///< [rad]
  double speed = 0.0;  ///< [rad/s]
};

/// Whether the gear is engaged for the coming step of length dt: the motor at an edge of the dead
/// band (angle - q_joint = +-b/2) and its torque tau pushing into that edge, or a free motor that
/// would reach the edge in its torque's direction within the step (its travel relative to the
/// joint, (w_motor - qd_joint) dt + tau / J dt^2 / 2, crosses the rest of the band), so that a
/// band narrower than a step's travel is crossed at once and the model tends to the plain servo
/// as b -> 0. Returns the edge (+1: motor ahead of the joint, -1: behind) or 0 (free: no torque
/// passes). Always engaged (+1) for backlash 0.
int GearEngagedEdge(const ServoParams& p, const MotorSide& m, double q_joint, double qd_joint,
                    double tau, double dt);

/// Advances a free motor side (inside the band) by dt under its own torque: J dw/dt = tau, the
/// back-EMF implicit (stable for any armature, also 0), the current limit explicit. Returns the
/// torque the motor made [N m].
double StepFreeMotor(const ServoParams& p, double duty, double stiffness, double dt, MotorSide* m);

/// After the physics step: keeps the motor within the band of the joint (q_joint, qd_joint). An
/// engaged gear, or a motor that reached an edge, moves with the joint (the rotor's momentum at
/// the impact is not transferred: an inelastic stop, see doc/simulator.md).
/// @param edge what GearEngagedEdge returned for the step.
void FollowJoint(const ServoParams& p, int edge, double q_joint, double qd_joint, MotorSide* m);

}  // namespace lipmwalk::sim
