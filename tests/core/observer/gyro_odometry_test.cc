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

GTEST_TEST(GyroOdometryTest, RatesOfATiltedTorsoAreTheTurnRate) {
  for (double roll : {-0.3, 0.0, 0.2}) {
    for (double pitch : {-0.2, 0.0, 0.4}) {
      EXPECT_NEAR(CalcVerticalYawRate(GyroOfVerticalTurn(roll, pitch, 1.0), roll, pitch), 1.0,
                  1e-12);
      EXPECT_NEAR(CalcHeadingRate(GyroOfVerticalTurn(roll, pitch, 1.0), roll, pitch), 1.0, 1e-12);
    }
  }
  // a rotation about a horizontal world axis has no vertical component
  const Eigen::Vector3d w = RotationZYX(0.2, 0.3, 0.0).transpose() * Eigen::Vector3d(0.4, -0.5, 0);
  EXPECT_NEAR(CalcVerticalYawRate({w.x(), w.y(), w.z()}, 0.2, 0.3), 0.0, 1e-12);
}

GyroBiasParams Bias(double stand_tau = 5.0) {
  GyroBiasParams p;
  p.stand_time_constant = stand_tau;
  return p;
}

// The simulator's gyro is the mean rate over the cycle and its tilt the cycle's end
// (src/sim/simulator.cc): an asymmetric gait whose roll and pitch sway in phase at the same
// frequency (roll 0.08 sin(2π t), pitch 0.05 + 0.06 sin(2π t + 0.3), the heading 0.1 sin(π t): no
// net turn) rectifies the end tilt's error, (sin φ_end − sin φ_mid) ω_y ≈ dt/2 φ̇ θ̇: dt/2 ⟨φ̇ θ̇⟩ =
// 0.006 · 0.0905 = 5.4e-4 rad/s (about
// what the simulated miscalibrated robot's odometry drifted with exact sensors, 0.0007 rad/s);
// the mid tilt (the mean of the last frame's and this one's) leaves an error of order dt².
GTEST_TEST(GyroOdometryTest, ACycleMeanGyroIsTakenAtTheCyclesMidTilt) {
  constexpr double kPi = 3.14159265358979323846;
  const double a = 0.08, b = 0.06, w = 2.0 * kPi, phase = 0.3;
  auto angles = [&](double t, double* roll, double* pitch, double* yaw) {
    *roll = a * std::sin(w * t);
    *pitch = 0.05 + b * std::sin(w * t + phase);
    *yaw = 0.1 * std::sin(kPi * t);
  };
  auto body_rates = [&](double t) {
    double roll, pitch, yaw;
    angles(t, &roll, &pitch, &yaw);
    const double droll = a * w * std::cos(w * t), dpitch = b * w * std::cos(w * t + phase);
    const double dpsi = 0.1 * kPi * std::cos(kPi * t);
    const double sr = std::sin(roll), cr = std::cos(roll), sp = std::sin(pitch),
                 cp = std::cos(pitch);
    return Eigen::Vector3d(droll - dpsi * sp, dpitch * cr + dpsi * cp * sr,
                           -dpitch * sr + dpsi * cp * cr);
  };
  const int n = static_cast<int>(std::lround(10.0 / kDt));
  GyroYawState s;
  StartGyroStep(&s);
  double end_tilt = 0.0;
  for (int i = 1; i <= n; ++i) {
    // the mean of the body rates over the cycle (a fine midpoint rule)
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int k = 0; k < 24; ++k) mean += body_rates((i - 1 + (k + 0.5) / 24.0) * kDt) / 24.0;
    double roll, pitch, yaw;
    angles(i * kDt, &roll, &pitch, &yaw);
    const std::array<double, 3> gyro{mean.x(), mean.y(), mean.z()};
    UpdateGyroYaw(gyro, roll, pitch, kDt, true, GyroMotion::kWalking, Bias(), &s);
    end_tilt += CalcHeadingRate(gyro, roll, pitch) * kDt;
  }
  const double truth = 0.1 * std::sin(kPi * n * kDt);
  const double rectified = 0.5 * kDt * 0.5 * a * w * b * w * std::cos(phase) * n * kDt;
  EXPECT_NEAR(end_tilt - truth, rectified, 0.2 * std::abs(rectified));
  EXPECT_NEAR(s.step_yaw, truth, 0.05 * std::abs(rectified));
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
    UpdateGyroYaw(gyro, roll, pitch, kDt, true, GyroMotion::kWalking, Bias(), &s);
    torso_z += gyro[2] * kDt;
    if (i % per_step == 0 || i == n) total += TakeStepYaw(1.0 * per_step * kDt, 0.2, &s);
  }
  EXPECT_NEAR(total, 6.0, 1e-9);
  EXPECT_NEAR(torso_z, 6.0 * std::cos(roll) * std::cos(pitch), 1e-9);
}

