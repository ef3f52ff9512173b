// Fuzz target: the walking engine's Update (include/lipmwalk/walking_engine.h) with arbitrary
// sensor frames and walk requests, NaN, +-inf and 1e308 included.
//
// The bytes are a program of cycles. Each step starts with an op byte: bit 0 reads a new walk
// request (mode, speed, target, ratio, steps, id; numbers from FuzzInput::Double), bits 1-4
// overwrite parts of that cycle's sensor frame (joint angles, the IMU, the FSRs, the time) with
// fuzzed numbers, bits 5-7 repeat the cycle 1 to 8 times; op 0x1f resets the engine; op 0x3f
// asks for a run-time parameter change (WalkingEngine::SetParams: the posture's parameters moved
// by fuzzed amounts, valid or not). A request also carries a fuzzed head and arm request
// (UpperBodyRequest) when its next byte says so. Between the
// overwrites the frame is the kinematic echo of the previous cycle's targets (the robot is
// exactly where it was told to be, its support sole flat, the time advancing by the cycle), so
// that the engine walks as on a robot and the fuzzed values hit a walking engine.
//
// Invariants, every cycle: every number of MotionOutput is finite (targets, stiffness, odometry,
// phase, WalkDebug); every joint target is within the official joint limits (nao_data.h); every
// stiffness in [0, 1], the phase in [0, 1]. After the program: the engine is not stuck — with the
// echo and a stand request it stands again (WalkState::kStanding) within 10 s.
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/body/body_model.h"
#include "core/body/kinematics.h"
#include "core/body/nao_data.h"
#include "fuzz/fuzz_common.h"
#include "lipmwalk/walking_engine.h"

namespace {

using namespace lipmwalk;
using lipmwalk::fuzz::AllFinite;
using lipmwalk::fuzz::FuzzInput;

constexpr int kMaxCycles = 1500;          // of the program (18 s at 12 ms)
constexpr double kRecoveryTime_s = 10.0;  // to stand again after the program
constexpr double kLimitTolerance_rad = 1e-9;

// The torso [roll, pitch] of the posture q standing flat on the `support` sole (kBoth: the left
// one), as the frame's torso_angles (the same as tests/core/engine/echo_torso.h).
std::array<double, 2> EchoTorsoAngles(const body::BodyModel& model, const LolaJointArray& q,
                                      SupportLeg support) {
  body::LinkPoses poses;
  body::CalcLinkPoses(model, FromLola(q), &poses);
  const body::Side side = support == SupportLeg::kRight ? body::Side::kRight : body::Side::kLeft;
  const Eigen::Vector3d up = body::CalcSolePose(model, poses, side).linear().col(2);
  return {std::atan2(up.y(), up.z()), -std::asin(std::clamp(up.x(), -1.0, 1.0))};
}

bool Finite(const Pose2& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta);
}

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string Describe(const WalkRequest& r) {
  std::string s = "request mode " + std::to_string(static_cast<int>(r.mode)) + " speed (" +
                  Num(r.speed.x) + ", " + Num(r.speed.y) + ", " + Num(r.speed.theta) +
                  ") target (" + Num(r.target.x) + ", " + Num(r.target.y) + ", " +
                  Num(r.target.theta) + ") ratio " + Num(r.target_speed_ratio) + " steps " +
                  std::to_string(r.num_steps);
  for (int k = 0; k < r.num_steps && k < kMaxRequestedSteps; ++k) {
    const Pose2& p = r.steps[k].step;
    s += " [" + Num(p.x) + ", " + Num(p.y) + ", " + Num(p.theta) + "]";
  }
  return s;
}

