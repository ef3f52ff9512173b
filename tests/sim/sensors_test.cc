#include "sim/sensors.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "core/body/nao_data.h"
#include "sim/simulator.h"
#include "sim/stand_controller.h"

namespace lipmwalk::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::array<body::Vec3, 4> LeftFsrs() {
  const body::RobotData& d = body::NaoData();
  return {d.p_AFsr[0], d.p_AFsr[1], d.p_AFsr[2], d.p_AFsr[3]};
}

GTEST_TEST(SensorsTest, FootForceSplitSumsToTheForceAndReproducesTheCop) {
  const std::array<body::Vec3, 4> fsr = LeftFsrs();
  // the rectangle of the bilinear weights: mean edges of the FSR layout
  const double x_front = 0.5 * (fsr[0][0] + fsr[1][0]), x_rear = 0.5 * (fsr[2][0] + fsr[3][0]);
  const double y_left = 0.5 * (fsr[0][1] + fsr[2][1]), y_right = 0.5 * (fsr[1][1] + fsr[3][1]);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector2d cop(x_rear + u(rng) * (x_front - x_rear),
                              y_right + u(rng) * (y_left - y_right));
    const double force = 60.0 * u(rng);
    const std::array<double, 4> f = DistributeFootForce(force, cop, fsr);
    // corners of the rectangle in FSR order FL, FR, RL, RR
    const Eigen::Vector2d corner[4] = {
        {x_front, y_left}, {x_front, y_right}, {x_rear, y_left}, {x_rear, y_right}};
    double sum = 0.0;
    Eigen::Vector2d moment = Eigen::Vector2d::Zero();
    for (int k = 0; k < 4; ++k) {
      EXPECT_GE(f[k], 0.0);
      sum += f[k];
      moment += f[k] * corner[k];
    }
    // exact up to rounding
    EXPECT_NEAR(sum, force, 1e-12);
    if (force > 1e-3) {
      EXPECT_LT((moment / sum - cop).norm(), 1e-12);
    }
  }
}

GTEST_TEST(SensorsTest, ACopOutsideTheFsrRectangleIsClippedToItsEdge) {
  const std::array<body::Vec3, 4> fsr = LeftFsrs();
  // far in front, centred: the two front sensors share everything
  const std::array<double, 4> front = DistributeFootForce(10.0, {0.5, 0.003}, fsr);
  EXPECT_NEAR(front[0] + front[1], 10.0, 1e-12);
  EXPECT_EQ(front[2], 0.0);
  EXPECT_EQ(front[3], 0.0);
  // far behind and outside (left): all on RearLeft
  const std::array<double, 4> rear_left = DistributeFootForce(10.0, {-0.5, 0.5}, fsr);
  EXPECT_NEAR(rear_left[2], 10.0, 1e-12);
  // no force, no reading; a negative force is no force
  for (double f : DistributeFootForce(-3.0, {0.0, 0.0}, fsr)) EXPECT_EQ(f, 0.0);
}

GTEST_TEST(SensorsTest, TorsoAnglesAreRollAndPitchOfGravity) {
  const auto R = [](double yaw, double pitch, double roll) {
    return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
        .toRotationMatrix();
  };
  // Z-Y-X Euler angles: yaw never shows, roll and pitch come back exactly
  for (double yaw : {0.0, 1.0, -2.5}) {
    const std::array<double, 2> a = TorsoAngles(R(yaw, 0.3, -0.2));
    EXPECT_NEAR(a[0], -0.2, 1e-12);
    EXPECT_NEAR(a[1], 0.3, 1e-12);
  }
  // leaning forward (about +y) is a positive pitch
  EXPECT_GT(TorsoAngles(R(0.0, 0.1, 0.0))[1], 0.0);
  EXPECT_NEAR(TorsoAngles(Eigen::Matrix3d::Identity())[0], 0.0, 1e-15);
}

GTEST_TEST(SensorsTest, NoiseIsSeededBoundedAndQuantized) {
  SensorFrame truth;
  for (int j = 0; j < kNumLolaJoints; ++j) truth.joint_position[j] = 0.01 * j - 0.1;
  truth.fsr.fill(0.5);
  // no noise: the identity
  SensorNoiseModel none(NoNoise(), 1);
  const SensorFrame same = none.Corrupt(truth);
  EXPECT_EQ(same.joint_position, truth.joint_position);
  EXPECT_EQ(same.accelerometer, truth.accelerometer);
  EXPECT_EQ(same.fsr, truth.fsr);
  // the same seed gives the same sequence, another seed another one
  SensorNoiseModel a(DefaultNoise(), 42), b(DefaultNoise(), 42), c(DefaultNoise(), 43);
  for (int i = 0; i < 10; ++i) {
    const SensorFrame fa = a.Corrupt(truth), fb = b.Corrupt(truth), fc = c.Corrupt(truth);
    EXPECT_EQ(fa.gyroscope, fb.gyroscope);
    EXPECT_EQ(fa.fsr, fb.fsr);
    EXPECT_NE(fa.gyroscope, fc.gyroscope);
    // the 12-bit encoder step; quantisation moves an angle by at most half a step
    const double lsb = 2.0 * kPi / 4096.0;
    for (int j = 0; j < kNumLolaJoints; ++j) {
      if (j == Index(Joint::kLHand) || j == Index(Joint::kRHand)) continue;
      const double steps = fa.joint_position[j] / lsb;
      EXPECT_NEAR(steps, std::round(steps), 1e-9);
      EXPECT_LE(std::abs(fa.joint_position[j] - truth.joint_position[j]), 0.5 * lsb + 1e-12);
    }
    for (double f : fa.fsr) EXPECT_GE(f, 0.0);
  }
}

