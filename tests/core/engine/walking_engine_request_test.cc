// The engine's boundary against hostile input (issue 11): walk requests with NaN, inf, absurd
// finite values and out-of-domain fields, a frozen sensor frame, a start posture beyond the joint
// limits. Each test names what ba82c00 did with that input. The robot is the kinematic echo
// (echo_loop.h): exactly its joint targets, one cycle late.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "common/alloc_counter.h"  // counts this program's heap allocations
#include "core/body/nao_data.h"
#include "echo_loop.h"
#include "lipmwalk/walking_engine.h"
#include "walk_requests.h"

namespace lipmwalk {
namespace {

using testing::Speed;
using testing::Stand;
using testing::Steps;
using testing::Target;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

const body::RobotData& Nao() { return body::NaoData(); }

// Every joint target finite and inside the joint's range (nao_data.h).
bool WithinJointLimits(const LolaJointArray& q, std::string* why) {
  for (int j = 0; j < kNumLolaJoints; ++j) {
    const body::JointData& jd = Nao().joints[j];
    if (!std::isfinite(q[j]) || q[j] < jd.q_min || q[j] > jd.q_max) {
      *why = std::string(jd.name) + " = " + std::to_string(q[j]);
      return false;
    }
  }
  return true;
}

// Single support phases the engine went through: the phase durations t_e - t_b of the in-sync
// phase, one per phase (a new phase starts where the phase time jumps back), and the steps that
// led into them.
struct PhaseLog {
  std::vector<double> durations;
  std::vector<Pose2> steps;
  double last_t = 0.0;
  bool walking = false;
  void Record(const MotionOutput& out) {
    const bool in_phase = out.state == WalkState::kWalking;
    if (in_phase && (!walking || out.debug.t < last_t)) {
      durations.push_back(out.debug.t_e - out.debug.t_b);
      steps.push_back(out.debug.step);
    }
    walking = in_phase;
    last_t = in_phase ? out.debug.t : 0.0;
  }
  double MinDuration() const {
    return durations.empty() ? 0.0 : *std::min_element(durations.begin(), durations.end());
  }
};

// Runs `request` until the engine stands (or max_cycles); the number of cycles it took.
int UntilStanding(EchoLoop* loop, const WalkRequest& request, int max_cycles) {
  for (int k = 0; k < max_cycles; ++k) {
    if (loop->Step(request).state == WalkState::kStanding && k > 0) return k;
  }
  return max_cycles;
}

// Finding 1 of issue 11: a NaN or inf in a request (speed, target, target_speed_ratio, a step)
// turned the joint targets NaN within 27 cycles on ba82c00, for good (30 s of sane requests did
// not recover). Now each is rejected at the boundary: every cycle that carries it has
// kFaultRequest and is counted, the last valid request (walking at 0.15 m/s) stays in force, the
// targets stay finite and within the joint limits, and a stand request afterwards stops the walk.
GTEST_TEST(WalkingEngineRequestTest, NonFiniteRequestsAreRejectedAndTheLastValidOneStays) {
  struct Case {
    const char* what;
    WalkRequest request;
  };
  std::vector<Case> cases;
  cases.push_back({"speed NaN", Speed(kNaN, kNaN, kNaN)});
  cases.push_back({"speed vx NaN", Speed(kNaN, 0.0, 0.0)});
  cases.push_back({"speed +inf", Speed(kInf, 0.0, 0.0)});
  cases.push_back({"speed -inf turn", Speed(0.1, 0.0, -kInf)});
  cases.push_back({"target NaN", Target(kNaN, 0.0, 0.0)});
  cases.push_back({"target inf heading", Target(1.0, 0.0, kInf)});
  WalkRequest ratio = Target(1.0, 0.5, 0.0);
  ratio.target_speed_ratio = kNaN;
  cases.push_back({"target_speed_ratio NaN", ratio});
  cases.push_back({"step NaN", Steps({{0.03, 0.0, 0.0}, {kNaN, 0.0, 0.0}})});
  cases.push_back({"step -inf", Steps({{0.03, -kInf, 0.0}})});
  WalkRequest unused = Speed(0.1, 0.0, 0.0);
  unused.steps[15].step.theta = kNaN;  // a field the mode does not use
  cases.push_back({"NaN in an unused step", unused});

  const Params params;
  const WalkRequest walk = Speed(0.15, 0.0, 0.0);
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    // `loop` gets the bad request, `reference` keeps getting the last valid one
    EchoLoop loop(params), reference(params);
    for (int k = 0; k < 100; ++k) loop.Step(Stand()), reference.Step(Stand());
    for (int k = 0; k < 200; ++k) loop.Step(walk), reference.Step(walk);
    ASSERT_EQ(loop.out().state, WalkState::kWalking);
    EXPECT_EQ(loop.out().debug.rejected_requests, 0u);
    std::string why;
    int unflagged = 0, outside = 0, different = 0;
    for (int k = 0; k < 250; ++k) {  // 3 s of the bad request, every cycle
      const MotionOutput& out = loop.Step(c.request);
      const MotionOutput& ref = reference.Step(walk);
      if (!(out.debug.faults & kFaultRequest)) ++unflagged;
      if (!WithinJointLimits(out.joint_target, &why) || !IsFinite(out)) ++outside;
      // the last valid request stays in force: the walk is exactly the reference's
      if (out.joint_target != ref.joint_target || out.odometry.x != ref.odometry.x) ++different;
    }
    EXPECT_EQ(unflagged, 0);
    EXPECT_EQ(outside, 0) << why;
    EXPECT_EQ(different, 0);
    EXPECT_EQ(loop.out().debug.rejected_requests, 250u);
    EXPECT_EQ(loop.out().state, WalkState::kWalking);
    EXPECT_GT(loop.out().odometry.x, 0.3);  // 5.4 s, most of it at 0.15 m/s
    // a valid request clears the fault, a stand request stops the walk
    EXPECT_EQ(loop.Step(walk).debug.faults & kFaultRequest, 0u);
    EXPECT_LT(UntilStanding(&loop, Stand(), 400), 400);
    EXPECT_TRUE(WithinJointLimits(loop.out().joint_target, &why)) << why;
    EXPECT_TRUE(IsFinite(loop.out()));
  }
}

// Finding 2 of issue 11: `target 1e308 1e308 0` (a finite request, accepted by a request line)
// left the planner's stored speed NaN on ba82c00: phases of 50 ms (20 support changes per
// second), zero steps, planning failures climbing 20 per second, stand requests ignored. Now the
// target is clipped to engine::kMaxTargetDistance along its direction: the engine walks towards
// it with phases of nominal length and real steps, the odometry is the composition of the steps
// it took, and a stand request stops it.
GTEST_TEST(WalkingEngineRequestTest, AFarTargetIsClippedAndWalkedTowardsSanely) {
  Params params;
  params.observer.measured_odometry = false;  // the odometry: the commanded steps, exactly
  params.observer.gyro_odometry = false;      // the echo's gyro stays 0
  for (const Pose2& target : {Pose2{1e308, 1e308, 0.0}, Pose2{-1e308, 0.0, 1e308},
                              Pose2{std::numeric_limits<double>::max(), 0.0, 0.0}}) {
    SCOPED_TRACE(target.x);
    EchoLoop loop(params);
    for (int k = 0; k < 100; ++k) loop.Step(Stand());
    PhaseLog log;
    const WalkRequest request = Target(target.x, target.y, target.theta);
    for (int k = 0; k < 700; ++k) log.Record(loop.Step(request));  // 8.4 s
    const MotionOutput& out = loop.out();
    EXPECT_EQ(out.state, WalkState::kWalking);
    EXPECT_TRUE(IsFinite(out));
    EXPECT_EQ(out.debug.faults & kFaultRequest, 0u);  // clipped, not rejected
    EXPECT_LE(out.debug.planning_failures, 2u);
    // phases of the nominal length (0.25 s; a lateral step shortens one by 1.85 s/m x 0.11 m at
    // most, planner.duration_per_step_y): never the 50 ms of ba82c00
    ASSERT_GT(log.durations.size(), 20u);
    EXPECT_GT(log.MinDuration(), 0.15);
    // it walked towards the target: well over a metre in its direction
    const double heading = std::atan2(target.y, target.x);
    const double along = out.odometry.x * std::cos(heading) + out.odometry.y * std::sin(heading);
    if (target.theta == 0.0) {
      EXPECT_GT(along, 1.0);
    }
    // the odometry is the composition of the executed steps (start and first phase: zero steps)
    Pose2 executed;
    for (const Pose2& s : log.steps) executed = Compose(executed, s);
    EXPECT_NEAR(out.odometry.x, executed.x, 0.1);  // the phase in progress: up to one step
    EXPECT_NEAR(out.odometry.y, executed.y, 0.1);
    // a stand request stops it
    EXPECT_LT(UntilStanding(&loop, Stand(), 500), 500);
  }
}

// Finding 2, the speed variants: vx = NaN for 20 cycles (then a sane speed), speed (inf, 0, 0),
// and a finite but absurd speed (1e308, 0, 0). On ba82c00 the first two left the planner's speed
// NaN for good (50 ms phases); the absurd one was scaled to a zero speed. Now the non-finite ones
// are rejected, the absurd one is clipped to the speed limit along its direction (0.30 m/s), and
// a following sane speed walks with nominal phases at that speed.
GTEST_TEST(WalkingEngineRequestTest, BadSpeedsLeaveThePlannerSane) {
  Params params;
  params.observer.measured_odometry = false;
  params.observer.gyro_odometry = false;
  struct Case {
    const char* what;
    WalkRequest request;
    int cycles;
    bool rejected;
  };
  const std::vector<Case> cases = {{"vx NaN for 20 cycles", Speed(kNaN, 0.0, 0.0), 20, true},
                                   {"speed (inf, 0, 0)", Speed(kInf, 0.0, 0.0), 200, true},
                                   {"speed (1e308, 0, 0)", Speed(1e308, 0.0, 0.0), 500, false}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    EchoLoop loop(params);
    for (int k = 0; k < 100; ++k) loop.Step(Stand());
    for (int k = 0; k < 100; ++k) loop.Step(Speed(0.1, 0.0, 0.0));
    for (int k = 0; k < c.cycles; ++k) {
      const MotionOutput& out = loop.Step(c.request);
      EXPECT_EQ((out.debug.faults & kFaultRequest) != 0, c.rejected);
      ASSERT_TRUE(IsFinite(out));
    }
    if (!c.rejected) {
      // clipped along its direction: the walk is the one at the forward limit (to the rounding
      // of the clip's scale, an ulp of the speed); ba82c00 scaled it to a zero speed
      EchoLoop reference(params);
      for (int k = 0; k < 100; ++k) reference.Step(Stand());
      for (int k = 0; k < 100; ++k) reference.Step(Speed(0.1, 0.0, 0.0));
      for (int k = 0; k < c.cycles; ++k) {
        reference.Step(Speed(params.planner.max_speed_forward, 0.0, 0.0));
      }
      EXPECT_NEAR(loop.out().odometry.x, reference.out().odometry.x, 1e-9);
      EXPECT_GT(loop.out().odometry.x, 0.8);
    }
    PhaseLog log;
    const double x0 = loop.out().odometry.x;
    const int n = static_cast<int>(4.0 / params.cycle_time);
    for (int k = 0; k < n; ++k) log.Record(loop.Step(Speed(0.1, 0.0, 0.0)));
    EXPECT_GT(log.MinDuration(), 0.2);
    EXPECT_LT(log.durations.size(), 20u);  // 4 s of 0.25 s phases: 16
    EXPECT_LE(loop.out().debug.planning_failures, 2u);
    // 0.1 m/s (from up to 0.3 m/s, decelerating 0.05 m/s per step: within the first second)
    EXPECT_NEAR(loop.out().odometry.x - x0, 0.4, 0.15);
    EXPECT_LT(UntilStanding(&loop, Stand(), 500), 500);
  }
}

// Finding 3 of issue 11: requests outside their fields' domains. On ba82c00 a mode outside the
// enum stopped the walk (the planner read it as no request), num_steps = -1 stopped it too (an
// empty list), num_steps = 17 ran 16 steps of whatever the array held, and a target_speed_ratio
// of 0 or below walked at 5 % of the limits. Now each is rejected (kFaultRequest) and the last
// valid request, walking at 0.15 m/s, goes on.
GTEST_TEST(WalkingEngineRequestTest, OutOfDomainFieldsAreRejected) {
  std::vector<std::pair<const char*, WalkRequest>> cases;
  for (int mode : {-1, 4, 7, 1 << 30}) {
    WalkRequest r = Speed(0.1, 0.0, 0.0);
    r.mode = static_cast<WalkRequest::Mode>(mode);
    cases.emplace_back("mode", r);
  }
  for (int n : {-1, kMaxRequestedSteps + 1, 1 << 30}) {
    WalkRequest r = Steps({{0.03, 0.0, 0.0}});
    r.num_steps = n;
    cases.emplace_back("num_steps", r);
  }
  for (double ratio : {0.0, -0.5, -1e308}) {
    WalkRequest r = Target(2.0, 0.0, 0.0);
    r.target_speed_ratio = ratio;
    cases.emplace_back("target_speed_ratio", r);
  }
  const Params params;
  for (const auto& [what, request] : cases) {
    SCOPED_TRACE(what);
    EchoLoop loop(params), reference(params);
    const WalkRequest walk = Speed(0.15, 0.0, 0.0);
    for (int k = 0; k < 100; ++k) loop.Step(Stand()), reference.Step(Stand());
    for (int k = 0; k < 150; ++k) loop.Step(walk), reference.Step(walk);
    int unflagged = 0, different = 0;
    for (int k = 0; k < 250; ++k) {
      const MotionOutput& out = loop.Step(request);
      if (!(out.debug.faults & kFaultRequest)) ++unflagged;
      if (out.joint_target != reference.Step(walk).joint_target) ++different;
    }
    EXPECT_EQ(unflagged, 0);
    EXPECT_EQ(different, 0);  // the walk goes on exactly as with the last valid request
    EXPECT_EQ(loop.out().debug.rejected_requests, 250u);
    EXPECT_EQ(loop.out().state, WalkState::kWalking);
  }
}

// Smaller finding of issue 11: a start posture outside the joint limits (the sensor check accepts
// encoders up to 0.2 rad past a limit) was echoed as the target for 33 cycles on ba82c00, up to
// 0.035 rad past the limit. Now the targets are within the limits from the first cycle: the
// first target is the measured posture clamped into the limits, and the blend into the stand goes
// on from there within the motors' speed.
GTEST_TEST(WalkingEngineRequestTest, AStartPostureBeyondTheLimitsNeverBecomesATarget) {
  const Params params;
  LolaJointArray q0 = WalkingEngine(params).StandPosture();
  // 0.035 rad past the limit, both sides, in the joints that start far from the stand
  const Joint past_max[] = {Joint::kLKneePitch, Joint::kRAnkleRoll, Joint::kLShoulderPitch};
  const Joint past_min[] = {Joint::kRKneePitch, Joint::kLAnklePitch, Joint::kHeadYaw};
  for (Joint j : past_max) q0[Index(j)] = Nao().joints[Index(j)].q_max + 0.035;
  for (Joint j : past_min) q0[Index(j)] = Nao().joints[Index(j)].q_min - 0.035;
  EchoLoop loop(params, q0);
  std::string why;
  int outside = 0;
  for (int k = 0; k < 150; ++k) {
    const MotionOutput& out = loop.Step(Stand());
    if (!WithinJointLimits(out.joint_target, &why)) {
      ++outside;
      ADD_FAILURE() << "cycle " << k << ": " << why;
    }
    if (k == 0) {
      for (Joint j : past_max) {
        EXPECT_NEAR(out.joint_target[Index(j)], Nao().joints[Index(j)].q_max, 2e-3);
      }
    }
  }
  EXPECT_EQ(outside, 0);
  EXPECT_EQ(loop.out().debug.faults & kFaultJointPosition, 0u);  // within the check's margin
}

// Smaller finding of issue 11: a frozen sensor frame whose time still advances went unnoticed on
// ba82c00; a gyro frozen at 0.1 rad/s (the rate of a turn) turned the odometry's heading by the
// gyro odometry's integral, 0.1 rad/s x 7 s = 0.7 rad (issue: 0.9 rad in 7 s). Now the
// kFrozenFrameRepeats-th repeat of the frame while walking is the last one taken: from the next
// on, kFaultFrozenFrame, the model instead of the stale measurement (no gyro step rotation, the
// commanded steps), and the heading stays where the commanded straight walk keeps it. The fault
// clears with the first frame that differs.
GTEST_TEST(WalkingEngineRequestTest, AFrozenFrameWhileWalkingIsDetected) {
  Params params;
  // the kinematic echo has no servo lag: its joints at a support change are the targets of a
  // delay ahead, so its "measured" step is not the executed one (slow_loop.h's step ratio off)
  params.observer.step_ratio_time_constant = 0.0;
  ASSERT_TRUE(params.observer.gyro_odometry);
  // the odometry's translation: the commanded steps (in the echo the measured ones run short by
  // the observer's delay, 60 ms, against the echo's 12 ms)
  params.observer.measured_odometry = false;
  EchoLoop loop(params);
  const WalkRequest walk = Speed(0.15, 0.0, 0.0);
  for (int k = 0; k < 100; ++k) loop.Step(Stand());
  for (int k = 0; k < 200; ++k) loop.Step(walk);
  ASSERT_EQ(loop.out().state, WalkState::kWalking);
  ASSERT_EQ(loop.out().debug.fault_count, 0u);
  SensorFrame frozen = loop.frame();
  frozen.gyroscope = {0.0, 0.0, 0.1};
  const double heading0 = loop.out().odometry.theta;
  const double x0 = loop.out().odometry.x;
  const int n = static_cast<int>(7.0 / params.cycle_time);
  std::string why;
  int flagged = 0;
  for (int k = 0; k < n; ++k) {
    const MotionOutput& out = loop.StepWith(frozen, walk);
    frozen.time += params.cycle_time;
    const bool fault = (out.debug.faults & kFaultFrozenFrame) != 0;
    // the first frame and its first kFrozenFrameRepeats repeats are taken
    EXPECT_EQ(fault, k > kFrozenFrameRepeats) << "cycle " << k;
    flagged += fault;
    EXPECT_TRUE(WithinJointLimits(out.joint_target, &why)) << why;
    EXPECT_TRUE(IsFinite(out));
  }
  EXPECT_EQ(loop.out().debug.frozen_frames, static_cast<std::uint32_t>(flagged));
  EXPECT_EQ(loop.out().state, WalkState::kWalking);
  // the heading: at most the 4 taken frames' gyro (0.1 rad/s x 48 ms) besides the walk's own
  EXPECT_LT(std::abs(WrapAngle(loop.out().odometry.theta - heading0)), 0.02);
  EXPECT_NEAR(loop.out().odometry.x - x0, 0.15 * 7.0, 0.1);
  // live again: no fault from the first differing frame on
  for (int k = 0; k < 50; ++k) {
    EXPECT_EQ(loop.Step(walk).debug.faults & kFaultFrozenFrame, 0u) << "cycle " << k;
  }
  // the end of the stop phase (targets at rest, so the echo's frames repeat) and the stand that
  // follows (the echo's frame does not change) are no fault
  int k = 0;
  for (; k < 500 && (k < 10 || loop.out().state != WalkState::kStanding); ++k) {
    EXPECT_EQ(loop.Step(Stand()).debug.faults & kFaultFrozenFrame, 0u) << "cycle " << k;
  }
  EXPECT_LT(k, 500);
  for (k = 0; k < 100; ++k) EXPECT_EQ(loop.Step(Stand()).debug.faults, kFaultNone);
}

// IsFinite (motion_output.h), the invariant the last guard keeps and a fuzzer checks: any one
// non-finite number anywhere in the output makes it false.
GTEST_TEST(WalkingEngineRequestTest, IsFiniteSeesEveryNumberOfTheOutput) {
  MotionOutput out;
  EXPECT_TRUE(IsFinite(out));
  std::vector<double*> fields = {&out.joint_target[7],
                                 &out.stiffness[0],
                                 &out.odometry.theta,
                                 &out.odometry_delta.y,
                                 &out.phase,
                                 &out.debug.com_expected[1],
                                 &out.debug.com_measured[0],
                                 &out.debug.com_estimated[1],
                                 &out.debug.com_innovation[0],
                                 &out.debug.com_target[1],
                                 &out.debug.pivot[0],
                                 &out.debug.x0[1],
                                 &out.debug.xd0[0],
                                 &out.debug.t,
                                 &out.debug.t_b,
                                 &out.debug.t_e,
                                 &out.debug.step.x,
                                 &out.debug.next_step.theta,
                                 &out.debug.feet_measured.y};
  for (double* v : fields) {
    for (double bad : {kNaN, kInf, -kInf}) {
      const double saved = *v;
      *v = bad;
      EXPECT_FALSE(IsFinite(out));
      *v = saved;
    }
  }
  out.debug.cycle_cost_us = kInf;  // a measured duration, not the engine's state
  EXPECT_TRUE(IsFinite(out));
}

// The public joint ranges (what a fuzzer checks the targets against) are the robot's.
GTEST_TEST(WalkingEngineRequestTest, JointLimitsAreTheRobotsRanges) {
  const WalkingEngine engine{Params{}};
  const LolaJointArray lo = engine.JointLowerLimits(), hi = engine.JointUpperLimits();
  for (int j = 0; j < kNumLolaJoints; ++j) {
    EXPECT_EQ(lo[j], Nao().joints[j].q_min) << Nao().joints[j].name;
    EXPECT_EQ(hi[j], Nao().joints[j].q_max) << Nao().joints[j].name;
    EXPECT_LT(lo[j], hi[j]);
  }
}

// One hostile number: NaN, infinities, denormals, the largest doubles, zeros of both signs, or a
// plausible value.
double HostileNumber(std::mt19937* rng) {
  static const double kSpecial[] = {kNaN,
                                    -kNaN,
                                    kInf,
                                    -kInf,
                                    std::numeric_limits<double>::denorm_min(),
                                    -std::numeric_limits<double>::denorm_min(),
                                    std::numeric_limits<double>::min(),
                                    1e308,
                                    -1e308,
                                    std::numeric_limits<double>::max(),
                                    std::numeric_limits<double>::lowest(),
                                    0.0,
                                    -0.0,
                                    1e-300,
                                    1e30};
  std::uniform_int_distribution<int> pick(0, 2 * static_cast<int>(std::size(kSpecial)));
  const int i = pick(*rng);
  if (i < static_cast<int>(std::size(kSpecial))) return kSpecial[i];
  std::uniform_real_distribution<double> plausible(-2.0, 2.0);
  return plausible(*rng);
}

WalkRequest HostileRequest(std::mt19937* rng) {
  WalkRequest r;
  std::uniform_int_distribution<int> mode(-2, 6), steps(-5, 20), coin(0, 3);
  r.mode = static_cast<WalkRequest::Mode>(mode(*rng));
  r.speed = {HostileNumber(rng), HostileNumber(rng), HostileNumber(rng)};
  r.target = {HostileNumber(rng), HostileNumber(rng), HostileNumber(rng)};
  r.target_speed_ratio = coin(*rng) == 0 ? HostileNumber(rng) : 1.0;
  r.num_steps = steps(*rng);
  for (StepRequest& s : r.steps) {
    // mostly finite steps, so that step lists get executed too
    s.step = coin(*rng) == 0 ? Pose2{HostileNumber(rng), HostileNumber(rng), HostileNumber(rng)}
                             : Pose2{0.05 * HostileNumber(rng) / 2.0, 0.0, 0.0};
    if (!std::isfinite(s.step.x) && coin(*rng) != 0) s.step.x = 0.02;
  }
  r.id = static_cast<std::uint32_t>((*rng)());
  return r;
}

WalkRequest SaneRequest(std::mt19937* rng) {
  std::uniform_int_distribution<int> kind(0, 3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  switch (kind(*rng)) {
    case 0:
      return Stand();
    case 1:
      return Speed(0.2 * u(*rng), 0.1 * u(*rng), 1.0 * u(*rng));
    case 2:
      return Target(1.0 * u(*rng), 0.5 * u(*rng), 1.0 * u(*rng));
    default:
      return Steps({{0.03, 0.0, 0.0}, {0.03 * u(*rng), 0.03 * u(*rng), 0.2 * u(*rng)}});
  }
}

// Item 5 of the engine side: thousands of cycles of hostile requests (NaN, inf,
// denormals, +-1e308 in every field, random modes, random step lists, a new one every cycle or
// held for a while, interleaved with sane ones), the frames from the echo. Every output is
// finite (IsFinite: the joint targets, the odometry, every WalkDebug quantity), the targets stay
// within the joint limits, nothing allocates; afterwards a stand request brings the engine to
// rest within a bounded time, and a sane speed walks with nominal phases and speed.
GTEST_TEST(WalkingEngineRequestTest, HostileRequestsNeverPoisonTheEngine) {
  Params params;
  // the kinematic echo has no servo lag: its joints at a support change are the targets of a
  // delay ahead, so its "measured" step is not the executed one (slow_loop.h's step ratio off)
  params.observer.step_ratio_time_constant = 0.0;
  params.observer.gyro_odometry = false;      // the echo's gyro stays 0
  params.observer.measured_odometry = false;  // the commanded steps (see the frozen frame's test)
  std::mt19937 rng(20261217);
  std::uniform_int_distribution<int> segment_kind(0, 2), hold(1, 120);
  for (int game = 0; game < 3; ++game) {
    SCOPED_TRACE(game);
    EchoLoop loop(params);
    for (int k = 0; k < 100; ++k) loop.Step(Stand());
    std::string why;
    int non_finite = 0, outside = 0, rejected = 0;
    long allocations = 0;
    int cycles = 0;
    while (cycles < 4000) {
      const int kind = segment_kind(rng);
      const int n = hold(rng);
      const WalkRequest held = kind == 0 ? SaneRequest(&rng) : HostileRequest(&rng);
      for (int k = 0; k < n; ++k, ++cycles) {
        // kind 2: a new hostile request every cycle
        const WalkRequest request = kind == 2 ? HostileRequest(&rng) : held;
        const long before = testing::AllocationCount();
        const MotionOutput& out = loop.Step(request);
        allocations += testing::AllocationCount() - before;
        if (!IsFinite(out)) ++non_finite;
        if (!WithinJointLimits(out.joint_target, &why)) ++outside;
        rejected += (out.debug.faults & kFaultRequest) != 0;
        EXPECT_EQ(out.debug.faults & kFaultNonFinite, 0u) << "cycle " << cycles;
      }
    }
    EXPECT_EQ(non_finite, 0);
    EXPECT_EQ(outside, 0) << why;
    EXPECT_EQ(allocations, 0);
    EXPECT_GT(rejected, 1000);  // the battery did reach the check
    EXPECT_EQ(loop.out().debug.non_finite_outputs, 0u);
    EXPECT_EQ(loop.out().debug.frozen_frames, 0u);  // the echo's frames are live
    // a stand request: at rest within 6 s (from the fastest walk: 6 steps of deceleration and
    // the stop phase take under 2 s; a step list in progress finishes its current step first)
    const int to_stand = UntilStanding(&loop, Stand(), 500);
    EXPECT_LT(to_stand, 500);
    EXPECT_EQ(loop.out().state, WalkState::kStanding);
    // a sane speed walks: nominal phases, the requested speed, no planning failure
    const std::uint32_t failures = loop.out().debug.planning_failures;
    PhaseLog log;
    const int n = static_cast<int>(6.0 / params.cycle_time);
    Pose2 at_2s;
    for (int k = 0; k < n; ++k) {
      log.Record(loop.Step(Speed(0.15, 0.0, 0.0)));
      if (k == static_cast<int>(2.0 / params.cycle_time)) at_2s = loop.out().odometry;
      ASSERT_TRUE(IsFinite(loop.out()));
    }
    EXPECT_GT(log.MinDuration(), 0.2);
    EXPECT_LE(log.durations.size(), 25u);  // 6 s of 0.25 s phases: 24 at most
    EXPECT_LE(loop.out().debug.planning_failures - failures, 2u);
    // 0.15 m/s straight ahead from 2 s to 6 s: 0.6 m in the robot's frame at 2 s
    const Pose2 walked = Compose(Inverse(at_2s), loop.out().odometry);
    EXPECT_NEAR(walked.x, 0.6, 0.1);
    EXPECT_NEAR(walked.y, 0.0, 0.05);
    EXPECT_LT(UntilStanding(&loop, Stand(), 500), 500);
  }
}

}  // namespace
}  // namespace lipmwalk
