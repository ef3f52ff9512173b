// MJCF of the Nao H25, generated from the body data table (core/body/nao_data.h).
//
// The model is built from lipmwalk::body::NaoData() alone: one body per link, each at the joint
// that moves it (offset p_PJ from the parent's joint, frames parallel to the torso frame T at the
// zero pose), <inertial pos mass fullinertia> with the tensor about the link's CoM (the URDF
// convention, data/nao/nao_model.md section 0), hinge axes and official limits from the joint
// table. Modelling choices that are not body data (collision shapes, friction, gear efficiency,
// assumed rotor inertia, solver sizes) are ModelOptions fields or named constants in mjcf.cc, each
// with its rationale.
//
// The coupled RHipYawPitch. The Nao has one motor for both HipYawPitch joints. The model keeps two
// hinge joints (so that the legs' kinematics stay alike) tied by an <equality><joint> constraint
// q_R = q_L, and a single torque actuator on LHipYawPitch. The alternative, one actuator on a fixed
// tendon over both joints, applies the same torque to both joints but does not tie their angles:
// under unequal leg loads they would drift apart, which the hardware cannot do. With the constraint
// the motor's torque limit applies once, the reaction of the right leg flows through the linkage to
// the one motor, and the measured LHipYawPitch is the motor's angle, as on the robot.
#pragma once

#include <string>

#include "core/body/nao_data.h"

namespace lipmwalk::sim {

/// Simulation choices that are not body data. Defaults are the documented values.
struct ModelOptions {
  /// Physics time step [s]. 2 ms: 6 steps per 12 ms cycle, 5 per 10 ms cycle; the step of
  /// models/nao_*.xml and of SimOptions built in code (the servo tests, the LoLA emulator, the
  /// system identification's replay, which resolves latency in whole steps). A scenario's run
  /// takes its robot's coarser converged default instead (DefaultPhysicsStep, sim/scenario.h).
  double timestep = 0.002;
  /// Coulomb friction of every robot geom against the floor [-]. 0.7: the soleFriction of an SPL
  /// code base listed in data/nao/nao_model.md section 6 (S18); rubber soles on the artificial turf
  /// of an SPL field lie around 0.6-1.0. MuJoCo uses the larger of the two geoms' values, so the
  /// robot's geoms and the floor carry the same value.
  double friction = 0.7;
  /// Friction cone of the contacts: elliptic (true) or MuJoCo's default pyramidal one. With the
  /// pyramidal cone a loaded sole creeps in yaw under walking's small torsional moments (mean
  /// |yaw rate| 6.5 deg/s at 0.30 m/s) and slides sideways; the elliptic cone with impratio 10
  /// cuts the yaw creep to 2.6 deg/s (doc/simulator.md "The contact", contact_test).
  bool elliptic_cone = true;
  /// Ratio of the frictional to the normal constraint impedance (MuJoCo impratio; elliptic cone
  /// only) [-]. 10: friction 10 times harder than the normal direction; MuJoCo's manual
  /// recommends values above 1 against slip with elliptic cones. 30 and 100 lower the creep by at
  /// most 0.15 deg/s more (measured): what remains is not the cone's softness.
  double impratio = 10.0;
  /// MuJoCo's sparse constraint Jacobian (jacobian="sparse") instead of its automatic choice
  /// (dense below 60 dofs): 7 % (14 % with every joint's friction loss) less CPU time for a
  /// walking run, with the same results to six digits (60 s at 0.20 m/s, measured;
  /// doc/simulator.md, "Cost").
  bool sparse_jacobian = true;
  /// List the geom pairs that can touch in the MJCF (<contact><pair>, collision="predefined")
  /// instead of MuJoCo's broadphase finding them every physics step: the same contacts in the
  /// same order, so the same motion bit for bit (mjcf_test), for 5 % less CPU time of a walking
  /// run (doc/simulator.md, "Cost"). Off: MuJoCo's dynamic collision with contype/conaffinity.
  bool predefined_contact_pairs = true;
  /// Softness of the joints' friction-loss constraint (MuJoCo solimpfriction dmin = dmax [-],
  /// solreffriction time constant [s]): below the breakaway torque a soft friction constraint
  /// lets a joint creep at about (1 - d) / d * a0 * timeconst * d / 2, a0 the unresisted
  /// acceleration. d = 0.999 and 4 ms (two physics steps, MuJoCo's lower bound) keep the creep
  /// below a tenth of an encoder step per second (servo_test).
  double joint_friction_impedance = 0.999;
  double joint_friction_timeconst = 0.004;
  /// Gearbox efficiency applied to the joint stall torque (NaoData gives motor value x ratio,
  /// without losses) [-]. 0.7: a multi-stage spur gearbox at about 0.9 per stage over 3-4 stages.
  double gear_efficiency = 0.7;
  /// Weld the torso to the world (no free joint), torso origin at fixed_base_height: for servo
  /// tests that need the legs in the air.
  bool fixed_base = false;
  double fixed_base_height = 0.6;  ///< [m]
  /// Gravity on (9.81 m/s^2 down); off only for tests of the servos' pure inertial response.
  bool gravity = true;
  /// Time constant of the soft equality q_R = q_L (MuJoCo solref[0]); at least 2 timesteps [s].
  double hip_coupling_timeconst = 0.004;
  /// Contact buffer (MuJoCo's default 100). Standing makes 8 contacts, a robot collapsing onto the
  /// floor at most 9 (measured); 128 leaves room for leg-leg contacts and obstacles.
  int nconmax = 128;
  /// Constraint rows (default 500): 33 standing, at most 46 while collapsing (measured).
  int njmax = 768;
  int offscreen_width = 640;   ///< offscreen render buffer [px]
  int offscreen_height = 480;  ///< [px]
};

/// Rotor inertia assumed for a motor part of the data table [kg m^2], or a negative value if the
/// part is unknown. No datasheet gives the Nao motors' rotor inertia: these are *estimated*
/// typical values of coreless DC motors of the part's diameter (22 mm: 2.5 g cm^2, range
/// 1.5-4 g cm^2; 16-17 mm: 0.6 g cm^2, range 0.3-1 g cm^2; data/nao/actuators.md). The joint
/// armature is this times gear_ratio^2 (the rotor inertia reflected through the gear; the gear
/// wheels' own inertia is smaller and not counted).
double AssumedRotorInertia(const char* motor_model);

/// Joint armature = AssumedRotorInertia(motor) * gear_ratio^2 [kg m^2] (0 for an unknown part).
double JointArmature(const body::JointData& joint);

/// The largest torque the servo of a joint can deliver: gear_efficiency * stall torque [N m].
double JointTorqueLimit(const body::JointData& joint, const ModelOptions& options);

/// The MJCF text of the robot on a flat floor. Deterministic: the same data and options give the
/// same string (models/nao_v6.xml is GenerateNaoMjcf(NaoData(kV6), ModelOptions{})).
/// Names: bodies are the data's link names, hinge joints and their <motor>s the official joint
/// names, sites "accelerometer", "gyrometer", "LSole", "RSole" and the FSR names ("LFsrFL", ...),
/// sensors "<joint>_pos", "accelerometer", "gyrometer", "torso_quat", "com".
std::string GenerateNaoMjcf(const body::RobotData& data, const ModelOptions& options);

}  // namespace lipmwalk::sim
