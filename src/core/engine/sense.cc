#include "core/engine/sense.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>

namespace lipmwalk::engine {
namespace {

bool Finite3(const std::array<double, 3>& v, double bound) {
  for (double x : v) {
    if (!std::isfinite(x) || std::abs(x) > bound) return false;
  }
  return true;
}

}  // namespace

CheckedSensors CheckSensorFrame(const body::BodyModel& model, const SensorFrame& frame,
                                const SensorFallback& fallback) {
  CheckedSensors out;
  if (!std::isfinite(frame.time) || frame.time <= fallback.last_time) out.faults |= kFaultTime;

  // joints: finite and near their range, else the fallback
  constexpr double kJointMargin = 0.2;  // [rad] encoders may read slightly beyond the limits
  const JointArray q = FromLola(frame.joint_position);
  for (int i = 0; i < kNumJoints; ++i) {
    const body::JointModel& j = model.joints[i];
    const bool ok =
        std::isfinite(q[i]) && q[i] >= j.q_min - kJointMargin && q[i] <= j.q_max + kJointMargin;
    out.q[i] = ok ? q[i] : fallback.q[i];
    if (!ok) out.faults |= kFaultJointPosition;
  }
  out.q[Index(Joint::kRHipYawPitch)] = out.q[Index(Joint::kLHipYawPitch)];

  // IMU: all or nothing
  const bool angles_ok =
      std::isfinite(frame.torso_angles[0]) && std::isfinite(frame.torso_angles[1]) &&
      std::abs(frame.torso_angles[0]) < 1.5 && std::abs(frame.torso_angles[1]) < 1.5;
  out.imu_valid =
      angles_ok && Finite3(frame.gyroscope, 30.0) && Finite3(frame.accelerometer, 100.0);
  if (out.imu_valid) {
    out.gyroscope = frame.gyroscope;
    out.accelerometer = frame.accelerometer;
    out.torso_angles = frame.torso_angles;
  } else {
    out.torso_angles = {fallback.roll, fallback.pitch};
    out.faults |= kFaultImu;
  }

  for (double f : frame.fsr) {
    if (!std::isfinite(f) || f < -1.0 || f > 30.0) out.faults |= kFaultFsr;
  }
  if (!(out.faults & kFaultFsr)) out.fsr = frame.fsr;
  return out;
}

int CountFrameRepeats(const SensorFrame& frame, FrameRepeatState* state) {
  auto same = [](const auto& a, const auto& b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  const bool repeat = state->has_frame && same(frame.joint_position, state->joint_position) &&
                      same(frame.gyroscope, state->gyroscope) &&
                      same(frame.accelerometer, state->accelerometer) &&
                      same(frame.torso_angles, state->torso_angles);
  state->repeats = repeat ? state->repeats + 1 : 0;
  state->joint_position = frame.joint_position;
  state->gyroscope = frame.gyroscope;
  state->accelerometer = frame.accelerometer;
  state->torso_angles = frame.torso_angles;
  state->has_frame = true;
  return state->repeats;
}

void DiscardStaleMeasurement(const SensorFallback& fallback, CheckedSensors* sensors) {
  sensors->q = fallback.q;
  sensors->q[Index(Joint::kRHipYawPitch)] = sensors->q[Index(Joint::kLHipYawPitch)];
  sensors->gyroscope = {};
  sensors->accelerometer = {};
  sensors->torso_angles = {fallback.roll, fallback.pitch};
  sensors->imu_valid = false;
  sensors->faults |= kFaultFrozenFrame;
}

MeasuredCom MeasureCom(const body::BodyModel& model, const JointArray& q, double roll, double pitch,
                       bool sole_axes) {
  body::LinkPoses poses;
  body::CalcLinkPoses(model, q, &poses);
  MeasuredCom m;
  m.p_TC = body::CalcCenterOfMass(model, poses);
  // torso orientation in a gravity-aligned frame G without yaw
  const Eigen::Matrix3d R_GT = (Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                   .toRotationMatrix();
  std::array<Eigen::Vector3d, 2> p_GS;  // the soles in G [m]
  std::array<double, 2> heading{};      // the soles' headings in G [rad]
  for (body::Side side : {body::Side::kLeft, body::Side::kRight}) {
    const int i = body::Index(side);
    const Eigen::Isometry3d X_TS = body::CalcSolePose(model, poses, side);
    p_GS[i] = R_GT * X_TS.translation();
    // the sole's heading in G: its x axis projected on the ground
    const Eigen::Vector3d x_S = R_GT * X_TS.linear().col(0);
    heading[i] = std::atan2(x_S.y(), x_S.x());
    const Eigen::Vector3d p_GSC = R_GT * m.p_TC - p_GS[i];  // sole to CoM, in G
    const Eigen::AngleAxisd R_HG(-heading[i], Eigen::Vector3d::UnitZ());
    m.p_SC[i] = R_HG * p_GSC;
    m.z_S[i] = sole_axes ? Eigen::Vector3d(R_HG * (R_GT * X_TS.linear().col(2)))
                         : Eigen::Vector3d::UnitZ();
  }
  const Eigen::Vector2d p_LR =
      Eigen::Rotation2Dd(-heading[0]) * (p_GS[1] - p_GS[0]).head<2>();  // left sole to right
  m.X_LR = {p_LR.x(), p_LR.y(), WrapAngle(heading[1] - heading[0])};
  return m;
}

}  // namespace lipmwalk::engine
