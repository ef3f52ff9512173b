#include "core/engine/sense.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <random>

#include "core/observer/slow_loop.h"

namespace lipmwalk::engine {
namespace {

const body::BodyModel& Model() {
  static const body::BodyModel model = body::MakeBodyModel();
  return model;
}

SensorFallback Fallback() {
  SensorFallback f;
  f.q.fill(0.0);
  f.roll = 0.01;
  f.pitch = -0.02;
  f.last_time = 1.0;
  return f;
}

// With the torso orientation that makes a sole level, the measured CoM is the CoM in that sole's
// frame, whatever the yaw: two routes through the kinematics agree.
GTEST_TEST(SenseTest, MeasuredComEqualsComInTheLevelSoleFrame) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (int n = 0; n < 200; ++n) {
    JointArray q{};
    for (Joint j : kLeftLegJoints) q[Index(j)] = u(rng);
    for (Joint j : kRightLegJoints) q[Index(j)] = u(rng);
    q[Index(Joint::kLKneePitch)] += 0.8;
    q[Index(Joint::kRKneePitch)] += 0.8;
    q[Index(Joint::kRHipYawPitch)] = q[Index(Joint::kLHipYawPitch)];
    body::LinkPoses poses;
    body::CalcLinkPoses(Model(), q, &poses);
    const Eigen::Vector3d p_TC = body::CalcCenterOfMass(Model(), poses);
    for (body::Side side : {body::Side::kLeft, body::Side::kRight}) {
      const Eigen::Isometry3d X_TS = body::CalcSolePose(Model(), poses, side);
      // R_ST = Rz(yaw) Ry(pitch) Rx(roll): level the sole by that roll and pitch
      const Eigen::Matrix3d R_ST = X_TS.linear().transpose();
      const double pitch = std::asin(-R_ST(2, 0));
      const double roll = std::atan2(R_ST(2, 1), R_ST(2, 2));
      const MeasuredCom m = MeasureCom(Model(), q, roll, pitch);
      const Eigen::Vector3d expected = X_TS.inverse() * p_TC;
      // tolerance: rounding through a few rotations
      EXPECT_LT((m.p_SC[body::Index(side)] - expected).norm(), 1e-12) << n;
      EXPECT_LT((m.p_TC - p_TC).norm(), 1e-15);
    }
  }
}

// Upright zero pose: the CoM is straight above the soles' midpoint by the published height.
GTEST_TEST(SenseTest, ZeroPoseCoMHeightAboveTheSole) {
  JointArray q{};
  const MeasuredCom m = MeasureCom(Model(), q, 0.0, 0.0);
  const body::RobotData& d = body::NaoData();
  EXPECT_NEAR(m.p_SC[0].z(), d.com_height_zero_pose, 1e-4);  // published to 0.1 mm
  EXPECT_NEAR(m.p_SC[0].y() + m.p_SC[1].y(), 2 * d.p_TCm_zero_pose[1], 1e-4);
  EXPECT_NEAR(m.p_SC[0].y() - m.p_SC[1].y(), -0.1, 1e-12);  // soles 100 mm apart
}

// The measured step between the soles: in the zero pose the right sole is the hip distance to the
// right of the left; with both soles level (the torso upright) it is the right sole's position in
// the left sole's frame, wherever the legs place the feet.
GTEST_TEST(SenseTest, MeasuredFeetAreTheRightSoleInTheLeftSolesFrame) {
  const MeasuredCom zero = MeasureCom(Model(), JointArray{}, 0.0, 0.0);
  EXPECT_NEAR(zero.X_LR.x, 0.0, 1e-12);
  EXPECT_NEAR(zero.X_LR.y, -2.0 * Model().leg.hip_offset_y, 1e-12);
  EXPECT_NEAR(zero.X_LR.theta, 0.0, 1e-12);

  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> pitch(-0.4, 0.4);
  for (int n = 0; n < 100; ++n) {
    // hip and ankle pitch cancel: each sole stays level, placed forward or back
    JointArray q{};
    const double hl = pitch(rng), hr = pitch(rng);
    q[Index(Joint::kLHipPitch)] = hl;
    q[Index(Joint::kLAnklePitch)] = -hl;
    q[Index(Joint::kRHipPitch)] = hr;
    q[Index(Joint::kRAnklePitch)] = -hr;
    body::LinkPoses poses;
    body::CalcLinkPoses(Model(), q, &poses);
    const Eigen::Isometry3d X_TL = body::CalcSolePose(Model(), poses, body::Side::kLeft);
    const Eigen::Isometry3d X_TR = body::CalcSolePose(Model(), poses, body::Side::kRight);
    const Eigen::Isometry3d X_LR = X_TL.inverse() * X_TR;
    const MeasuredCom m = MeasureCom(Model(), q, 0.0, 0.0);
    EXPECT_NEAR(m.X_LR.x, X_LR.translation().x(), 1e-12) << n;
    EXPECT_NEAR(m.X_LR.y, X_LR.translation().y(), 1e-12) << n;
    EXPECT_NEAR(m.X_LR.theta, 0.0, 1e-12) << n;
  }
}

GTEST_TEST(SenseTest, InvalidJointTakesTheFallbackAndIsReported) {
  SensorFrame f;
  f.time = 1.012;
  f.joint_position.fill(0.0);
  f.joint_position[Index(Joint::kLKneePitch)] = std::numeric_limits<double>::quiet_NaN();
  f.joint_position[Index(Joint::kRAnkleRoll)] = 3.0;  // far beyond its range
  SensorFallback fb = Fallback();
  fb.q[Index(Joint::kLKneePitch)] = 0.9;
  const CheckedSensors c = CheckSensorFrame(Model(), f, fb);
  EXPECT_EQ(c.q[Index(Joint::kLKneePitch)], 0.9);
  EXPECT_EQ(c.q[Index(Joint::kRAnkleRoll)], 0.0);
  EXPECT_TRUE(c.faults & kFaultJointPosition);
  EXPECT_FALSE(c.faults & kFaultImu);
  for (double v : c.q) EXPECT_TRUE(std::isfinite(v));
}

GTEST_TEST(SenseTest, InvalidImuFallsBackToTheModelOrientation) {
  SensorFrame f;
  f.time = 1.012;
  f.gyroscope[1] = std::numeric_limits<double>::infinity();
  f.torso_angles = {0.3, 0.2};
  const CheckedSensors c = CheckSensorFrame(Model(), f, Fallback());
  EXPECT_FALSE(c.imu_valid);
  EXPECT_TRUE(c.faults & kFaultImu);
  EXPECT_EQ(c.torso_angles[0], 0.01);
  EXPECT_EQ(c.torso_angles[1], -0.02);
  EXPECT_EQ(c.gyroscope[1], 0.0);
}

GTEST_TEST(SenseTest, TimeMustIncrease) {
  SensorFrame f;
  f.time = 1.0;  // equal to the last accepted frame
  EXPECT_TRUE(CheckSensorFrame(Model(), f, Fallback()).faults & kFaultTime);
  f.time = 1.012;
  EXPECT_EQ(CheckSensorFrame(Model(), f, Fallback()).faults, kFaultNone);
}

// The frozen-frame count: bit-identical joints, gyro, accelerometer and torso angles count as a
// repeat whatever the time and the FSRs say; a change of one bit anywhere in them (even -0 for
// +0) starts the count again.
GTEST_TEST(SenseTest, FrameRepeatsCountBitIdenticalFrames) {
  FrameRepeatState state;
  SensorFrame f;
  f.joint_position.fill(0.1);
  f.gyroscope = {0.01, -0.02, 0.1};
  EXPECT_EQ(CountFrameRepeats(f, &state), 0);  // the first frame repeats nothing
  for (int k = 1; k <= 5; ++k) {
    f.time += 0.012;      // time goes on
    f.fsr[k % 8] += 0.1;  // the FSRs are not compared
    EXPECT_EQ(CountFrameRepeats(f, &state), k);
  }
  SensorFrame g = f;
  g.accelerometer[1] = std::nextafter(g.accelerometer[1], 1.0);  // one ulp
  EXPECT_EQ(CountFrameRepeats(g, &state), 0);
  EXPECT_EQ(CountFrameRepeats(g, &state), 1);
  g.joint_position[3] = 0.0;
  EXPECT_EQ(CountFrameRepeats(g, &state), 0);
  g.joint_position[3] = -0.0;  // equal, but not the same bits
  EXPECT_EQ(CountFrameRepeats(g, &state), 0);
  g.torso_angles[0] = 0.2;
  EXPECT_EQ(CountFrameRepeats(g, &state), 0);
  EXPECT_EQ(CountFrameRepeats(g, &state), 1);
}

// A stale frame's measurement is dropped whole: the joints, the IMU and the angles take the
// fallback (the model), the time check stays as it was.
GTEST_TEST(SenseTest, StaleMeasurementTakesTheFallbackEverywhere) {
  SensorFrame f;
  f.time = 1.012;
  f.joint_position.fill(0.05);
  f.gyroscope = {0.0, 0.0, 0.1};
  f.torso_angles = {0.1, 0.05};
  SensorFallback fb = Fallback();
  fb.q.fill(0.2);
  fb.q[Index(Joint::kLHipYawPitch)] = -0.3;
  CheckedSensors c = CheckSensorFrame(Model(), f, fb);
  ASSERT_EQ(c.faults, kFaultNone);
  DiscardStaleMeasurement(fb, &c);
  EXPECT_EQ(c.faults, kFaultFrozenFrame);
  EXPECT_FALSE(c.imu_valid);
  for (int i = 0; i < kNumJoints; ++i) {
    if (i != Index(Joint::kRHipYawPitch)) {
      EXPECT_EQ(c.q[i], fb.q[i]);
    }
  }
  EXPECT_EQ(c.q[Index(Joint::kRHipYawPitch)], -0.3);  // one motor: the left joint's value
  EXPECT_EQ(c.gyroscope[2], 0.0);
  EXPECT_EQ(c.torso_angles[0], fb.roll);
  EXPECT_EQ(c.torso_angles[1], fb.pitch);
}

// The sole tilt of core/observer/slow_loop.h: encoder offsets o on a leg (the servo holds the
// target minus o; the engine reads the target) with that leg's true sole level on the floor. The
// measured sole, from the read angles and the torso's true tilt, is tilted by the offsets' sum,
// roll (hip roll + ankle roll) and pitch (hip pitch + knee + ankle pitch), to first order (the
// hip roll axis leans by the leg's pitch sum, here within 0.05 rad: second-order terms below 2e-3
// rad for 2 degree offsets), whatever the posture, so also whatever the correction adds to the
// targets.
GTEST_TEST(SenseTest, SoleTiltIsTheSumOfTheLegsEncoderOffsets) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  const double o = 0.0349;  // 2 degrees
  struct Offsets {
    double hip_roll, ankle_roll, hip_pitch, knee, ankle_pitch;
  };
  const Offsets cases[] = {{-o, -o, 0, 0, 0}, {o, o, 0, 0, 0}, {o, 0, 0, 0, 0},  {0, -o, 0, 0, 0},
                           {0, 0, 0, -o, -o}, {0, 0, o, o, 0}, {o, -o, o, 0, -o}};
  for (body::Side side : {body::Side::kLeft, body::Side::kRight}) {
    const bool left = side == body::Side::kLeft;
    for (const Offsets& c : cases) {
      for (int n = 0; n < 20; ++n) {
        JointArray q{};  // the true angles: a walking posture, the leg's pitch sum within 0.05
        for (bool l : {true, false}) {
          q[Index(l ? Joint::kLHipRoll : Joint::kRHipRoll)] = u(rng);
          q[Index(l ? Joint::kLHipPitch : Joint::kRHipPitch)] = -0.4 + u(rng);
          q[Index(l ? Joint::kLKneePitch : Joint::kRKneePitch)] = 0.8 + u(rng);
          q[Index(l ? Joint::kLAnklePitch : Joint::kRAnklePitch)] = -0.4 + u(rng);
          q[Index(l ? Joint::kLAnkleRoll : Joint::kRAnkleRoll)] = u(rng);
        }
        body::LinkPoses poses;
        body::CalcLinkPoses(Model(), q, &poses);
        const Eigen::Matrix3d R_ST = body::CalcSolePose(Model(), poses, side).linear().transpose();
        const double pitch = std::asin(-R_ST(2, 0));  // the torso's tilt that levels the sole
        const double roll = std::atan2(R_ST(2, 1), R_ST(2, 2));
        JointArray read = q;
        read[Index(left ? Joint::kLHipRoll : Joint::kRHipRoll)] += c.hip_roll;
        read[Index(left ? Joint::kLAnkleRoll : Joint::kRAnkleRoll)] += c.ankle_roll;
        read[Index(left ? Joint::kLHipPitch : Joint::kRHipPitch)] += c.hip_pitch;
        read[Index(left ? Joint::kLKneePitch : Joint::kRKneePitch)] += c.knee;
        read[Index(left ? Joint::kLAnklePitch : Joint::kRAnklePitch)] += c.ankle_pitch;
        const MeasuredCom level = MeasureCom(Model(), q, roll, pitch);
        const Eigen::Vector2d t0 = observer::SoleTilt(level.z_S[body::Index(side)]);
        EXPECT_LT(t0.norm(), 1e-12);  // read without offsets: level
        const MeasuredCom m = MeasureCom(Model(), read, roll, pitch);
        const Eigen::Vector2d t = observer::SoleTilt(m.z_S[body::Index(side)]);
        EXPECT_NEAR(t.x(), c.hip_roll + c.ankle_roll, 2e-3) << left << " " << n;
        EXPECT_NEAR(t.y(), c.hip_pitch + c.knee + c.ankle_pitch, 2e-3) << left << " " << n;
      }
    }
  }
}