// The torso of a walk that turns: the heading ψ(t) = 0.8 t + 0.1 sin(π t) [rad], the roll
// φ = 0.08 sin(2π 2 t) and the pitch θ = 0.05 + 0.06 cos(2π 2 t) oscillating out of phase (the
// sway of a 2 Hz gait: a coning motion). The gyro reads the exact body rates of R_WT =
// Rz(ψ) Ry(θ) Rx(φ) at each cycle's middle; integrated over 10 s in 0.25 s steps, the heading's
// change is ψ(10) − ψ(0) = 8 rad. The vertical component of the angular velocity (what the engine
// integrated before issue 13) differs by ∫ sin θ dφ ≈ a b w T / 2 = 0.08 · 0.06 · 4π · 10 / 2 =
// 0.30 rad.
GTEST_TEST(GyroOdometryTest, IntegratesAConingTurnToTheAnalyticHeading) {
  constexpr double kPi = 3.14159265358979323846;
  const double a = 0.08, b = 0.06, w = 2.0 * kPi * 2.0;
  auto psi = [&](double t) { return 0.8 * t + 0.1 * std::sin(kPi * t); };
  auto state_at = [&](double t, double* roll, double* pitch) {
    *roll = a * std::sin(w * t);
    *pitch = 0.05 + b * std::cos(w * t);
    const double droll = a * w * std::cos(w * t), dpitch = -b * w * std::sin(w * t);
    const double dpsi = 0.8 + 0.1 * kPi * std::cos(kPi * t);
    // body rates of the ZYX Euler angles
    const double sr = std::sin(*roll), cr = std::cos(*roll);
    const double sp = std::sin(*pitch), cp = std::cos(*pitch);
    return std::array<double, 3>{droll - dpsi * sp, dpitch * cr + dpsi * cp * sr,
                                 -dpitch * sr + dpsi * cp * cr};
  };
  const double dt = 0.001;  // fine, so that the midpoint rule's error is far below the tolerance
  const int n = static_cast<int>(std::lround(10.0 / dt));
  const int per_step = static_cast<int>(std::lround(0.25 / dt));
  GyroYawState s;
  StartGyroStep(&s);
  double heading = 0.0, vertical = 0.0;
  for (int i = 0; i < n; ++i) {
    double roll = 0.0, pitch = 0.0;
    const std::array<double, 3> gyro = state_at((i + 0.5) * dt, &roll, &pitch);
    UpdateGyroYaw(gyro, roll, pitch, dt, true, GyroMotion::kWalking, Bias(), &s);
    vertical += CalcVerticalYawRate(gyro, roll, pitch) * dt;
    if ((i + 1) % per_step == 0) heading += TakeStepYaw(0.2, 0.2, &s);
  }
  const double truth = psi(10.0) - psi(0.0);
  EXPECT_NEAR(heading, truth, 1e-4);
  EXPECT_NEAR(truth - vertical, a * b * w * 10.0 / 2.0, 0.02);
}

