#include "core/observer/gyro_odometry.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

namespace lipmwalk::observer {
namespace {

constexpr double kDt = 0.012;  // the V6 cycle [s]

Eigen::Matrix3d RotationZYX(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// The gyro of a torso with a fixed tilt turning about the world's vertical at `rate`:
// ω_T = R_WTᵀ (0, 0, rate) (the yaw drops out).
std::array<double, 3> GyroOfVerticalTurn(double roll, double pitch, double rate) {
  const Eigen::Vector3d w = RotationZYX(roll, pitch, 0.7).transpose() * Eigen::Vector3d(0, 0, rate);
  return {w.x(), w.y(), w.z()};
}

GTEST_TEST(GyroOdometryTest, VerticalRateOfATiltedTorsoIsTheTurnRate) {
  for (double roll : {-0.3, 0.0, 0.2}) {
    for (double pitch : {-0.2, 0.0, 0.4}) {
      EXPECT_NEAR(CalcVerticalYawRate(GyroOfVerticalTurn(roll, pitch, 1.0), roll, pitch), 1.0,
                  1e-12);
    }
  }
  // a rotation about a horizontal world axis has no vertical component
  const Eigen::Vector3d w = RotationZYX(0.2, 0.3, 0.0).transpose() * Eigen::Vector3d(0.4, -0.5, 0);
  EXPECT_NEAR(CalcVerticalYawRate({w.x(), w.y(), w.z()}, 0.2, 0.3), 0.0, 1e-12);
}

// A 1 rad/s turn for 6 s with the torso tilted (roll 0.2, pitch 0.4): the integral over the steps
// is 6 rad; the torso's own z axis would see only cos(0.2) cos(0.4) = 0.903 of it.
GTEST_TEST(GyroOdometryTest, IntegratesATiltedTurnAboutTheVertical) {
  const double roll = 0.2, pitch = 0.4;
  const auto gyro = GyroOfVerticalTurn(roll, pitch, 1.0);
  GyroYawState s;
  StartGyroStep(&s);
  const int n = static_cast<int>(std::lround(6.0 / kDt));
  const int per_step = static_cast<int>(std::lround(0.25 / kDt));
  double total = 0.0, torso_z = 0.0;
  for (int i = 1; i <= n; ++i) {
    UpdateGyroYaw(gyro, roll, pitch, kDt, true, false, 2.0, &s);
    torso_z += gyro[2] * kDt;
    if (i % per_step == 0 || i == n) total += TakeStepYaw(1.0 * per_step * kDt, 0.2, &s);
  }
  EXPECT_NEAR(total, 6.0, 1e-9);
  EXPECT_NEAR(torso_z, 6.0 * std::cos(roll) * std::cos(pitch), 1e-9);
}

// Standing 1 s with a bias of 0.005 rad/s and 0.005 rad/s white noise (the simulator's defaults):
// the mean of 83 frames is within 4 sigma/sqrt(83) of the bias, and a following still "walk" turns
// by no more than that error times its duration.
GTEST_TEST(GyroOdometryTest, EstimatesTheBiasWhileStanding) {
  const double bias = 0.005, noise = 0.005, roll = 0.05, pitch = -0.1;
  std::mt19937 rng(3);
  std::normal_distribution<double> n01(0.0, 1.0);
  auto frame = [&]() {
    const Eigen::Vector3d b = RotationZYX(roll, pitch, 0).transpose() * Eigen::Vector3d(0, 0, bias);
    return std::array<double, 3>{b.x() + noise * n01(rng), b.y() + noise * n01(rng),
                                 b.z() + noise * n01(rng)};
  };
  GyroYawState s;
  const int stand = static_cast<int>(std::lround(1.0 / kDt));
  for (int i = 0; i < stand; ++i) UpdateGyroYaw(frame(), roll, pitch, kDt, true, true, 5.0, &s);
  const double tolerance = 4.0 * noise / std::sqrt(static_cast<double>(stand));
  EXPECT_NEAR(s.bias, bias, tolerance);
  EXPECT_EQ(s.step_yaw, 0.0);  // standing adds no rotation
  StartGyroStep(&s);
  const int walk = static_cast<int>(std::lround(10.0 / kDt));
  for (int i = 0; i < walk; ++i) UpdateGyroYaw(frame(), roll, pitch, kDt, true, false, 5.0, &s);
  // the bias error over 10 s plus the white noise's random walk (4 sigma)
  EXPECT_NEAR(s.step_yaw, 0.0, 10.0 * tolerance + 4.0 * noise * kDt * std::sqrt(1.0 * walk));
  // without the estimate the same 10 s would turn by 10 s x 0.005 rad/s = 0.05 rad
  EXPECT_LT(std::abs(s.step_yaw), 0.5 * 10.0 * bias);
}

GTEST_TEST(GyroOdometryTest, BiasMeanIsLimitedToItsTimeConstant) {
  GyroYawState s;
  const double tau = 1.2;  // 100 frames
  for (int i = 0; i < 1000; ++i) UpdateGyroYaw({0, 0, 0.01}, 0, 0, kDt, true, true, tau, &s);
  EXPECT_EQ(s.bias_samples, 100);
  // a new bias is followed with the window's time constant: after 100 frames 1 - (1 - 1/100)^100
  for (int i = 0; i < 100; ++i) UpdateGyroYaw({0, 0, 0.02}, 0, 0, kDt, true, true, tau, &s);
  EXPECT_NEAR(s.bias, 0.02 - 0.01 * std::pow(0.99, 100), 1e-12);
}

GTEST_TEST(GyroOdometryTest, FallsBackToTheCommandedRotation) {
  GyroYawState s;
  StartGyroStep(&s);
  bool used = false;
  for (int i = 0; i < 20; ++i) UpdateGyroYaw({0, 0, 0.5}, 0, 0, kDt, true, false, 2.0, &s);
  EXPECT_NEAR(TakeStepYaw(0.1, 0.2, &s, &used), 0.5 * 20 * kDt, 1e-12);  // 0.12 rad
  EXPECT_TRUE(used);
  // one invalid frame in the step: the commanded rotation
  for (int i = 0; i < 20; ++i) UpdateGyroYaw({0, 0, 0.5}, 0, 0, kDt, i != 7, false, 2.0, &s);
  EXPECT_EQ(TakeStepYaw(0.1, 0.2, &s, &used), 0.1);
  EXPECT_FALSE(used);
  // the next step is valid again
  for (int i = 0; i < 20; ++i) UpdateGyroYaw({0, 0, 0.5}, 0, 0, kDt, true, false, 2.0, &s);
  EXPECT_NEAR(TakeStepYaw(0.1, 0.2, &s, &used), 0.12, 1e-12);
  EXPECT_TRUE(used);
  // an implausible rotation (0.6 rad against 0.1 commanded): the commanded one
  for (int i = 0; i < 100; ++i) UpdateGyroYaw({0, 0, 0.5}, 0, 0, kDt, true, false, 2.0, &s);
  EXPECT_EQ(TakeStepYaw(0.1, 0.2, &s, &used), 0.1);
  EXPECT_FALSE(used);
  // a state never started (no step begun) is not valid
  GyroYawState fresh;
  EXPECT_EQ(TakeStepYaw(0.3, 0.2, &fresh, &used), 0.3);
  EXPECT_FALSE(used);
}

}  // namespace
}  // namespace lipmwalk::observer