void Check(const MotionOutput& out, int cycle, const WalkRequest& request) {
  const std::string at = " at cycle " + std::to_string(cycle) + ", " + Describe(request);
  const body::RobotData& nao = body::NaoData();
  for (int j = 0; j < kNumLolaJoints; ++j) {
    const double q = out.joint_target[j];
    const body::JointData& jd = nao.joints[j];
    FUZZ_CHECK(std::isfinite(q), std::string("joint target ") + jd.name + " is not finite" + at);
    FUZZ_CHECK(q >= jd.q_min - kLimitTolerance_rad && q <= jd.q_max + kLimitTolerance_rad,
               std::string("joint target ") + jd.name + " = " + std::to_string(q) +
                   " outside its limits [" + std::to_string(jd.q_min) + ", " +
                   std::to_string(jd.q_max) + "]" + at);
    const double k = out.stiffness[j];
    FUZZ_CHECK(std::isfinite(k) && k >= 0.0 && k <= 1.0,
               std::string("stiffness of ") + jd.name + " = " + std::to_string(k) + at);
  }
  FUZZ_CHECK(Finite(out.odometry_delta) && Finite(out.odometry), "odometry not finite" + at);
  FUZZ_CHECK(std::isfinite(out.phase) && out.phase >= 0.0 && out.phase <= 1.0,
             "phase " + std::to_string(out.phase) + at);
  const int support = static_cast<int>(out.support_leg);
  const int state = static_cast<int>(out.state);
  FUZZ_CHECK(support >= 0 && support <= 2 && state >= 0 && state <= 3, "bad enum" + at);
  const WalkDebug& d = out.debug;
  FUZZ_CHECK(AllFinite(d.com_expected) && AllFinite(d.com_measured) && AllFinite(d.com_estimated) &&
                 AllFinite(d.com_innovation) && AllFinite(d.com_target) && AllFinite(d.pivot) &&
                 AllFinite(d.x0) && AllFinite(d.xd0),
             "a WalkDebug CoM quantity is not finite" + at);
  FUZZ_CHECK(std::isfinite(d.t) && std::isfinite(d.t_b) && std::isfinite(d.t_e) && Finite(d.step) &&
                 Finite(d.next_step) && Finite(d.feet_measured) && std::isfinite(d.cycle_cost_us),
             "a WalkDebug phase or step quantity is not finite" + at);
}

WalkRequest ReadRequest(FuzzInput* in, const WalkRequest& previous) {
  WalkRequest r = previous;
  const std::uint8_t head = in->Byte();
  r.mode = static_cast<WalkRequest::Mode>(head % 4);
  if (head & 0x04) r.id += 1;
  switch (r.mode) {
    case WalkRequest::Mode::kStand:
      break;
    case WalkRequest::Mode::kSpeed:
      r.speed = {in->Double(0.4), in->Double(0.2), in->Double(2.0)};
      break;
    case WalkRequest::Mode::kTarget:
      r.target = {in->Double(3.0), in->Double(3.0), in->Double(4.0)};
      if (head & 0x08) r.target_speed_ratio = in->Double(1.0);
      break;
    case WalkRequest::Mode::kSteps:
      r.num_steps = (head >> 4) % (kMaxRequestedSteps + 1);
      for (int k = 0; k < r.num_steps; ++k) {
        r.steps[k].step = {in->Double(0.1), in->Double(0.1), in->Double(0.5)};
      }
      break;
  }
  const std::uint8_t upper = in->Byte();
  if (upper & 0x01) {
    r.upper_body.head = (upper & 0x02) != 0;
    r.upper_body.head_yaw_rad = in->Double(3.0);
    r.upper_body.head_pitch_rad = in->Double(1.0);
  }
  if (upper & 0x04) {
    r.upper_body.arms = (upper & 0x08) != 0;
    for (int k = 0; k < 6; ++k) {
      r.upper_body.left_arm_rad[k] = in->Double(3.0);
      r.upper_body.right_arm_rad[k] = in->Double(3.0);
    }
  }
  return r;
}

