#include "sim/simulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "sim/stand_controller.h"

namespace lipmwalk::sim {
namespace {

// A simulator with the robot standing in the stand posture.
struct Standing {
  explicit Standing(const SimOptions& o) : sim(o) {
    const StandPosture p =
        ComputeStandPosture(sim.model(), sim.index(), sim.robot_data(), StandPostureSpec{});
    target = ToLola(p.q);
    stiffness = StandStiffness();
    sim.Reset(p.q, stiffness);
  }
  Simulator sim;
  LolaJointArray target{};
  LolaJointArray stiffness{};
};

GTEST_TEST(SimulatorTest, TheCycleMustBeAWholeMultipleOfThePhysicsStep) {
  SimOptions o;
  o.cycle_s = 0.012;
  EXPECT_EQ(Simulator(o).steps_per_cycle(), 6);
  o.cycle_s = 0.010;
  EXPECT_EQ(Simulator(o).steps_per_cycle(), 5);
  o.cycle_s = 0.011;
  EXPECT_THROW(Simulator{o}, std::invalid_argument);
  o.cycle_s = 0.012;
  o.latency.sensor_frames = -1;
  EXPECT_THROW(Simulator{o}, std::invalid_argument);
}

GTEST_TEST(SimulatorTest, DefaultLatencyIsAbout40msFromCommandToMeasurement) {
  const LatencyOptions v6 = DefaultLatency(0.012);
  EXPECT_EQ(v6.actuator_frames, 1);
  EXPECT_EQ(v6.sensor_frames, 1);
  const LatencyOptions v5 = DefaultLatency(0.010);
  EXPECT_EQ(v5.actuator_frames, 2);
  EXPECT_EQ(v5.sensor_frames, 1);
  for (double cycle : {0.010, 0.012}) {
    const LatencyOptions l = DefaultLatency(cycle);
    const double total = (l.actuator_frames + l.sensor_frames + 1) * cycle;
    // the nearest whole number of cycles to 40 ms
    EXPECT_LE(std::abs(total - 0.040), 0.5 * cycle) << cycle;
  }
}

// A HeadYaw step commanded at cycle k0 first shows in the frame of cycle k0 + N_a + N_s + 1.
GTEST_TEST(SimulatorTest, ACommandShowsInTheFramesAfterTheActuatorAndSensorDelays) {
  for (const LatencyOptions lat :
       {LatencyOptions{0, 0}, LatencyOptions{1, 1}, LatencyOptions{2, 1}, LatencyOptions{0, 3}}) {
    SimOptions o;
    o.latency = lat;
    Standing s(o);
    const int head = Index(Joint::kHeadYaw);
    const double before = s.sim.frame().joint_position[head];
    constexpr int k0 = 10;
    int k_response = -1;
    for (int k = 0; k < 30 && k_response < 0; ++k) {
      // 0.1 mrad: far above the still robot's drift, far below one cycle of servo motion
      if (std::abs(s.sim.frame().joint_position[head] - before) > 1e-4) k_response = k;
      EXPECT_NEAR(s.sim.frame().time, k * o.cycle_s, 1e-9);
      LolaJointArray target = s.target;
      if (k >= k0) target[head] += 0.3;
      s.sim.Step(target, s.stiffness);
    }
    EXPECT_EQ(k_response - k0, lat.actuator_frames + lat.sensor_frames + 1)
        << "N_a " << lat.actuator_frames << " N_s " << lat.sensor_frames;
  }
}

// With gear play the gears' engagement (and so the armature in the mass matrix) is decided at the
// end of a physics step for the command of the coming one, which the delay lines already hold:
// one MuJoCo position stage (mj_step1) per physics step. A robot without actuator delay, fed the
// same commands one cycle later by the caller, applies the same command at every physics step
// but cannot foresee it at a cycle's start, and decides its gears again there (a second mj_step1
// where an armature changed): the motion must be the same, at more cost. Not bit for bit: the
// second mj_step1 after an armature change leaves rounding differences (1e-15 rad/s after 0.5 s
// here, measured); 1e-9 (rad, rad/s, m) is far above those and far below any motion that matters
// (an encoder step is 1.5e-3 rad).
GTEST_TEST(SimulatorTest, ForeseenGearCommandsSaveThePositionStageAndKeepTheMotion) {
  SimOptions foreseen;
  foreseen.latency = LatencyOptions{1, 1};
  for (const Joint j : kLeftLegJoints) foreseen.variation.backlash_rad[Index(j)] = 0.0244;
  for (const Joint j : kRightLegJoints) {
    if (j != Joint::kRHipYawPitch) foreseen.variation.backlash_rad[Index(j)] = 0.0244;
  }
  SimOptions unforeseen = foreseen;
  unforeseen.latency = LatencyOptions{0, 1};
  Standing a(foreseen), b(unforeseen);
  LolaJointArray delayed = a.target;  // b's command: a's of the cycle before (the reset's first)
  for (int k = 0; k < 120; ++k) {
    // the leg pitch joints swing +-0.06 rad at 2 Hz: the servo torques change sign, the gears
    // open and close
    LolaJointArray target = a.target;
    const double swing = 0.06 * std::sin(2.0 * M_PI * 2.0 * k * foreseen.cycle_s);
    for (const Joint j : {Joint::kLHipPitch, Joint::kLKneePitch, Joint::kLAnklePitch,
                          Joint::kRHipPitch, Joint::kRKneePitch, Joint::kRAnklePitch}) {
      target[Index(j)] += swing;
    }
    a.sim.Step(target, a.stiffness);
    b.sim.Step(delayed, b.stiffness);
    delayed = target;
  }
  ASSERT_EQ(a.sim.physics_steps(), b.sim.physics_steps());
  EXPECT_EQ(a.sim.position_stages(), a.sim.physics_steps());
  // the unforeseen commands did change armatures at cycle starts (the case this test is about)
  EXPECT_GT(b.sim.position_stages(), b.sim.physics_steps());
  for (int i = 0; i < a.sim.model()->nq; ++i) {
    EXPECT_NEAR(a.sim.data()->qpos[i], b.sim.data()->qpos[i], 1e-9) << "qpos " << i;
  }
  for (int i = 0; i < a.sim.model()->nv; ++i) {
    EXPECT_NEAR(a.sim.data()->qvel[i], b.sim.data()->qvel[i], 1e-9) << "qvel " << i;
  }
}

// With gravity off and the feet leaving the floor, only the push changes the robot's momentum:
// M v_C = impulse.
GTEST_TEST(SimulatorTest, APushChangesTheMomentumByItsImpulse) {
  SimOptions o;
  o.model.gravity = false;
  Standing s(o);
  const Push push{0.1, {0.3, -0.2, 1.0}, 0.1};
  s.sim.SetPushes({push});
  const double mass = s.sim.robot_data().total_mass;
  const Eigen::Vector3d c_start = s.sim.ground_truth().p_WC;
  for (int k = 0; k < 5; ++k) s.sim.Step(s.target, s.stiffness);  // until t = 0.06: no push yet
  const Eigen::Vector3d c0 = s.sim.ground_truth().p_WC;
  // at rest without gravity the robot stays put (0.1 mm)
  EXPECT_LT((c0 - c_start).norm(), 1e-4);
  for (int k = 0; k < 30; ++k) s.sim.Step(s.target, s.stiffness);  // past t = 0.2
  const Eigen::Vector3d c1 = s.sim.ground_truth().p_WC;
  const double t1 = s.sim.time();
  for (int k = 0; k < 10; ++k) s.sim.Step(s.target, s.stiffness);
  const Eigen::Vector3d v = (s.sim.ground_truth().p_WC - c1) / (s.sim.time() - t1);
  for (int k = 0; k < 3; ++k) {
    // exact up to the contact of the first steps (the soles start on the floor): 2 % of the
    // largest component, 1 N s
    EXPECT_NEAR(mass * v[k], push.impulse[k], 0.02) << k;
  }
  EXPECT_GT(c1.z(), c0.z());
}

GTEST_TEST(SimulatorTest, ACollapsingRobotOverflowsNoContactOrConstraintBuffer) {
  Standing s(SimOptions{});
  const LolaJointArray limp{};  // stiffness 0: the robot falls over
  for (int k = 0; k < 250; ++k) s.sim.Step(s.target, limp);
  EXPECT_LT(s.sim.ground_truth().p_WT.z(), 0.2);  // it did collapse
  EXPECT_EQ(s.sim.warning_count(mjWARN_CONTACTFULL), 0);
  EXPECT_EQ(s.sim.warning_count(mjWARN_CNSTRFULL), 0);
  for (int w = 0; w < mjNWARNING; ++w) EXPECT_EQ(s.sim.warning_count(w), 0) << w;
}

GTEST_TEST(SimulatorTest, ResetPutsTheSolesOnTheFloorAtRest) {
  Standing s(SimOptions{});
  const GroundTruth& gt = s.sim.ground_truth();
  EXPECT_EQ(s.sim.time(), 0.0);
  EXPECT_NEAR(gt.p_WT.x(), 0.0, 1e-12);
  EXPECT_NEAR(gt.p_WT.y(), 0.0, 1e-12);
  EXPECT_TRUE(gt.R_WT.isIdentity(1e-12));
  // the stand posture's CoM is 262 mm above the soles, and the soles are on the floor
  EXPECT_NEAR(gt.p_WC.z(), 0.262, 1e-6);
  EXPECT_EQ(s.sim.applied_target(), s.target);
}

}  // namespace
}  // namespace lipmwalk::sim
