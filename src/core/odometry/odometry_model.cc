#include "core/odometry/odometry_model.h"

#include <algorithm>
#include <cmath>

namespace lipmwalk::odometry {

FusedRotation FuseStepRotation(double kinematic, double kinematic_var, double gyro, double gyro_var,
                               bool gyro_valid, double gyro_heading_var) {
  FusedRotation f;
  const double vk = std::max(kinematic_var, 1e-12);
  if (!gyro_valid || !std::isfinite(gyro) ||
      std::abs(WrapAngle(gyro - kinematic)) > kMaxGyroDeviation) {
    f.theta = kinematic;
    f.var = vk;
    return f;
  }
  const double vg = std::max(gyro_var, 1e-12);
  f.gyro_weight = vk / (vk + vg);
  f.theta = WrapAngle(kinematic + f.gyro_weight * WrapAngle(gyro - kinematic));
  if (gyro_heading_var < 0.0) {
    f.var = f.gyro_weight * vg;  // = (1 − w)² vk + w² vg for independent steps
  } else {
    const double u = 1.0 - f.gyro_weight;
    f.var = u * u * vk + f.gyro_weight * f.gyro_weight * gyro_heading_var;
  }
  return f;
}

Eigen::Matrix3d StepCovariance(const Pose2& step, double rotation_var) {
  const double sx = kTranslationStdFloor + kTranslationStdPerStep * std::abs(step.x);
  const double sy = kTranslationStdFloor + kTranslationStdPerStep * std::abs(step.y);
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  c(0, 0) = sx * sx;
  c(1, 1) = sy * sy;
  c(2, 2) = std::max(0.0, rotation_var);
  return c;
}

Eigen::Matrix3d PropagateCovariance(const Pose2& X_WA, const Eigen::Matrix3d& cov_WA,
                                    const Pose2& step, const Eigen::Matrix3d& step_cov) {
  const double c = std::cos(X_WA.theta), s = std::sin(X_WA.theta);
  Eigen::Matrix3d J = Eigen::Matrix3d::Identity();
  J(0, 2) = -s * step.x - c * step.y;
  J(1, 2) = c * step.x - s * step.y;
  Eigen::Matrix3d G = Eigen::Matrix3d::Identity();
  G(0, 0) = c;
  G(0, 1) = -s;
  G(1, 0) = s;
  G(1, 1) = c;
  const Eigen::Matrix3d out = J * cov_WA * J.transpose() + G * step_cov * G.transpose();
  return 0.5 * (out + out.transpose());  // symmetric to rounding
}

}  // namespace lipmwalk::odometry
