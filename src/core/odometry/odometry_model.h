// The odometry's step model (issue 13): the fusion of a step's rotation from the gyro with the
// kinematic one, and the covariance of each step and of the accumulated pose, for a
// self-locator.
//
// A step's rotation has two estimates (walking_engine.cc ExecutedStep):
//  - the gyro's (core/observer/gyro_odometry.h): the heading change of the torso over the phase.
//    Its own error is the bias estimate's error times the phase's duration plus the integrated
//    white noise (observer::GyroStep::step_var: bias_var T² + rate_var dt T, about (0.0002 rad)²
//    per phase after a 1 s stand); the heading's variance grows by more (GyroStep::var: the
//    correlation with the bias error of the steps before, bias_var ((t + T)² − t²));
//  - the kinematic one, the feet's relative yaw measured from the joints at the support change
//    (or the commanded one without a valid measurement): blind to the sole's yaw slip on the
//    floor, which is its error, kSlipYawStd per step.
// They are fused by their inverse variances (the minimum-variance, Kalman, combination of two
// independent estimates) with the gyro step's own variance σ_g²: θ = θ_k + w (θ_g − θ_k),
// w = σ_k² / (σ_k² + σ_g²). The weight is the step's, not the heading's: the kinematic step
// cannot undo the bias error the heading already carries (it knows nothing of the steps before),
// and on an imperfect robot its slip is systematic (every turning step of a slipping robot turns
// less than its joints say), so nothing averages it out. Before, the weight took the heading's
// growth, which grows with the time walked: after 60 s of walking (the square course) w fell to
// 0.92 and 8 % of every turning step's slip went into the heading (doc/odometry.md). The fused
// rotation's contribution to the heading's variance is (1 − w)² σ_k² + w² var_g with var_g the
// gyro's heading growth. With the defaults w is above 0.999: the gyro carries the heading, the
// kinematics a step without a valid gyro (an invalid IMU frame) and a gyro step more than
// kMaxGyroDeviation (0.5 rad) from it (implausible: the kinematic one alone).
//
// The translation of a step is the measured one (observer.measured_odometry); its error per step
// is modelled as independent along and across: σ = kTranslationStdFloor + kTranslationStdPerStep
// |s| per axis (the servos' lag and the soles' slip grow with the step); the numbers are
// *estimated* (2 mm and 3 % of the step: the evaluation's odometry ended 1-2 % of the distance
// off before issue 13) and checked against the error spread the evaluation measures
// (`lipmwalk-eval --odometry`, doc/odometry.md "Covariance"). The pose's covariance in the odometry
// frame W is propagated per step by the linearised composition X' = X s:
//   Σ' = J Σ Jᵀ + G Σ_s Gᵀ,  J = ∂X'/∂X,  G = ∂X'/∂s = blockdiag(R(θ), 1).
#pragma once

#include <Eigen/Core>

#include "lipmwalk/types.h"

namespace lipmwalk::odometry {

/// The kinematic rotation's error per step: the sole's yaw slip the joints do not see [rad].
/// *Estimated* 0.02 rad (range 0.01-0.06): walking forward on the simulated Nao the landings turn
/// the robot by ±0.012 rad each, on the diagonal by up to −0.058 rad (doc/engine.md).
inline constexpr double kSlipYawStd = 0.02;
/// A gyro step further than this from the kinematic one is not taken [rad]: a gross failure
/// only. The gyro's disagreement with the kinematics is mostly slip, which the gyro is there to
/// see: with 0.2 rad (the first version's gate) the weak_knees robot's turning steps, which slip
/// by more than that, fell back to the commanded rotation, and its 90 deg turn after a 3 m walk
/// ended 0.28 rad off in the odometry (0.026 rad with 0.5; doc/odometry.md).
inline constexpr double kMaxGyroDeviation = 0.5;
/// The translation's error per step and axis: floor [m] and share of the step [-].
inline constexpr double kTranslationStdFloor = 0.002;
inline constexpr double kTranslationStdPerStep = 0.03;

struct FusedRotation {
  double theta = 0.0;        ///< the step's rotation [rad]
  double var = 0.0;          ///< its contribution to the heading's variance [rad²]
  double gyro_weight = 0.0;  ///< w, 0 when the gyro was not taken [-]
};

/// Fuses the gyro's rotation of a step with the kinematic one (see above).
/// @param kinematic, kinematic_var the kinematic estimate and its variance [rad], [rad²] (> 0)
/// @param gyro, gyro_var the gyro's and the variance of its own error [rad], [rad²] (the weight);
///   gyro_valid false: the kinematic one alone
/// @param gyro_heading_var the growth of the heading's variance from the gyro's step, with the
///   correlation with the steps before [rad²]; < 0: gyro_var (independent steps): var = w σ_g²
FusedRotation FuseStepRotation(double kinematic, double kinematic_var, double gyro, double gyro_var,
                               bool gyro_valid, double gyro_heading_var = -1.0);

/// The covariance of a step (x, y, θ in the frame it starts from) with its rotation's variance
/// [m², rad²].
Eigen::Matrix3d StepCovariance(const Pose2& step, double rotation_var);

/// Propagates the covariance of X_WA (in W, x y θ) through X_WB = X_WA s with the step's
/// covariance Σ_s (in A): Σ_WB = J Σ_WA Jᵀ + G Σ_s Gᵀ.
Eigen::Matrix3d PropagateCovariance(const Pose2& X_WA, const Eigen::Matrix3d& cov_WA,
                                    const Pose2& step, const Eigen::Matrix3d& step_cov);

}  // namespace lipmwalk::odometry
