#include "core/body/leg_ik.h"

#include <algorithm>
#include <cmath>

#include "core/body/rotation.h"

namespace lipmwalk::body {
namespace {

constexpr double kTwoPi = 6.28318530717958647692;
// A hip-ankle distance within this of the reachable range still counts as reachable: the straight
// leg (zero pose) sits exactly on the boundary and rounding may put it 1e-16 m outside [m].
constexpr double kReachTolerance = 1e-9;
// Rotation matrices farther than this from orthonormal are rejected as input [-].
constexpr double kOrthonormalTolerance = 1e-6;
// Sole targets farther than this from the torso are rejected as input: no leg pose is, and it
// keeps every intermediate value far from overflow [m].
constexpr double kMaxTargetDistance = 10.0;

double Clamp(double x, double lo, double hi) { return std::min(std::max(x, lo), hi); }
double Wrap(double a) { return std::remainder(a, kTwoPi); }

Eigen::Matrix3d Rx(double a) { return RotX(a); }
Eigen::Matrix3d Ry(double a) { return RotY(a); }
Eigen::Matrix3d Rz(double a) { return RotZ(a); }

double SideSign(Side side) { return side == Side::kLeft ? 1.0 : -1.0; }

bool IsValidPose(const Eigen::Isometry3d& X) {
  if (!X.matrix().allFinite() || X.translation().norm() > kMaxTargetDistance) return false;
  const Eigen::Matrix3d R = X.linear();
  return (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <
             kOrthonormalTolerance &&
         R.determinant() > 0.0;
}

// The ankle target of one leg in the frame M = Rx(-s b) at the hip joint (see leg_ik.h).
struct HipTarget {
  Eigen::Matrix3d R_MA;  // M R_HA
  Eigen::Vector3d p_MA;  // M p_HA [m]
};

HipTarget CalcHipTarget(const LegDimensions& d, const Eigen::Isometry3d& X_TS, Side side) {
  const double s = SideSign(side);
  // ankle: foot_height above the sole along the sole normal
  const Eigen::Vector3d p_TA = X_TS.translation() + X_TS.linear().col(2) * d.foot_height;
  const Eigen::Vector3d p_TH(0.0, s * d.hip_offset_y, -d.hip_offset_z);
  const Eigen::Matrix3d M = Rx(-s * d.hip_axis_tilt);
  return {M * X_TS.linear(), M * (p_TA - p_TH)};
}

// Knee angle from the hip-ankle distance (law of cosines), the distance clamped to the reachable
// range; *reachable is false where the clamp changed it.
double CalcKnee(const LegDimensions& d, double distance, double min_distance, bool* reachable) {
  *reachable = distance <= d.hip_to_ankle_max + kReachTolerance &&
               distance >= min_distance - kReachTolerance;
  const double r = Clamp(distance, min_distance, d.hip_to_ankle_max);
  // r^2 = thigh^2 + tibia^2 + 2 thigh tibia cos(q3)
  const double c = (r * r - d.thigh * d.thigh - d.tibia * d.tibia) / (2.0 * d.thigh * d.tibia);
  return std::acos(Clamp(c, -1.0, 1.0));
}

// Step 1: the HipYawPitch this leg alone needs (6 DoF, exact where reachable).
double CalcOwnHipYawPitch(const BodyModel& model, const HipTarget& t, Side side) {
  const LegDimensions& d = model.leg;
  const double s = SideSign(side);
  // hip seen from the ankle, in A
  const Eigen::Vector3d p_AH = -t.R_MA.transpose() * t.p_MA;
  bool reachable = true;
  const double q3 = CalcKnee(d, p_AH.norm(), d.hip_to_ankle_min[Index(side)], &reachable);
  // ankle roll: p_AH = Rx(-q5) w with w in the x-z plane
  const double q5 = std::atan2(p_AH.y(), p_AH.z());
  const Eigen::Vector3d w = Rx(q5) * p_AH;
  // ankle pitch: w = Ry(-q4) u, u = Ry(-q3) (0, 0, thigh) + (0, 0, tibia)
  const double u_x = -d.thigh * std::sin(q3);
  const double u_z = d.tibia + d.thigh * std::cos(q3);
  const double q4 = Wrap(std::atan2(u_x, u_z) - std::atan2(w.x(), w.z()));
  // hip: Rz(psi) Rx(phi) Ry(q2) = R_MA Rx(-q5) Ry(-q3 - q4), psi from its first two columns
  const Eigen::Matrix3d N = t.R_MA * Rx(-q5) * Ry(-q3 - q4);
  const double psi = std::atan2(-N(0, 1), N(1, 1));
  return -s * psi;
}

struct LegSolution {
  std::array<double, 6> q;  // hip yaw-pitch .. ankle roll [rad]
  double yaw_residual;      // [rad]
  bool reachable;
};

// Step 3: one leg with its HipYawPitch fixed (5 DoF: ankle position and sole normal exact).
LegSolution SolveWithHipYawPitch(const BodyModel& model, const HipTarget& t, Side side, double q0) {
  const LegDimensions& d = model.leg;
  const double s = SideSign(side);
  // undo the hip yaw: Rz(-psi) M, psi = -s q0
  const Eigen::Matrix3d Y = Rz(s * q0);
  const Eigen::Vector3d p = Y * t.p_MA;
  const Eigen::Matrix3d R = Y * t.R_MA;
  LegSolution sol;
  // knee from the hip-ankle distance
  const double q3 = CalcKnee(d, p.norm(), d.hip_to_ankle_min[Index(side)], &sol.reachable);
  // hip roll: p = Rx(phi) (x, 0, -r), r >= 0
  const double phi = std::atan2(p.y(), -p.z());
  const double r = std::hypot(p.y(), p.z());
  // hip pitch: (x, -r) = Ry(q2) u, u = (-tibia sin q3, -thigh - tibia cos q3); both point down, so
  // compare the angles of the negated vectors, which stay near zero
  const double q2 = Wrap(std::atan2(-p.x(), r) -
                         std::atan2(d.tibia * std::sin(q3), d.thigh + d.tibia * std::cos(q3)));
  // ankle: K = (Rx(phi) Ry(q2 + q3))^T R = Ry(q4) Rx(q5) Rz(delta)
  const Eigen::Matrix3d K = (Rx(phi) * Ry(q2 + q3)).transpose() * R;
  const double q5 = std::asin(Clamp(-K(1, 2), -1.0, 1.0));
  const double q4 = std::atan2(K(0, 2), K(2, 2));
  const double delta = std::atan2(K(1, 0), K(1, 1));
  sol.q = {q0, phi + s * d.hip_axis_tilt, q2, q3, q4, q5};
  sol.yaw_residual = -delta;
  return sol;
}

// Writes one leg's joints clamped to the limits; true where a clamp exceeded the tolerance.
bool WriteLeg(const BodyModel& model, const std::array<double, 6>& leg_q, Side side,
              JointArray* q) {
  bool clamped = false;
  const std::array<Joint, 6>& joints = LegJoints(side);
  for (int i = 0; i < 6; ++i) {
    const JointModel& j = model.joints[Index(joints[i])];
    const double v = Clamp(leg_q[i], j.q_min, j.q_max);
    clamped = clamped || std::abs(v - leg_q[i]) > kIkLimitTolerance;
    (*q)[Index(joints[i])] = v;
  }
  return clamped;
}

IkStatus LegStatus(bool reachable, bool limited) {
  if (!reachable) return IkStatus::kUnreachable;
  return limited ? IkStatus::kJointLimit : IkStatus::kOk;
}

int Severity(IkStatus s) {
  switch (s) {
    case IkStatus::kOk:
      return 0;
    case IkStatus::kJointLimit:
      return 1;
    case IkStatus::kUnreachable:
      return 2;
    case IkStatus::kInvalidInput:
      return 3;
  }
  return 3;
}

}  // namespace

IkStatus WorseStatus(IkStatus a, IkStatus b) { return Severity(a) >= Severity(b) ? a : b; }

IkStatus SolveLegIkWithHipYawPitch(const BodyModel& model, const Eigen::Isometry3d& X_TS, Side side,
                                   double hip_yaw_pitch, JointArray* q, double* yaw_residual) {
  if (!IsValidPose(X_TS) || !std::isfinite(hip_yaw_pitch)) return IkStatus::kInvalidInput;
  const LegSolution sol =
      SolveWithHipYawPitch(model, CalcHipTarget(model.leg, X_TS, side), side, hip_yaw_pitch);
  const bool limited = WriteLeg(model, sol.q, side, q);
  if (yaw_residual != nullptr) *yaw_residual = sol.yaw_residual;
  return LegStatus(sol.reachable, limited);
}

LegIkResult SolveLegIk(const BodyModel& model, const Eigen::Isometry3d& X_TL,
                       const Eigen::Isometry3d& X_TR, double left_weight, JointArray* q) {
  LegIkResult result;
  // reject what has no meaning; *q stays as it was
  if (!IsValidPose(X_TL) || !IsValidPose(X_TR) || !(left_weight >= 0.0 && left_weight <= 1.0)) {
    result.status = result.left = result.right = IkStatus::kInvalidInput;
    result.hip_yaw_pitch = (*q)[Index(Joint::kLHipYawPitch)];
    return result;
  }
  const HipTarget target_l = CalcHipTarget(model.leg, X_TL, Side::kLeft);
  const HipTarget target_r = CalcHipTarget(model.leg, X_TR, Side::kRight);

  // step 1: each leg alone
  result.hip_yaw_pitch_left = CalcOwnHipYawPitch(model, target_l, Side::kLeft);
  result.hip_yaw_pitch_right = CalcOwnHipYawPitch(model, target_r, Side::kRight);

  // step 2: merge, clamp to the limits of both joints
  const JointModel& jl = model.joints[Index(Joint::kLHipYawPitch)];
  const JointModel& jr = model.joints[Index(Joint::kRHipYawPitch)];
  const double merged =
      left_weight * result.hip_yaw_pitch_left + (1.0 - left_weight) * result.hip_yaw_pitch_right;
  const double q0 = Clamp(merged, std::max(jl.q_min, jr.q_min), std::min(jl.q_max, jr.q_max));
  const bool q0_limited = std::abs(q0 - merged) > kIkLimitTolerance;
  result.hip_yaw_pitch = q0;

  // step 3: both legs again with the merged value
  const LegSolution sol_l = SolveWithHipYawPitch(model, target_l, Side::kLeft, q0);
  const LegSolution sol_r = SolveWithHipYawPitch(model, target_r, Side::kRight, q0);
  const bool limited_l = WriteLeg(model, sol_l.q, Side::kLeft, q);
  const bool limited_r = WriteLeg(model, sol_r.q, Side::kRight, q);
  result.yaw_residual_left = sol_l.yaw_residual;
  result.yaw_residual_right = sol_r.yaw_residual;
  result.left = LegStatus(sol_l.reachable, limited_l || q0_limited);
  result.right = LegStatus(sol_r.reachable, limited_r || q0_limited);
  result.status = WorseStatus(result.left, result.right);
  return result;
}

void ClampToLimits(const BodyModel& model, JointArray* q) {
  for (int i = 0; i < kNumJoints; ++i) {
    (*q)[i] = Clamp((*q)[i], model.joints[i].q_min, model.joints[i].q_max);
  }
}

}  // namespace lipmwalk::body