GTEST_TEST(SensorsTest, AStandingRobotMeasuresGravityItsWeightAndNoRotation) {
  SimOptions o;        // no noise
  o.latency = {0, 0};  // the frame is the current state
  Simulator sim(o);
  const StandPosture p =
      ComputeStandPosture(sim.model(), sim.index(), sim.robot_data(), StandPostureSpec{});
  sim.Reset(p.q, StandStiffness());
  const LolaJointArray target = ToLola(p.q);
  // 3 s: the whole body's slow rocking on the servos and contacts settles within about 2 s
  for (int k = 0; k < 250; ++k) sim.Step(target, StandStiffness());
  const SensorFrame& f = sim.frame();
  // at rest: specific force +g along z of T, small x (the torso leans by the servo sag only)
  EXPECT_NEAR(f.accelerometer[2], 9.81, 0.02);
  EXPECT_NEAR(f.accelerometer[0], 0.0, 0.1);
  EXPECT_NEAR(f.accelerometer[1], 0.0, 0.02);
  for (double w : f.gyroscope) EXPECT_NEAR(w, 0.0, 1e-3);
  // torso angles consistent with the accelerometer's gravity direction (0.1 mrad at rest)
  EXPECT_NEAR(f.torso_angles[1], std::atan2(-f.accelerometer[0], f.accelerometer[2]), 1e-3);
  // FSRs: the robot's weight in kg, within 1 % (the contact solver's residual), split about evenly
  double total = 0.0, left = 0.0;
  for (int i = 0; i < 8; ++i) {
    total += f.fsr[i];
    if (i < 4) left += f.fsr[i];
  }
  EXPECT_NEAR(total, sim.robot_data().total_mass, 0.01 * sim.robot_data().total_mass);
  EXPECT_NEAR(left / total, 0.5, 0.05);
  // joints: the measured angles are the true ones
  for (int j = 0; j < kNumLolaJoints; ++j) {
    EXPECT_EQ(f.joint_position[j], sim.ground_truth().q[j]) << JointName(Joint(j));
  }
}

// An IMU mounted tilted by (roll, pitch): upright, it reads exactly the tilt; the accelerometer and
// the gyro are the torso-frame vectors in the tilted frame.
GTEST_TEST(SensorsTest, ATiltedImuSeesTheTorsoThroughItsMount) {
  const std::array<double, 2> tilt = {0.02, -0.03};
  SensorFrame f;
  f.accelerometer = {0.0, 0.0, 9.81};
  f.gyroscope = {0.1, 0.0, 0.0};  // rolling about T's x
  f.torso_angles = {0.0, 0.0};
  TiltImu(tilt, &f);
  EXPECT_NEAR(f.torso_angles[0], tilt[0], 1e-15);
  EXPECT_NEAR(f.torso_angles[1], tilt[1], 1e-15);
  // gravity's up direction in I = R_y(p) R_x(r) is (-sin p, sin r cos p, cos r cos p)
  EXPECT_NEAR(f.accelerometer[0], -9.81 * std::sin(tilt[1]), 1e-12);
  EXPECT_NEAR(f.accelerometer[1], 9.81 * std::sin(tilt[0]) * std::cos(tilt[1]), 1e-12);
  EXPECT_NEAR(f.accelerometer[2], 9.81 * std::cos(tilt[0]) * std::cos(tilt[1]), 1e-12);
  // the torso angles stay consistent with the accelerometer's gravity (as the fused angles are)
  EXPECT_NEAR(f.torso_angles[1],
              std::atan2(-f.accelerometer[0], std::hypot(f.accelerometer[1], f.accelerometer[2])),
              1e-12);
  const Eigen::Vector3d w_I = ImuMountRotation(tilt).transpose() * Eigen::Vector3d(0.1, 0.0, 0.0);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(f.gyroscope[k], w_I[k], 1e-15);
  EXPECT_NEAR(std::hypot(f.gyroscope[0], std::hypot(f.gyroscope[1], f.gyroscope[2])), 0.1, 1e-15);
  // a leaning torso: the angles are those of R_WT R_TI
  SensorFrame g;
  g.torso_angles = {0.1, 0.2};
  TiltImu(tilt, &g);
  const std::array<double, 2> expected =
      TorsoAngles(ImuMountRotation({0.1, 0.2}) * ImuMountRotation(tilt));
  EXPECT_NEAR(g.torso_angles[0], expected[0], 1e-15);
  EXPECT_NEAR(g.torso_angles[1], expected[1], 1e-15);
  // no tilt: nothing changes
  SensorFrame h = g;
  TiltImu({0.0, 0.0}, &h);
  EXPECT_EQ(h.torso_angles, g.torso_angles);
  EXPECT_EQ(h.accelerometer, g.accelerometer);
}

GTEST_TEST(SensorsTest, EncoderOffsetsAddToTheJointsButNotToTheHands) {
  SensorFrame f;
  for (int j = 0; j < kNumLolaJoints; ++j) f.joint_position[j] = 0.1 * j;
  LolaJointArray offset{};
  for (int j = 0; j < kNumLolaJoints; ++j) offset[j] = 0.001 * (j + 1);
  AddEncoderOffsets(offset, &f);
  for (int j = 0; j < kNumLolaJoints; ++j) {
    const bool hand = j == Index(Joint::kLHand) || j == Index(Joint::kRHand);
    EXPECT_DOUBLE_EQ(f.joint_position[j], 0.1 * j + (hand ? 0.0 : offset[j])) << j;
  }
}

}  // namespace
}  // namespace lipmwalk::sim