// Standing 1 s with a bias of 0.005 rad/s and 0.005 rad/s white noise (the simulator's defaults),
// before any walk: every frame is used (no walk's tail to wait for); the mean of the 83 frames is
// within 4 sigma/sqrt(83) of the bias, its variance is noise²/83, and a following still "walk"
// turns by no more than that error times its duration. (On main 318aef7 the first settle_time,
// 0.5 s, was not used: 42 frames.)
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
  const GyroBiasParams p = Bias();
  for (int i = 0; i < stand; ++i) {
    UpdateGyroYaw(frame(), roll, pitch, kDt, true, GyroMotion::kStanding, p, &s);
  }
  const int used = stand;
  EXPECT_EQ(s.bias_samples, used);
  // the heading rate's noise: the gyro's z noise over cos(pitch) plus a share of y
  const double rate_noise = noise / std::cos(pitch);
  const double tolerance = 4.0 * rate_noise / std::sqrt(static_cast<double>(used));
  EXPECT_NEAR(s.bias, bias, tolerance);
  EXPECT_NEAR(std::sqrt(s.bias_var), rate_noise / std::sqrt(1.0 * used), 0.4 * tolerance / 4.0);
  EXPECT_EQ(s.step_yaw, 0.0);  // standing adds no rotation to the step
  StartGyroStep(&s);
  const int walk = static_cast<int>(std::lround(10.0 / kDt));
  for (int i = 0; i < walk; ++i) {
    UpdateGyroYaw(frame(), roll, pitch, kDt, true, GyroMotion::kWalking, p, &s);
  }
  // the bias error over 10 s plus the white noise's random walk (4 sigma)
  EXPECT_NEAR(s.step_yaw, 0.0, 10.0 * tolerance + 4.0 * rate_noise * kDt * std::sqrt(1.0 * walk));
  // without the estimate the same 10 s would turn by 10 s x 0.005 rad/s = 0.05 rad
  EXPECT_LT(std::abs(s.step_yaw), 0.5 * 10.0 * bias);
}

// The walk's last turn arrives after it stopped (the servos lag): standing, the first
// settle_time's rotation is returned (for the odometry) and not taken as bias; a robot turned
// while it stands (0.5 rad/s, beyond max_still_rate) is not a bias either.
GTEST_TEST(GyroOdometryTest, StandingRotationIsMotionNotBias) {
  GyroYawState s;
  const GyroBiasParams p = Bias();
  StartGyroStep(&s);  // after a walk
  UpdateGyroYaw({0, 0, 0.0}, 0, 0, kDt, true, GyroMotion::kWalking, p, &s);
  TakeGyroStep(kDt, p, &s);
  double turned = 0.0;
  const int settle = static_cast<int>(std::lround(p.settle_time / kDt));
  for (int i = 0; i < settle - 1; ++i) {
    turned += UpdateGyroYaw({0, 0, 0.3}, 0, 0, kDt, true, GyroMotion::kStanding, p, &s);
  }
  EXPECT_NEAR(turned, 0.3 * (settle - 1) * kDt, 1e-12);
  EXPECT_EQ(s.bias_samples, 0);
  EXPECT_EQ(s.bias, 0.0);
  for (int i = 0; i < 200; ++i) {
    UpdateGyroYaw({0, 0, 0.001}, 0, 0, kDt, true, GyroMotion::kStanding, p, &s);
  }
  EXPECT_NEAR(s.bias, 0.001, 1e-12);
  turned = 0.0;
  for (int i = 0; i < 100; ++i) {
    turned += UpdateGyroYaw({0, 0, 0.5}, 0, 0, kDt, true, GyroMotion::kStanding, p, &s);
  }
  EXPECT_NEAR(turned, (0.5 - 0.001) * 100 * kDt, 1e-12);
  EXPECT_NEAR(s.bias, 0.001, 1e-12);
}

// Before the first walk the stand learns from its first frame; after a walk only once it has
// stood settle_time (the walk's last turn arrives after it stopped; a slipping robot's soles still
// creep at 0.002 rad/s 0.5 s after a turn on the spot, simulated weak_knees).
GTEST_TEST(GyroOdometryTest, BeforeTheFirstWalkTheStandLearnsFromItsFirstFrame) {
  const GyroBiasParams p = Bias();
  GyroYawState s;
  EXPECT_EQ(UpdateGyroYaw({0, 0, 0.002}, 0, 0, kDt, true, GyroMotion::kStanding, p, &s), 0.0);
  EXPECT_EQ(s.bias_samples, 1);
  EXPECT_NEAR(s.bias, 0.002, 1e-15);
  StartGyroStep(&s);
  UpdateGyroYaw({0, 0, 0.002}, 0, 0, kDt, true, GyroMotion::kWalking, p, &s);
  TakeGyroStep(kDt, p, &s);
  EXPECT_NEAR(UpdateGyroYaw({0, 0, 0.004}, 0, 0, kDt, true, GyroMotion::kStanding, p, &s),
              0.002 * kDt, 1e-15);
  EXPECT_EQ(s.bias_samples, 1);
}

