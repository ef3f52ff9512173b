#include "lipmwalk/walking_engine.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "common/alloc_counter.h"  // counts this program's heap allocations
#include "core/body/body_model.h"
#include "core/body/com_placement.h"
#include "core/body/kinematics.h"
#include "core/body/nao_data.h"
#include "core/observer/slow_loop.h"
#include "echo_loop.h"
#include "walk_requests.h"

namespace lipmwalk {
namespace {

using testing::Speed;
using testing::Stand;
using testing::Target;

void* volatile g_escape = nullptr;  // keeps the probe's allocation from being optimised away

const body::RobotData& Nao() { return body::NaoData(); }

// The largest change of joint j's target per cycle that its motor can follow at all: the no-load
// speed (the speed at zero torque, nao_data.h) times the cycle. A target moving faster than this
// is a jump no servo can execute.
double MaxStepPerCycle(int j, double cycle_time) {
  return Nao().joints[j].motor.no_load_speed * cycle_time;
}

double MaxJointDifference(const LolaJointArray& a, const LolaJointArray& b) {
  double d = 0.0;
  for (int j = 0; j < kNumLolaJoints; ++j) d = std::max(d, std::abs(a[j] - b[j]));
  return d;
}

// True when no joint moved further from `a` to `b` than its motor could in one cycle.
bool WithinSpeedLimits(const LolaJointArray& a, const LolaJointArray& b, double cycle_time,
                       std::string* why) {
  for (int j = 0; j < kNumLolaJoints; ++j) {
    if (!(std::abs(b[j] - a[j]) < MaxStepPerCycle(j, cycle_time))) {
      *why = std::string(Nao().joints[j].name) + " moved " + std::to_string(b[j] - a[j]);
      return false;
    }
  }
  return true;
}

bool FiniteAndWithinLimits(const LolaJointArray& q, std::string* why) {
  for (int j = 0; j < kNumLolaJoints; ++j) {
    const body::JointData& jd = Nao().joints[j];
    if (!std::isfinite(q[j]) || q[j] < jd.q_min || q[j] > jd.q_max) {
      *why = std::string(jd.name) + " = " + std::to_string(q[j]);
      return false;
    }
  }
  return true;
}

// A whole walk with the engine's allocation-free promise checked on every cycle: starting,
// walking with support changes, the observer correcting (the echo is one cycle late while the
// observer expects 40 ms, so there is always an innovation to correct), turning and sideways
// walking, a target, a step list and the stop. Not one call of operator new inside Update.
GTEST_TEST(WalkingEngineTest, NoHeapAllocationPerCycle) {
  Params params;
  ASSERT_TRUE(params.observer.enabled);
  EchoLoop loop(params);
  WalkRequest steps;
  steps.mode = WalkRequest::Mode::kSteps;
  steps.num_steps = 4;
  steps.steps[0].step = {0.03, 0.0, 0.0};
  steps.steps[1].step = {0.03, 0.02, 0.2};
  steps.steps[2].step = {0.02, 0.0, 0.0};
  steps.steps[3].step = {0.02, -0.02, -0.2};
  struct Segment {
    WalkRequest request;
    int cycles;
  };
  const std::vector<Segment> segments = {{Stand(), 100},  // the initial blend into the stand
                                         {Speed(0.2, 0.0, 0.0), 250},     // start, walk
                                         {Speed(0.1, 0.04, 0.6), 250},    // sideways and turning
                                         {Target(0.3, -0.1, -0.4), 400},  // a target
                                         {steps, 300},                    // a step list
                                         {Stand(), 150}};                 // stop and stand

  int walk_states[4] = {0, 0, 0, 0};
  int support_changes = 0, corrections = 0;
  SupportLeg last_support = SupportLeg::kBoth;
  double max_turn = 0.0;
  long allocations = 0;
  for (const Segment& segment : segments) {
    for (int k = 0; k < segment.cycles; ++k) {
      const long before = testing::AllocationCount();
      const MotionOutput& out = loop.Step(segment.request);
      allocations += testing::AllocationCount() - before;
      ++walk_states[static_cast<int>(out.state)];
      if (out.support_leg != SupportLeg::kBoth && out.support_leg != last_support) {
        ++support_changes;
      }
      last_support = out.support_leg;
      if (out.debug.com_estimated != out.debug.com_expected) ++corrections;
      // the steps' commanded turn (the echo's gyro stays 0, so the gyro odometry sees no turn)
      max_turn = std::max(max_turn, std::abs(out.debug.next_step.theta));
    }
  }
  EXPECT_EQ(allocations, 0);
  // the counter does count: one vector, built where the optimiser cannot drop it
  const long before = testing::AllocationCount();
  std::vector<double> probe(16, 1.0);
  g_escape = probe.data();
  EXPECT_EQ(testing::AllocationCount() - before, 1);
  // the run covered what it claims
  EXPECT_GE(loop.cycles(), 1000);
  for (int s = 0; s < 4; ++s) EXPECT_GT(walk_states[s], 0) << "walk state " << s;
  EXPECT_GT(support_changes, 30);
  EXPECT_GT(corrections, 300);
  EXPECT_GT(max_turn, 0.1);  // 0.6 rad/s: ~0.15 rad per turning step; the list: 0.2
  EXPECT_EQ(loop.out().state, WalkState::kStanding);
}

// Stand -> walk at 0.2 m/s -> stand, five times. No joint target ever moves faster than its motor's
// no-load speed allows (MaxStepPerCycle), at the start and stop transitions in particular, and each
// stop ends in the engine's stand posture.
GTEST_TEST(WalkingEngineTest, StartsAndStopsWithoutJumps) {
  const Params params;
  EchoLoop loop(params);
  const LolaJointArray stand = loop.engine().StandPosture();
  for (int k = 0; k < 100; ++k) loop.Step(Stand());
  // The stand posture is reached by the same CoM placement from a different warm start; each
  // converges to kComPlacementTolerance (50 µm of CoM). Moving the torso by 2 × 50 µm over legs of
  // ~0.2 m turns the hip, knee and ankle by at most ~1e-4 rad each: 1e-3 rad is a tenth of a
  // degree, far below what a Nao's joint encoders (~0.1°) resolve.
  constexpr double kStandTolerance = 1e-3;
  EXPECT_LT(MaxJointDifference(loop.out().joint_target, stand), kStandTolerance);

  LolaJointArray previous = loop.out().joint_target;
  double worst_ratio = 0.0;  // largest |Δq| / MaxStepPerCycle over all joints and cycles
  int worst_joint = -1, worst_cycle = -1;
  auto check = [&](const MotionOutput& out) {
    for (int j = 0; j < kNumLolaJoints; ++j) {
      const double ratio =
          std::abs(out.joint_target[j] - previous[j]) / MaxStepPerCycle(j, params.cycle_time);
      if (ratio > worst_ratio) {
        worst_ratio = ratio;
        worst_joint = j;
        worst_cycle = loop.cycles();
      }
    }
    previous = out.joint_target;
  };
  for (int round = 0; round < 5; ++round) {
    // walk until the walk is well under way (2 s), then ask to stand
    int walking = 0;
    for (int k = 0; k < 167; ++k) {
      check(loop.Step(Speed(0.2, 0.0, 0.0)));
      if (loop.out().state == WalkState::kWalking) ++walking;
    }
    EXPECT_GT(walking, 100) << "round " << round;
    int stopping = 0;
    for (int k = 0; k < 250 && loop.out().state != WalkState::kStanding; ++k) {
      check(loop.Step(Stand()));
      if (loop.out().state == WalkState::kStopping) ++stopping;
    }
    EXPECT_EQ(loop.out().state, WalkState::kStanding) << "round " << round;
    EXPECT_GT(stopping, 0) << "round " << round;
    // the resting CoM drifts back between the feet (at 2 cm/s): give it a second
    for (int k = 0; k < 84; ++k) check(loop.Step(Stand()));
    EXPECT_LT(MaxJointDifference(loop.out().joint_target, stand), kStandTolerance)
        << "round " << round;
  }
  EXPECT_LT(worst_ratio, 1.0) << Nao().joints[worst_joint].name << " at cycle " << worst_cycle;
}

// The first target is the measured posture, whatever it is; the engine blends from there into its
// stand over one second.
GTEST_TEST(WalkingEngineTest, FirstCyclesBlendFromTheMeasuredPosture) {
  const Params params;
  std::mt19937 rng(1234);
  for (int trial = 0; trial < 5; ++trial) {
    // an arbitrary posture within the limits: the stand ± 0.3 rad, clamped
    const LolaJointArray stand = WalkingEngine(params).StandPosture();
    std::uniform_real_distribution<double> offset(-0.3, 0.3);
    LolaJointArray q0;
    for (int j = 0; j < kNumLolaJoints; ++j) {
      const body::JointData& jd = Nao().joints[j];
      q0[j] = std::clamp(stand[j] + offset(rng), jd.q_min, jd.q_max);
    }
    EchoLoop loop(params, q0);
    const MotionOutput& first = loop.Step(Stand());
    // the first cycle has blended dt / 1 s of the way: Blend(0.012) = (1 − cos(0.012 π)) / 2 =
    // 3.6e-4 of a distance of at most 0.3 rad is 1.1e-4 rad; 2e-4 rad (0.01°) rounds it up
    EXPECT_LT(MaxJointDifference(first.joint_target, q0), 2e-4);
    LolaJointArray previous = first.joint_target;
    double worst_ratio = 0.0;
    // one second is 83.3 cycles: the blend is complete at cycle 84
    for (int k = 1; k < 84; ++k) {
      const MotionOutput& out = loop.Step(Stand());
      for (int j = 0; j < kNumLolaJoints; ++j) {
        worst_ratio = std::max(worst_ratio, std::abs(out.joint_target[j] - previous[j]) /
                                                MaxStepPerCycle(j, params.cycle_time));
      }
      previous = out.joint_target;
      if (k == 41) {
        // half way in time the raised-cosine blend is half way: far from both ends
        EXPECT_GT(MaxJointDifference(out.joint_target, q0), 0.05);
        EXPECT_GT(MaxJointDifference(out.joint_target, stand), 0.05);
      }
    }
    EXPECT_LT(worst_ratio, 1.0);
    // reached: the stand posture to the CoM placement tolerance (see StartsAndStopsWithoutJumps)
    EXPECT_LT(MaxJointDifference(loop.out().joint_target, stand), 1e-3);
    EXPECT_EQ(loop.out().state, WalkState::kStanding);
  }
}

// NaN/inf joint angles, IMU values and FSRs, and timestamps that do not increase: the targets stay
// finite, within the joint limits and smooth, the walk goes on, and MotionOutput::debug reports
// every faulty cycle with its fault bit and in the counter.
GTEST_TEST(WalkingEngineTest, InvalidSensorValuesNeverReachTheJoints) {
  const Params params;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  // the invalid values a fault writes, and the time of the last accepted frame
  struct Bad {
    double nan, inf, last_time;
  };
  struct Fault {
    const char* what;
    std::uint32_t bits;
    void (*apply)(const Bad&, SensorFrame*);
  };
  const std::vector<Fault> faults = {
      {"joint NaN", kFaultJointPosition,
       [](const Bad& b, SensorFrame* f) { f->joint_position[Index(Joint::kLKneePitch)] = b.nan; }},
      {"joint +inf", kFaultJointPosition,
       [](const Bad& b, SensorFrame* f) { f->joint_position[Index(Joint::kRHipPitch)] = b.inf; }},
      {"joint -inf", kFaultJointPosition,
       [](const Bad& b, SensorFrame* f) { f->joint_position[Index(Joint::kLHipRoll)] = -b.inf; }},
      {"joint out of range (limit 0.40 rad)", kFaultJointPosition,
       [](const Bad&, SensorFrame* f) { f->joint_position[Index(Joint::kRAnkleRoll)] = 3.0; }},
      {"all joints NaN", kFaultJointPosition,
       [](const Bad& b, SensorFrame* f) { f->joint_position.fill(b.nan); }},
      {"gyro NaN", kFaultImu, [](const Bad& b, SensorFrame* f) { f->gyroscope[0] = b.nan; }},
      {"accelerometer inf", kFaultImu,
       [](const Bad& b, SensorFrame* f) { f->accelerometer[2] = b.inf; }},
      {"torso angles NaN", kFaultImu,
       [](const Bad& b, SensorFrame* f) {
         f->torso_angles = {b.nan, b.nan};
       }},
      {"torso angle inf", kFaultImu,
       [](const Bad& b, SensorFrame* f) { f->torso_angles[1] = b.inf; }},
      {"FSR NaN", kFaultFsr, [](const Bad& b, SensorFrame* f) { f->fsr[3] = b.nan; }},
      {"FSR -inf", kFaultFsr, [](const Bad& b, SensorFrame* f) { f->fsr[6] = -b.inf; }},
      {"time repeated", kFaultTime, [](const Bad& b, SensorFrame* f) { f->time = b.last_time; }},
      {"time backwards", kFaultTime,
       [](const Bad& b, SensorFrame* f) { f->time = b.last_time - 1.0; }},
      {"time NaN", kFaultTime, [](const Bad& b, SensorFrame* f) { f->time = b.nan; }},
      {"everything at once", kFaultJointPosition | kFaultImu | kFaultFsr | kFaultTime,
       [](const Bad& b, SensorFrame* f) {
         f->joint_position.fill(b.nan);
         f->gyroscope = {b.inf, b.nan, b.inf};
         f->accelerometer = {b.nan, b.nan, b.nan};
         f->torso_angles = {b.inf, b.nan};
         f->fsr.fill(b.nan);
         f->time = -b.inf;
       }},
  };
  constexpr std::uint32_t kSensorFaults = kFaultJointPosition | kFaultImu | kFaultFsr | kFaultTime;

  EchoLoop loop(params);
  for (int k = 0; k < 100; ++k) loop.Step(Stand());
  for (int k = 0; k < 100; ++k) loop.Step(Speed(0.2, 0.0, 0.3));
  ASSERT_EQ(loop.out().state, WalkState::kWalking);
  ASSERT_EQ(loop.out().debug.fault_count, 0u);

  // each fault alone, at seeded random cycles of the walk, with clean cycles between
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> gap(3, 20);
  std::uint32_t count = 0;
  LolaJointArray previous = loop.out().joint_target;
  std::string why;
  for (int repeat = 0; repeat < 3; ++repeat) {
    for (const Fault& fault : faults) {
      for (int k = gap(rng); k > 0; --k) {
        const MotionOutput& out = loop.Step(Speed(0.2, 0.0, 0.3));
        EXPECT_EQ(out.debug.faults & kSensorFaults, 0u);
        EXPECT_EQ(out.debug.fault_count, count);
        EXPECT_TRUE(FiniteAndWithinLimits(out.joint_target, &why)) << why;
        EXPECT_TRUE(WithinSpeedLimits(previous, out.joint_target, params.cycle_time, &why)) << why;
        previous = out.joint_target;
      }
      SensorFrame bad = loop.frame();
      fault.apply(Bad{nan, inf, bad.time - loop.dt()}, &bad);
      const MotionOutput& out = loop.StepWith(bad, Speed(0.2, 0.0, 0.3));
      ++count;
      EXPECT_EQ(out.debug.faults & kSensorFaults, fault.bits) << fault.what;
      EXPECT_EQ(out.debug.fault_count, count) << fault.what;
      EXPECT_TRUE(FiniteAndWithinLimits(out.joint_target, &why)) << fault.what << ": " << why;
      // the fallback keeps the targets smooth: no jump beyond the no-load step of any joint
      EXPECT_TRUE(WithinSpeedLimits(previous, out.joint_target, params.cycle_time, &why))
          << fault.what << ": " << why;
      EXPECT_TRUE(std::isfinite(out.odometry.x) && std::isfinite(out.odometry.y) &&
                  std::isfinite(out.odometry.theta))
          << fault.what;
      EXPECT_NE(out.state, WalkState::kStanding) << fault.what;
      previous = out.joint_target;
    }
  }

  // a first frame with nothing usable: the engine starts from its own stand posture
  SensorFrame garbage;
  garbage.joint_position.fill(nan);
  garbage.gyroscope = {nan, nan, nan};
  garbage.accelerometer = {inf, inf, inf};
  garbage.torso_angles = {nan, nan};
  garbage.fsr.fill(nan);
  garbage.time = nan;
  WalkingEngine fresh(params);
  const MotionOutput out = fresh.Update(garbage, Stand());
  EXPECT_EQ(out.debug.faults & kSensorFaults, kSensorFaults);
  EXPECT_EQ(out.debug.fault_count, 1u);
  EXPECT_TRUE(FiniteAndWithinLimits(out.joint_target, &why)) << why;
  EXPECT_LT(MaxJointDifference(out.joint_target, fresh.StandPosture()), 1e-3);
}

// The phases the engine went through, read from the debug record: a new phase starts when the
// in-sync phase time jumps back (the hand-over: t_e -> t̄_b, or standing -> the start phase at
// −delay). debug.step is then the step s that led into it (Q_N in Q_{N−1}).
struct PhaseLog {
  std::vector<Pose2> steps;
  double last_t = 0.0;
  bool walking = false;
  void Record(const MotionOutput& out) {
    const bool in_phase = out.state != WalkState::kStanding;
    if (in_phase && (!walking || out.debug.t < last_t)) steps.push_back(out.debug.step);
    walking = in_phase;
    last_t = in_phase ? out.debug.t : 0.0;
  }
};

Pose2 ComposeAll(const std::vector<Pose2>& steps) {
  Pose2 X;
  for (const Pose2& s : steps) X = Compose(X, s);
  return X;
}

WalkRequest StepList(const std::vector<Pose2>& list) {
  WalkRequest request;
  request.mode = WalkRequest::Mode::kSteps;
  request.num_steps = static_cast<int>(list.size());
  for (std::size_t i = 0; i < list.size(); ++i) request.steps[i].step = list[i];
  return request;
}

// Runs a request from standing until the engine stands again, logging the phases.
PhaseLog WalkAndStand(EchoLoop* loop, const WalkRequest& request, int max_cycles) {
  PhaseLog log;
  for (int k = 0; k < max_cycles; ++k) {
    const MotionOutput& out = loop->Step(request);
    log.Record(out);
    if (k > 10 && out.state == WalkState::kStanding) break;
  }
  return log;
}

// Odometry, steps and headings are compositions of the same few doubles: 1e-12 m (rad) is
// rounding. Against the requested list, each executed step's y also carries Algorithm 1's eq. (4)
// residual (nm, up to µm for strongly asymmetric pendulums; step_planning.h): 1e-6 m in total.
constexpr double kRounding = 1e-12;
constexpr double kResidual = 1e-6;

// Mode kSteps: a list of steps with sideways motion and rotation, then stand. The list ramps the
// speed up and down within what the r_x cap allows and puts each sideways or turning step on the
// foot that is due (the outer foot, step_planner.h), so the engine executes it unchanged: the
// phases' steps are the start's and the first phase's zero steps, the list, and the stop's zero
// step; the final odometry is their composition. A turning step is shorter (planner.
// duration_per_step_turn): its turn is kept small enough that the step after it stays in the cap.
GTEST_TEST(WalkingEngineTest, OdometryOfAStepListIsTheCompositionOfItsSteps) {
  Params params;
  params.observer.measured_odometry = false;  // the commanded steps (measured ones: below)
  params.observer.gyro_odometry = false;      // the echo's gyro stays 0 (gyro_odometry_test, sim)
  EchoLoop loop(params);
  for (int k = 0; k < 100; ++k) loop.Step(Stand());
  // the left foot swings first (no sideways motion in step 0), so left-moving steps are even
  const std::vector<Pose2> list = {{0.005, 0.0, 0.0}, {0.01, 0.0, 0.0}, {0.015, 0.02, 0.1},
                                   {0.02, 0.0, 0.0},  {0.02, 0.0, 0.1}, {0.02, -0.03, -0.2},
                                   {0.015, 0.0, 0.0}, {0.01, 0.0, 0.0}, {0.005, 0.0, 0.0}};
  const PhaseLog log = WalkAndStand(&loop, StepList(list), 1000);
  ASSERT_EQ(loop.out().state, WalkState::kStanding);
  ASSERT_EQ(log.steps.size(), list.size() + 3);
  std::vector<Pose2> expected = {Pose2{}, Pose2{}};
  expected.insert(expected.end(), list.begin(), list.end());
  expected.push_back(Pose2{});
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(log.steps[i].x, expected[i].x, kResidual) << "phase " << i;
    EXPECT_NEAR(log.steps[i].y, expected[i].y, kResidual) << "phase " << i;
    EXPECT_NEAR(log.steps[i].theta, expected[i].theta, kRounding) << "phase " << i;
  }
  const Pose2 odometry = loop.out().odometry;
  const Pose2 executed = ComposeAll(log.steps);
  EXPECT_NEAR(odometry.x, executed.x, kRounding);
  EXPECT_NEAR(odometry.y, executed.y, kRounding);
  EXPECT_NEAR(odometry.theta, executed.theta, kRounding);
  const Pose2 requested = ComposeAll(list);
  EXPECT_NEAR(odometry.x, requested.x, kResidual);
  EXPECT_NEAR(odometry.y, requested.y, kResidual);
  EXPECT_NEAR(odometry.theta, requested.theta, kRounding);
  // standing still afterwards: the odometry does not move any more
  for (int k = 0; k < 50; ++k) loop.Step(StepList(list));
  EXPECT_EQ(loop.out().state, WalkState::kStanding);
  EXPECT_EQ(loop.out().odometry.x, odometry.x);
  EXPECT_EQ(loop.out().odometry.theta, odometry.theta);
}

// observer.measured_odometry: the odometry takes the steps measured between the soles. In the echo
// the robot is its targets one cycle late; with the sensor delay set to that cycle the measurement
// at each support change sees the feet where the commanded step put them, so the odometry is the
// list's composition up to the IK's and the CoM placement's residuals, and the rotation exactly.
// With a calibration offset in a knee (the measured joint differs from the real one by 0.05 rad)
// the measured steps differ from the commanded ones, and the odometry follows the measurement.
GTEST_TEST(WalkingEngineTest, MeasuredOdometryFollowsTheSolesWhereTheyWereMeasured) {
  const std::vector<Pose2> list = {{0.005, 0.0, 0.0}, {0.01, 0.0, 0.0}, {0.015, 0.02, 0.1},
                                   {0.02, 0.0, 0.0},  {0.02, 0.0, 0.1}, {0.02, -0.03, -0.2},
                                   {0.015, 0.0, 0.0}, {0.01, 0.0, 0.0}, {0.005, 0.0, 0.0}};
  Params params;
  params.observer.delay = params.cycle_time;
  ASSERT_TRUE(params.observer.measured_odometry);
  params.observer.gyro_odometry = false;  // the echo's gyro stays 0 (gyro_odometry_test, sim)
  const Pose2 requested = ComposeAll(list);
  {
    EchoLoop loop(params);
    for (int k = 0; k < 100; ++k) loop.Step(Stand());
    WalkAndStand(&loop, StepList(list), 1000);
    ASSERT_EQ(loop.out().state, WalkState::kStanding);
    const Pose2 odometry = loop.out().odometry;
    EXPECT_NEAR(odometry.x, requested.x, 1e-3);
    EXPECT_NEAR(odometry.y, requested.y, 1e-3);
    EXPECT_NEAR(odometry.theta, requested.theta, kRounding);
  }
  {
    EchoLoop loop(params);
    loop.offset()[Index(Joint::kLKneePitch)] = 0.05;
    for (int k = 0; k < 100; ++k) loop.Step(Stand());
    const PhaseLog log = WalkAndStand(&loop, StepList(list), 1000);
    ASSERT_EQ(loop.out().state, WalkState::kStanding);
    const Pose2 odometry = loop.out().odometry;
    const Pose2 commanded = ComposeAll(log.steps);
    EXPECT_GT(std::hypot(odometry.x - commanded.x, odometry.y - commanded.y), 2e-3);
    EXPECT_NEAR(odometry.theta, commanded.theta, kRounding);
  }
}

// A list the engine cannot take as it stands: steps too long to reach from rest within the r_x
// cap, and sideways/turning steps on the foot that is not due (the engine inserts a zero step).
// The odometry is still exactly the composition of what was executed, and sideways motion and
// rotation are taken as asked, in order.
GTEST_TEST(WalkingEngineTest, OdometryFollowsTheExecutedStepsWhereTheListIsAdapted) {
  Params params;
  params.observer.measured_odometry = false;
  params.observer.gyro_odometry = false;  // the echo's gyro stays 0 (gyro_odometry_test, sim)
  EchoLoop loop(params);
  for (int k = 0; k < 100; ++k) loop.Step(Stand());
  const std::vector<Pose2> list = {{0.03, 0.0, 0.0},    {0.04, 0.02, 0.15}, {0.04, 0.0, 0.0},
                                   {0.04, -0.03, -0.2}, {0.03, 0.0, 0.1},   {0.02, 0.0, 0.0}};
  const PhaseLog log = WalkAndStand(&loop, StepList(list), 1000);
  ASSERT_EQ(loop.out().state, WalkState::kStanding);
  const Pose2 odometry = loop.out().odometry;
  const Pose2 executed = ComposeAll(log.steps);
  EXPECT_NEAR(odometry.x, executed.x, kRounding);
  EXPECT_NEAR(odometry.y, executed.y, kRounding);
  EXPECT_NEAR(odometry.theta, executed.theta, kRounding);
  // the sideways and turning components, in order, are the requested ones
  std::vector<Pose2> lateral_executed, lateral_requested;
  for (const Pose2& s : log.steps) {
    if (std::abs(s.y) > kResidual || s.theta != 0.0) lateral_executed.push_back(s);
  }
  for (const Pose2& s : list) {
    if (s.y != 0.0 || s.theta != 0.0) lateral_requested.push_back(s);
  }
  ASSERT_EQ(lateral_executed.size(), lateral_requested.size());
  for (std::size_t i = 0; i < lateral_requested.size(); ++i) {
    EXPECT_NEAR(lateral_executed[i].y, lateral_requested[i].y, kResidual);
    EXPECT_EQ(lateral_executed[i].theta, lateral_requested[i].theta);
  }
  EXPECT_NEAR(odometry.theta, ComposeAll(list).theta, kRounding);
  // more phases than steps: the zero steps the outer-foot rule inserted
  EXPECT_GT(log.steps.size(), list.size() + 3);
}

// Mode kTarget: 1.5 m ahead, 0.5 m left, turned by 1 rad. The engine walks there, stops within the
// planner's tolerances (planner.target_tolerance_xy, _theta) and stands.
GTEST_TEST(WalkingEngineTest, TargetModeReachesTheTargetAndStands) {
  Params params;
  params.observer.gyro_odometry = false;  // the echo's gyro stays 0: it would never see the turn
  params.observer.delay =
      params.cycle_time;  // the echo's lag: the measured steps are the real ones
  EchoLoop loop(params);
  for (int k = 0; k < 100; ++k) loop.Step(Stand());
  const Pose2 target{1.5, 0.5, 1.0};
  const WalkRequest request = Target(target.x, target.y, target.theta);
  // 1.6 m at up to 0.3 m/s with the acceleration limits: well under a minute
  const PhaseLog log = WalkAndStand(&loop, request, static_cast<int>(60.0 / params.cycle_time));
  ASSERT_EQ(loop.out().state, WalkState::kStanding);
  EXPECT_GT(log.steps.size(), 10u);
  const Pose2 X_RG = Compose(Inverse(loop.out().odometry), target);  // target in the robot frame
  EXPECT_LE(std::hypot(X_RG.x, X_RG.y), params.planner.target_tolerance_xy);
  EXPECT_LE(std::abs(X_RG.theta), params.planner.target_tolerance_theta);
  // and it stays standing there, the request unchanged
  for (int k = 0; k < 200; ++k) loop.Step(request);
  EXPECT_EQ(loop.out().state, WalkState::kStanding);
}

// Forward and sideways together (inside the speed ellipsoid): the phases become asymmetric about
// their pivot passages (Algorithm 1 with a lateral step on every other phase), and the forward
// steps must alternate in length. The model alone walks the requested forward speed (odometry,
// steady state, 4 s to 8 s after the request); before the steps took the pivot-to-pivot time and
// the planner stopped adopting the longer steps the r_x cap made, the diagonal (0.2, 0.08) ran
// away to 0.30 m/s (the reach limit) and fell in the simulator.
GTEST_TEST(WalkingEngineTest, ForwardSpeedHoldsWithSidewaysMotion) {
  Params params;
  params.observer.enabled = false;
  for (const Pose2& v : {Pose2{0.2, 0.08, 0.0}, Pose2{0.25, -0.05, 0.0}, Pose2{0.1, 0.1, 0.0}}) {
    EchoLoop loop(params);
    for (int k = 0; k < 100; ++k) loop.Step(Stand());
    const int from = static_cast<int>(4.0 / params.cycle_time);
    const int to = static_cast<int>(8.0 / params.cycle_time);
    Pose2 start;
    for (int k = 0; k < to; ++k) {
      const MotionOutput& out = loop.Step(Speed(v.x, v.y, v.theta));
      if (k == from) start = out.odometry;
    }
    const Pose2 moved = Compose(Inverse(start), loop.out().odometry);
    const double vx = moved.x / ((to - 1 - from) * params.cycle_time);
    // the window holds a whole number of steps to within one phase (0.3 s of 4 s): 8 %
    EXPECT_NEAR(vx, v.x, 0.08 * v.x) << "request (" << v.x << ", " << v.y << ")";
    EXPECT_EQ(loop.out().debug.planning_failures, 0u);
  }
}

// Per-robot calibration offsets (params.h CalibrationParams): the engine works in true angles, so
// with offsets its targets are those of the uncalibrated engine plus the offsets, for a robot
// whose encoders read the commanded angles (the echo), through a stand and a walk.
GTEST_TEST(WalkingEngineTest, CalibrationOffsetsAreAppliedAtTheBoundary) {
  const Params plain;
  Params calibrated;
  LolaJointArray& c = calibrated.calibration.joint_offset;
  c[Index(Joint::kLHipRoll)] = 0.02;
  c[Index(Joint::kRAnklePitch)] = -0.03;
  c[Index(Joint::kHeadYaw)] = 0.01;
  // the robot is a's echo (true angles = a's targets); b's encoders read them plus the offsets,
  // its torso angles are the robot's
  EchoLoop a(plain), b(calibrated);
  double worst = 0.0;
  for (int i = 0; i < 400; ++i) {
    const WalkRequest r = i < 100 ? testing::Stand() : testing::Speed(0.15, 0.02, 0.2);
    SensorFrame fb = a.frame();
    for (int j = 0; j < kNumLolaJoints; ++j) fb.joint_position[j] += c[j];
    const MotionOutput& oa = a.Step(r);
    const MotionOutput& ob = b.StepWith(fb, r);
    for (int j = 0; j < kNumLolaJoints; ++j) {
      worst = std::max(worst, std::abs(ob.joint_target[j] - (oa.joint_target[j] + c[j])));
    }
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_EQ(a.out().state, WalkState::kWalking);
  const WalkingEngine ea(plain), eb(calibrated);
  for (int j = 0; j < kNumLolaJoints; ++j) {
    EXPECT_NEAR(eb.StandPosture()[j], ea.StandPosture()[j] + c[j], 1e-15);
    EXPECT_NEAR(eb.JointLowerLimits()[j], ea.JointLowerLimits()[j] + c[j], 1e-15);
    EXPECT_NEAR(eb.JointUpperLimits()[j], ea.JointUpperLimits()[j] + c[j], 1e-15);
  }
  // a parameter key per LoLA joint
  for (int j = 0; j < kNumLolaJoints; ++j) {
    EXPECT_EQ(std::string(kCalibrationKeys[j]), std::string("calibration.") + JointName(Joint(j)));
  }
}

// Each parameter out of its range (and a violated relation) makes the constructor throw
// std::invalid_argument whose message names the key.
GTEST_TEST(WalkingEngineTest, InvalidParametersThrowNamingTheKey) {
  int keys = 0;
  const Params defaults;
  VisitParams(defaults, [&](const char* key, const auto& value, ParamRange range, const char*) {
    using T = std::decay_t<decltype(value)>;
    if constexpr (!std::is_same_v<T, bool>) {
      ++keys;
      int index = 0;
      for (const double bad :
           {range.max + 1.0, range.min - 1.0, std::numeric_limits<double>::quiet_NaN()}) {
        if (std::is_integral_v<T> && !std::isfinite(bad)) continue;  // an int cannot be NaN
        Params params;
        VisitParams(params, [&](const char* k, auto& v, ParamRange, const char*) {
          if (std::string(k) == key) v = static_cast<std::decay_t<decltype(v)>>(bad);
        });
        try {
          WalkingEngine engine(params);
          ADD_FAILURE() << key << " = " << bad << " accepted";
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find(key), std::string::npos)
              << "'" << e.what() << "' does not name " << key;
        }
        ++index;
      }
      EXPECT_GE(index, 2);
    }
  });
  EXPECT_GT(keys, 50);
  // a relation between two valid values: the correction cap must contain the planning cap
  Params params;
  params.pendulum.balance_pivot_x_max = params.pendulum.pivot_x_max / 2.0;
  EXPECT_THROW(
      {
        try {
          WalkingEngine engine(params);
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("pendulum.balance_pivot_x"), std::string::npos)
              << e.what();
          throw;
        }
      },
      std::invalid_argument);
  EXPECT_NO_THROW(WalkingEngine(Params{}));
}

