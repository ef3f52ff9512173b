#include "sim/servo.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/body/nao_data.h"
#include "sim/simulator.h"

namespace lipmwalk::sim {
namespace {

using body::Link;

const ServoParams& Params(const std::array<ServoParams, kNumJoints>& p, Joint j) {
  return p[Index(j)];
}

// A leg pitch joint's servo, round numbers near the knee's.
ServoParams KneeLike() {
  ServoParams p;
  p.tau_stall = 5.95;
  p.no_load_speed = 6.963;
  p.e_sat = 0.1;
  p.armature = 0.0043;
  return p;
}

GTEST_TEST(ServoTest, ParamsFollowTheMotorData) {
  const body::RobotData& data = body::NaoData();
  const ModelOptions model;
  const ServoOptions servo;
  const auto params = ComputeServoParams(data, model, servo, RobotVariation{});
  for (int j = 0; j < kNumJoints; ++j) {
    const body::JointData& jd = data.joints[j];
    const ServoParams& p = params[j];
    EXPECT_DOUBLE_EQ(p.tau_stall, model.gear_efficiency * jd.motor.stall_torque);
    EXPECT_DOUBLE_EQ(p.no_load_speed, jd.motor.no_load_speed);
    EXPECT_DOUBLE_EQ(p.armature, JointArmature(jd));
    const bool leg =
        std::find(kLeftLegJoints.begin(), kLeftLegJoints.end(), Joint(j)) != kLeftLegJoints.end() ||
        std::find(kRightLegJoints.begin(), kRightLegJoints.end(), Joint(j)) !=
            kRightLegJoints.end();
    // Coulomb friction on the legs only (ServoOptions::coulomb_friction_legs_only)
    EXPECT_DOUBLE_EQ(p.coulomb, leg ? servo.coulomb_friction_share * p.tau_stall : 0.0)
        << JointName(Joint(j));
    EXPECT_DOUBLE_EQ(p.viscous, servo.viscous_friction_share * p.kd());
    EXPECT_EQ(p.backlash, 0.0);
    EXPECT_EQ(p.encoder_offset, 0.0);
    // the stall torque needs the stall current V / R_0: i / tau = w0 / (eta V)
    EXPECT_NEAR(p.amps_per_nm * p.tau_stall,
                jd.motor.stall_torque / (servo.motor_voltage / jd.motor.no_load_speed), 1e-12);
  }
  EXPECT_DOUBLE_EQ(Params(params, Joint::kLKneePitch).e_sat, servo.saturation_error_legs);
  EXPECT_DOUBLE_EQ(Params(params, Joint::kRAnkleRoll).e_sat, servo.saturation_error_legs);
  EXPECT_DOUBLE_EQ(Params(params, Joint::kLElbowRoll).e_sat, servo.saturation_error_arms);
  EXPECT_DOUBLE_EQ(Params(params, Joint::kHeadPitch).e_sat, servo.saturation_error_head);
  // the knee's torque constant at 12 V: stall current 65 mNm / (12 V / 911 rad/s) = 4.93 A
  EXPECT_NEAR(
      Params(params, Joint::kLKneePitch).amps_per_nm * Params(params, Joint::kLKneePitch).tau_stall,
      4.93, 0.01);
}

// servo_strength_scale k: stall torque and current limit x k, no-load speed / k (k_t = k_e); the
// other fields per joint; RHipYawPitch has LHipYawPitch's motor.
GTEST_TEST(ServoTest, TheVariationScalesTheMotorAndTheGear) {
  const body::RobotData& data = body::NaoData();
  const ModelOptions model;
  const ServoOptions servo;
  RobotVariation v;
  v.servo_strength_scale[Index(Joint::kLKneePitch)] = 0.7;
  v.joint_friction_scale[Index(Joint::kLKneePitch)] = 2.0;
  v.armature_scale[Index(Joint::kLKneePitch)] = 1.5;
  v.backlash_rad[Index(Joint::kLKneePitch)] = 0.02;
  v.joint_offset_rad[Index(Joint::kLHipYawPitch)] = 0.01;
  const auto nominal = ComputeServoParams(data, model, servo, RobotVariation{});
  const auto varied = ComputeServoParams(data, model, servo, v);
  const ServoParams& n = Params(nominal, Joint::kLKneePitch);
  const ServoParams& p = Params(varied, Joint::kLKneePitch);
  EXPECT_DOUBLE_EQ(p.tau_stall, 0.7 * n.tau_stall);
  EXPECT_DOUBLE_EQ(p.no_load_speed, n.no_load_speed / 0.7);
  // the same current makes 0.7 times the torque
  EXPECT_DOUBLE_EQ(p.amps_per_nm, n.amps_per_nm / 0.7);
  EXPECT_DOUBLE_EQ(p.coulomb, 2.0 * n.coulomb);
  EXPECT_DOUBLE_EQ(p.viscous, 2.0 * n.viscous);
  EXPECT_DOUBLE_EQ(p.armature, 1.5 * n.armature);
  EXPECT_EQ(p.backlash, 0.02);
  EXPECT_EQ(Params(varied, Joint::kRHipYawPitch).encoder_offset, 0.01);
  EXPECT_EQ(Params(varied, Joint::kRKneePitch).tau_stall,
            Params(nominal, Joint::kRKneePitch).tau_stall);
  // a weaker motor: at half its new no-load speed and full duty, the DC line gives 0.7 x
  EXPECT_NEAR(MotorTorque(p, 1.0, 1.0, 0.5 * p.no_load_speed), 0.5 * 0.7 * n.tau_stall, 1e-12);
}

GTEST_TEST(ServoTest, TheDutyIsTheErrorOverTheSaturationErrorClamped) {
  const ServoParams p = KneeLike();
  EXPECT_DOUBLE_EQ(ServoDuty(p, 0.12, 0.1), 0.2);
  EXPECT_DOUBLE_EQ(ServoDuty(p, 0.0, 0.1), -1.0);
  EXPECT_DOUBLE_EQ(ServoDuty(p, 1.0, 0.1), 1.0);
  // the encoder reads q + offset: a joint at 0 with a 0.01 rad offset sees an error of -0.01
  EXPECT_DOUBLE_EQ(ServoDuty(p, 0.0, 0.0 + 0.01), -0.1);
}

// The DC line tau = tau_s (u - w / w0), unclipped while below the current limit.
GTEST_TEST(ServoTest, TheTorqueFollowsTheTorqueSpeedLine) {
  const ServoParams p = KneeLike();
  for (double u : {-0.6, 0.0, 0.2, 0.5}) {
    for (double w : {-1.0, 0.0, 1.5}) {
      const double line = p.tau_stall * (u - w / p.no_load_speed);
      if (std::abs(line) > p.tau_stall) continue;
      EXPECT_NEAR(MotorTorque(p, u, 1.0, w), line, 1e-12) << u << " " << w;
    }
  }
  // Kp and the back-EMF slope are its derivatives
  EXPECT_NEAR(ComputeServoTorque(p, 0.12, 1.0, 0.1, 0.5), p.kp() * 0.02 - p.kd() * 0.5, 1e-12);
  // at full duty and half the no-load speed: half the stall torque
  EXPECT_NEAR(MotorTorque(p, 1.0, 1.0, 0.5 * p.no_load_speed), 0.5 * p.tau_stall, 1e-12);
  // at and beyond the no-load speed no torque pushes further
  EXPECT_LE(MotorTorque(p, 1.0, 1.0, p.no_load_speed), 0.0);
  EXPECT_LE(MotorTorque(p, 1.0, 1.0, 1.5 * p.no_load_speed), 0.0);
  EXPECT_GE(MotorTorque(p, -1.0, 1.0, -1.5 * p.no_load_speed), 0.0);
}

// Stiffness is a limit on the current: |tau| <= s tau_stall, whatever the error; below the limit
// the stiffness changes nothing (it is not a gain).
GTEST_TEST(ServoTest, StiffnessCapsTheTorqueAtStiffnessTimesTheLimit) {
  const ServoParams p = KneeLike();
  for (double s : {0.0, 0.25, 0.5, 0.9, 1.0}) {
    EXPECT_NEAR(MotorTorque(p, 1.0, s, 0.0), s * p.tau_stall, 1e-12) << s;
    EXPECT_NEAR(MotorTorque(p, -1.0, s, 0.0), -s * p.tau_stall, 1e-12) << s;
    // braking against a fast motion is capped too
    EXPECT_NEAR(MotorTorque(p, -1.0, s, 0.9 * p.no_load_speed), -s * p.tau_stall, 1e-12) << s;
  }
  // a small error needs 0.1 tau_stall: the same at stiffness 0.5 and 1
  EXPECT_EQ(MotorTorque(p, 0.1, 0.5, 0.0), MotorTorque(p, 0.1, 1.0, 0.0));
  // stiffness 0: no current, the joint is free (no back-EMF braking either)
  EXPECT_EQ(MotorTorque(p, 0.0, 0.0, -2.0), 0.0);
  // clamped to [0, 1]
  EXPECT_EQ(MotorTorque(p, 1.0, 3.0, 0.0), MotorTorque(p, 1.0, 1.0, 0.0));
  EXPECT_EQ(MotorTorque(p, 1.0, -1.0, 0.0), 0.0);
}

// Inside the dead band the gear passes no torque; at an edge, pushing into it, it does.
GTEST_TEST(ServoTest, NoTorquePassesTheGearInsideTheDeadBand) {
  ServoParams p = KneeLike();
  p.backlash = 0.02;
  const MotorSide centre{0.3, 0.0}, ahead{0.31, 0.0}, behind{0.29, 0.0};
  const double dt = 0.002;
  EXPECT_EQ(GearEngagedEdge(p, centre, 0.3, 0.0, 2.0, dt), 0);
  EXPECT_EQ(GearEngagedEdge(p, centre, 0.3, 0.0, -2.0, dt), 0);
  EXPECT_EQ(GearEngagedEdge(p, ahead, 0.3, 0.0, 2.0, dt), 1);
  EXPECT_EQ(GearEngagedEdge(p, ahead, 0.3, 0.0, -2.0, dt), 0);  // pulls away from the edge
  EXPECT_EQ(GearEngagedEdge(p, behind, 0.3, 0.0, -2.0, dt), -1);
  EXPECT_EQ(GearEngagedEdge(p, behind, 0.3, 0.0, 2.0, dt), 0);
  // a motor that reaches the edge within the step: 2 N m on 0.0043 kg m^2 travels 0.93 mrad in
  // 2 ms, more than the 0.5 mrad left to the edge
  const MotorSide near{0.3095, 0.0};
  EXPECT_EQ(GearEngagedEdge(p, near, 0.3, 0.0, 2.0, dt), 1);
  EXPECT_EQ(GearEngagedEdge(p, MotorSide{0.3085, 0.0}, 0.3, 0.0, 2.0, dt), 0);
  // backlash 0: always engaged
  p.backlash = 0.0;
  EXPECT_EQ(GearEngagedEdge(p, centre, 0.5, 0.0, -2.0, dt), 1);
}

// A free motor with its rotor inertia J under the DC line: w(t) = u w0 (1 - exp(-t / tm)),
// tm = J w0 / tau_s, while the current limit is not reached; it stops at the band's edge.
GTEST_TEST(ServoTest, AFreeMotorAcceleratesItsRotorAndStopsAtTheEdge) {
  ServoParams p = KneeLike();
  p.backlash = 1.0;  // wide: the motor stays free for the whole check
  const double u = 0.3, dt = 1e-5;
  MotorSide m{0.0, 0.0};
  const double tm = p.armature * p.no_load_speed / p.tau_stall;
  double t = 0.0;
  while (t < 3.0 * tm) {
    StepFreeMotor(p, u, 1.0, dt, &m);
    t += dt;
  }
  EXPECT_NEAR(m.speed, u * p.no_load_speed * (1.0 - std::exp(-t / tm)), 1e-3);
  // the edge: the motor is put at the band's edge and moves with the joint
  MotorSide e{0.6, 3.0};
  FollowJoint(p, 0, 0.0, 0.1, &e);
  EXPECT_DOUBLE_EQ(e.angle, 0.5);
  EXPECT_DOUBLE_EQ(e.speed, 0.1);
  // an engaged motor follows the joint at its edge
  MotorSide g{0.5, 0.0};
  FollowJoint(p, 1, 0.2, -0.3, &g);
  EXPECT_DOUBLE_EQ(g.angle, 0.7);
  EXPECT_DOUBLE_EQ(g.speed, -0.3);
}

// Fastest motion of a DC motor from rest against an inertia J: with tau = tau_max (1 - w / w0),
// J dw/dt = tau gives w(t) = w0 (1 - exp(-t / tm)), tm = J w0 / tau_max, and the angle
// theta(t) = w0 (t - tm (1 - exp(-t / tm))). Returns the t with theta(t) = angle (bisection).
// Gear friction F_c + b w makes it J dw/dt = (tau_max - F_c) - (tau_max / w0 + b) w: the same
// curve with tau_max - F_c and w0' = (tau_max - F_c) / (tau_max / w0 + b)
// (FastestTimeWithFriction).
double FastestTime(double angle, double J, double tau_max, double w0);
double FastestTimeWithFriction(double angle, double J, const ServoParams& p) {
  const double tau = p.tau_stall - p.coulomb;
  return FastestTime(angle, J, tau, tau / (p.kd() + p.viscous));
}
double FastestTime(double angle, double J, double tau_max, double w0) {
  const double tm = J * w0 / tau_max;
  const auto theta = [&](double t) { return w0 * (t - tm * (1.0 - std::exp(-t / tm))); };
  double a = 0.0, b = 10.0;
  for (int i = 0; i < 200; ++i) {
    const double c = 0.5 * (a + b);
    (theta(c) < angle ? a : b) = c;
  }
  return 0.5 * (a + b);
}

// Moment of inertia of links about an axis through point p_AO (in the frame of the first
// link, all frames parallel at the zero pose): sum of a^T I_Cm a + m |(c - o) x a|^2.
double InertiaAboutAxis(const body::RobotData& data, const std::vector<Link>& links,
                        const std::vector<body::Vec3>& p_OB, const body::Vec3& axis) {
  double J = 0.0;
  for (std::size_t i = 0; i < links.size(); ++i) {
    const body::LinkData& l = data.links[Index(links[i])];
    const double* I = l.I_Cm.data();
    const double a[3] = {axis[0], axis[1], axis[2]};
    // a^T I a with the symmetric tensor (ixx iyy izz ixy ixz iyz)
    J += a[0] * a[0] * I[0] + a[1] * a[1] * I[1] + a[2] * a[2] * I[2] + 2 * a[0] * a[1] * I[3] +
         2 * a[0] * a[2] * I[4] + 2 * a[1] * a[2] * I[5];
    const double c[3] = {p_OB[i][0] + l.p_LCm[0], p_OB[i][1] + l.p_LCm[1], p_OB[i][2] + l.p_LCm[2]};
    const double x[3] = {c[1] * a[2] - c[2] * a[1], c[2] * a[0] - c[0] * a[2],
                         c[0] * a[1] - c[1] * a[0]};
    J += l.mass * (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
  }
  return J;
}

struct StepResult {
  double t90 = -1.0;          // first time the joint passed 90 % of the step [s]
  double coupling_max = 0.0;  // max |q_R - q_L| of the hip yaw-pitch pair [rad]
};

// A fixed-torso robot without latency at one physics step per cycle: step `joint` from q0 to q1.
StepResult RunStep(Joint joint, double q0, double q1, bool gravity, double duration) {
  SimOptions o;
  o.model.fixed_base = true;
  o.model.gravity = gravity;
  o.cycle_s = o.model.timestep;
  o.latency = {0, 0};
  Simulator sim(o);
  JointArray q{};
  q[Index(joint)] = q0;
  if (joint == Joint::kLHipYawPitch) q[Index(Joint::kRHipYawPitch)] = q0;
  LolaJointArray stiffness{};
  stiffness.fill(1.0);
  sim.Reset(q, stiffness);
  LolaJointArray target = ToLola(q);
  target[Index(joint)] = q1;
  StepResult r;
  const int steps = static_cast<int>(std::lround(duration / o.cycle_s));
  for (int k = 0; k < steps; ++k) {
    sim.Step(target, stiffness);
    const JointArray& qt = sim.ground_truth().q;
    r.coupling_max = std::max(r.coupling_max, std::abs(qt[Index(Joint::kRHipYawPitch)] -
                                                       qt[Index(Joint::kLHipYawPitch)]));
    if (r.t90 < 0.0 && (qt[Index(joint)] - q0) / (q1 - q0) >= 0.9) r.t90 = sim.time();
  }
  return r;
}

// The knee, torso fixed, no gravity, legs straight: only the tibia, ankle and foot turn about the
// knee axis (y), with the ankle servos holding the foot. A step of 10 e_sat keeps the servo at
// full duty until 90 %, so it must follow the motor's own limit curve.
GTEST_TEST(ServoTest, KneeStepReaches90PercentAsFastAsTheMotorAllowsAndNoFaster) {
  const body::RobotData& data = body::NaoData();
  const ModelOptions model;
  const ServoOptions servo;
  const body::JointData& knee = data.joints[Index(Joint::kLKneePitch)];
  const body::Vec3 p_KA = data.joints[Index(Joint::kLAnklePitch)].p_PJ;  // ankle from the knee
  // J = tibia + ankle + foot about the knee axis + the reflected rotor inertia
  const double J_links = InertiaAboutAxis(data, {Link::kLTibia, Link::kLAnkle, Link::kLFoot},
                                          {{0, 0, 0}, p_KA, p_KA}, knee.axis);
  const double J = J_links + JointArmature(knee);
  // the arithmetic, for the record: J = 0.0043 (armature 2.5e-7 * 130.85^2) + 0.0060 (links)
  EXPECT_NEAR(J, 0.0103, 0.0005);
  const ServoParams p =
      ComputeServoParams(data, model, servo, RobotVariation{})[Index(Joint::kLKneePitch)];
  EXPECT_NEAR(p.tau_stall, 5.95, 0.01);                    // 0.7 * 8.505 N m
  const double step = 10.0 * servo.saturation_error_legs;  // 1 rad
  // tm = J w0 / tau_max = 12 ms; 0.9 rad at no more than w0 takes at least 129 ms: t_min ~ 141 ms
  // without friction; the gear friction (1.5 % Coulomb, 2 % viscous) adds about 3 %
  const double t_min = FastestTimeWithFriction(0.9 * step, J, p);
  const StepResult r = RunStep(Joint::kLKneePitch, 0.0, step, false, 0.5);
  ASSERT_GT(r.t90, 0.0) << "never reached 90 %";
  std::printf("knee: J %.5f kg m^2, t90 %.3f s, motor bound %.4f s\n", J, r.t90, t_min);
  // the simulated servo follows the limit curve. Tolerances: the 2 ms resolution of the check
  // (late by up to one step); the integrator can be early by up to two steps (the torque uses the
  // speed at the start of the step, the position update the speed at its end); 2 % for the
  // ankle's inertial coupling
  EXPECT_GE(r.t90, t_min - 2 * model.timestep) << "faster than the motor allows";
  EXPECT_LE(r.t90, 1.02 * t_min + model.timestep) << "t_min " << t_min;
}

// HeadYaw turns about z: no gravity torque, so gravity stays on. A 2 rad step (10 e_sat).
GTEST_TEST(ServoTest, HeadYawStepReaches90PercentAsFastAsTheMotorAllows) {
  const body::RobotData& data = body::NaoData();
  const ModelOptions model;
  const ServoOptions servo;
  const body::JointData& yaw = data.joints[Index(Joint::kHeadYaw)];
  const double J =
      InertiaAboutAxis(data, {Link::kNeck, Link::kHead}, {{0, 0, 0}, {0, 0, 0}}, yaw.axis) +
      JointArmature(yaw);
  const double step = 10.0 * servo.saturation_error_head;
  const double t_min = FastestTimeWithFriction(
      0.9 * step, J,
      ComputeServoParams(data, model, servo, RobotVariation{})[Index(Joint::kHeadYaw)]);
  const StepResult r = RunStep(Joint::kHeadYaw, -0.5 * step, 0.5 * step, true, 0.8);
  ASSERT_GT(r.t90, 0.0);
  std::printf("head yaw: J %.5f kg m^2, t90 %.3f s, motor bound %.4f s\n", J, r.t90, t_min);
  // tolerances as for the knee
  EXPECT_GE(r.t90, t_min - 2 * model.timestep);
  EXPECT_LE(r.t90, 1.02 * t_min + model.timestep) << "t_min " << t_min;
}

// One motor drives both HipYawPitch joints: the right one follows the left during a fast step
// with gravity on (the legs hang from the fixed torso).
GTEST_TEST(ServoTest, CoupledHipStaysCoupledDuringAStep) {
  const StepResult r = RunStep(Joint::kLHipYawPitch, 0.0, -0.6, true, 0.6);
  ASSERT_GT(r.t90, 0.0);
  std::printf("hip yaw-pitch step: t90 %.3f s, max |q_R - q_L| %.2e rad\n", r.t90, r.coupling_max);
  // the soft equality constraint (time constant 4 ms) yields about 0.7 mrad while the motor
  // accelerates both legs at full torque: it must stay below one 12-bit encoder step (1.53 mrad),
  // which the robot's own sensors could not resolve
  EXPECT_LT(r.coupling_max, 2.0 * 3.14159265358979 / 4096.0);
}

// A fixed-torso robot without gravity, no latency, one physics step per cycle, every joint held at
// 0 with stiffness 1, the LKneePitch at stiffness `knee_stiffness` with its target `knee_target`.
// Returns the knee angle after `duration` [rad].
double KneeAfter(const RobotVariation& v, double knee_target, double knee_stiffness,
                 double duration, std::vector<double>* trace = nullptr) {
  SimOptions o;
  o.model.fixed_base = true;
  o.model.gravity = false;
  o.cycle_s = o.model.timestep;
  o.latency = {0, 0};
  o.variation = v;
  Simulator sim(o);
  LolaJointArray stiffness{};
  stiffness.fill(1.0);
  stiffness[Index(Joint::kLKneePitch)] = knee_stiffness;
  sim.Reset(JointArray{}, stiffness);
  LolaJointArray target{};
  target[Index(Joint::kLKneePitch)] = knee_target;
  const int steps = static_cast<int>(std::lround(duration / o.cycle_s));
  for (int k = 0; k < steps; ++k) {
    sim.Step(target, stiffness);
    if (trace != nullptr) trace->push_back(sim.ground_truth().q[Index(Joint::kLKneePitch)]);
  }
  return sim.ground_truth().q[Index(Joint::kLKneePitch)];
}

// Gear friction: a motor torque below the breakaway (Coulomb) torque moves nothing; above it the
// joint turns. The stiffness caps the motor's torque at s tau_stall (the duty is saturated).
GTEST_TEST(ServoTest, NoMotionBelowTheBreakawayTorque) {
  const ServoParams p = ComputeServoParams(body::NaoData(), ModelOptions{}, ServoOptions{},
                                           RobotVariation{})[Index(Joint::kLKneePitch)];
  const double below = 0.8 * p.coulomb / p.tau_stall, above = 1.5 * p.coulomb / p.tau_stall;
  const double q_below = KneeAfter(RobotVariation{}, 1.0, below, 1.0);
  const double q_above = KneeAfter(RobotVariation{}, 1.0, above, 1.0);
  std::printf("knee: F_c %.4f N m; after 1 s at 0.8 F_c %.2e rad, at 1.5 F_c %.3f rad\n", p.coulomb,
              q_below, q_above);
  // MuJoCo's friction loss is a soft constraint (impedance 0.99): the creep below the breakaway
  // torque stays under a tenth of one encoder step (1.5 mrad) in a second
  EXPECT_LT(std::abs(q_below), 0.1 * 2.0 * M_PI / 4096.0);
  // above it: the net torque 0.5 F_c accelerates J ~ 0.0103 kg m^2 until the back-EMF balances
  // it; after 1 s the knee has turned far more than the creep: at least 0.1 rad
  EXPECT_GT(q_above, 0.1);
}

// The dead band: with play b the motor first crosses b/2 alone (the joint, held by its friction,
// does not move), in the free motor's time theta(t) = u w0 (t - tm (1 - exp(-t / tm))) = b / 2.
GTEST_TEST(ServoTest, TheJointWaitsWhileTheMotorCrossesTheDeadBand) {
  RobotVariation v;
  const double b = 0.06;
  v.backlash_rad[Index(Joint::kLKneePitch)] = b;
  const ServoParams p = ComputeServoParams(body::NaoData(), ModelOptions{}, ServoOptions{},
                                           v)[Index(Joint::kLKneePitch)];
  const double target = 0.03;  // duty 0.3
  const double u = target / p.e_sat;
  const double w_inf = u * p.no_load_speed, tm = p.armature * p.no_load_speed / p.tau_stall;
  double t_cross = 0.0;
  {
    double lo = 0.0, hi = 1.0;
    for (int i = 0; i < 100; ++i) {
      const double c = 0.5 * (lo + hi);
      (w_inf * (c - tm * (1.0 - std::exp(-c / tm))) < 0.5 * b ? lo : hi) = c;
    }
    t_cross = lo;
  }
  std::vector<double> q;
  KneeAfter(v, target, 1.0, 0.2, &q);
  // the first step at which the joint has moved by more than 1e-5 rad
  int first = -1;
  for (std::size_t k = 0; k < q.size(); ++k) {
    if (std::abs(q[k]) > 1e-5) {
      first = static_cast<int>(k);
      break;
    }
  }
  ASSERT_GE(first, 0) << "the joint never moved";
  const double t_moved = 0.002 * (first + 1);
  std::printf("dead band %.3f rad: motor crosses in %.4f s (analytic), joint moves at %.3f s\n", b,
              t_cross, t_moved);
  // the joint starts within one physics step after the crossing (explicit integration)
  EXPECT_GE(t_moved, t_cross);
  EXPECT_LE(t_moved, t_cross + 2 * 0.002);
  // and then goes to the target
  EXPECT_NEAR(q.back(), target, 0.01);
}

// Backlash 0 is the plain servo: a tiny play gives the same motion as none (continuity), and 0
// gives exactly the motion of a robot whose variation was never touched.
GTEST_TEST(ServoTest, ZeroBacklashIsThePlainServo) {
  std::vector<double> plain, zero, tiny;
  KneeAfter(RobotVariation{}, 0.5, 1.0, 0.3, &plain);
  RobotVariation v0;
  v0.backlash_rad[Index(Joint::kLKneePitch)] = 0.0;
  KneeAfter(v0, 0.5, 1.0, 0.3, &zero);
  RobotVariation v1;
  v1.backlash_rad[Index(Joint::kLKneePitch)] = 1e-7;
  KneeAfter(v1, 0.5, 1.0, 0.3, &tiny);
  ASSERT_EQ(plain.size(), tiny.size());
  double dev = 0.0;
  for (std::size_t k = 0; k < plain.size(); ++k) {
    EXPECT_EQ(plain[k], zero[k]);
    dev = std::max(dev, std::abs(plain[k] - tiny[k]));
  }
  std::printf("max |q(b = 1e-7) - q(b = 0)| = %.2e rad\n", dev);
  // the play itself (1e-7) plus one step of armature switching: well below an encoder step
  EXPECT_LT(dev, 1e-4);
}

// servo_strength_scale k on the simulated joint: a saturated step's fastest curve uses k tau_stall
// and w0 / k (the knee step as above, at k = 0.6: less torque, but a higher no-load speed, so
// that a large step of a light shank is faster).
GTEST_TEST(ServoTest, AWeakerMotorFollowsTheScaledMotorCurve) {
  RobotVariation v;
  v.servo_strength_scale[Index(Joint::kLKneePitch)] = 0.6;
  const ServoParams p = ComputeServoParams(body::NaoData(), ModelOptions{}, ServoOptions{},
                                           v)[Index(Joint::kLKneePitch)];
  std::vector<double> q;
  KneeAfter(v, 1.0, 1.0, 1.0, &q);
  double t90 = -1.0;
  for (std::size_t k = 0; k < q.size(); ++k) {
    if (q[k] >= 0.9) {
      t90 = 0.002 * (k + 1);
      break;
    }
  }
  const body::RobotData& data = body::NaoData();
  const body::Vec3 p_KA = data.joints[Index(Joint::kLAnklePitch)].p_PJ;
  const double J =
      InertiaAboutAxis(data, {Link::kLTibia, Link::kLAnkle, Link::kLFoot}, {{0, 0, 0}, p_KA, p_KA},
                       data.joints[Index(Joint::kLKneePitch)].axis) +
      p.armature;
  const double t_min = FastestTimeWithFriction(0.9, J, p);
  std::printf("knee at strength 0.6: t90 %.3f s, motor bound %.4f s\n", t90, t_min);
  ASSERT_GT(t90, 0.0);
  EXPECT_GE(t90, t_min - 2 * 0.002);
  EXPECT_LE(t90, 1.02 * t_min + 0.002);
}

// The current the torque needs: a knee held against a load reports |tau| i_stall / tau_stall.
GTEST_TEST(ServoTest, TheReportedCurrentIsTheTorqueOverTheTorqueConstant) {
  SimOptions o;
  o.model.fixed_base = true;
  o.cycle_s = o.model.timestep;
  o.latency = {0, 0};
  Simulator sim(o);
  LolaJointArray stiffness{};
  stiffness.fill(1.0);
  JointArray q{};
  q[Index(Joint::kLKneePitch)] = 1.0;  // the shank sticks out backwards: gravity loads the knee
  sim.Reset(q, stiffness);
  const LolaJointArray target = ToLola(q);
  for (int k = 0; k < 500; ++k) sim.Step(target, stiffness);
  const int a = sim.index().actuator_id[Index(Joint::kLKneePitch)];
  const double tau = sim.data()->ctrl[a];
  const ServoParams& p = sim.servo_params()[Index(Joint::kLKneePitch)];
  EXPECT_GT(std::abs(tau), 0.1);
  EXPECT_NEAR(sim.joint_current_a()[Index(Joint::kLKneePitch)], std::abs(tau) * p.amps_per_nm,
              1e-6);
}

}  // namespace
}  // namespace lipmwalk::sim

namespace lipmwalk::sim {
namespace {

// The joints' viscous gear friction b (ServoParams::viscous; an explicit torque -b qd each physics
// step, src/sim/simulator.cc) takes the kinetic energy it should: head and arms coasting with the
// current cut (stiffness 0: no motor torque; no Coulomb friction off the legs; no gravity, torso
// fixed, inside the joint limits) lose sum_j b_j qd_j^2 dt over the steps (speeds at each step's
// start), to 2 %: the semi-implicit Euler step's own energy error at 2 ms (0.8 % here, 0.9 % with
// MuJoCo's implicit damping instead, measured).
GTEST_TEST(ServoTest, ViscousFrictionTakesBTimesSpeedSquaredFromCoastingJoints) {
  SimOptions o;
  o.model.fixed_base = true;
  o.model.gravity = false;
  o.cycle_s = o.model.timestep;
  o.latency = {0, 0};
  Simulator sim(o);
  const mjModel* m = sim.model();
  const mjData* d = sim.data();
  LolaJointArray stiffness{};
  stiffness.fill(1.0);
  // elbows bent inside their limits (the elbow rolls' range ends short of 0)
  JointArray q0{};
  q0[Index(Joint::kLElbowRoll)] = -0.6;
  q0[Index(Joint::kRElbowRoll)] = 0.6;
  sim.Reset(q0, stiffness);
  LolaJointArray target = ToLola(q0);
  const std::vector<Joint> moving = {Joint::kHeadYaw, Joint::kLShoulderPitch, Joint::kRShoulderRoll,
                                     Joint::kLWristYaw};
  const std::vector<double> goal = {0.6, -0.5, -0.4, 0.6};
  for (std::size_t i = 0; i < moving.size(); ++i) target[Index(moving[i])] = goal[i];
  for (int k = 0; k < 40; ++k) sim.Step(target, stiffness);  // 80 ms: under way
  // every head and arm joint coasts (the legs hang still from the fixed torso, decoupled)
  for (int j = 0; j < kNumLolaJoints; ++j) {
    const JointGroup g = GroupOf(static_cast<Joint>(j));
    if (g == JointGroup::kHead || g == JointGroup::kArm) stiffness[j] = 0.0;
  }
  const auto kinetic = [&] {
    std::vector<mjtNum> mv(m->nv);
    mj_mulM(m, d, mv.data(), d->qvel);
    double e = 0.0;
    for (int i = 0; i < m->nv; ++i) e += 0.5 * d->qvel[i] * mv[i];
    return e;
  };
  const double e0 = kinetic();
  double dissipated = 0.0;
  for (int k = 0; k < 50; ++k) {  // 100 ms coasting
    for (int j = 0; j < kNumLolaJoints; ++j) {
      const int dof = sim.index().dof_adr[j];
      if (dof >= 0) dissipated += sim.servo_params()[j].viscous * d->qvel[dof] * d->qvel[dof];
    }
    sim.Step(target, stiffness);
  }
  dissipated *= m->opt.timestep;
  const double e1 = kinetic();
  std::printf("kinetic energy %.6g -> %.6g J, viscous dissipation %.6g J\n", e0, e1, dissipated);
  ASSERT_GT(dissipated, 0.02 * e0);  // a measurable share of the energy
  EXPECT_NEAR(e0 - e1, dissipated, 0.02 * dissipated);
}

}  // namespace
}  // namespace lipmwalk::sim
