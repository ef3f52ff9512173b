#include "core/odometry/odometry_model.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <random>

namespace lipmwalk::odometry {
namespace {

// Two independent estimates: the inverse-variance weights, the fused variance below both.
GTEST_TEST(OdometryModelTest, FusesByInverseVariances) {
  // equal variances: the mean, half the variance
  FusedRotation f = FuseStepRotation(0.10, 4e-4, 0.20, 4e-4, true);
  EXPECT_NEAR(f.theta, 0.15, 1e-12);
  EXPECT_NEAR(f.var, 2e-4, 1e-15);
  EXPECT_NEAR(f.gyro_weight, 0.5, 1e-12);
  // the gyro 9x more certain: w = 0.9, var = 0.9 vg = 1 / (1/vk + 1/vg)
  f = FuseStepRotation(0.0, 9e-4, 0.1, 1e-4, true);
  EXPECT_NEAR(f.gyro_weight, 0.9, 1e-12);
  EXPECT_NEAR(f.theta, 0.09, 1e-12);
  EXPECT_NEAR(f.var, 1.0 / (1.0 / 9e-4 + 1.0 / 1e-4), 1e-15);
  // the defaults: a gyro step after a 1 s stand, (0.0003 rad)², against the slip's 0.02 rad
  f = FuseStepRotation(0.0, kSlipYawStd * kSlipYawStd, 0.05, 9e-8, true);
  EXPECT_GT(f.gyro_weight, 0.99);
  // across ±π: wrapped
  f = FuseStepRotation(3.1, 1e-4, -3.1, 1e-4, true);
  EXPECT_NEAR(std::abs(f.theta), 3.14159265358979323846, 1e-9);
}

GTEST_TEST(OdometryModelTest, AnInvalidOrImplausibleGyroLeavesTheKinematicRotation) {
  FusedRotation f = FuseStepRotation(0.1, 4e-4, 0.12, 1e-8, false);
  EXPECT_EQ(f.theta, 0.1);
  EXPECT_EQ(f.var, 4e-4);
  EXPECT_EQ(f.gyro_weight, 0.0);
  f = FuseStepRotation(0.1, 4e-4, 0.1 + kMaxGyroDeviation + 0.01, 1e-8, true);
  EXPECT_EQ(f.theta, 0.1);
  f = FuseStepRotation(0.1, 4e-4, std::nan(""), 1e-8, true);
  EXPECT_EQ(f.theta, 0.1);
}

// A turning step whose sole slipped by 0.3 rad (a weak robot turning: the feet turned as
// commanded, the robot did not): the gyro sees it and is taken. With the first version's 0.2 rad
// gate the kinematic (commanded) rotation was kept, and the weak_knees robot's 90 deg turn after
// a 3 m walk ended 0.28 rad off in the odometry (doc/odometry.md).
GTEST_TEST(OdometryModelTest, ASlippingStepIsTheGyros) {
  const FusedRotation f = FuseStepRotation(0.385, kSlipYawStd * kSlipYawStd, 0.085, 1e-7, true);
  EXPECT_GT(f.gyro_weight, 0.99);
  EXPECT_NEAR(f.theta, 0.085, 0.001);
}

// After a minute of walking on a bias learnt in a 1 s stand (bias_var (0.0008 rad/s)², the
// standing rate's (0.005 rad/s)² noise, 12 ms cycles): a 0.25 s turning step whose sole slipped
// by 0.1 rad (the joints say 0.4 rad, the gyro 0.3 rad). The step's own gyro error is
// bias_var T² + rate_var dt T = (0.00034 rad)², the kinematic one (0.02 rad)²: w = 0.99971, and
// 0.1 rad of slip moves the step by 0.03 mrad. Weighing the heading's growth instead,
// bias_var ((t + T)² − t²) + rate_var dt T = (0.0044 rad)², the fusion took w = 0.954: 4.6 mrad
// of every such step's slip went into the heading (main 318aef7; the square course's four turns
// on the spot, after up to a minute of walking, ended up to 8.5 deg off on the slipping robots,
// doc/odometry.md).
GTEST_TEST(OdometryModelTest, TheWeightIsTheGyroStepsOwnErrorNotTheHeadingsGrowth) {
  const double bias_var = 0.0008 * 0.0008, rate_var = 0.005 * 0.005, dt = 0.012, T = 0.25;
  const double t = 60.0;
  const double step_var = bias_var * T * T + rate_var * dt * T;
  const double heading_var = bias_var * ((t + T) * (t + T) - t * t) + rate_var * dt * T;
  const double vk = kSlipYawStd * kSlipYawStd;
  const FusedRotation f = FuseStepRotation(0.4, vk, 0.3, step_var, true, heading_var);
  EXPECT_NEAR(f.gyro_weight, vk / (vk + step_var), 1e-12);
  EXPECT_GT(f.gyro_weight, 0.9997);
  EXPECT_NEAR(f.theta, 0.3 + 0.1 * (1.0 - f.gyro_weight), 1e-12);
  EXPECT_LT(f.theta - 0.3, 3e-5);
  // its share of the heading's variance: (1 − w)² vk + w² heading_var
  const double u = 1.0 - f.gyro_weight;
  EXPECT_NEAR(f.var, u * u * vk + f.gyro_weight * f.gyro_weight * heading_var, 1e-15);
  // the old weighing: w = vk / (vk + heading_var) = 0.954
  const FusedRotation old = FuseStepRotation(0.4, vk, 0.3, heading_var, true);
  EXPECT_NEAR(old.gyro_weight, vk / (vk + heading_var), 1e-12);
  EXPECT_LT(old.gyro_weight, 0.96);
  EXPECT_GT(old.theta - 0.3, 0.004);
}

GTEST_TEST(OdometryModelTest, StepCovarianceGrowsWithTheStep) {
  const Eigen::Matrix3d c = StepCovariance({0.05, -0.02, 0.1}, 1e-4);
  const double sx = kTranslationStdFloor + kTranslationStdPerStep * 0.05;
  const double sy = kTranslationStdFloor + kTranslationStdPerStep * 0.02;
  EXPECT_NEAR(c(0, 0), sx * sx, 1e-15);
  EXPECT_NEAR(c(1, 1), sy * sy, 1e-15);
  EXPECT_NEAR(c(2, 2), 1e-4, 1e-15);
  EXPECT_EQ(c(0, 1), 0.0);
  EXPECT_EQ(c(0, 2), 0.0);
}

// The propagated covariance against a Monte Carlo of the composition: 40 steps of a curve
// (0.05 m, 0.01 m, 0.03 rad) with noise drawn from the step covariance; the empirical covariance
// of the end pose agrees with the linearised propagation within 10 % (20000 samples: the
// sampling error of a variance is sqrt(2/20000) = 1 %; the rest is the linearisation).
GTEST_TEST(OdometryModelTest, PropagationMatchesAMonteCarloOfTheComposition) {
  const Pose2 step{0.05, 0.01, 0.03};
  const Eigen::Matrix3d step_cov = StepCovariance(step, 2.5e-5);
  const int kSteps = 40, kSamples = 20000;
  Pose2 X;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int i = 0; i < kSteps; ++i) {
    cov = PropagateCovariance(X, cov, step, step_cov);
    X = Compose(X, step);
  }
  const Eigen::Matrix3d L = step_cov.llt().matrixL();
  std::mt19937 rng(11);
  std::normal_distribution<double> n01(0.0, 1.0);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (int k = 0; k < kSamples; ++k) {
    Pose2 Y;
    for (int i = 0; i < kSteps; ++i) {
      const Eigen::Vector3d e = L * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
      Y = Compose(Y, {step.x + e.x(), step.y + e.y(), step.theta + e.z()});
    }
    const Eigen::Vector3d d(Y.x - X.x, Y.y - X.y, WrapAngle(Y.theta - X.theta));
    mean += d;
    second += d * d.transpose();
  }
  mean /= kSamples;
  const Eigen::Matrix3d empirical = second / kSamples - mean * mean.transpose();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(empirical(i, i), cov(i, i), 0.10 * cov(i, i)) << i;
  }
  // the heading's uncertainty couples into the position across the path
  EXPECT_NEAR(empirical(0, 2), cov(0, 2), 0.10 * std::sqrt(cov(0, 0) * cov(2, 2)));
  EXPECT_NEAR(empirical(1, 2), cov(1, 2), 0.10 * std::sqrt(cov(1, 1) * cov(2, 2)));
  EXPECT_NEAR(cov(2, 2), kSteps * 2.5e-5, 1e-12);
}

}  // namespace
}  // namespace lipmwalk::odometry