// The stand posture puts the CoM stance.com_height above the soles (paper section 4), over the
// walking frame's origin (the optimal pivot, pivot_x ahead of the sole origins) and midway between
// the feet; both soles flat and level (forward kinematics of the body model).
GTEST_TEST(WalkingEngineTest, StandPostureHasTheComAtTheStanceHeight) {
  for (const int version : {6, 5}) {
    Params params;
    params.robot_version = version;
    params.cycle_time = version == 5 ? 0.010 : 0.012;
    const WalkingEngine engine(params);
    const body::BodyModel model =
        body::MakeBodyModel(version == 5 ? body::RobotVersion::kV5 : body::RobotVersion::kV6);
    const JointArray q = FromLola(engine.StandPosture());
    body::LinkPoses poses;
    body::CalcLinkPoses(model, q, &poses);
    const Eigen::Vector3d p_TC = body::CalcCenterOfMass(model, poses);
    const Eigen::Isometry3d X_TL = body::CalcSolePose(model, poses, body::Side::kLeft);
    const Eigen::Isometry3d X_TR = body::CalcSolePose(model, poses, body::Side::kRight);
    // the soles are parallel (flat on the same ground): same orientation, same height
    EXPECT_LT((X_TL.linear() - X_TR.linear()).norm(), 1e-9);
    const Eigen::Vector3d p_LR = X_TL.inverse() * X_TR.translation();
    EXPECT_NEAR(p_LR.x(), 0.0, 1e-9);
    EXPECT_NEAR(p_LR.z(), 0.0, 1e-9);
    EXPECT_NEAR(p_LR.y(), -2.0 * params.stance.foot_y, 1e-9);
    // the CoM from the point between the sole origins, in the sole frame
    const Eigen::Vector3d p_LC = X_TL.inverse() * p_TC;
    const Eigen::Vector3d p_MC = p_LC - 0.5 * p_LR;
    // the CoM placement converges to kComPlacementTolerance (50 µm)
    EXPECT_NEAR(p_MC.z(), params.stance.com_height, body::kComPlacementTolerance);
    EXPECT_NEAR(p_MC.x(), params.pendulum.pivot_x, body::kComPlacementTolerance);
    EXPECT_NEAR(p_MC.y(), 0.0, body::kComPlacementTolerance);
  }
}

