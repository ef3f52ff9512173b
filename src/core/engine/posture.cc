#include "core/engine/posture.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace lipmwalk::engine {

Eigen::Matrix3d TorsoRotation(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Isometry3d ToIsometry(const SolePose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = TorsoRotation(pose.roll, pose.pitch, pose.yaw);
  X.translation() << pose.x, pose.y, pose.z;
  return X;
}

double CalcTorsoRoll(const BodyMotionParams& params, const PostureTarget& target,
                     double stance_width) {
  const double offset = target.p_FC.y() - 0.5 * (target.left.y + target.right.y);
  const double roll = std::clamp(-params.torso_roll_per_com_offset * offset, -params.max_torso_roll,
                                 params.max_torso_roll);
  if (!(params.torso_roll_fade_spread > 0.0)) return roll;
  // the fade over the soles' spread beyond the stance's width (wide sideways steps)
  const double spread =
      std::abs(target.left.y - target.right.y) - stance_width - params.torso_roll_fade_start;
  return roll * std::clamp(1.0 - spread / params.torso_roll_fade_spread, 0.0, 1.0);
}

double PlannedTorsoRoll(double amplitude, double u, double ramp_share) {
  constexpr double kPi = 3.14159265358979323846;
  const double share = std::clamp(ramp_share, 1e-3, 0.5);
  const double v = std::clamp(u, 0.0, 1.0);
  return amplitude * std::sin(0.5 * kPi * std::min(1.0, std::min(v, 1.0 - v) / share));
}

double LimitTorsoRollRate(double roll, double last_roll, double max_rate, double dt) {
  if (!(max_rate > 0.0)) return roll;
  const double step = max_rate * dt;
  return std::clamp(roll, last_roll - step, last_roll + step);
}

void SetArmsAndHead(const StanceParams& stance, double arm_swing, JointArray* q) {
  JointArray& j = *q;
  j[Index(Joint::kHeadYaw)] = 0.0;
  j[Index(Joint::kHeadPitch)] = 0.0;
  // left arm; the right one mirrored (roll and yaw change sign), swinging the other way
  j[Index(Joint::kLShoulderPitch)] = stance.arm_shoulder_pitch - arm_swing;
  j[Index(Joint::kLShoulderRoll)] = stance.arm_shoulder_roll;
  j[Index(Joint::kLElbowYaw)] = stance.arm_elbow_yaw;
  j[Index(Joint::kLElbowRoll)] = stance.arm_elbow_roll;
  j[Index(Joint::kLWristYaw)] = 0.0;
  j[Index(Joint::kRShoulderPitch)] = stance.arm_shoulder_pitch + arm_swing;
  j[Index(Joint::kRShoulderRoll)] = -stance.arm_shoulder_roll;
  j[Index(Joint::kRElbowYaw)] = -stance.arm_elbow_yaw;
  j[Index(Joint::kRElbowRoll)] = -stance.arm_elbow_roll;
  j[Index(Joint::kRWristYaw)] = 0.0;
  j[Index(Joint::kLHand)] = 0.0;
  j[Index(Joint::kRHand)] = 0.0;
}

body::ComPlacementResult SolvePosture(const body::BodyModel& model, const StanceParams& stance,
                                      const PostureTarget& target, Eigen::Vector3d* p_FT,
                                      JointArray* q) {
  SetArmsAndHead(stance, target.arm_swing, q);
  if (target.has_upper_body) {
    for (const Joint j : kUpperBodyJoints) (*q)[Index(j)] = target.upper_body[Index(j)];
  }
  const Eigen::Matrix3d R_FT =
      TorsoRotation(target.torso_roll, target.torso_pitch, target.torso_yaw);
  const body::ComPlacementResult result =
      body::PlaceCom(model, ToIsometry(target.left), ToIsometry(target.right), target.p_FC, R_FT,
                     target.left_weight, p_FT, q);
  body::ClampToLimits(model, q);
  return result;
}

LolaJointArray MakeStiffness(const StiffnessParams& params) {
  LolaJointArray s{};
  for (int i = 0; i < kNumLolaJoints; ++i) {
    const Joint j = static_cast<Joint>(i);
    switch (j) {
      case Joint::kHeadYaw:
      case Joint::kHeadPitch:
        s[i] = params.head;
        break;
      case Joint::kLAnklePitch:
      case Joint::kLAnkleRoll:
      case Joint::kRAnklePitch:
      case Joint::kRAnkleRoll:
        s[i] = params.ankles;
        break;
      case Joint::kLHipYawPitch:
      case Joint::kLHipRoll:
      case Joint::kLHipPitch:
      case Joint::kLKneePitch:
      case Joint::kRHipRoll:
      case Joint::kRHipPitch:
      case Joint::kRKneePitch:
        s[i] = params.legs;
        break;
      default:
        s[i] = params.arms;
        break;
    }
  }
  return s;
}

}  // namespace lipmwalk::engine
