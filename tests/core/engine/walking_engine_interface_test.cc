// What a team's framework asks of the engine's interface (issue 14): head and arm requests passed
// through with their mass in the CoM placement, and parameters changed at run time between steps
// without a posture jump. The robot is the kinematic echo (echo_loop.h): exactly its joint
// targets, one cycle late.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "common/alloc_counter.h"  // counts this program's heap allocations
#include "core/body/body_model.h"
#include "core/body/com_placement.h"
#include "core/body/kinematics.h"
#include "echo_loop.h"
#include "lipmwalk/walking_engine.h"
#include "walk_requests.h"

namespace lipmwalk {
namespace {

using testing::Speed;
using testing::Stand;

constexpr int kSecond = 84;  // cycles of 12 ms in about a second

const body::BodyModel& Model() {
  static const body::BodyModel model = body::MakeBodyModel(body::RobotVersion::kV6);
  return model;
}

double Q(const LolaJointArray& q, Joint j) { return q[Index(j)]; }

// The whole-body CoM in the frame midway between the two soles (x, y) [m]: where the CoM
// placement puts it relative to the feet.
Eigen::Vector2d ComBetweenSoles(const LolaJointArray& lola) {
  const JointArray q = FromLola(lola);
  body::LinkPoses poses;
  body::CalcLinkPoses(Model(), q, &poses);
  const Eigen::Vector3d p_TC = body::CalcCenterOfMass(Model(), poses);
  const Eigen::Isometry3d X_TL = body::CalcSolePose(Model(), poses, body::Side::kLeft);
  const Eigen::Isometry3d X_TR = body::CalcSolePose(Model(), poses, body::Side::kRight);
  const Eigen::Vector3d p_LC = X_TL.inverse() * p_TC;
  const Eigen::Vector3d p_LR = X_TL.inverse() * X_TR.translation();
  return (p_LC - 0.5 * p_LR).head<2>();
}

WalkRequest WithUpperBody(WalkRequest r) {
  r.upper_body.head = true;
  r.upper_body.head_yaw_rad = 0.5;
  r.upper_body.head_pitch_rad = 0.4;
  r.upper_body.arms = true;
  // both arms stretched forward (shoulder pitch 0), elbows straight, the hands half open
  r.upper_body.left_arm_rad = {0.0, 0.1, -1.0, -0.05, 0.0, 0.5};
  r.upper_body.right_arm_rad = {0.0, -0.1, 1.0, 0.05, 0.0, 0.5};
  return r;
}

TEST(UpperBodyRequest, HeadAndArmsReachTheirTargetsAndTheLegsKeepTheCom) {
  EchoLoop loop{Params{}};
  for (int i = 0; i < 2 * kSecond; ++i) loop.Step(Stand());
  const LolaJointArray before = loop.out().joint_target;
  const Eigen::Vector2d com_before = ComBetweenSoles(before);

  const WalkRequest request = WithUpperBody(Stand());
  for (int i = 0; i < 2 * kSecond; ++i) loop.Step(request);
  const LolaJointArray after = loop.out().joint_target;
  EXPECT_EQ(Q(after, Joint::kHeadYaw), 0.5);
  EXPECT_EQ(Q(after, Joint::kHeadPitch), 0.4);
  EXPECT_EQ(Q(after, Joint::kLShoulderPitch), 0.0);
  EXPECT_EQ(Q(after, Joint::kRElbowYaw), 1.0);
  EXPECT_EQ(Q(after, Joint::kLHand), 0.5);

  // the arms forward move the CoM: with the legs left as they were, it would sit well ahead
  LolaJointArray naive = before;
  for (const Joint j :
       {Joint::kHeadYaw, Joint::kHeadPitch, Joint::kLShoulderPitch, Joint::kLShoulderRoll,
        Joint::kLElbowYaw, Joint::kLElbowRoll, Joint::kLHand, Joint::kRShoulderPitch,
        Joint::kRShoulderRoll, Joint::kRElbowYaw, Joint::kRElbowRoll, Joint::kRHand}) {
    naive[Index(j)] = after[Index(j)];
  }
  const double naive_shift_m = (ComBetweenSoles(naive) - com_before).norm();
  EXPECT_GT(naive_shift_m, 0.005);
  // ... the engine moved the legs instead: the CoM stays where the stand puts it
  EXPECT_LT((ComBetweenSoles(after) - com_before).norm(), 0.1 * naive_shift_m);
  EXPECT_LT((ComBetweenSoles(after) - com_before).norm(), 0.0005);
  EXPECT_GT(std::abs(Q(after, Joint::kLHipPitch) - Q(before, Joint::kLHipPitch)), 0.005);
}

TEST(UpperBodyRequest, ApproachedAtTheUpperBodySpeedAndReleasedBackToTheEnginesOwn) {
  const Params params;
  const double max_step = params.body_motion.upper_body_speed * params.cycle_time;
  EchoLoop loop{params};
  for (int i = 0; i < 2 * kSecond; ++i) loop.Step(Speed(0.1, 0.0, 0.0));
  WalkRequest request = Speed(0.1, 0.0, 0.0);
  request.upper_body.head = true;
  request.upper_body.head_pitch_rad = 0.4;
  double last = Q(loop.out().joint_target, Joint::kHeadPitch);
  int cycles = 0;
  while (Q(loop.out().joint_target, Joint::kHeadPitch) != 0.4 && cycles < 100) {
    loop.Step(request);
    const double now = Q(loop.out().joint_target, Joint::kHeadPitch);
    EXPECT_LE(std::abs(now - last), max_step + 1e-12);
    last = now;
    ++cycles;
  }
  // 0.4 rad at 3 rad/s: 0.133 s, 12 cycles of 12 ms
  EXPECT_EQ(cycles, static_cast<int>(std::ceil(0.4 / max_step - 1e-9)));

  // released: back to the engine's own head (0) at the same speed, then exactly there
  const WalkRequest plain = Speed(0.1, 0.0, 0.0);
  cycles = 0;
  while (Q(loop.out().joint_target, Joint::kHeadPitch) != 0.0 && cycles < 100) {
    loop.Step(plain);
    const double now = Q(loop.out().joint_target, Joint::kHeadPitch);
    EXPECT_LE(std::abs(now - last), max_step + 1e-12);
    last = now;
    ++cycles;
  }
  EXPECT_EQ(cycles, static_cast<int>(std::ceil(0.4 / max_step - 1e-9)));
  for (int i = 0; i < kSecond; ++i) {
    loop.Step(plain);
    ASSERT_EQ(Q(loop.out().joint_target, Joint::kHeadPitch), 0.0);
  }
}

TEST(UpperBodyRequest, BeyondTheJointLimitsClippedNonFiniteRejected) {
  EchoLoop loop{Params{}};
  for (int i = 0; i < 2 * kSecond; ++i) loop.Step(Stand());
  WalkRequest request = Stand();
  request.upper_body.head = true;
  request.upper_body.head_pitch_rad = 5.0;
  for (int i = 0; i < kSecond; ++i) loop.Step(request);
  const double q_max = Model().joints[Index(Joint::kHeadPitch)].q_max;
  EXPECT_EQ(Q(loop.out().joint_target, Joint::kHeadPitch), q_max);
  EXPECT_EQ(loop.out().debug.faults & kFaultRequest, 0u);

  WalkRequest bad = request;
  bad.upper_body.head_pitch_rad = 0.1;
  bad.upper_body.left_arm_rad[2] = std::numeric_limits<double>::quiet_NaN();
  loop.Step(bad);
  EXPECT_NE(loop.out().debug.faults & kFaultRequest, 0u);
  // the last valid request stays in force: the head stays at the limit
  EXPECT_EQ(Q(loop.out().joint_target, Joint::kHeadPitch), q_max);
}

TEST(UpperBodyRequest, UpdateStaysAllocationFree) {
  EchoLoop loop{Params{}};
  for (int i = 0; i < kSecond; ++i) loop.Step(Stand());
  const long before = testing::AllocationCount();
  for (int i = 0; i < 2 * kSecond; ++i) loop.Step(WithUpperBody(Speed(0.15, 0.0, 0.2)));
  EXPECT_EQ(testing::AllocationCount() - before, 0);
}

// The parameters the run-time change test switches to: the posture's (CoM height, feet apart,
// torso pitch, arms) and a gain.
Params Changed() {
  Params p;
  p.stance.com_height -= 0.012;
  p.stance.foot_y += 0.006;
  p.stance.torso_pitch += 0.05;
  p.stance.arm_shoulder_roll += 0.1;
  p.observer.max_error *= 2.0;
  return p;
}

// Every visited value (doubles, ints, bools) equal; names the first that is not.
::testing::AssertionResult SameParams(const Params& a, const Params& b) {
  std::vector<double> values;
  VisitParams(a, [&](const char*, const auto& v, ParamRange, const char*) {
    values.push_back(static_cast<double>(v));
  });
  std::size_t i = 0;
  const char* first_difference = nullptr;
  VisitParams(b, [&](const char* key, const auto& v, ParamRange, const char*) {
    if (values[i++] != static_cast<double>(v) && first_difference == nullptr)
      first_difference = key;
  });
  if (first_difference == nullptr) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "first difference: " << first_difference;
}

TEST(SetParams, RefusesWhatCannotChangeAndKeepsItsParameters) {
  EchoLoop loop{Params{}};
  for (int i = 0; i < kSecond; ++i) loop.Step(Stand());
  Params v5;
  v5.robot_version = 5;
  EXPECT_STREQ(loop.engine().SetParams(v5).key, "robot_version");
  Params cycle;
  cycle.cycle_time = 0.010;
  EXPECT_STREQ(loop.engine().SetParams(cycle).key, "cycle_time");
  Params bad;
  bad.stance.com_height = 1.0;
  EXPECT_STREQ(loop.engine().SetParams(bad).key, "stance.com_height");
  for (int i = 0; i < kSecond; ++i) loop.Step(Stand());
  EXPECT_TRUE(SameParams(loop.engine().params(), Params{}));
}

TEST(SetParams, TakenOverAtTheNextSupportChangeAndBlendedWithoutAJump) {
  const Params old_params;
  const Params new_params = Changed();
  EchoLoop loop{old_params};
  const WalkRequest walk = Speed(0.15, 0.0, 0.0);
  for (int i = 0; i < 3 * kSecond; ++i) loop.Step(walk);
  // the largest change of a joint target per cycle while walking (the last second) [rad]
  double walk_step = 0.0;
  LolaJointArray last = loop.out().joint_target;
  for (int i = 0; i < kSecond; ++i) {
    loop.Step(walk);
    for (int j = 0; j < kNumLolaJoints; ++j) {
      walk_step = std::max(walk_step, std::abs(loop.out().joint_target[j] - last[j]));
    }
    last = loop.out().joint_target;
  }
  // the stand postures of the two sets differ by a jump far beyond a cycle's motion
  const LolaJointArray stand_old = loop.engine().StandPosture();
  const LolaJointArray stand_new = WalkingEngine(new_params).StandPosture();
  double posture_change = 0.0;
  for (int j = 0; j < kNumLolaJoints; ++j) {
    posture_change = std::max(posture_change, std::abs(stand_new[j] - stand_old[j]));
  }
  ASSERT_GT(posture_change, 3.0 * walk_step);

  // mid-phase: nothing changes until the support leg does
  while (loop.out().phase > 0.5 || loop.out().phase < 0.2) loop.Step(walk);
  const long allocations = testing::AllocationCount();
  EXPECT_EQ(loop.engine().SetParams(new_params).key, nullptr);
  EXPECT_EQ(testing::AllocationCount() - allocations, 0);
  const SupportLeg support = loop.out().support_leg;
  int cycles_to_change = 0;
  while (loop.out().support_leg == support) {
    loop.Step(walk);
    EXPECT_TRUE(SameParams(loop.engine().params(), old_params)) << "at cycle " << cycles_to_change;
    ++cycles_to_change;
    ASSERT_LT(cycles_to_change, kSecond);
  }
  // the blend: no joint moves faster than the walk's own motion plus the posture change spread
  // over the blend (0.5 s; the smoothstep's slope peaks at 1.5 times the mean)
  const double blend_step = 1.5 * posture_change * old_params.cycle_time / 0.5;
  double max_step = 0.0;
  last = loop.out().joint_target;
  for (int i = 0; i < kSecond; ++i) {
    loop.Step(walk);
    for (int j = 0; j < kNumLolaJoints; ++j) {
      max_step = std::max(max_step, std::abs(loop.out().joint_target[j] - last[j]));
    }
    last = loop.out().joint_target;
    ASSERT_EQ(loop.out().debug.faults & kFaultNonFinite, 0u);
  }
  EXPECT_LE(max_step, walk_step + blend_step);
  EXPECT_LT(max_step, posture_change);
  // after the blend: exactly the new set, and its stand posture once at rest
  EXPECT_TRUE(SameParams(loop.engine().params(), new_params));
  for (int i = 0; i < 5 * kSecond; ++i) loop.Step(Stand());
  EXPECT_EQ(loop.out().state, WalkState::kStanding);
  const LolaJointArray standing = loop.out().joint_target;
  const LolaJointArray stand = loop.engine().StandPosture();
  for (int j = 0; j < kNumLolaJoints; ++j) {
    EXPECT_EQ(stand[j], stand_new[j]) << JointName(static_cast<Joint>(j));
  }
  // at rest the CoM sits where the new stand puts it, to the placement's tolerance (the joints
  // then differ by up to a few 1e-5 rad: the placement stops within its tolerance, from another
  // start), and the upper body is the new stance's exactly
  EXPECT_LT((ComBetweenSoles(standing) - ComBetweenSoles(stand)).norm(),
            2.0 * body::kComPlacementTolerance);
  EXPECT_EQ(Q(standing, Joint::kLShoulderRoll), new_params.stance.arm_shoulder_roll);
  for (int j = 0; j < kNumLolaJoints; ++j) {
    EXPECT_NEAR(standing[j], stand[j], 1e-3) << JointName(static_cast<Joint>(j));
  }
}

TEST(SetParams, WhileStandingBlendsAtOnce) {
  EchoLoop loop{Params{}};
  for (int i = 0; i < 2 * kSecond; ++i) loop.Step(Stand());
  const Params new_params = Changed();
  ASSERT_EQ(loop.engine().SetParams(new_params).key, nullptr);
  loop.Step(Stand());
  // the first cycle is already on the way: the CoM height between the two
  const double h = loop.engine().params().stance.com_height;
  EXPECT_LT(h, Params{}.stance.com_height);
  EXPECT_GT(h, new_params.stance.com_height);
  for (int i = 0; i < kSecond; ++i) loop.Step(Stand());
  EXPECT_TRUE(SameParams(loop.engine().params(), new_params));
}

}  // namespace
}  // namespace lipmwalk