// A constant offset of the measured CoM (both hip rolls read 0.02 rad more than commanded, the
// measured CoM sits ~4 mm off in y) does not upset the closed loop: the observer keeps correcting,
// no planning fails, the walk goes on at the requested speed and the error does not grow. (Why the
// reported innovation cannot shrink in the echo: observer_absorption_test.cc.)
GTEST_TEST(WalkingEngineTest, ConstantComOffsetDoesNotUpsetTheClosedLoop) {
  Params params;
  params.observer.delay = params.cycle_time;  // the echo is one cycle late: no innovation without
                                              // the offset
  EchoLoop loop(params);
  for (int k = 0; k < 100; ++k) loop.Step(Stand());
  for (int k = 0; k < 250; ++k) loop.Step(Speed(0.2, 0.0, 0.0));
  ASSERT_EQ(loop.out().state, WalkState::kWalking);
  const Pose2 start = loop.out().odometry;
  loop.offset()[Index(Joint::kLHipRoll)] = 0.02;
  loop.offset()[Index(Joint::kRHipRoll)] = 0.02;
  double max_error = 0.0;
  for (int k = 0; k < 500; ++k) {
    const MotionOutput& out = loop.Step(Speed(0.2, 0.0, 0.0));
    ASSERT_EQ(out.state, WalkState::kWalking) << "cycle " << k;
    max_error =
        std::max(max_error, std::abs(out.debug.com_measured[1] - out.debug.com_expected[1]));
    std::string why;
    ASSERT_TRUE(FiniteAndWithinLimits(out.joint_target, &why)) << why;
  }
  // 6 s at 0.2 m/s: 1.2 m; the speed ramp is done, the walk keeps its speed to a few percent
  const double walked = loop.out().odometry.x - start.x;
  EXPECT_NEAR(walked / (500 * params.cycle_time), 0.2, 0.01);
  EXPECT_GT(max_error, 0.002);  // the offset is there ...
  EXPECT_LT(max_error, 0.006);  // ... and does not grow
}