// Walking in place (no stand before: the bias estimate starts at 0) the phase means learn the
// bias with walk_time_constant from the kMinInPlaceSteps-th phase on: after 40 s of 0.25 s
// phases (w = 1/80 each) the error is 0.005 (1 − 1/80)^158 = 0.0007 rad/s plus the noise's
// share; phases that walk somewhere learn nothing.
GTEST_TEST(GyroOdometryTest, EstimatesTheBiasWhileWalkingInPlace) {
  const double bias = 0.005, noise = 0.005;
  std::mt19937 rng(5);
  std::normal_distribution<double> n01(0.0, 1.0);
  const GyroBiasParams p = Bias();
  const int per_step = static_cast<int>(std::lround(0.25 / kDt));
  auto walk = [&](GyroMotion motion, double seconds, GyroYawState* s) {
    StartGyroStep(s);
    const int n = static_cast<int>(std::lround(seconds / kDt));
    for (int i = 1; i <= n; ++i) {
      UpdateGyroYaw({0, 0, bias + noise * n01(rng)}, 0, 0, kDt, true, motion, p, s);
      if (i % per_step == 0) TakeGyroStep(kDt, p, s);
    }
  };
  GyroYawState walking;
  walk(GyroMotion::kWalking, 40.0, &walking);
  EXPECT_EQ(walking.bias, 0.0);
  GyroYawState in_place;
  walk(GyroMotion::kWalkingInPlace, 40.0, &in_place);
  const double w = per_step * kDt / p.walk_time_constant;
  const double expected_error = bias * std::pow(1.0 - w, 160 - kMinInPlaceSteps + 1);
  EXPECT_NEAR(in_place.bias, bias, expected_error + 0.0005);
  EXPECT_LT(std::abs(in_place.bias - bias), 0.2 * bias);
  // the first steps in place after a step that walked learn nothing (the torso may still turn)
  GyroYawState after_turn;
  walk(GyroMotion::kWalking, 0.25, &after_turn);
  walk(GyroMotion::kWalkingInPlace, 0.5, &after_turn);
  EXPECT_EQ(after_turn.bias, 0.0);
  walk(GyroMotion::kWalkingInPlace, 0.25, &after_turn);
  EXPECT_NE(after_turn.bias, 0.0);
}

// A step's variance: bias_var ((t + T)² − t²) + rate_var dt T after t walked on the same bias
// estimate: the steps' variances add up to bias_var (Σ T)² + rate_var dt Σ T, the variance of a
// bias error held over the whole walk (fully correlated across the steps), not N bias_var T².
GTEST_TEST(GyroOdometryTest, StepVarianceFromTheBiasAndTheNoise) {
  GyroYawState s;
  s.initialized = true;
  s.bias_var = 1e-6;
  s.rate_var = 2.5e-5;
  StartGyroStep(&s);
  const double T = 20 * kDt;
  double total_var = 0.0;
  for (int k = 0; k < 10; ++k) {
    for (int i = 0; i < 20; ++i) {
      UpdateGyroYaw({0, 0, 0.1}, 0, 0, kDt, true, GyroMotion::kWalking, Bias(), &s);
    }
    const GyroStep step = TakeGyroStep(kDt, Bias(), &s);
    EXPECT_TRUE(step.valid);
    EXPECT_NEAR(step.duration, T, 1e-12);
    EXPECT_NEAR(step.yaw, 0.1 * T, 1e-12);
    if (k == 0) {
      EXPECT_NEAR(step.var, 1e-6 * T * T + 2.5e-5 * kDt * T, 1e-15);
    }
    // the step's own error (what the fusion weighs) is the same in every step; the heading's
    // growth takes the correlation with the steps before: 2 t T bias_var more after t walked
    EXPECT_NEAR(step.step_var, 1e-6 * T * T + 2.5e-5 * kDt * T, 1e-15);
    EXPECT_NEAR(step.var - step.step_var, 1e-6 * 2.0 * (k * T) * T, 1e-15);
    total_var += step.var;
  }
  EXPECT_NEAR(total_var, 1e-6 * 100 * T * T + 2.5e-5 * kDt * 10 * T, 1e-12);
  // a stand learns the bias: each frame k of the mean replaces 1/k of it; the walked time's
  // correlation shrinks by the same share (after frames 1..n: the first frame replaces it all)
  EXPECT_NEAR(s.bias_walk_time, 10 * T, 1e-12);
  GyroYawState t = s;
  t.bias_samples = 9;
  const int settle = static_cast<int>(std::ceil(Bias().settle_time / kDt));
  for (int i = 0; i < settle; ++i) {  // the last frame is the first past the settle time
    UpdateGyroYaw({0, 0, 0.0}, 0, 0, kDt, true, GyroMotion::kStanding, Bias(), &t);
  }
  EXPECT_EQ(t.bias_samples, 10);
  EXPECT_NEAR(t.bias_walk_time, 10 * T * 0.9, 1e-12);
}