// Without the sole axes (tilt14: the engine asks for them only with the sole tilt on) every other
// output is the same to the bit and z_S is the vertical.
GTEST_TEST(SenseTest, WithoutSoleAxesOnlyTheSoleAxesAreLeftOut) {
  JointArray q{};
  q[Index(Joint::kLHipRoll)] = 0.05;
  q[Index(Joint::kLHipPitch)] = -0.4;
  q[Index(Joint::kLKneePitch)] = 0.8;
  q[Index(Joint::kLAnklePitch)] = -0.4;
  q[Index(Joint::kRAnkleRoll)] = -0.03;
  q[Index(Joint::kRKneePitch)] = 0.5;
  const MeasuredCom with = MeasureCom(Model(), q, 0.02, -0.03, true);
  const MeasuredCom without = MeasureCom(Model(), q, 0.02, -0.03, false);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(with.p_SC[i], without.p_SC[i]);
    EXPECT_EQ(without.z_S[i], Eigen::Vector3d::UnitZ());
    EXPECT_GT((with.z_S[i] - Eigen::Vector3d::UnitZ()).norm(), 1e-3);  // tilted: it was computed
  }
  EXPECT_EQ(with.p_TC, without.p_TC);
  EXPECT_EQ(with.X_LR.x, without.X_LR.x);
  EXPECT_EQ(with.X_LR.y, without.X_LR.y);
  EXPECT_EQ(with.X_LR.theta, without.X_LR.theta);
}

}  // namespace
}  // namespace lipmwalk::engine