// The phase duration t_e − t_b of every cycle of `cycles` cycles walking at 0.2 m/s, after 100
// cycles of stand and 250 of walking; from cycle `offset_from` on both hip rolls read 0.02 rad
// more than commanded.
std::vector<double> PhaseDurations(const Params& params, int offset_from, int cycles) {
  EchoLoop loop(params);
  for (int k = 0; k < 100; ++k) loop.Step(Stand());
  for (int k = 0; k < 250; ++k) loop.Step(Speed(0.2, 0.0, 0.0));
  std::vector<double> durations;
  for (int k = 0; k < cycles; ++k) {
    if (k == offset_from) {
      loop.offset()[Index(Joint::kLHipRoll)] = 0.02;
      loop.offset()[Index(Joint::kRHipRoll)] = 0.02;
    }
    const MotionOutput& out = loop.Step(Speed(0.2, 0.0, 0.0));
    EXPECT_EQ(out.state, WalkState::kWalking);
    durations.push_back(out.debug.t_e - out.debug.t_b);
  }
  return durations;
}

// "A constant CoM offset is absorbed within a few steps", with the observer's bias estimate
// (observer.bias_time_constant, beyond the paper): the offset of ConstantComOffsetDoesNotUpset...
// first disturbs the lateral timing (the refit shifts t_e by ~20 ms), then the bias takes it over
// and the phases return to the undisturbed walk's duration. Without the bias (the paper's
// observer) the timing stays disturbed. Measured on the phase duration, which does not depend on
// where in the gait cycle the two walks are.
GTEST_TEST(WalkingEngineTest, ConstantComOffsetIsAbsorbedByTheBiasEstimate) {
  Params params;
  // the bias estimate alone: the slow loop (observer.offset_time_constant, the ratios, the
  // accelerating pivot cap; slow_loop.h) off, which would absorb the offset itself
  params.observer.offset_time_constant = 0.0;
  params.observer.duration_ratio_time_constant = 0.0;
  params.observer.step_ratio_time_constant = 0.0;
  params.observer.accelerating_pivot_cap = 0.015;
  params.observer.delay = params.cycle_time;  // the echo's lag: no innovation without the offset
  const int cycles_per_step =
      static_cast<int>(params.pendulum.single_support_duration / params.cycle_time);
  const int settle = 8 * cycles_per_step;  // a few steps: 2 s
  const int cycles = settle + 4 * cycles_per_step;
  // the undisturbed walk: its steady phase duration (both legs alike)
  const std::vector<double> reference = PhaseDurations(params, cycles, cycles);
  const auto [ref_min, ref_max] = std::minmax_element(reference.begin(), reference.end());
  // steady to a tenth of the bound below (the echoed CoM differs from the commanded one by the CoM
  // placement tolerance, 50 µm, which the observer corrects by µs of timing)
  ASSERT_LT(*ref_max - *ref_min, 1e-4);
  auto worst_deviation = [&](const std::vector<double>& d, int from, int to) {
    double worst = 0.0;
    for (int k = from; k < to; ++k) worst = std::max(worst, std::abs(d[k] - *ref_min));
    return worst;
  };
  for (const double tau : {0.0, 0.5}) {
    params.observer.bias_time_constant = tau;
    const std::vector<double> disturbed = PhaseDurations(params, 0, cycles);
    const double first_step = worst_deviation(disturbed, 0, 2 * cycles_per_step);
    const double after = worst_deviation(disturbed, settle, cycles);
    EXPECT_GT(first_step, 0.005) << "tau " << tau;  // the offset does disturb at first
    if (tau > 0.0) {
      // absorbed: 2 s is four time constants, e^-4 of the first ~20 ms is < 1 ms
      EXPECT_LT(after, 0.001) << "tau " << tau;
    } else {
      EXPECT_GT(after, 0.005) << "tau " << tau;  // the paper's observer keeps chasing it
    }
  }
}