// A run-time parameter change: the defaults with the posture's parameters moved (SetParams
// refuses what is invalid, non-finite and out of range included).
Params ReadParams(FuzzInput* in) {
  Params p;
  p.stance.com_height += in->Double(0.05);
  p.stance.foot_y += in->Double(0.02);
  p.stance.torso_pitch += in->Double(0.2);
  p.pendulum.single_support_duration += in->Double(0.1);
  p.planner.max_speed_forward += in->Double(0.2);
  return p;
}

// Overwrites parts of the frame as the op byte says.
void Perturb(std::uint8_t op, FuzzInput* in, SensorFrame* f) {
  if (op & 0x02) {  // joints: one, or all
    const int which = in->Byte() % (kNumLolaJoints + 1);
    if (which == kNumLolaJoints) {
      for (double& q : f->joint_position) q = in->Double(3.0);
    } else {
      f->joint_position[which] = in->Double(3.0);
    }
  }
  if (op & 0x04) {  // the IMU: a bit per vector
    const std::uint8_t which = in->Byte();
    if (which & 1)
      for (double& v : f->accelerometer) v = in->Double(30.0);
    if (which & 2)
      for (double& v : f->gyroscope) v = in->Double(10.0);
    if (which & 4)
      for (double& v : f->torso_angles) v = in->Double(1.0);
  }
  if (op & 0x08) {
    for (double& v : f->fsr) v = in->Double(5.0);
  }
  if (op & 0x10) f->time = in->Double(100.0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const Params params;  // the engine's defaults
  static const body::BodyModel model = body::MakeBodyModel();
  WalkingEngine engine(params);
  const double dt = params.cycle_time;
  FuzzInput in(data, size);

  LolaJointArray target = engine.StandPosture();
  SupportLeg support = SupportLeg::kBoth;
  double t = 0.0;
  const auto echo = [&]() {
    SensorFrame f;
    f.time = t;
    f.joint_position = target;
    f.torso_angles = EchoTorsoAngles(model, target, support);
    return f;
  };
  const auto cycle = [&](const SensorFrame& f, const WalkRequest& request, int n) {
    const MotionOutput out = engine.Update(f, request);
    Check(out, n, request);
    target = out.joint_target;
    support = out.support_leg;
    t += dt;
    return out;
  };

  WalkRequest request;
  int n = 0;
  while (!in.empty() && n < kMaxCycles) {
    const std::uint8_t op = in.Byte();
    if (op == 0x1f) {
      engine.Reset();
      continue;
    }
    if (op == 0x3f) {
      engine.SetParams(ReadParams(&in));
      continue;
    }
    if (op & 0x01) request = ReadRequest(&in, request);
    // the fuzzed values of this op, kept for its repeats
    SensorFrame overwrite = echo();
    Perturb(op, &in, &overwrite);
    const int repeat = 1 + (op >> 5);
    for (int k = 0; k < repeat && n < kMaxCycles; ++k, ++n) {
      SensorFrame f = echo();
      if (op & 0x02) f.joint_position = overwrite.joint_position;
      if (op & 0x04) {
        f.accelerometer = overwrite.accelerometer;
        f.gyroscope = overwrite.gyroscope;
        f.torso_angles = overwrite.torso_angles;
      }
      if (op & 0x08) f.fsr = overwrite.fsr;
      if (op & 0x10) f.time = overwrite.time;
      cycle(f, request, n);
    }
  }

  // not stuck: a stand request with a sane robot ends in the stand
  const WalkRequest stand;
  const int recovery_cycles = static_cast<int>(kRecoveryTime_s / dt);
  for (int k = 0; k < recovery_cycles; ++k, ++n) {
    const MotionOutput out = cycle(echo(), stand, n);
    if (out.state == WalkState::kStanding) return 0;
  }
  lipmwalk::fuzz::FuzzFail("the engine does not stand within " + std::to_string(kRecoveryTime_s) +
                           " s of a stand request after " + std::to_string(n - recovery_cycles) +
                           " fuzzed cycles (the last fuzzed " + Describe(request) + ")");
}