GTEST_TEST(GyroOdometryTest, BiasMeanIsLimitedToItsTimeConstant) {
  GyroYawState s;
  const GyroBiasParams p = Bias(1.2);  // 100 frames
  const GyroMotion m = GyroMotion::kStanding;
  for (int i = 0; i < 1000; ++i) UpdateGyroYaw({0, 0, 0.01}, 0, 0, kDt, true, m, p, &s);
  EXPECT_EQ(s.bias_samples, 100);
  // a new bias is followed with the window's time constant: after 100 frames 1 - (1 - 1/100)^100
  for (int i = 0; i < 100; ++i) UpdateGyroYaw({0, 0, 0.02}, 0, 0, kDt, true, m, p, &s);
  EXPECT_NEAR(s.bias, 0.02 - 0.01 * std::pow(0.99, 100), 1e-12);
}

GTEST_TEST(GyroOdometryTest, FallsBackToTheCommandedRotation) {
  GyroYawState s;
  StartGyroStep(&s);
  bool used = false;
  const GyroMotion m = GyroMotion::kWalking;
  for (int i = 0; i < 20; ++i) UpdateGyroYaw({0, 0, 0.5}, 0, 0, kDt, true, m, Bias(2.0), &s);
  EXPECT_NEAR(TakeStepYaw(0.1, 0.2, &s, &used), 0.5 * 20 * kDt, 1e-12);  // 0.12 rad
  EXPECT_TRUE(used);
  // one invalid frame in the step: the commanded rotation
  for (int i = 0; i < 20; ++i) UpdateGyroYaw({0, 0, 0.5}, 0, 0, kDt, i != 7, m, Bias(2.0), &s);
  EXPECT_EQ(TakeStepYaw(0.1, 0.2, &s, &used), 0.1);
  EXPECT_FALSE(used);
  // the next step is valid again
  for (int i = 0; i < 20; ++i) UpdateGyroYaw({0, 0, 0.5}, 0, 0, kDt, true, m, Bias(2.0), &s);
  EXPECT_NEAR(TakeStepYaw(0.1, 0.2, &s, &used), 0.12, 1e-12);
  EXPECT_TRUE(used);
  // an implausible rotation (0.6 rad against 0.1 commanded): the commanded one
  for (int i = 0; i < 100; ++i) UpdateGyroYaw({0, 0, 0.5}, 0, 0, kDt, true, m, Bias(2.0), &s);
  EXPECT_EQ(TakeStepYaw(0.1, 0.2, &s, &used), 0.1);
  EXPECT_FALSE(used);
  // a state never started (no step begun) is not valid
  GyroYawState fresh;
  EXPECT_EQ(TakeStepYaw(0.3, 0.2, &fresh, &used), 0.3);
  EXPECT_FALSE(used);
}

}  // namespace
}  // namespace lipmwalk::observer