// The slow loop's heat relief (issue 11, core/observer/slow_loop.h) through the engine: standing
// with both knees reported at 80 C (above heat_relief_full_c) the commanded CoM sits the full
// heat_relief_height higher above the sole than with knees at 30 C (the CoM placement is exact to
// 50 µm), reached at kHeatReliefRate; with the relief off, or without a reported temperature, the
// targets are those of cold knees bit for bit.
GTEST_TEST(WalkingEngineTest, HeatReliefRaisesTheStanceForHotKneesOnly) {
  const body::BodyModel model = body::MakeBodyModel();
  auto com_height = [&](const LolaJointArray& targets) {
    body::LinkPoses poses;
    const JointArray q = FromLola(targets);
    body::CalcLinkPoses(model, q, &poses);
    const Eigen::Isometry3d X_TL = body::CalcSolePose(model, poses, body::Side::kLeft);
    return (X_TL.inverse() * body::CalcCenterOfMass(model, poses)).z();
  };
  auto stand_with = [&](const Params& params, double knee_c, double seconds) {
    EchoLoop loop(params);
    const int cycles = static_cast<int>(seconds / params.cycle_time);
    for (int k = 0; k < cycles; ++k) {
      SensorFrame f = loop.frame();
      if (std::isfinite(knee_c)) {
        f.joint_temperature.fill(30.0);
        f.joint_temperature[Index(Joint::kLKneePitch)] = knee_c;
        f.joint_temperature[Index(Joint::kRKneePitch)] = knee_c;
      }
      loop.StepWith(f, Stand());
    }
    return loop.out().joint_target;
  };
  Params params;
  params.observer.heat_relief_height = 0.010;
  params.observer.heat_relief_start_c = 60.0;
  params.observer.heat_relief_full_c = 74.0;
  const double settle = 1.0 + 0.010 / observer::kHeatReliefRate + 1.0;  // blend, rise, margin
  const LolaJointArray cold = stand_with(params, 30.0, settle);
  const LolaJointArray hot = stand_with(params, 80.0, settle);
  EXPECT_NEAR(com_height(hot) - com_height(cold), 0.010, 1e-4);
  EXPECT_LT(hot[Index(Joint::kLKneePitch)], cold[Index(Joint::kLKneePitch)] - 0.05);  // less bent
  // the rise runs from the first cycle (the first second blends the output from the measured
  // posture): after 2.5 s half of it
  const LolaJointArray rising = stand_with(params, 80.0, 2.5);
  EXPECT_NEAR(com_height(rising) - com_height(cold), 0.005, 5e-4);
  // off, or no temperature reported: no change at all
  const LolaJointArray unknown =
      stand_with(params, std::numeric_limits<double>::quiet_NaN(), settle);
  EXPECT_EQ(unknown, cold);
  Params off = params;
  off.observer.heat_relief_height = 0.0;
  EXPECT_EQ(stand_with(off, 80.0, settle), stand_with(off, 30.0, settle));
}

}  // namespace
}  // namespace lipmwalk
